#!/bin/sh
# scripts/check_nofp.sh OBJ... : proves object files hold no floating-point arithmetic or
# conversion instruction. Disassembles each object (objdump -d; the right cross objdump for
# aarch64 / armv7 objects, chosen from the ELF header; OBJDUMP overrides) and rejects:
#   x86:     SSE/AVX scalar and packed float arithmetic, compares, min/max, sqrt, rcp/rsqrt,
#            rounding, dot/horizontal ops (…ss/sd/ps/pd), every cvt*, FMA (vfmadd…/vfnmsub…),
#            and x87 (fadd, fmul, fld, fist, …);
#   aarch64: every f* instruction except fmov (register moves), scvtf/ucvtf;
#   armv7:   any .f16/.f32/.f64 data-type instruction except moves/loads/stores, every vcvt,
#            vsqrt/vdiv.
# Bitwise and move instructions on vector registers (movaps, xorps, pand, fmov, vmov) are
# allowed: they do not compute with floats. Prints "file: function: instruction" for each
# offence and exits 1 if there is any; exits 2 on usage errors or an unreadable object.
# Arguments may be globs (quoted or not); directories are searched for *.o.
set -u
if [ $# -eq 0 ]; then echo "usage: $0 OBJ|DIR|GLOB..." >&2; exit 2; fi

elf_machine() { # e_machine (little-endian ELF): 62 x86-64, 3 i386, 183 aarch64, 40 arm
  od -An -tu2 -j18 -N2 "$1" 2>/dev/null | tr -d ' '
}

bad=0; checked=0
check_one() {
  f=$1
  m=$(elf_machine "$f")
  case "$m" in
    62|3) od_=${OBJDUMP:-objdump}; arch=x86 ;;
    183) od_=${OBJDUMP:-aarch64-linux-gnu-objdump}; arch=a64 ;;
    40) od_=${OBJDUMP:-arm-linux-gnueabihf-objdump}; arch=a32 ;;
    *) echo "$f: not an ELF object this script knows (e_machine '$m')" >&2; return 2 ;;
  esac
  command -v "$od_" >/dev/null 2>&1 || od_=objdump
  out=$("$od_" -d --no-show-raw-insn "$f" 2>&1) || { echo "$f: $od_ failed: $out" >&2; return 2; }
  hits=$(printf '%s\n' "$out" | awk -v arch="$arch" -v file="$f" '
    /^[0-9a-f]+ <.*>:$/ { fn = $2; gsub(/[<>:]/, "", fn); next }
    /^ *[0-9a-f]+:\t/ {
      line = $0; sub(/^ *[0-9a-f]+:\t/, "", line)
      split(line, w, /[ \t]+/); op = w[1]
      if (op ~ /^(rep|repz|repnz|lock|data16|bnd|notrack)$/) op = w[2]
      bad = 0
      if (arch == "x86") {
        if (op ~ /^v?(add|sub|mul|div|sqrt|min|max|rcp|rsqrt|round|hadd|hsub|addsub|dp|cmp[a-z]*|u?comi|fixupimm|getexp|getmant|scalef|range|reduce)(ss|sd|ps|pd|sh|ph)$/) bad = 1
        else if (op ~ /^v?cvt/) bad = 1
        else if (op ~ /^vf(n?m(add|sub)|maddsub|msubadd)/) bad = 1
        else if (op ~ /^f(add|sub|subr|mul|div|divr|sqrt|ld|ld1|ldz|ldpi|ldl2e|ldl2t|ldlg2|ldln2|st|stp|ist|istp|isttp|ild|iadd|isub|isubr|imul|idiv|idivr|icom|icomp|com|comp|compp|comi|comip|ucom|ucomp|ucompp|ucomi|ucomip|chs|abs|rndint|scale|sin|cos|sincos|ptan|patan|yl2x|yl2xp1|2xm1|prem|prem1|xtract|cmov[a-z]*|tst|xam)[pslt]*$/) bad = 1
      } else if (arch == "a64") {
        if (op ~ /^f/ && op != "fmov") bad = 1
        else if (op ~ /^[su]cvtf$/) bad = 1
      } else {
        if (op ~ /\.f(16|32|64)/ && op !~ /^(vmov|vldr|vstr|vld[1-4]|vst[1-4]|vldm|vstm|vpush|vpop|vdup|vext|vswp|vtrn|vzip|vuzp|vrev)/) bad = 1
        else if (op ~ /^vcvt/ || op ~ /^v(sqrt|div)/) bad = 1
      }
      if (bad) printf "%s: %s: %s\n", file, fn, line
    }')
  checked=$((checked + 1))
  if [ -n "$hits" ]; then printf '%s\n' "$hits"; return 1; fi
  return 0
}

set -f
for a in "$@"; do
  set +f
  for f in $a; do
    if [ -d "$f" ]; then list=$(find "$f" -name '*.o' | sort); else list=$f; fi
    for g in $list; do
      if [ ! -r "$g" ]; then echo "$g: cannot read" >&2; exit 2; fi
      check_one "$g"; rc=$?
      [ $rc -eq 2 ] && exit 2
      [ $rc -ne 0 ] && bad=$((bad + 1))
    done
  done
  set -f
done
set +f
if [ "$bad" -ne 0 ]; then echo "check_nofp: floating-point instructions in $bad of $checked object(s)" >&2; exit 1; fi
echo "check_nofp: $checked object(s) free of floating-point instructions"
