#!/bin/sh
# Outputs other tools understand (issue 18): JSON through the one escaping writer (hostile names,
# --json - alone on stdout, the metadata block), the render EXR's attributes and channels as
# exrheader (and oiiotool, when installed) shows them, every dump format read back from its
# sidecar alone, --fail-below gating with the worst pixel, LUTRA_THREADS, bench --peer's build
# folder, the equirect shape warning, and every file-writing verb naming its file.
. "$(dirname "$0")/lib.sh"
command -v python3 >/dev/null 2>&1 && PY=1 || PY=0
F="--lspec-size 32 --env studio:128x64"
HERE=$(cd "$(dirname "$0")" && pwd)

# ---- JSON ----
# a scene whose name holds a quote, a backslash, a control byte and a byte that is not UTF-8
N=$(printf 'we"ird\\na\001me\377')
printf 'material m\nmesh s sphere 8\ninstance s m\n' > "$T/$N.scene"
"$LUTRA" bench --scene "$T/$N.scene" --env studio:64x32 --paths si-u16 --threads 1 --simd scalar --frames 1 --rounds 1 \
  --warmup 0 --size 32x18 --json - >"$T/b.json" 2>"$T/b.err"
rc=$?
[ $rc -eq 0 ] && pass "bench --json - exits 0" || fail "bench --json - exits 0" "exit $rc: $(head -3 "$T/b.err")"
grep -q '^scene  *path' "$T/b.err" && pass "bench --json -: the table goes to stderr" || fail "bench --json -: the table goes to stderr"
if [ "$PY" = 1 ]; then
  if python3 - "$T/b.json" >"$T/py" 2>&1 <<'PYEOF'
import json, sys
raw = open(sys.argv[1], "rb").read()
raw.decode("utf-8")                     # valid UTF-8 whatever the name held
j = json.loads(raw)                     # and nothing but JSON on stdout
want = 'we"ird\\na\x01me\ufffd'         # the byte 0xff became U+FFFD, the rest survived
assert j["lutra"]["scene"] == want, repr(j["lutra"]["scene"])
assert j["results"][0]["scene"] == want
assert j["schema"] == "lutra-bench/2"
m = j["lutra"]["machine"]
assert m["arch"] and m["cores_online"] >= 1 and m["simd"] == "scalar", m
assert j["lutra"]["version"] and j["lutra"]["revision"] and j["lutra"]["environment"] == "studio:64x32"
PYEOF
  then pass "bench JSON escapes a hostile scene name"; else fail "bench JSON escapes a hostile scene name" "$(cat "$T/py")"; fi
else
  skip "bench JSON escapes a hostile scene name" "no python3"
fi
# error's JSON with an environment path holding a quote and a backslash
E=$(printf 'e"n\\v.exr')
"$LUTRA" env studio --size 64x32 -o "$T/$E" >/dev/null 2>&1
"$LUTRA" error --env "$T/$E" --size 32x18 --reference-spp 1 --spp 1 --paths si-u16 --no-noise --lspec-size 32 \
  --out "$T/errout" --cache "$T/cache" --threads 1 --json - >"$T/e.json" 2>"$T/e.err"
rc=$?
[ $rc -eq 0 ] && pass "error --json - exits 0" || fail "error --json - exits 0" "exit $rc: $(head -3 "$T/e.err")"
if [ "$PY" = 1 ]; then
  if python3 - "$T/e.json" "$T/$E" >"$T/py" 2>&1 <<'PYEOF'
import json, sys
j = json.load(open(sys.argv[1]))
assert j["schema"] == "lutra-error/2"
assert j["lutra"]["environment"] == sys.argv[2], (j["lutra"]["environment"], sys.argv[2])
assert j["lutra"]["machine"]["threads"] == 1
assert j["paths"][0]["path"] == "si-u16" and j["paths"][0]["pixels"] > 0
PYEOF
  then pass "error JSON: environment path escaped, machine and paths"; else fail "error JSON: environment path escaped, machine and paths" "$(cat "$T/py")"; fi
fi

