#!/bin/sh
# make firmware-test: builds the firmware (firmware/README.md) for a Cortex-M3 with no FPU, runs it
# under qemu's MPS2 AN385 board, and checks that
#   1. the render code it links has no floating point: no VFP instruction in the ELF and no
#      soft-float helper (__aeabi_f*, __aeabi_d*) linked at all;
#   2. its framebuffer, dumped through semihosting, is bit-identical to the host's
#      `lutra render --path si-fixed --raster fixed --dump F --dump-format rgb565` of the same frame;
#   3. nothing called malloc (the firmware's _sbrk fails the run) and the frame was timed;
# then prints the figures of the README's low-end table (flash, RAM, instructions, ms at 100 MHz).
# The same for the Cortex-M0+ build (ARMv6-M) on qemu's micro:bit (see TARGETS below).
# Without the toolchain (scripts/deps.sh firmware) it skips, except in CI (CI=true), where it fails.
set -u
SRC=$(cd "$(dirname "$0")/.." && pwd)
LUTRA=${LUTRA:-$SRC/build/lutra}
BUILD=${BUILD:-build}
O=$BUILD/firmware
W=${FW_W:-160} H=${FW_H:-120} SEG=${FW_SEG:-8}
F="--lspec-size 32 --env studio:256x128 --segments $SEG"
# cpu:board: the M3 on the MPS2 AN385; the M0+ build (ARMv6-M) on qemu's micro:bit, whose
# cortex-m0 model runs the same ISA, with the SoC's flash and SRAM enlarged (docs/firmware.md)
TARGETS=${FW_TARGETS:-"cortex-m3:an385 cortex-m0plus:microbit"}
npass=0 nfail=0
pass() { echo "PASS $1"; npass=$((npass + 1)); }
fail() { echo "FAIL $1${2:+: $2}"; nfail=$((nfail + 1)); }
# the soft-float helpers an object defines or calls; the VFP instructions in its disassembly
softfloat() { arm-none-eabi-nm "$1" | awk '{print $NF}' | grep -E '^__aeabi_[fd]|^__(add|sub|mul|div)[sd]f3$|^__(fix|float)' | tr '\n' ' '; }
vfp_count() { arm-none-eabi-objdump -d "$1" | grep -cE '	v(ld|st|mov|add|sub|mul|div|cvt|cmp|push|pop|mrs|msr|abs|neg|sqrt|fm|fn)[a-z0-9.]*	'; }
finish() { echo "firmware-test: $npass passed, $nfail failed"; [ "$nfail" = 0 ]; exit $?; }

