#!/bin/sh
# Cross-builds the core library and its test suites for each low-end target and runs them under
# qemu-user: aarch64 (NEON), armv7 (Cortex-A7, NEON-VFPv4, hard float) and i386 (scalar and SSE2,
# chosen at run time; the build needs SSE2 for IEEE single-precision scalar maths).
# Usage: scripts/cross-test.sh [aarch64] [armv7] [i386]   (default: all three)
# qemu runs without -L: the dynamic loader and libraries come from Debian multiarch (libc6:arm64,
# libc6:armhf, libc6:i386, pulled in by libcmocka-dev:<arch>). The older cross libc under
# /usr/<triple> (libc6-<arch>-cross 2.36-8) hangs in pthread_create under qemu-user 7.2.
# Also proves the integer kernels of each cross build float-free by disassembly (scripts/check_nofp.sh
# on its fixedpoint lane objects, its *.nofp.o units and si-fixed's lane geometry, every backend),
# and renders chart at 320x180 on each target where the cross renderer exists (bench/cross_render).
set -u
cd "$(dirname "$0")/.." || exit 1
targets=${*:-aarch64 armv7 i386}
status=0
summary=""
for t in $targets; do
  case $t in
    aarch64) cc=aarch64-linux-gnu-gcc; run="qemu-aarch64" ;;
    armv7) cc=arm-linux-gnueabihf-gcc; run="qemu-arm -cpu cortex-a7" ;;
    i386) cc=i686-linux-gnu-gcc; run="qemu-i386" ;;
    *) echo "cross-test: unknown target '$t' (aarch64, armv7 or i386)" >&2; exit 2 ;;
  esac
  command -v "$cc" >/dev/null || { echo "cross-test: $cc not found (scripts/deps.sh cross installs it)" >&2; exit 1; }
  echo "== cross-test $t ($cc, $run)"
  out=$(make --no-print-directory -j2 BUILD="build/cross-$t" CC="$cc" RUN="$run" WERROR="${CROSS_WERROR:-0}" core-test 2>&1)
  rc=$?
  echo "$out" | grep -v -E '^(cc|rm -f|ar|aarch64|arm-linux|i686)' | tail -n 30
  line=$(echo "$out" | grep -E '^[0-9]+ passed, [0-9]+ failed' | tail -1)
  summary="$summary
  $t: ${line:-build failed}"
  [ $rc -eq 0 ] || status=1
  o="build/cross-$t/obj"
  if sh scripts/check_nofp.sh "$o/fixedpoint/fx.*.o" "$o/fixedpoint/*.nofp.o" "$o/render/*.nofp.o" "$o/render/si_fixed_geo.*.o" "$o/render/si_fixed_bg.*.o"; then
    summary="$summary (nofp ok)"
  else echo "FAIL cross-test $t: floating-point instructions in the integer kernels"; summary="$summary (nofp FAILED)"; status=1; fi
  if [ -x scripts/cross-render.sh ]; then
    sh scripts/cross-render.sh "$t" "$cc" "$run" || status=1
  fi
done
echo "== cross-test summary:$summary"
exit $status
