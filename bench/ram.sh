#!/bin/sh
# Builds and runs bench/ram.c (core only): the RAM a si-fixed frame needs, from platform/mem.h's
# accounting (the smallest table set at a PSNR target is `lutra budget`). Usage: bench/ram.sh [--size WxH]
# Environment: BUILD (default build), CC.
set -eu
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
make --no-print-directory -j2 BUILD="$BUILD" lib >/dev/null
${CC:-cc} -std=c11 -O2 -ffp-contract=off -D_POSIX_C_SOURCE=200809L -I. bench/ram.c "$BUILD/liblutra.a" -lpthread -lm -o "$BUILD/ram"
exec "$BUILD/ram" "$@"