# ---- EXR metadata and channels ----
expect_ok "render EXR with every AOV and --alpha" "$LUTRA" render $F --size 96x64 --quiet --aov depth,normal,id,overdraw --alpha \
  --path is --spp 2 --seed 7 -o "$T/m.exr"
if command -v exrheader >/dev/null 2>&1; then
  exrheader "$T/m.exr" >"$T/mh" 2>&1
  ok=1; miss=""
  for c in R G B A Z windowDepth N.X N.Y N.Z instanceId triangleId overdraw; do grep -q "^ *$c," "$T/mh" || { ok=0; miss="$miss $c"; }; done
  [ $ok = 1 ] && pass "exrheader: channels Z, N.X/N.Y/N.Z, instanceId, triangleId" || fail "exrheader: channels" "missing:$miss"
  ok=1; miss=""
  for a in 'software (type string): "lutra ' 'lutra:version (type string)' 'lutra:revision (type string)' \
           'lutra:path (type string): "is"' 'lutra:spp (type int): 2' 'lutra:seed (type int): 7' \
           'lutra:scene (type string): "chart"' 'lutra:environment (type string): "studio:128x64"' \
           'worldToCamera (type m44f)' 'worldToNDC (type m44f)' 'lutra:near (type float): 0.1' 'lutra:far (type float): 100'; do
    grep -qF "$a" "$T/mh" || { ok=0; miss="$miss [$a]"; }
  done
  [ $ok = 1 ] && pass "exrheader: software, version, revision, path, spp, seed, scene, environment, camera" || fail "exrheader: attributes" "missing:$miss"
  "$LUTRA" env studio --size 64x32 -o "$T/st.exr" >/dev/null 2>&1
  exrheader "$T/st.exr" 2>&1 | grep -q 'envmap (type envmap): latitude-longitude map' && pass "env studio: envmap latlong" || fail "env studio: envmap latlong"
else
  skip "exrheader: channels and attributes" "exrheader not installed (Debian package openexr)"
fi
if command -v oiiotool >/dev/null 2>&1; then
  oiiotool --info -v "$T/m.exr" >"$T/oi" 2>&1
  grep -q 'worldToCamera' "$T/oi" && grep -q 'lutra:spp' "$T/oi" && pass "oiiotool --info -v shows the attributes" || fail "oiiotool --info -v shows the attributes" "$(head -5 "$T/oi")"
else
  skip "oiiotool --info -v" "oiiotool not installed (Debian package openimageio-tools); exrheader checked the same"
fi

# ---- dumps read from the sidecar alone ----
for f in rgb565 rgba8888 bgra8888 argb8888 rgb888 bgr888 rgba16f; do
  for r in top-down bottom-up; do
    expect_out "pattern $f $r names its files" "^wrote .*p_$f.raw \\(\\+ .*p_$f.raw.json\\)" \
      "$LUTRA" dump pattern --format $f --size 37x21 --stride 300 --row-order $r --exposure 0.5 -o "$T/p_$f.raw"
    if [ "$PY" = 1 ]; then python3 "$HERE/fb_read.py" "$T/p_$f.raw" "$f $r"; else skip "$f $r read from its sidecar" "no python3"; fi
  done
  expect_out "info $f: fourcc" "format: +$f \\(DRM fourcc [A-Z0-9]{4}" "$LUTRA" dump info "$T/p_$f.raw"
done
expect_out "dump info: row order" "row order: +bottom-up" "$LUTRA" dump info "$T/p_rgba16f.raw"
expect_out "dump convert names its file" "^wrote .*c.png" "$LUTRA" dump convert "$T/p_bgr888.raw" -o "$T/c.png"
expect_ok "render dump bgra8888 bottom-up" "$LUTRA" render $F --size 48x27 --quiet --dump "$T/r.raw" --dump-format bgra8888 --dump-row-order bottom-up
if [ "$PY" = 1 ]; then
  if python3 - "$T/r.raw.json" >"$T/py" 2>&1 <<'PYEOF'
