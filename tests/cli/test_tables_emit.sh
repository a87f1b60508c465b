#!/bin/sh
# lutra tables emit-c: the emitted C compiles into a program that links only the core library
# (liblutra.a beside the lutra binary) and renders the chart with si-fixed bit-identically to the
# host's `lutra render --path si-fixed --hash` (tests/emit/emit_render.c).
. "$(dirname "$0")/lib.sh"
SRC="$(cd "$(dirname "$0")/../.." && pwd)"
LIB="$(dirname "$LUTRA")/liblutra.a"
CC=${CC:-cc}
F="--lspec-size 32 --env studio:256x128"
if ! command -v "$CC" >/dev/null 2>&1 || [ ! -f "$LIB" ]; then
  skip "emit-c program" "no C compiler or no $LIB"
  exit 0
fi
# emitted PATH OUT PROG: emit-c --path PATH to $T/OUT, compile it into $T/PROG with the core-only
# program, and compare its chart hash with the host render's at two sizes
emitted() {
  path=$1 out=$2 prog=$3
  id=$(echo "$out" | tr 'a-z' 'A-Z')
  expect_ok "emit-c --path $path chart" "$LUTRA" tables emit-c --scene chart $F --path "$path" -o "$T/$out" --quiet
  [ -s "$T/$out.c" ] && [ -s "$T/$out.h" ] && pass "emit-c $path writes OUT.c and OUT.h" || fail "emit-c $path writes OUT.c and OUT.h"
  # LT_TEST_SAN: the sanitizer flags the library was built with (scripts/sanitize.sh), else empty
  # shellcheck disable=SC2086
  if "$CC" -std=c11 -O1 -Wall -Wextra -Werror ${LT_TEST_SAN:-} -D_POSIX_C_SOURCE=200809L -I"$SRC" -I"$T" "-DEMITTED_H=\"$out.h\"" \
       -DEMITTED_N="${id}_NBLOBS" -DEMITTED_BLOBS="${out}_blobs" -o "$T/$prog" "$SRC/tests/emit/emit_render.c" \
       "$T/$out.c" "$LIB" -lm -lpthread 2>"$T/cc.err"; then
    pass "the emitted $path tables compile with a core-only program (-Wall -Wextra -Werror)"
  else fail "the emitted $path tables compile with a core-only program" "$(head -5 "$T/cc.err")"; fi
  for sz in "96 64" "160 90"; do
    set -- $sz
    o=$("$T/$prog" "$1" "$2" 2>&1)
    a=$(echo "$o" | grep '^hash rgba')
    b=$("$LUTRA" render --scene chart $F --path "$path" --size "${1}x${2}" --hash --quiet -o "$T/h.exr" | grep '^hash rgba')
    # the float set's program names the path it chose from the set's D format
    if [ -n "$a" ] && [ "$a" = "$b" ] && { [ "$path" = si-fixed ] || echo "$o" | grep -q "^path $path\$"; }; then
      pass "emitted $path chart ${1}x${2} is bit-identical to the host render"
    else fail "emitted $path chart ${1}x${2} is bit-identical" "emitted: $o, host: $b"; fi
  done
}
emitted si-fixed tables_chart er
# --path si-u16: the float set as const arrays, read by lt_si_from_blobs and lent to the si-u16 path
emitted si-u16 tables_u16 eru
# and it is not the si-fixed image (the two programs really read different sets)
a=$("$T/eru" 96 64 | grep '^hash rgba'); b=$("$T/er" 96 64 | grep '^hash rgba')
[ -n "$a" ] && [ "$a" != "$b" ] && pass "the si-u16 and si-fixed programs render different images" || fail "si-u16 vs si-fixed programs" "$a / $b"
expect_fail "emit-c refuses a path without tables" "--path is: emit-c writes an si path's tables" "$LUTRA" tables emit-c --scene chart --path is -o "$T/x"
# only the levels some material reads: single.scene (s = 0.3 of 11 levels) keeps 2
expect_out "emit-c single keeps the mirror level and s = 0.3 only" "in 2 of 11 levels" "$LUTRA" tables emit-c --scene "$SRC/scenes/single.scene" $F -o "$T/tables_single"
# what emit-c writes is what the plan computes from its formulas (render/si_plan.c), byte for byte
e=$(sed -n 's/.*: [0-9]* blobs, \([0-9]*\) bytes of tables.*/\1/p' "$T/out")
"$LUTRA" tables plan --scene "$SRC/scenes/single.scene" --path si-fixed --lspec-size 32 --json "$T/plan.json"
p=$(sed -n 's/.*"total_plan_bytes": \([0-9]*\).*/\1/p' "$T/plan.json")
[ -n "$e" ] && [ "$e" = "$p" ] && pass "emit-c writes the plan's bytes ($e)" || fail "emit-c writes the plan's bytes" "emitted $e, plan $p"
expect_fail "emit-c needs -o" "-o OUT is required" "$LUTRA" tables emit-c --scene chart
