#!/bin/sh
# make bench-qemu-insn: guest instructions per shaded pixel of each si path's shading entry on the
# small-CPU targets, counted under qemu-user (armv7 Cortex-A7 NEON-VFPv4 hard float; aarch64
# Cortex-A53), per SIMD backend (scalar, neon). The x86_64 target counts the scalar build under
# callgrind instead, to cross-check the method against `make bench-insn`.
#
# Counter: qemu-user 7.2 here has no plugin library, so the count comes from qemu's own log,
#   qemu-<arch> -d nochain,in_asm,exec -D LOG prog ...   |  awk -f bench/qemu-count.awk
# (each translation block's size from its in_asm listing, summed over the exec trace, one line per
# executed block because nochain disables chaining). It calibrates itself on every run: the
# program bench/qemu-calib.c, built for the target, loops 2 instructions 100000 x D times, so the
# counts of D = 1 and D = 3 must differ by exactly 400000, and the count of D = 1 must equal
# qemu -singlestep's (one block per instruction) trace line count. Any difference stops the script.
#
# Method (difference): bench/cross_render --path P (the core-only chart renderer) linked with
# bench/shade_repeat.c, which makes each call of the frame's shading entry (lt_si_shade_rgba for
# si-f32 / si-u16 / si-u8, lt_sifx_shade_px for si-fixed) run K more times on the same inputs
# (LT_SHADE_REPEAT=K). insn/px = (count(K) - count(0)) / (K x shaded pixels): the entry's inclusive
# count per pixel, the same quantity as bench-insn's "shade/px", with everything else (start-up,
# the chart, the raster, the background, the gather) cancelled. The tables are x86-64's, saved by
# the x86-64 build and loaded by the target (--load-tables: no bake under qemu); the image must
# not change with K (its FNV-1a is compared). qemu counts guest instructions, not cycles.
#
# Environment: TARGETS (default armv7; also aarch64, x86_64), SIZE (default 160x90, as bench-insn),
# PATHS (default "si-fixed si-u16 si-u8 si-f32"), K (default 2), BUILD_ROOT (default build: uses
# BUILD_ROOT/cross-TARGET like scripts/cross-render.sh, and BUILD_ROOT/scalar for x86_64).
set -eu
cd "$(dirname "$0")/.."
R=${BUILD_ROOT:-build}
TARGETS=${TARGETS:-armv7}
SIZE=${SIZE:-160x90}
PATHS=${PATHS:-"si-fixed si-u16 si-u8 si-f32"}
K=${K:-2}
CF="-std=c11 -O2 -ffp-contract=off -fno-strict-aliasing -D_POSIX_C_SOURCE=200809L -I."
WRAP="-Wl,--wrap=lt_si_shade_rgba,--wrap=lt_sifx_shade_px"
# the program runs only the frame on loaded tables; a tiny environment keeps its unused build short
ARGS="--size $SIZE --env-size 8x4"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
die() { echo "qemu-insn: $*" >&2; exit 1; }

build() { # build-dir cc simd arch-flags -> build-dir/cross_render_insn
  make --no-print-directory -j2 BUILD="$1" CC="$2" SIMD="$3" WERROR="${CROSS_WERROR:-0}" lib >/dev/null 2>"$tmp/build.err" ||
    { tail -5 "$tmp/build.err" >&2; die "building liblutra in $1 failed"; }
  # shellcheck disable=SC2086
  "$2" $CF $4 bench/cross_render.c bench/shade_repeat.c "$1/liblutra.a" $WRAP -lpthread -lm -o "$1/cross_render_insn" \
    2>"$tmp/build.err" || { tail -5 "$tmp/build.err" >&2; die "compiling bench/cross_render.c for $1 failed"; }
}

# count PROG ARGS...: prints the instructions executed; stdout of PROG goes to $tmp/out
count() {
  case $t in
    x86_64)
      valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" >"$tmp/out" 2>"$tmp/err" ||
        { tail -5 "$tmp/err" >&2; die "$t: $* failed under callgrind"; }
      c=$(sed -n 's/.*Collected : *\([0-9]*\).*/\1/p' "$tmp/err" | tail -1)
      [ -n "$c" ] || die "$t: no callgrind count"
      echo "$c" ;;
    *)
      # shellcheck disable=SC2086
      set -- $QEMU -d nochain,in_asm,exec -D /proc/self/fd/3 "$@"
      r=$("$@" 3>&1 >"$tmp/out" 2>"$tmp/err" | awk -f bench/qemu-count.awk) || die "$t: the counter failed"
      set -- $r
      [ $# -eq 4 ] && [ "$1" -gt 0 ] || die "$t: no count ($r)"
      [ "$3" -eq 0 ] && [ "$4" -eq 0 ] ||
        die "$t: $3 executed blocks without a listing, $4 blocks listed twice with different sizes: the count is not exact"
      echo "$1" ;;
  esac
}

