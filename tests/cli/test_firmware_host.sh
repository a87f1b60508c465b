#!/bin/sh
# The firmware's frame code (firmware/fw_main.c) built for the host with -DFW_HOST (firmware/fw_host.c
# in place of the bare-metal platform): its RGB565 dump must be bit-identical to
# `lutra render --path si-fixed --raster fixed --dump-format rgb565` of the same frame. This runs
# in every `make test`; `make firmware-test` runs the same code on the Cortex-M targets.
. "$(dirname "$0")/lib.sh"
SRC="$(cd "$(dirname "$0")/../.." && pwd)"
LIB="$(dirname "$LUTRA")/liblutra.a"
CC=${CC:-cc}
F="--lspec-size 32 --env studio:256x128 --segments 8"
if ! command -v "$CC" >/dev/null 2>&1 || [ ! -f "$LIB" ]; then
  skip "firmware host build" "no C compiler or no $LIB"
  exit 0
fi
expect_ok "emit-c for the firmware" "$LUTRA" tables emit-c --scene chart $F -o "$T/tables" --quiet
EMIT="-I$T -DEMITTED_H=\"tables.h\" -DEMITTED_N=TABLES_NBLOBS -DEMITTED_BLOBS=tables_blobs"
# shellcheck disable=SC2086
if "$CC" -std=c11 -O1 -Wall -Wextra -Werror ${LT_TEST_SAN:-} -D_POSIX_C_SOURCE=200809L -I"$SRC" $EMIT -o "$T/gen" \
     "$SRC/firmware/gen_frame.c" "$T/tables.c" "$LIB" -lm -lpthread 2>"$T/cc.err"; then pass "gen_frame builds"
else fail "gen_frame builds" "$(head -5 "$T/cc.err")"; fi
for sz in "160 120" "64 48"; do
  set -- $sz
  "$T/gen" "$1" "$2" 8 "$T/fw_frame" >"$T/gen.log" 2>&1 || fail "gen_frame ${1}x$2" "$(cat "$T/gen.log")"
  # shellcheck disable=SC2086
  if "$CC" -std=c11 -O1 -Wall -Wextra -Werror ${LT_TEST_SAN:-} -D_POSIX_C_SOURCE=200809L -DFW_HOST -DFW_DUMP=\"fw.raw\" \
       -I"$SRC" -I"$SRC/firmware" $EMIT -o "$T/fw" "$SRC/firmware/fw_main.c" "$SRC/firmware/fw_host.c" "$T/fw_frame.c" \
       "$T/tables.c" "$LIB" -lm -lpthread 2>"$T/cc.err"; then :
  else fail "the firmware builds for the host" "$(head -5 "$T/cc.err")"; continue; fi
  rm -f "$T/fw.raw"
  (cd "$T" && ./fw >fw.log 2>&1) && grep -q "^fw: wrote fw.raw" "$T/fw.log" || fail "firmware (host) ${1}x$2 runs" "$(cat "$T/fw.log")"
  "$LUTRA" render --scene chart $F --size "${1}x$2" --path si-fixed --raster fixed --dump "$T/host.raw" --dump-format rgb565 \
    --quiet -o "$T/h.exr" >/dev/null
  if [ -s "$T/fw.raw" ] && cmp -s "$T/fw.raw" "$T/host.raw"; then
    pass "firmware frame code (host build) ${1}x$2 is bit-identical to render --raster fixed --dump-format rgb565"
  else fail "firmware frame code ${1}x$2 bit-identical" "$(cmp "$T/fw.raw" "$T/host.raw" 2>&1 | head -1)"; fi
done
# the host comparison really runs the integer raster: its float framebuffer differs from the float
# raster's (their RGB565 dumps happen to agree at these sizes: the barycentric differences, within
# 3.5e-6, vanish in 5-6 bits; docs/firmware.md)
a=$("$LUTRA" render --scene chart $F --size 64x48 --path si-fixed --raster fixed --hash --quiet -o "$T/a.exr" | grep '^hash rgba')
b=$("$LUTRA" render --scene chart $F --size 64x48 --path si-fixed --hash --quiet -o "$T/b.exr" | grep '^hash rgba')
[ -n "$a" ] && [ "$a" != "$b" ] && pass "render --raster fixed changes the float framebuffer ($a vs $b)" \
  || fail "render --raster fixed changes the float framebuffer" "fixed '$a', float '$b'"
