# Float-freedom of the integer kernels by disassembly (scripts/check_nofp.sh): the SIMD objects
# of fixedpoint/ and si-fixed's lanes render/si_fixed_geo.simd.c and si_fixed_bg.simd.c (one per backend built)
# and the *.nofp.o units of the build under test hold no floating-point instruction; the same
# kernels cross-compiled for NEON (aarch64, armv7) and SSE2 (i386) when those compilers are
# present (scripts/cross-test.sh also checks the objects of each cross build); and the checker does reject float code on every architecture
# (negative controls, so a broken checker cannot pass silently).
# To cover more objects (e.g. the renderer's si-fixed kernels), add their paths or globs to
# NOFP_OBJS below: scripts/check_nofp.sh takes objects, globs and directories.
. "$(dirname "$0")/lib.sh"
SRC=$(cd "$(dirname "$0")/../.." && pwd)
CHECK="$SRC/scripts/check_nofp.sh"
OBJ=$(dirname "$LUTRA")/obj
NOFP_OBJS="$OBJ/fixedpoint/fx.*.o $OBJ/fixedpoint/*.nofp.o $OBJ/render/*.nofp.o $OBJ/raster/*.nofp.o $OBJ/render/si_fixed_geo.*.o $OBJ/render/si_fixed_bg.*.o"

n=0
for f in $NOFP_OBJS; do [ -e "$f" ] && n=$((n + 1)); done
if [ "$n" -lt 2 ]; then fail "nofp: kernel objects exist" "none under $OBJ/fixedpoint"
else expect_out "nofp: fixedpoint SIMD and nofp objects ($n)" "free of floating-point" sh "$CHECK" $NOFP_OBJS
fi
# si-fixed: the per-pixel kernel unit must exist in this build (render/si_fixed_px.nofp.c)
if [ -e "$OBJ/render/si_fixed_px.nofp.o" ]; then
  expect_out "nofp: si-fixed per-pixel kernels (render/si_fixed_px.nofp.o)" "free of floating-point" sh "$CHECK" "$OBJ/render/si_fixed_px.nofp.o"
else fail "nofp: si-fixed kernel object exists" "no $OBJ/render/si_fixed_px.nofp.o"; fi
# si-fixed: the lane geometry and background, one object per backend of this build
for unit in geo:geometry bg:background; do
  u=${unit%%:*} what=${unit#*:}
  n=0
  for f in "$OBJ"/render/si_fixed_$u.*.o; do [ -e "$f" ] && n=$((n + 1)); done
  if [ "$n" -ge 1 ]; then
    expect_out "nofp: si-fixed lane $what ($n backends: render/si_fixed_$u.*.o)" "free of floating-point" sh "$CHECK" "$OBJ"/render/si_fixed_$u.*.o
  else fail "nofp: si-fixed lane $what objects exist" "no $OBJ/render/si_fixed_$u.*.o"; fi
done

# negative control, native
printf 'float lt_nofp_probe(float a, float b) { return a * b + 1.0f; }\nint lt_nofp_int(int a) { return a * 3; }\n' > "$T/probe.c"
printf 'int lt_nofp_int(int a, int b) { return a * b + (a >> 3); }\n' > "$T/int.c"
if cc -O2 -c "$T/probe.c" -o "$T/probe.o" 2>"$T/cc.err"; then
  expect_fail "nofp: checker rejects native float code" "floating-point instructions in 1" sh "$CHECK" "$T/probe.o"
  sh "$CHECK" "$T/probe.o" 2>/dev/null | grep -q 'lt_nofp_probe: .*mulss' && pass "nofp: checker names the function and instruction" \
    || fail "nofp: checker names the function and instruction"
  sh "$CHECK" "$T/probe.o" 2>/dev/null | grep -q 'lt_nofp_int' && fail "nofp: integer function not flagged" || pass "nofp: integer function not flagged"
else skip "nofp: native negative control" "cc failed"; fi
cc -O2 -c "$T/int.c" -o "$T/int.o" 2>/dev/null && expect_out "nofp: checker accepts integer code" "1 object" sh "$CHECK" "$T/int.o"
expect_fail "nofp: checker fails on a missing object" "cannot read" sh "$CHECK" "$T/nothere.o"

# cross: the NEON (aarch64, armv7) or SSE2 (i386) lane kernels and a negative control per architecture
cross() { # name compiler flags...
  name=$1; ccx=$2; shift 2
  if ! command -v "$ccx" >/dev/null 2>&1; then skip "nofp: $name" "$ccx not installed"; return; fi
  if "$ccx" "$@" -O2 -c "$T/probe.c" -o "$T/probe-$name.o" 2>/dev/null; then
    expect_fail "nofp: checker rejects $name float code" "floating-point instructions" sh "$CHECK" "$T/probe-$name.o"
  else skip "nofp: $name negative control" "$ccx failed"; fi
  gro=""; [ "$name" = aarch64 ] && gro=-mgeneral-regs-only
  if "$ccx" "$@" $gro -I"$SRC" -std=c11 -O2 -ffp-contract=off -D_POSIX_C_SOURCE=200809L \
       -c "$SRC/render/si_fixed_px.nofp.c" -o "$T/sifx-$name.o" 2>"$T/cc.err"; then
    expect_out "nofp: si-fixed per-pixel kernels ($name${gro:+, $gro})" "free of floating-point" sh "$CHECK" "$T/sifx-$name.o"
  else fail "nofp: compile render/si_fixed_px.nofp.c for $name"; sed 's/^/  | /' "$T/cc.err" | head -5; fi
  be=neon bf=""; [ "$name" = i386 ] && be=sse2 bf=-msse2
  BE=$(echo $be | tr a-z A-Z)
  for src in fixedpoint/fx.simd.c render/si_fixed_geo.simd.c render/si_fixed_bg.simd.c; do
    o="$T/$(basename "$src" .simd.c)-$name.o"
    if "$ccx" "$@" $bf -I"$SRC" -std=c11 -O2 -ffp-contract=off -D_POSIX_C_SOURCE=200809L -DLT_HAVE_$BE=1 \
         -DLT_SIMD_BACKEND=$be -DLT_SIMD_BACKEND_$BE=1 -c "$SRC/$src" -o "$o" 2>"$T/cc.err"; then
      expect_out "nofp: $src $BE lanes ($name)" "free of floating-point" sh "$CHECK" "$o"
    else fail "nofp: compile $src for $name"; sed 's/^/  | /' "$T/cc.err" | head -5; fi
  done
}
cross aarch64 aarch64-linux-gnu-gcc -mcpu=cortex-a53
cross armv7 arm-linux-gnueabihf-gcc -mcpu=cortex-a7 -mfpu=neon-vfpv4 -mfloat-abi=hard
cross i386 i686-linux-gnu-gcc -mfpmath=387
