# lutra dump: pattern -> info -> convert (PNG, EXR), sidecar and argument errors, and dump scene on
# the built-ins, the scene files and broken scene files.
. "$(dirname "$0")/lib.sh"
SRC=$(cd "$(dirname "$0")/../.." && pwd)

for f in rgb565 rgba8888 rgba16f; do
  expect_ok "pattern $f" "$LUTRA" dump pattern --format $f --size 33x17 -o "$T/p_$f.raw"
  [ -f "$T/p_$f.raw.json" ] && pass "sidecar beside $f" || fail "sidecar beside $f"
  expect_out "info $f" "format: +$f" "$LUTRA" dump info "$T/p_$f.raw"
  expect_ok "convert $f to png" "$LUTRA" dump convert "$T/p_$f.raw" -o "$T/p_$f.png"
  expect_ok "convert $f to exr" "$LUTRA" dump convert "$T/p_$f.raw" -o "$T/p_$f.exr"
  head -c 8 "$T/p_$f.png" | od -An -c | grep -q 'P   N   G' && pass "png magic $f" || fail "png magic $f"
  head -c 4 "$T/p_$f.exr" | od -An -tx1 | grep -q '76 2f 31 01' && pass "exr magic $f" || fail "exr magic $f"
done
# sizes: 33 * 17 pixels at 2, 4 and 8 bytes
[ "$(wc -c < "$T/p_rgb565.raw")" -eq 1122 ] && pass "rgb565 size" || fail "rgb565 size"
[ "$(wc -c < "$T/p_rgba16f.raw")" -eq 4488 ] && pass "rgba16f size" || fail "rgba16f size"
expect_ok "padded stride" "$LUTRA" dump pattern --format rgb565 --size 33x17 --stride 68 -o "$T/s.raw"
expect_out "padded stride info" "stride: +68 bytes" "$LUTRA" dump info "$T/s.raw"
expect_fail "stride too small" "stride 10 is outside 66" "$LUTRA" dump pattern --size 33x17 --stride 10 -o "$T/bad.raw"
[ ! -e "$T/bad.raw" ] && pass "no file after a failed write" || fail "no file after a failed write"
# EXR from rgba16f is readable by the env tools too
if command -v exrheader >/dev/null 2>&1; then
  expect_out "exrheader reads the converted EXR" "channels" exrheader "$T/p_rgba16f.exr"
fi

# sidecar errors
cp "$T/p_rgb565.raw" "$T/t.raw"
expect_fail "missing sidecar" "cannot open the sidecar .*t.raw.json" "$LUTRA" dump convert "$T/t.raw" -o "$T/t.png"
sed 's/"rgb565"/"rgb999"/' "$T/p_rgb565.raw.json" > "$T/t.raw.json"
expect_fail "unknown format" "t.raw.json: unknown format 'rgb999'" "$LUTRA" dump convert "$T/t.raw" -o "$T/t.png"
sed 's/"height": 17/"height": 18/' "$T/p_rgb565.raw.json" > "$T/t.raw.json"
expect_fail "size disagrees" "1122 bytes, but the sidecar says stride 66 x height 18 = 1188" "$LUTRA" dump info "$T/t.raw"
grep -v '"width"' "$T/p_rgb565.raw.json" > "$T/t.raw.json"
expect_fail "missing field" "missing field 'width'" "$LUTRA" dump info "$T/t.raw"
[ ! -e "$T/t.png" ] && pass "no png after failures" || fail "no png after failures"
expect_fail "unknown output type" "expected a .png or .exr" "$LUTRA" dump convert "$T/p_rgb565.raw" -o "$T/x.bmp"
expect_fail "convert without -o" "missing -o" "$LUTRA" dump convert "$T/p_rgb565.raw"
expect_fail "convert without input" "missing the FILE.raw" "$LUTRA" dump convert -o "$T/x.png"
expect_fail "unknown subverb" "unknown subverb 'frobnicate'" "$LUTRA" dump frobnicate
expect_fail "bad format choice" "rgb999" "$LUTRA" dump pattern --format rgb999 -o "$T/x.raw"

# scenes
expect_out "dump scene chart" "camera eye 0 0 25.5 target 0 0 0 up 0 1 0 fov 40 near 0.100000001 far 100" \
  "$LUTRA" dump scene chart
"$LUTRA" dump scene chart > "$T/chart.scene" 2>/dev/null
[ "$(grep -c '^instance sphere' "$T/chart.scene")" -eq 49 ] && pass "chart has 49 spheres" || fail "chart has 49 spheres"
expect_out "chart segments" "mesh sphere sphere 128" "$LUTRA" dump scene chart --segments 128
expect_ok "scene file of the chart" "$LUTRA" dump scene "$SRC/scenes/chart.scene"
"$LUTRA" dump scene "$SRC/scenes/chart.scene" | tail -n +2 > "$T/a" 2>/dev/null
"$LUTRA" dump scene chart | tail -n +2 > "$T/b" 2>/dev/null
cmp -s "$T/a" "$T/b" && pass "chart file = built-in" || fail "chart file = built-in"
expect_ok "extremes loads" "$LUTRA" dump scene extremes --load
if [ -d "$DATA/meshes" ]; then
  expect_ok "bunny loads" env LUTRA_DATA="$DATA" "$LUTRA" dump scene bunny --load
  grep -q "2844 triangles" "$T/err" && pass "bunny triangles" || fail "bunny triangles"
  expect_ok "example scene" env LUTRA_DATA="$DATA" "$LUTRA" dump scene "$SRC/scenes/example.scene" --load
else
  skip "bunny loads" "no shared data at $DATA"
fi
expect_fail "data folder missing" "LUTRA_DATA=/nonexistent/x" env LUTRA_DATA=/nonexistent/x "$LUTRA" dump scene dragon
expect_fail "unknown scene" "'nosuch' is neither a built-in scene" "$LUTRA" dump scene nosuch
printf 'size 64 64\nmaterial m roughness abc\n' > "$T/bad.scene"
expect_fail "scene error names file:line:col" "bad.scene:2:22: expected a number for roughness, got 'abc'" \
  "$LUTRA" dump scene "$T/bad.scene"
printf 'mesh s sphere 8\nmaterial m\ninstance s nope\n' > "$T/bad.scene"
expect_fail "undefined material" "bad.scene:3:12: undefined material 'nope'" "$LUTRA" dump scene "$T/bad.scene"
expect_fail "missing scene file" "nosuch.scene: cannot open" "$LUTRA" dump scene "$T/nosuch.scene"
expect_ok "dump scene -o" "$LUTRA" dump scene extremes -o "$T/e.scene"
expect_ok "written scene parses" "$LUTRA" dump scene "$T/e.scene"