missing=""
command -v arm-none-eabi-gcc >/dev/null 2>&1 || missing="$missing gcc-arm-none-eabi"
command -v qemu-system-arm >/dev/null 2>&1 || missing="$missing qemu-system-arm"
if [ -z "$missing" ]; then
  case "$(arm-none-eabi-gcc -print-file-name=rdimon.specs)" in /*) ;; *) missing="$missing libnewlib-arm-none-eabi" ;; esac
fi
if [ -n "$missing" ]; then
  if [ "${CI:-}" = true ]; then
    fail "firmware toolchain" "missing$missing (CI installs it with scripts/deps.sh firmware)"
    finish
  fi
  echo "SKIP firmware-test: missing$missing (install: sh scripts/deps.sh firmware)"
  exit 0
fi
mkdir -p "$O"

# ---- the frame's data, on the host ----
if ! "$LUTRA" tables emit-c --scene chart $F -o "$O/tables" --quiet >"$O/emit.log" 2>&1; then
  fail "lutra tables emit-c" "$(tail -3 "$O/emit.log")"; finish
fi
EMIT="-I$O -DEMITTED_H=\"tables.h\" -DEMITTED_N=TABLES_NBLOBS -DEMITTED_BLOBS=tables_blobs"
# shellcheck disable=SC2086
if ! ${CC:-cc} -std=c11 -O1 -Wall -Wextra -Werror -D_POSIX_C_SOURCE=200809L -I"$SRC" $EMIT -o "$O/gen_frame" \
     "$SRC/firmware/gen_frame.c" "$O/tables.c" "$BUILD/liblutra.a" -lm -lpthread 2>"$O/gen.err"; then
  fail "gen_frame builds" "$(head -5 "$O/gen.err")"; finish
fi
if ! "$O/gen_frame" "$W" "$H" "$SEG" "$O/fw_frame" >"$O/gen.log" 2>&1; then
  fail "gen_frame runs" "$(cat "$O/gen.log")"; finish
fi
"$LUTRA" render --scene chart $F --size "${W}x$H" --path si-fixed --raster fixed --dump "$O/host.raw" \
  --dump-format rgb565 --quiet -o "$O/host.exr" >"$O/host.log" 2>&1 || { fail "host render" "$(cat "$O/host.log")"; finish; }
"$LUTRA" render --scene chart $F --size "${W}x$H" --path si-fixed --dump "$O/float.raw" \
  --dump-format rgb565 --quiet -o "$O/float.exr" >"$O/float.log" 2>&1 || { fail "host render (float raster)" "$(cat "$O/float.log")"; finish; }

# ---- the firmware: the core sources it links (the rest of the core is not needed on the target) ----
CORE="raster/fixed.nofp.c render/si_fixed_px.nofp.c render/si_fixed_dispatch.c render/path_tables_io.c
      fixedpoint/hdr.nofp.c fixedpoint/lut.nofp.c fixedpoint/rsqrt.nofp.c fixedpoint/rsqrt_tab.nofp.c fixedpoint/fx_dispatch.c"
SIMD="render/si_fixed_geo.simd.c render/si_fixed_bg.simd.c fixedpoint/fx.simd.c"
for target in $TARGETS; do
  cpu=${target%%:*} board=${target#*:}
  case $board in
    an385) BDEF="" QEMU="-M mps2-an385 -cpu cortex-m3" TICK="40 64" ;; # timer0 25 MHz: 40 ns a tick
    microbit) BDEF="-DFW_BOARD_NRF51" TICK="125 128"                    # TIMER0 16 MHz: 62.5 ns a tick
      QEMU="-M microbit -global nrf51-soc.flash-size=4194304 -global nrf51-soc.sram-size=1048576" ;;
    *) fail "$target" "unknown board $board"; continue ;;
  esac
  D="$O/$cpu"
  rm -rf "$D" && mkdir -p "$D"
  # -fno-short-enums: the blobs store enums as int32 (render/path_tables_io.c asserts it)
  CF="-mcpu=$cpu -mthumb -mfloat-abi=soft -fno-short-enums -std=c11 -O2 -g -ffunction-sections -fdata-sections
      -ffp-contract=off -fno-strict-aliasing -Wall -Wextra -Werror -I$SRC -I$SRC/firmware -I$O -DLT_HAVE_SCALAR=1 --specs=nano.specs $BDEF"
  ok=1
  for f in $CORE firmware/fw_platform.c; do
    # shellcheck disable=SC2086
    arm-none-eabi-gcc $CF -c "$SRC/$f" -o "$D/$(basename "$f" .c).o" 2>>"$D/cc.err" || ok=0
  done
  for f in $SIMD; do
    # shellcheck disable=SC2086
    arm-none-eabi-gcc $CF -DLT_SIMD_BACKEND=scalar -DLT_SIMD_BACKEND_SCALAR=1 -c "$SRC/$f" \
      -o "$D/$(basename "$f" .simd.c).scalar.o" 2>>"$D/cc.err" || ok=0
  done
  # shellcheck disable=SC2086
  arm-none-eabi-gcc $CF -c "$O/tables.c" -o "$D/tables.o" 2>>"$D/cc.err" || ok=0
  # shellcheck disable=SC2086
  arm-none-eabi-gcc $CF -c "$O/fw_frame.c" -o "$D/fw_frame.o" 2>>"$D/cc.err" || ok=0
  # shellcheck disable=SC2086
  arm-none-eabi-gcc $CF $EMIT -c "$SRC/firmware/fw_main.c" -o "$D/fw_main.o" 2>>"$D/cc.err" || ok=0
  # shellcheck disable=SC2086
  [ $ok = 1 ] && arm-none-eabi-gcc -mcpu="$cpu" -mthumb -mfloat-abi=soft --specs=nano.specs \
    -nostartfiles -L "$SRC/firmware" -T "$SRC/firmware/fw_$board.ld" -Wl,--defsym=FW_STACK=0x8000 -Wl,--gc-sections -Wl,--no-enum-size-warning \
    -Wl,-Map="$D/fw.map" -o "$D/fw.elf" "$D"/*.o 2>>"$D/cc.err" || ok=0
  if [ $ok = 1 ]; then pass "$cpu: the firmware builds (-mcpu=$cpu -mthumb -mfloat-abi=soft)"
  else fail "$cpu: the firmware builds" "$(head -8 "$D/cc.err")"; continue; fi

  # ---- no float (the same greps find float in a known-float object: the check can fail) ----
  printf 'float f(float a, float b) { return a * b + 1.0f; }\ndouble g(double x) { return x / 3.0; }\n' >"$D/probe.c"
  arm-none-eabi-gcc -mcpu="$cpu" -mthumb -mfloat-abi=soft -O2 -c "$D/probe.c" -o "$D/probe_soft.o"
  arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -O2 -c "$D/probe.c" -o "$D/probe_vfp.o"
  if [ -n "$(softfloat "$D/probe_soft.o")" ] && [ "$(vfp_count "$D/probe_vfp.o")" -gt 0 ]; then
    pass "$cpu: the no-float greps find the float of a probe (soft-float calls, VFP instructions)"
  else fail "$cpu: the no-float greps find a probe's float"; fi
  rm -f "$D/probe"*
  sf=$(softfloat "$D/fw.elf")
  [ -z "$sf" ] && pass "$cpu: no soft-float helper linked (__aeabi_f*, __aeabi_d*, libgcc's float routines)" \
    || fail "$cpu: no soft-float helper linked" "$sf"
  arm-none-eabi-objdump -d "$D/fw.elf" >"$D/fw.dis"
  vfp=$(vfp_count "$D/fw.elf")
  [ "$vfp" = 0 ] && pass "$cpu: no VFP instruction in the ELF ($(grep -c '^ *[0-9a-f]*:' "$D/fw.dis") instructions disassembled)" \
    || fail "$cpu: no VFP instruction in the ELF" "$vfp, first: $(grep -m1 -E '	v[a-z]' "$D/fw.dis")"

  # ---- run (semihosting paths are relative to qemu's working directory) ----
  rm -f "$D/fw.raw"
  # shellcheck disable=SC2086
  ( cd "$D" && timeout 150 qemu-system-arm $QEMU -kernel fw.elf -nographic -monitor none \
      -serial none -semihosting-config enable=on,target=native -icount shift=6 >run.log 2>&1 )
  rc=$?
  [ $rc = 0 ] && grep -q "^fw: wrote" "$D/run.log" && pass "$cpu: runs under qemu ($QEMU) and exits 0" \
    || { fail "$cpu: runs under qemu" "exit $rc: $(tail -3 "$D/run.log")"; continue; }
  if cmp -s "$D/fw.raw" "$O/host.raw"; then
    pass "$cpu: the firmware's RGB565 framebuffer is bit-identical to lutra render --raster fixed --dump-format rgb565 ($(wc -c <"$O/host.raw") bytes)"
  else fail "$cpu: framebuffer bit-identical to the host" "$(cmp "$D/fw.raw" "$O/host.raw" 2>&1 | head -1)"; fi

  # not part of the claim (the float raster's barycentrics differ by up to 3.5e-6): said, not asserted
  if cmp -s "$D/fw.raw" "$O/float.raw"; then echo "  (also identical to the float raster's dump, lutra render without --raster fixed)"
  else echo "  (differs from the float raster's dump in $(cmp -l "$D/fw.raw" "$O/float.raw" | wc -l) bytes)"; fi

  # ---- figures ----
  # shellcheck disable=SC2086
  sh "$SRC/firmware/figures.sh" "$D" "$O/tables.c" "$W" "$H" $TICK | tee "$D/figures.txt"
done
finish
