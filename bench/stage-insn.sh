#!/bin/sh
# bench/stage-insn.sh: instructions per frame and per pixel of each stage of one chart frame, from
# callgrind (docs/render.md's stage table). Counts instructions, not time: repeatable under load.
#   sh bench/stage-insn.sh [LUTRA] [PATH] [SEGMENTS]     (defaults: build/lutra si-u16 32)
# Three frames (--frames 2 renders a warm-up frame and two counted ones) of chart 1280x720 at 1
# thread, avx2, L_spec 256, with --png so the display buffer is on where the build has one, under
# --toggle-collect=lt_frame_render, so set-up is not counted; the counts are the inclusive ones of
# each stage's entry divided by 3. Then the outputs (EXR half
# ZIP, PNG), counted apart. Entry names of both the frame before the path contract (6f693d4)
# and after it are listed, so the same script measures both.
set -eu
LUTRA=${1:-build/lutra}
P=${2:-si-u16}
SEG=${3:-32}
command -v valgrind >/dev/null 2>&1 || { echo "stage-insn: valgrind is not installed" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
valgrind --tool=callgrind --collect-atstart=no --toggle-collect=lt_frame_render --callgrind-out-file="$tmp/f.out" \
  "$LUTRA" render --path "$P" --segments "$SEG" --frames 2 --threads 1 --simd avx2 -o "$tmp/x.exr" --png "$tmp/x.png" \
  --quiet >/dev/null 2>&1
valgrind --tool=callgrind --collect-atstart=no --toggle-collect=lt_tonemap_write_png --toggle-collect=lt_io_write_exr \
  --toggle-collect=lt_io_write_png_rgba8 \
  --callgrind-out-file="$tmp/o.out" "$LUTRA" render --path "$P" --segments "$SEG" --threads 1 --simd avx2 \
  --lspec-size 32 -o "$tmp/x.exr" --png "$tmp/x.png" --quiet >/dev/null 2>&1
callgrind_annotate --inclusive=yes "$tmp/f.out" > "$tmp/f.txt" 2>/dev/null
callgrind_annotate --inclusive=yes "$tmp/o.out" > "$tmp/o.txt" 2>/dev/null
# the inclusive count of the first entry matching one of the names (a file:function line)
ir() { f=$1; shift; for n in "$@"; do v=$(grep -E "[/ ]([a-z_]+/)?[a-z_.]+\.c:$n \[" "$f" | head -1 | awk '{gsub(",", "", $1); print $1}'); [ -n "$v" ] && { echo "$v"; return; }; done; echo 0; }
total=$(grep "PROGRAM TOTALS" "$tmp/f.txt" | awk '{gsub(",", "", $1); print $1}')
W=1280; H=720; PX=$((W * H))
shaded=$("$LUTRA" render --path "$P" --segments "$SEG" --threads 1 --lspec-size 32 -o "$tmp/y.exr" 2>/dev/null | \
         awk '/shaded \+/ {for (i = 1; i <= NF; i++) if ($i == "shaded") print $(i - 1)}')
bg=$((PX - shaded))
setup=$(ir "$tmp/f.txt" lt_raster_setup)
world=$(ir "$tmp/f.txt" world_task)
raster=$(ir "$tmp/f.txt" lt_raster_tile)
back=$(ir "$tmp/f.txt" lt_tile_background lt_si_background_rows)
kern=$(ir "$tmp/f.txt" lt_si_shade_rgba lt_sifx_shade_px lt_is_shade)
interp=$(ir "$tmp/f.txt" lt_tile_interp lt_si_interp)
coll=$(ir "$tmp/f.txt" lt_tile_collect lt_si_collect)
png=$(ir "$tmp/o.txt" lt_tonemap_write_png lt_io_write_png_rgba8)
disp=$(ir "$tmp/f.txt" tile_display)
exr=$(ir "$tmp/o.txt" lt_io_write_exr)
echo "chart $SEG segments ${W}x$H, $P, avx2, 1 thread: $shaded covered + $bg background px ($LUTRA)"
printf '%-26s %14s %10s\n' stage "insn/frame" "insn/px"
row() { printf '%-26s %14s %10s\n' "$1" "$(($2 / 3))" "$(awk -v a="$2" -v b="$3" 'BEGIN { printf "%.1f", a / 3 / b }')"; }
row "frame (all)" "$total" "$PX"
row "vertex+bin (raster setup)" "$setup" "$PX"
row "world vertices" "$world" "$PX"
row "raster (tiles)" "$raster" "$PX"
row "background" "$back" "$bg"
row "shade: collect" "$coll" "$shaded"
row "shade: interpolation" "$interp" "$shaded"
row "shade: kernel" "$kern" "$shaded"
row "display buffer (in tiles)" "$disp" "$PX"
printf '%-26s %14s %10s\n' "output: png (file)" "$png" "$(awk -v a="$png" -v b="$PX" 'BEGIN { printf "%.1f", a / b }')"
printf '%-26s %14s %10s\n' "output: exr" "$exr" "$(awk -v a="$exr" -v b="$PX" 'BEGIN { printf "%.1f", a / b }')"
