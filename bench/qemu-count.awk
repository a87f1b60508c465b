# bench/qemu-count.awk: guest instructions executed, from the log of
#   qemu-<arch> -d nochain,in_asm,exec -D FILE prog ...
# in_asm prints each translation block (TB) once, when it is translated: "IN: [symbol]" then one
# line "0xADDR:  bytes  insn" per guest instruction. exec prints "Trace N: 0xHOST [a/PC/b/c] ..."
# each time a TB starts executing; nochain disables TB chaining, so every executed TB prints one.
# The count is the sum over the Trace lines of the size of the TB starting at PC. Addresses are
# compared without 0x and leading zeros (armv7 prints 8 hex digits, aarch64 16).
# Prints "insns traces missing resized": missing = Trace lines whose PC had no listing (should be
# 0), resized = listings of an already listed PC with another size (a retranslation that could
# make a count ambiguous; should be 0).
function norm(a) { sub(/^0x/, "", a); sub(/:$/, "", a); sub(/^0+/, "", a); return tolower(a) }
function close_tb() {
  if (first != "") {
    if ((first in size) && size[first] != n) resized++
    size[first] = n
  }
  inblk = 0; first = ""
}
/^IN:/ { close_tb(); inblk = 1; n = 0; next }
inblk && /^0x[0-9a-fA-F]+:/ { if (first == "") first = norm($1); n++; next }
inblk { close_tb() }
/^Trace / { traces++; split($4, f, "/"); pc = norm(substr(f[2], 1)); if (pc in size) tot += size[pc]; else missing++ }
END { printf "%.0f %d %d %d\n", tot, traces, missing + 0, resized + 0 }
