#!/bin/sh
# lutra render: the default run writes out/chart.exr and out/chart.png in the current folder;
# every path renders; outputs, AOVs and dumps; bad flags and values fail with messages.
. "$(dirname "$0")/lib.sh"

# small maps keep each render quick (the default run uses the full defaults)
F="--lspec-size 32 --env studio:256x128"
D="$T/cwd"
mkdir -p "$D"
if (cd "$D" && "$LUTRA" render --quiet >"$T/def.out" 2>"$T/def.err"); then pass "render default exits 0"; else fail "render default exits 0" "$(head -5 "$T/def.err")"; fi
[ -s "$D/out/chart.exr" ] && pass "default writes out/chart.exr" || fail "default writes out/chart.exr"
[ -s "$D/out/chart.png" ] && pass "default writes out/chart.png" || fail "default writes out/chart.png"
if grep -q -E '^chart 1280x720 si-u16 [a-z0-9]+ [0-9]+ threads?: [0-9.]+ ms/frame' "$T/def.out"; then pass "default prints ms/frame, size, path, backend"
else fail "default prints ms/frame, size, path, backend" "$(head -3 "$T/def.out")"; fi
if command -v exrheader >/dev/null 2>&1; then
  if exrheader "$D/out/chart.exr" >"$T/hdr" 2>&1 && grep -q "(0 0) - (1279 719)" "$T/hdr"; then pass "exrheader reads out/chart.exr"
  else fail "exrheader reads out/chart.exr" "$(head -5 "$T/hdr")"; fi
else skip "exrheader reads out/chart.exr" "exrheader not installed"; fi
ls "$D/out" | grep -q tmp && fail "no temporary files left" || pass "no temporary files left"

for p in si-f32 si-f16 si-u8; do
  expect_out "path $p" "^chart 96x64 $p " "$LUTRA" render $F --path "$p" --size 96x64 --quiet -o "$T/$p.exr"
done
expect_out "path is" "^chart 64x36 is " "$LUTRA" render $F --path is --spp 2 --size 64x36 --quiet -o "$T/is.exr"
expect_out "path fis" "^chart 64x36 fis " "$LUTRA" render $F --path fis --spp 4 --size 64x36 --quiet -o "$T/fis.exr"
expect_out "is original model" "^chart 48x27 is " "$LUTRA" render $F --path is --model original --spp 1 --size 48x27 --quiet -o "$T/iso.exr"
expect_out "scalar backend" "si-u16 scalar 1 thread" "$LUTRA" render $F --simd scalar --threads 1 --size 96x64 --quiet -o "$T/sc.exr"
expect_out "extremes scene" "^extremes " "$LUTRA" render $F --scene extremes --path si-u8 --size 96x64 --quiet -o "$T/ex.exr"
# finite everywhere: lutra render refuses to write a framebuffer holding a NaN or Inf (exit 1)
for p in si-f32 si-f16 si-u16 is fis; do
  expect_out "extremes finite on $p" "^extremes 48x27 $p " "$LUTRA" render $F --scene extremes --path "$p" --spp 1 --size 48x27 --quiet -o "$T/ex-$p.exr"
done
expect_out "frames median" "median of 3" "$LUTRA" render $F --frames 3 --size 96x64 -o "$T/fr.exr"
expect_out "tables bytes reported" "tables: [0-9.]+ KB \\(D slices" "$LUTRA" render $F --size 96x64 -o "$T/tb.exr"
# L_ms / L_d: the small maps by default, SH9 on request (docs/accuracy.md)
expect_out "env-diffuse map default" "L_ms/L_d [0-9.]+ KB [0-9]+ maps 32x32" "$LUTRA" render $F --size 96x64 -o "$T/dm.exr"
expect_out "env-diffuse sh9" "source [0-9.]+ KB, SH [0-9.]+ KB\\)" "$LUTRA" render $F --env-diffuse sh9 --size 96x64 -o "$T/ds.exr"
expect_fail "env-diffuse bad value" "env-diffuse" "$LUTRA" render $F --env-diffuse sh3 --size 96x64 -o "$T/db.exr"