calibrate() { # the counter must see exactly the 2-instruction loop of bench/qemu-calib.c
  # shellcheck disable=SC2086
  $CC -O2 $AF bench/qemu-calib.c -o "$tmp/calib" || die "$t: cannot build bench/qemu-calib.c"
  c1=$(count "$tmp/calib" 1)
  c3=$(count "$tmp/calib" 3)
  d=$((c3 - c1))
  if [ "$t" != x86_64 ]; then
    # shellcheck disable=SC2086
    ss=$($QEMU -singlestep -d nochain,exec -D /proc/self/fd/3 "$tmp/calib" 1 3>&1 >/dev/null 2>&1 | grep -c '^Trace ')
    [ "$ss" -eq "$c1" ] || die "$t: calibration: block count $c1 != qemu -singlestep count $ss"
    echo "calibration $t: loop 2 insn x 200000 more iterations -> +$d (want 400000); total $c1 = -singlestep $ss"
  else
    echo "calibration $t: loop 2 insn x 200000 more iterations -> +$d (want 400000)"
  fi
  [ "$d" -eq 400000 ] || die "$t: calibration: the counter is off ($d != 400000)"
}

# x86-64's tables, one file per path (they do not depend on the frame size)
build "$R/cross-x86_64" cc auto ""
for p in $PATHS; do
  "$R/cross-x86_64/cross_render_insn" --path "$p" --size 8x8 --save-tables "$tmp/$p.tab" >/dev/null ||
    die "x86-64: saving the $p tables failed"
done

echo "guest instructions per shaded pixel in the frame's shading entry (difference method, K = $K), chart $SIZE"
for t in $TARGETS; do
  case $t in
    armv7) CC=arm-linux-gnueabihf-gcc; AF="-mcpu=cortex-a7 -mfpu=neon-vfpv4 -mfloat-abi=hard"; QEMU="qemu-arm -cpu cortex-a7"
           BD="$R/cross-armv7"; SIMD=auto; BACKENDS="scalar neon" ;;
    aarch64) CC=aarch64-linux-gnu-gcc; AF="-mcpu=cortex-a53"; QEMU="qemu-aarch64 -cpu cortex-a53"
             BD="$R/cross-aarch64"; SIMD=auto; BACKENDS="scalar neon" ;;
    x86_64) CC=cc; AF=""; QEMU=""; BD="$R/scalar"; SIMD=scalar; BACKENDS="scalar"
            command -v valgrind >/dev/null 2>&1 || die "x86_64 counts with valgrind, which is not installed" ;;
    *) die "unknown target '$t' (armv7, aarch64, x86_64)" ;;
  esac
  command -v "$CC" >/dev/null 2>&1 || die "$CC not found (scripts/deps.sh cross installs it)"
  [ -z "$QEMU" ] || command -v "${QEMU%% *}" >/dev/null 2>&1 || die "${QEMU%% *} not found"
  build "$BD" "$CC" "$SIMD" "$AF"
  calibrate
  printf '%-8s %-7s %-9s %7s %13s %13s %9s\n' target backend path shaded "count(K=0)" "count(K=$K)" insn/px
  for b in $BACKENDS; do
    for p in $PATHS; do
      c0=$(export LUTRA_SIMD="$b" LT_SHADE_REPEAT=0; count "$BD/cross_render_insn" --path "$p" $ARGS --load-tables "$tmp/$p.tab")
      o0=$(cat "$tmp/out")
      ck=$(export LUTRA_SIMD="$b" LT_SHADE_REPEAT="$K"; count "$BD/cross_render_insn" --path "$p" $ARGS --load-tables "$tmp/$p.tab")
      ok=$(cat "$tmp/out")
      px=$(echo "$o0" | sed -n 's/.*: \([0-9]*\) shaded, .*/\1/p')
      [ -n "$px" ] && [ "$px" -gt 0 ] || die "$t $b $p: no shaded pixels in '$o0'"
      [ "$o0" = "$ok" ] || die "$t $b $p: the image changed with the repeat ('$o0' / '$ok')"
      [ "$ck" -gt "$c0" ] || die "$t $b $p: count(K=$K) $ck <= count(0) $c0: is bench/shade_repeat.c linked?"
      printf '%-8s %-7s %-9s %7s %13s %13s %9.1f\n' "$t" "$b" "$p" "$px" "$c0" "$ck" \
        "$(awk -v a="$c0" -v c="$ck" -v k="$K" -v n="$px" 'BEGIN { print (c - a) / (k * n) }')"
    done
  done
done