import json, sys
j = json.load(open(sys.argv[1]))
assert j["drm_fourcc"] == "AR24" and j["row_order"] == "bottom-up", j
assert {c["name"]: c["shift"] for c in j["channels"]} == {"B": 0, "G": 8, "R": 16, "A": 24}, j["channels"]
assert j["lutra"]["scene"] == "chart" and j["lutra"]["environment"] == "studio:128x64", j["lutra"]
PYEOF
  then pass "render dump sidecar names fourcc, rows, scene"; else fail "render dump sidecar names fourcc, rows, scene" "$(cat "$T/py")"; fi
fi

# ---- CI gating ----
G="--size 32x18 --reference-spp 1 --spp 1 --paths si-u16,si-u8 --no-noise --lspec-size 32 --out $T/g --cache $T/cache --threads 1"
"$LUTRA" error $G --fail-below 200 >"$T/g.out" 2>"$T/g.err"; rc=$?
[ $rc -eq 3 ] && pass "error --fail-below 200 exits 3" || fail "error --fail-below 200 exits 3" "exit $rc"
grep -qE '^lutra error: FAIL si-u16: PSNR -?[0-9.]+ dB is below --fail-below 200 dB against is-1; max error [0-9.e+-]+ @ \([0-9]+, [0-9]+, [RGB]\): values are ' "$T/g.err" \
  && pass "error --fail-below names the worst pixel" || fail "error --fail-below names the worst pixel" "$(head -3 "$T/g.err")"
expect_out "error --fail-below -100 passes" "^PASS: every path is at or above -100 dB" "$LUTRA" error $G --fail-below -100
B="--size 32x18 --reference-spp 1 --no-noise --paths si-u8 --lspec-list 16,32 --res-list 8 --cache $T/cache --threads 1 --quiet"
"$LUTRA" budget $B --fail-below 300 >"$T/g.out" 2>"$T/g.err"; rc=$?
[ $rc -eq 3 ] && pass "budget --fail-below 300 exits 3" || fail "budget --fail-below 300 exits 3" "exit $rc"
grep -qE 'FAIL si-u8: no configuration reaches --fail-below 300 dB against the converged split-sum; the best, si-u8 L32 r8, is [0-9.]+ dB; max error .* @ \([0-9]+, [0-9]+, [RGB]\)' "$T/g.err" \
  && pass "budget --fail-below names the best configuration and its worst pixel" || fail "budget --fail-below names the worst pixel" "$(head -3 "$T/g.err")"
expect_out "budget --fail-below 0 passes" "^PASS: every path has a configuration at or above 0 dB" "$LUTRA" budget $B --fail-below 0

# ---- LUTRA_THREADS ----
expect_out "LUTRA_THREADS=1 is the default" "avx2|sse2|scalar|neon 1 thread:" env LUTRA_THREADS=1 "$LUTRA" render $F --size 16x9 --quiet -o "$T/t.exr"
expect_out "--threads wins over LUTRA_THREADS" " 2 threads:" env LUTRA_THREADS=1 "$LUTRA" render $F --size 16x9 --quiet --threads 2 -o "$T/t.exr"
for bad in 0 abc 3x 999; do
  env LUTRA_THREADS=$bad "$LUTRA" render --size 8x8 -o "$T/t.exr" >/dev/null 2>"$T/te"; rc=$?
  [ $rc -eq 2 ] && grep -q "LUTRA_THREADS='$bad': expected a whole number of threads in 1..256" "$T/te" \
    && pass "LUTRA_THREADS=$bad is a usage error" || fail "LUTRA_THREADS=$bad is a usage error" "exit $rc: $(cat "$T/te")"
done

# ---- bench --peer builds beside the executable, not in the working folder ----
mkdir -p "$T/bin" "$T/cwd"
cp "$LUTRA" "$T/bin/lutra"
cat > "$T/fakepeer.c" <<'CEOF'
#include <stdio.h>
int main(void) { puts("RESULT median_ms=1.5 min_ms=1.0 max_ms=2.0 covered=100"); return 0; }
CEOF
(cd "$T/cwd" && LUTRA_PEER_SRC="$T/fakepeer.c" "$T/bin/lutra" bench --peer --paths si-u16 --threads 1 --simd scalar --frames 1 \
  --rounds 1 --warmup 0 --size 32x18 --segments 8 >"$T/peer.out" 2>"$T/peer.err")
