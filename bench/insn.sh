#!/bin/sh
# make bench-insn: instructions per shaded pixel for each shading path, on the scalar build, from
# callgrind. Stable across machine load (it counts instructions, not time) and a proxy for small
# in-order CPUs.
#
# Method: `lutra render` of the chart at $SIZE (default 160x90), 1 thread, under
#   valgrind --tool=callgrind --collect-atstart=no --toggle-collect=lt_frame_render
# so only the frame (vertex, bin, raster, background and shading: everything lt_frame_render runs,
# callees included) is counted; set-up (scene, tables, L_spec prefilter, is materials) is not. The
# count is divided by the shaded (covered) pixels the render prints ("frame/px"). "shade/px" is the
# inclusive count of the path's shading entry alone (callgrind_annotate --inclusive=yes:
# lt_si_shade_rgba, lt_sifx_shade_px, lt_is_shade, lt_fis_shade) over the same pixels: the
# per-pixel shading without the raster, the background and the frame's gather. At a small size
# the frame count is dominated by the vertex stage (47040 triangles), so shade/px is the figure to
# compare paths by. L_spec is built at 32x32 (--lspec-size 32) to keep the uncounted set-up short
# under valgrind; the per-pixel instruction path does not depend on it. is and fis run at $SPP
# (default 4) samples per pixel.
# Environment: BUILD (default build/scalar), SIZE, SPP, PATHS, ENV (default studio), BACKEND
# (default scalar: the scalar build; sse2, avx2 or neon build every backend of the target into
# BUILD and count that one, e.g. BUILD=build BACKEND=avx2 PATHS=si-fixed sh bench/insn.sh).
set -eu
BUILD=${BUILD:-build/scalar}
BACKEND=${BACKEND:-scalar}
SIZE=${SIZE:-160x90}
SPP=${SPP:-4}
ENV=${ENV:-studio}
[ -n "${PATHS:-}" ] && PATHS_SET=1
PATHS=${PATHS:-"si-f32 si-f16 si-u16 si-u8 fis is"}
command -v valgrind >/dev/null 2>&1 || { echo "bench-insn: valgrind is not installed (apt-get install valgrind)" >&2; exit 1; }
if [ "$BACKEND" = scalar ]; then simd=scalar; else simd=auto; fi
make --no-print-directory BUILD="$BUILD" SIMD=$simd -j2 "$BUILD/lutra" >/dev/null
LUTRA=$BUILD/lutra
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# si-fixed joins when this build has the path
if [ -z "${PATHS_SET:-}" ] && "$LUTRA" render --path si-fixed --size 8x8 --lspec-size 8 --env studio:64x32 --quiet \
    -o "$tmp/probe.exr" >/dev/null 2>&1; then PATHS="$PATHS si-fixed"; fi
echo "instructions per shaded pixel: chart $SIZE, env $ENV, $BACKEND backend ($BUILD), 1 thread, is/fis at $SPP spp"
echo "counted: lt_frame_render and everything it calls (callgrind --toggle-collect), / shaded pixels"
printf '%-9s %14s %9s %11s %11s\n' path frame_insn shaded frame/px shade/px
for p in $PATHS; do
  valgrind --tool=callgrind --collect-atstart=no --toggle-collect=lt_frame_render \
    --callgrind-out-file="$tmp/cg.$p" "$LUTRA" render --path "$p" --spp "$SPP" --size "$SIZE" --env "$ENV" \
    --threads 1 --simd "$BACKEND" --lspec-size 32 -o "$tmp/$p.exr" >"$tmp/out.$p" 2>"$tmp/err.$p" ||
    { echo "bench-insn: $p failed:"; tail -5 "$tmp/err.$p"; exit 1; }
  ir=$(sed -n 's/.*Collected : *\([0-9]*\).*/\1/p' "$tmp/err.$p" | tail -1)
  px=$(sed -n 's/.*; \([0-9]*\) shaded + .*/\1/p' "$tmp/out.$p" | tail -1)
  [ -n "$ir" ] && [ -n "$px" ] && [ "$px" -gt 0 ] || { echo "bench-insn: $p: no count ($ir) or pixels ($px)"; exit 1; }
  case $p in
    si-fixed) fn=lt_sifx_shade_px ;;
    si-*) fn=lt_si_shade_rgba ;; # the frame's si entry: shades and writes RGBA
    fis) fn=lt_fis_shade ;;
    is) fn=lt_is_shade ;;
  esac
  sh_ir=$(callgrind_annotate --inclusive=yes "$tmp/cg.$p" 2>/dev/null | grep -E "[ :]$fn( |$|\[)" | head -1 |
          awk '{gsub(",", "", $1); print $1}')
  [ -n "$sh_ir" ] || { echo "bench-insn: $p: no callgrind count for $fn (renamed?)"; exit 1; }
  printf '%-9s %14s %9s %11.0f %11.0f\n' "$p" "$ir" "$px" "$(awk "BEGIN{print $ir / $px}")" "$(awk "BEGIN{print $sh_ir / $px}")"
done
