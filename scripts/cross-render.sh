#!/bin/sh
# Renders chart at 320x180 with si-fixed and si-u16 on a target under qemu-user (or natively) with
# the core-only program bench/cross_render.c, and compares with the x86-64 build:
#   - si-fixed: shading the tables x86-64 built (saved and loaded) must give x86-64's FNV-1a of the
#     float RGBA output (bit-identical), on every SIMD backend of the target; and so must the
#     target's own table build: the bakes call platform/dmath.h, not libm, for every
#     transcendental function, so the float tables are the same bytes on every target (before,
#     i386's libm made the L_spec prefilter differ in the last bits). When the tables differ, the
#     "part" lines (one checksum per table, level and material) are diffed against x86-64's to say
#     which one;
#   - si-u16 (float): PSNR (peak 1, covered pixels) against x86-64's image >= 60 dB (stated
#     tolerance, docs/si-fixed.md).
# Usage: scripts/cross-render.sh TARGET CC "RUN"   (TARGET aarch64 | armv7 | i386 | x86_64)
# Called by scripts/cross-test.sh for each target. Builds into ${CROSS_RENDER_BUILD:-build}/cross-TARGET
# (the same library cross-test builds); the x86-64 reference links ${CROSS_RENDER_BUILD:-build}/liblutra.a.
set -u
cd "$(dirname "$0")/.." || exit 1
t=${1:?target}; cc=${2:?compiler}; run=${3:-}
B=${CROSS_RENDER_BUILD:-build}
case $t in
  aarch64) af="-mcpu=cortex-a53" ;;
  armv7) af="-mcpu=cortex-a7 -mfpu=neon-vfpv4 -mfloat-abi=hard" ;;
  i386) af="-msse2 -mfpmath=sse" ;;
  x86_64) af="" ;;
  *) echo "cross-render: unknown target '$t'" >&2; exit 2 ;;
esac
ARGS="--size 320x180"
build() { # target cc flags -> prints the program path
  bt=$1; bcc=$2; shift 2
  # the host's reference links the host's own library ($B, which make test has built), not a copy
  lb="$B/cross-$bt"; [ "$bt" = x86_64 ] && lb="$B"
  mkdir -p "$B/cross-$bt"
  make --no-print-directory -j2 BUILD="$lb" CC="$bcc" WERROR="${CROSS_WERROR:-0}" lib >/dev/null 2>"$B/cross-render.err" || {
    echo "cross-render: building liblutra for $bt failed:" >&2; tail -5 "$B/cross-render.err" >&2; return 1; }
  "$bcc" -std=c11 -O2 -ffp-contract=off -fno-strict-aliasing -D_POSIX_C_SOURCE=200809L -I. "$@" \
    bench/cross_render.c "$lb/liblutra.a" -lpthread -lm -o "$B/cross-$bt/cross_render" 2>"$B/cross-render.err" || {
    echo "cross-render: compiling bench/cross_render.c for $bt failed:" >&2; tail -5 "$B/cross-render.err" >&2; return 1; }
}
mkdir -p "$B"
echo "== cross-render $t (chart 320x180, si-fixed and si-u16)"
ref="$B/cross-x86_64/cross_render.out"
if [ ! -s "$ref" ] || [ "$B/cross-x86_64/cross_render" -ot bench/cross_render.c ] || [ -n "$(find platform fixedpoint shading tables raster render bench -newer "$ref" \( -name '*.c' -o -name '*.h' \) 2>/dev/null | head -1)" ]; then
  build x86_64 cc || exit 1
  "$B/cross-x86_64/cross_render" $ARGS --write-u16 "$B/cross-x86_64/siu16.f32" --save-tables "$B/cross-x86_64/tables.bin" >"$ref" 2>&1 || { cat "$ref"; echo "FAIL cross-render x86_64 reference"; exit 1; }
fi
want=$(sed -n 's/^si-fixed fnv1a \([0-9a-f]*\)$/\1/p' "$ref")
if [ "$t" = x86_64 ]; then grep -v '^part ' "$ref"; echo "PASS cross-render x86_64 si-fixed $want"; exit 0; fi
build "$t" "$cc" $af || exit 1
out=$($run "$B/cross-$t/cross_render" $ARGS --compare-u16 "$B/cross-x86_64/siu16.f32" --load-tables "$B/cross-x86_64/tables.bin" 2>&1); rc=$?
echo "$out" | grep -v '^part ' | sed 's/^/  /'
got=$(echo "$out" | sed -n 's/^si-fixed fnv1a \([0-9a-f]*\)$/\1/p')
got86=$(echo "$out" | sed -n 's/^si-fixed x86-64-tables fnv1a \([0-9a-f]*\)$/\1/p')
tab=$(echo "$out" | sed -n 's/^si-u16 tables fnv1a \([0-9a-f]*\) .*/\1/p')
tab86=$(sed -n 's/^si-u16 tables fnv1a \([0-9a-f]*\) .*/\1/p' "$ref")
status=0
if [ $rc -ne 0 ]; then echo "FAIL cross-render $t: exit $rc"; status=1; fi
# 1. the per-pixel integer shading: x86-64's tables shaded here give x86-64's bytes (hard check)
if [ -n "$got86" ] && [ "$got86" = "$want" ]; then echo "PASS cross-render $t si-fixed from the x86-64 tables bit-identical to x86-64 ($got86)"
else echo "FAIL cross-render $t si-fixed from the x86-64 tables ${got86:-none} != x86-64 $want"; status=1; fi
# 2. the whole pipeline with this target's own float table build: the same tables, the same bytes
if [ -n "$got" ] && [ "$got" = "$want" ]; then echo "PASS cross-render $t si-fixed with its own tables bit-identical to x86-64 ($got)"
else
  echo "FAIL cross-render $t si-fixed with its own tables ${got:-none} != x86-64 $want (tables ${tab:-none}, x86-64 $tab86)"
  grep '^part ' "$ref" >"$B/cross-$t/parts.x86_64"
  parts=$(echo "$out" | grep '^part ' | diff "$B/cross-$t/parts.x86_64" - | sed -n 's/^> part \([^ ]*\).*/\1/p' | tr '\n' ' ')
  [ -n "$parts" ] && echo "  tables that differ from x86-64's: $parts"
  status=1
fi
psnr=$(echo "$out" | sed -n 's/^si-u16 vs x86-64 si-u16: PSNR \([^ ]*\) dB.*/\1/p')
if [ -n "$psnr" ] && awk -v p="$psnr" 'BEGIN { exit !(p == "inf" || p >= 60) }'; then
  echo "PASS cross-render $t si-u16 within tolerance of x86-64 (PSNR $psnr dB >= 60)"
else echo "FAIL cross-render $t si-u16 PSNR ${psnr:-none} against x86-64 (need >= 60 dB)"; status=1; fi
exit $status
