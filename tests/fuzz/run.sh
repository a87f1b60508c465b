#!/bin/sh
# Builds every fuzz target (tests/fuzz/fuzz_*.c) with clang, libFuzzer, ASan and UBSan, makes the
# seed corpora, and runs each target for FUZZ_SECONDS (default 25). Fails on any crash, leak,
# sanitizer report, timeout (FUZZ_TIMEOUT s per input, default 10) or out-of-memory
# (FUZZ_RSS_MB, default 2048). Findings go to build/fuzz/findings/<target>/; each must become a
# regression test (tests/host/test_robust.c) before it is fixed.
# Usage: tests/fuzz/run.sh [TARGET...]   (default: every target; FUZZ_SECONDS=0 only builds)
set -u
cd "$(dirname "$0")/../.." || exit 1
secs=${FUZZ_SECONDS:-25}
tmo=${FUZZ_TIMEOUT:-10}
rss=${FUZZ_RSS_MB:-2048}
B=build/fuzz
DATA=${LUTRA_DATA:-$(cd .. && pwd)/shared/data}
CC=${FUZZ_CC:-clang}
command -v "$CC" >/dev/null || { echo "fuzz: $CC not found (scripts/deps.sh fuzz installs it)" >&2; exit 1; }
san="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
echo "== fuzz: building the libraries with $CC (libFuzzer instrumentation, ASan, UBSan)"
# SIMD=scalar: the targets parse files, options and sidecars, and never shade, so the SSE2 and AVX2
# kernels (about 2 min of compiling) would only be built to be linked unused
make --no-print-directory -j2 BUILD=$B CC="$CC" SIMD=scalar SAN="-fsanitize=fuzzer-no-link $san" OPT="-O1" WERROR=0 EXTRA_CFLAGS=-DLT_FUZZING \
  $B/liblutra.a $B/liblutra_io.a $B/liblutra_cli.a $B/lutra >$B.log 2>&1 || { tail -30 $B.log; exit 1; }
pkg=$(pkg-config --cflags --libs OpenEXR zlib)
targets=${*:-$(ls tests/fuzz/fuzz_*.c | sed 's#.*/fuzz_\(.*\)\.c#\1#')}
for t in $targets; do
  $CC -std=c11 -g -O1 -Wall -Wextra -I. -D_GNU_SOURCE -fsanitize=fuzzer $san tests/fuzz/fuzz_$t.c -o $B/fuzz_$t \
    $B/liblutra_cli.a $B/liblutra_io.a $B/liblutra.a $pkg -lstdc++ -lpthread -lm || exit 1
done

# ---- seed corpora: hand-made ones in tests/fuzz/seeds/, the rest made here (small) ----
L=$B/lutra
S=$B/seeds
rm -rf $S && mkdir -p $S
for t in $targets; do mkdir -p $S/$t; [ -d tests/fuzz/seeds/$t ] && cp tests/fuzz/seeds/$t/* $S/$t/ 2>/dev/null; done
export ASAN_OPTIONS=detect_leaks=0
[ -d $S/scene ] && cp scenes/*.scene $S/scene/
if [ -d $S/exr ]; then
  for c in none rle zips zip piz pxr24 b44 b44a; do $L env studio --size 16x8 --compression $c -o $S/exr/studio_$c.exr >/dev/null 2>&1; done
  $L env studio --size 16x8 --half -o $S/exr/studio_half.exr >/dev/null 2>&1
  for f in "$DATA"/envmaps/*.exr; do [ -f "$f" ] && head -c 4096 "$f" > "$S/exr/cut_$(basename "$f")"; done
fi
if [ -d $S/hdr ]; then
  for f in "$DATA"/envmaps/*.hdr; do [ -f "$f" ] && head -c 8192 "$f" > "$S/hdr/cut_$(basename "$f")"; done
fi
if [ -d $S/obj ]; then
  for f in "$DATA"/meshes/*.obj; do [ -f "$f" ] && head -c 4096 "$f" > "$S/obj/cut_$(basename "$f")"; done
fi
if [ -d $S/ply ]; then
  f="$DATA/meshes/bun_zipper_res4.ply"; [ -f "$f" ] && head -c 8192 "$f" > $S/ply/cut_bunny.ply
fi
if [ -d $S/lut ]; then
  $L tables build --res 3 --format all -o $B/lut-seeds --quiet --threads 1 >/dev/null 2>&1
  $L tables build --res 3 --format u8 --remap --fixed r=0.04,g=0 -o $B/lut-seeds-fixed --quiet --threads 1 >/dev/null 2>&1
  for f in $B/lut-seeds/*.lut $B/lut-seeds-fixed/*.lut; do [ -f "$f" ] && [ "$(wc -c < "$f")" -le 4096 ] && cp "$f" $S/lut/; done
fi
if [ -d $S/sidecar ]; then
  for f in rgb565 rgba8888 rgba16f; do $L dump pattern --format $f --size 3x2 -o $B/p_$f.raw >/dev/null 2>&1 && cp $B/p_$f.raw.json $S/sidecar/; done
fi
if [ -d $S/ltlm ]; then
  $L env prefilter studio --format all --levels 2 --size 8 --samples 4 --small 4 --r-levels 2 --sh-s 2 -o $B/ltlm-seeds \
    --threads 1 --quiet >/dev/null 2>&1
  for f in $B/ltlm-seeds/*.ltlm; do [ -f "$f" ] && [ "$(wc -c < "$f")" -le 8192 ] && cp "$f" $S/ltlm/; done
fi
if [ -d $S/ltset ]; then
  $L tables bake --scene scenes/single.scene --path si-u16,si-u8 --lspec-size 8 --env studio:16x8 -o $B/ltset-seeds --quiet --threads 1 >/dev/null 2>&1
  for f in $B/ltset-seeds/*.ltset; do [ -f "$f" ] && [ "$(wc -c < "$f")" -le 65536 ] && cp "$f" $S/ltset/; done
fi
unset ASAN_OPTIONS
[ "$secs" = 0 ] && { echo "== fuzz: built $targets"; exit 0; }

# ---- run ----
status=0
for t in $targets; do
  C=$B/corpus/$t F=$B/findings/$t
  mkdir -p $C $F
  start=$(date +%s)
  ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    nice -n 10 $B/fuzz_$t -max_total_time=$secs -timeout=$tmo -rss_limit_mb=$rss -malloc_limit_mb=$rss \
      -max_len=65536 -print_final_stats=1 -artifact_prefix=$F/ $C $S/$t >$B/fuzz_$t.log 2>&1
  rc=$?
  stats=$(grep -E '^stat::number_of_executed_units' $B/fuzz_$t.log | awk '{print $2}')
  if [ $rc -ne 0 ]; then
    echo "FAIL fuzz_$t (exit $rc after $(( $(date +%s) - start )) s): $(ls $F | head -3 | tr '\n' ' ')"
    grep -E 'ERROR|SUMMARY|fuzz check failed|Test unit written' $B/fuzz_$t.log | head -8 | sed 's/^/  | /'
    status=1
  else
    echo "PASS fuzz_$t: ${stats:-?} inputs in $(( $(date +%s) - start )) s, corpus $(ls $C | wc -l) files"
  fi
done
exit $status