expect_ok "aov layers" "$LUTRA" render $F --size 96x64 --quiet --aov depth,normal,id,overdraw --float -o "$T/aov.exr"
if command -v exrheader >/dev/null 2>&1; then
  exrheader "$T/aov.exr" >"$T/aovh" 2>&1
  ok=1; for c in Z windowDepth N.X N.Y N.Z instanceId triangleId overdraw; do grep -q "^ *$c," "$T/aovh" || ok=0; done
  [ $ok = 1 ] && pass "aov layers in the EXR" || fail "aov layers in the EXR" "$(grep -E '^ +[A-Za-z.]+,' "$T/aovh" | tr '\n' ' ')"
  grep -q "R, 32-bit floating-point" "$T/aovh" && pass "--float stores float" || fail "--float stores float"
else skip "aov layers in the EXR" "exrheader not installed"; fi

expect_ok "png and dump" "$LUTRA" render $F --size 96x64 --quiet --png "$T/a.png" --dump "$T/a.raw" --dump-format rgb565 --exposure 1
[ -s "$T/a.png" ] && pass "png written" || fail "png written"
if [ -f "$T/a.raw" ] && [ "$(wc -c <"$T/a.raw")" -eq $((96 * 64 * 2)) ] && grep -q '"rgb565"' "$T/a.raw.json"; then pass "rgb565 dump + sidecar"
else fail "rgb565 dump + sidecar"; fi

# determinism through the command: same bytes for 1 and 2 threads
"$LUTRA" render $F --size 96x64 --quiet --threads 1 --float -o "$T/t1.exr" >/dev/null 2>&1
"$LUTRA" render $F --size 96x64 --quiet --threads 2 --float -o "$T/t2.exr" >/dev/null 2>&1
cmp -s "$T/t1.exr" "$T/t2.exr" && pass "1 and 2 threads write the same EXR bytes" || fail "1 and 2 threads write the same EXR bytes"

expect_fail "unknown path" "path" "$LUTRA" render $F --path si-u4 --size 8x8
expect_fail "bad size" "size" "$LUTRA" render $F --size 0x10
expect_fail "bad spp" "spp" "$LUTRA" render $F --path is --spp 0
expect_fail "unknown aov" "unknown layer 'colour'" "$LUTRA" render $F --aov depth,colour -o "$T/x.exr"
expect_fail "unknown diffuse model" "bad value 'exact' for --model" "$LUTRA" render $F --model exact
# every si path renders every diffuse variant (issue 19), and they differ where the chart has g > 0
for m in reduced bound albedo original; do
  "$LUTRA" render $F --path si-u16 --model $m --size 64x36 --hash --quiet -o "$T/m_$m.exr" 2>/dev/null | sed -n 's/^hash rgba //p' > "$T/m_$m.hash"
done
[ -s "$T/m_reduced.hash" ] && [ "$(cat "$T"/m_*.hash | sort -u | wc -l)" -eq 4 ] && pass "si-u16 renders 4 distinct diffuse variants" \
  || fail "si-u16 renders 4 distinct diffuse variants"
expect_out "si-fixed renders the bound variant" "^chart 48x27 si-fixed " "$LUTRA" render $F --path si-fixed --model bound --size 48x27 --quiet -o "$T/fxb.exr"
expect_fail "unknown scene" "nosuchscene" "$LUTRA" render $F --scene nosuchscene.lutra --size 8x8
expect_fail "missing env file" "nosuch.exr" "$LUTRA" render --env "$T/nosuch.exr" --size 8x8
expect_fail "unknown flag" "--bogus" "$LUTRA" render --bogus
expect_fail "unwritable output" "out|No such|cannot" "$LUTRA" render $F --size 8x8 --quiet -o "$T/nodir/x.exr"
[ ! -e "$T/nodir" ] && pass "failed write leaves nothing" || fail "failed write leaves nothing"
