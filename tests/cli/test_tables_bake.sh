#!/bin/sh
# lutra tables bake and render --tables DIR: renders from baked files are byte-identical to
# run-time baking (the --hash of the float framebuffer), and a set baked for anything else is
# refused with the field that differs. tests/cli/ltset.py reads the files from
# docs/tables-format.md alone.
. "$(dirname "$0")/lib.sh"
S="$(cd "$(dirname "$0")/../.." && pwd)/scenes"
PY="$(dirname "$0")/ltset.py"
F="--lspec-size 32 --env studio:256x128"
R="--size 96x64 --quiet --hash"

expect_ok "bake chart si-u16, si-fixed, si-f16, si-u8" "$LUTRA" tables bake --scene chart $F --path si-u16,si-fixed,si-f16,si-u8 -o "$T/chart" --quiet
for p in si-u16 si-fixed si-f16 si-u8; do
  "$LUTRA" render --scene chart $F --path $p $R -o "$T/a.exr" | grep '^hash rgba' >"$T/run.h"
  "$LUTRA" render --scene chart $F --path $p $R --tables "$T/chart" -o "$T/b.exr" | grep '^hash rgba' >"$T/baked.h"
  if [ -s "$T/run.h" ] && cmp -s "$T/run.h" "$T/baked.h"; then pass "chart $p: baked render is byte-identical to run-time baking"
  else fail "chart $p: baked render is byte-identical" "$(cat "$T/run.h") vs $(cat "$T/baked.h")"; fi
done
expect_ok "bake single.scene si-f32" "$LUTRA" tables bake --scene "$S/single.scene" $F --path si-f32 -o "$T/single" --quiet
a=$("$LUTRA" render --scene "$S/single.scene" $F --path si-f32 $R -o "$T/a.exr" | grep '^hash rgba')
b=$("$LUTRA" render --scene "$S/single.scene" $F --path si-f32 $R --tables "$T/single" -o "$T/b.exr" | grep '^hash rgba')
[ -n "$a" ] && [ "$a" = "$b" ] && pass "single si-f32: baked render is byte-identical" || fail "single si-f32: baked render is byte-identical" "$a vs $b"
# the measuring verbs read them too
# the measuring verbs read them too (bench has no --lspec-size: a set at the default 256)
expect_ok "bake single.scene si-u16 at the default L_spec size" "$LUTRA" tables bake --scene "$S/single.scene" --env studio:256x128 -o "$T/s256" --quiet
expect_out "bench reads --tables" "si-u16" "$LUTRA" bench --scene "$S/single.scene" --env studio:256x128 --paths si-u16 --threads 1 --simd scalar --frames 1 --warmup 0 --rounds 1 --size 64x36 --tables "$T/s256" --quiet
expect_fail "bench refuses a set for another scene" "baked for other materials" "$LUTRA" bench --scene chart --env studio:256x128 --paths si-u16 --threads 1 --simd scalar --frames 1 --warmup 0 --rounds 1 --size 64x36 --tables "$T/s256" --quiet

# an independent reader accepts the file and sees the blobs the format lists
if python3 "$PY" "$T/chart/si-u16.ltset" >"$T/ls.out" 2>&1 && grep -q '^blob lspec.data u32 ' "$T/ls.out" && grep -q '^blob mat.sh f32 49x54 ' "$T/ls.out"; then
  pass "ltset.py reads the file from the document"
else fail "ltset.py reads the file from the document" "$(head -3 "$T/ls.out")"; fi

# refusals, each naming what differs
expect_fail "refuses other materials" "baked for other materials" "$LUTRA" render --scene "$S/single.scene" $F --path si-u16 $R --tables "$T/chart" -o "$T/c.exr"
expect_fail "refuses another environment" "baked under another environment" "$LUTRA" render --scene chart --lspec-size 32 --env studio:128x64 --path si-u16 $R --tables "$T/chart" -o "$T/c.exr"
expect_fail "refuses a path it was not baked for" "si-f32.ltset.*bake it with: lutra tables bake" "$LUTRA" render --scene chart $F --path si-f32 $R --tables "$T/chart" -o "$T/c.exr"
expect_fail "refuses another L_spec size" "L_spec size 32, not 64" "$LUTRA" render --scene chart --lspec-size 64 --env studio:256x128 --path si-u16 $R --tables "$T/chart" -o "$T/c.exr"
expect_fail "refuses another L format" "L_spec format" "$LUTRA" render --scene chart $F --lformat f32 --path si-u16 $R --tables "$T/chart" -o "$T/c.exr"
expect_fail "refuses another reflection" "reflect taps, not mirror" "$LUTRA" render --scene chart $F --reflect mirror --path si-u16 $R --tables "$T/chart" -o "$T/c.exr"
mkdir -p "$T/old"
python3 "$PY" "$T/chart/si-u16.ltset" --set-code "lutra 0.0.1 (0000000)" "$T/old/si-u16.ltset"
expect_fail "refuses another code version" "baked by another code version \(lutra 0.0.1" "$LUTRA" render --scene chart $F --path si-u16 $R --tables "$T/old" -o "$T/c.exr"
cp "$T/chart/si-u16.ltset" "$T/old/si-u16.ltset"
printf 'X' | dd of="$T/old/si-u16.ltset" bs=1 seek=5000 conv=notrunc 2>/dev/null
expect_fail "refuses a damaged file" "checksum mismatch" "$LUTRA" render --scene chart $F --path si-u16 $R --tables "$T/old" -o "$T/c.exr"
head -c 3000 "$T/chart/si-u16.ltset" >"$T/old/si-u16.ltset"
expect_fail "refuses a truncated file" "truncated" "$LUTRA" render --scene chart $F --path si-u16 $R --tables "$T/old" -o "$T/c.exr"
printf 'not a table' >"$T/old/si-u16.ltset"
expect_fail "refuses another file" "not a lutra tables file" "$LUTRA" render --scene chart $F --path si-u16 $R --tables "$T/old" -o "$T/c.exr"
expect_fail "bake needs -o" "-o DIR is required" "$LUTRA" tables bake --scene chart
expect_fail "bake refuses a non-si path" "'is' is not an si path" "$LUTRA" tables bake --scene chart --path is -o "$T/x"