if [ -x "$T/bin/peer/peer_llvmpipe" ] && [ ! -e "$T/cwd/build" ]; then pass "bench --peer builds in <exe dir>/peer, not ./build"
elif grep -q "cannot build the llvmpipe peer" "$T/peer.err"; then skip "bench --peer build folder" "no compiler or OSMesa to link the peer"
else fail "bench --peer builds in <exe dir>/peer, not ./build" "$(ls "$T/cwd" "$T/bin"; head -3 "$T/peer.err")"; fi

# ---- environment shape ----
"$LUTRA" env studio --size 64x36 -o "$T/wide.exr" >/dev/null 2>&1
"$LUTRA" render --env "$T/wide.exr" --lspec-size 32 --size 16x9 --quiet -o "$T/w.exr" >/dev/null 2>"$T/we"; rc=$?
[ $rc -eq 0 ] && grep -q "warning: .*wide.exr is 64x36, not 2:1: it is read as an equirectangular map" "$T/we" \
  && pass "a 64x36 environment renders with a warning" || fail "a 64x36 environment renders with a warning" "exit $rc: $(cat "$T/we")"
"$LUTRA" render --env "$T/st.exr" --lspec-size 32 --size 16x9 --quiet -o "$T/w.exr" >/dev/null 2>"$T/we"
grep -q "not 2:1" "$T/we" && fail "a 2:1 environment gets no warning" || pass "a 2:1 environment gets no warning"
expect_out "env info prints the projection" "projection: +not 2:1" "$LUTRA" env info "$T/wide.exr"

# ---- cube maps: a cross read as an environment ----
if [ "$PY" = 1 ]; then
  python3 "$HERE/cube_cross.py" "$T/cross.hdr"
  expect_out "env info reads a cross" "projection: +cube map, resampled into this 64x32 equirect" "$LUTRA" env info "cross:$T/cross.hdr"
  expect_ok "render under a cross" "$LUTRA" render --env "cross:$T/cross.hdr" --lspec-size 32 --size 64x36 --quiet \
    --dump "$T/cube.raw" --dump-format rgba16f
  # the corners look along -z (inside the +Z face, the cross's centre: 0.2 0.4 0.8) and are background
  if python3 - "$T/cube.raw" >"$T/py" 2>&1 <<'PYEOF'
import json, struct, sys
s = json.load(open(sys.argv[1] + ".json")); d = open(sys.argv[1], "rb").read()
for x, y in ((0, 0), (63, 0), (0, 35), (63, 35)):
    o = y * s["stride"] + x * 8
    r, g, b, a = struct.unpack("<4e", d[o:o + 8])
    assert abs(r - 0.2) < 0.01 and abs(g - 0.4) < 0.01 and abs(b - 0.8) < 0.01, (x, y, r, g, b)
PYEOF
  then pass "the default camera sees the cross's +Z face"; else fail "the default camera sees the cross's +Z face" "$(cat "$T/py")"; fi
else
  skip "cube maps" "no python3 to write a cross"
fi

# ---- every verb that writes a file names it ----
expect_out "env studio names its file" "^wrote .*s2.exr \\(64x32, float\\)" "$LUTRA" env studio --size 64x32 -o "$T/s2.exr"
expect_out "dump scene -o names its file" "^wrote .*e.scene" "$LUTRA" dump scene extremes -o "$T/e.scene"
expect_out "tables dump -o names its file" "^wrote .*d.csv" "$LUTRA" tables dump E --res 4 -o "$T/d.csv"
expect_out "tables error --csv names its file" "^wrote .*te.csv" "$LUTRA" tables error --res-list 4 --only E --format u8 \
  --samples 10 --csv "$T/te.csv" --threads 1
expect_out "bench --json FILE names its file" "^wrote .*bb.json" "$LUTRA" bench --paths si-u16 --threads 1 --simd scalar \
  --frames 1 --rounds 1 --warmup 0 --size 16x9 --json "$T/bb.json"
