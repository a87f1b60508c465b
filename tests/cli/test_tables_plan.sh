#!/bin/sh
# lutra tables plan: scenes whose answers follow from their materials by hand (the counts and
# bytes below are worked out from the scene files and render/si.h's layouts, not read back).
. "$(dirname "$0")/lib.sh"
S="$(cd "$(dirname "$0")/../.." && pwd)/scenes"
J() { "$LUTRA" tables plan "$@" --json - >"$T/plan.json" 2>"$T/plan.err"; }
# has NAME KEY VALUE: the JSON holds "KEY": VALUE
has() { if grep -q -E "\"$2\": $3[,]?\$" "$T/plan.json"; then pass "$1"; else fail "$1" "no \"$2\": $3 in $(grep -E "\"$2\"" "$T/plan.json" | head -2)"; fi; }

expect_out "plan chart prints the plan" "^total: full set [0-9]+ bytes; si bakes today [0-9]+ bytes; plan" "$LUTRA" tables plan --scene chart

# single.scene: one gold sphere, rho 0, s 0.3, g > 0
J --scene "$S/single.scene" --path si-u16
has "single: no diffuse lobe" d 0
has "single: one conductor" conductor 1
has "single: 6 slices (ss, ms x RGB)" slices 6
# u16: (N - 1) words of 4 bytes per slice, N = 32
has "single: 1D bytes 6 x 31 x 4" d_1d_bytes 744
# s = 0.3 -> 11 levels (s * 10 integral); read: level 3 (64^2) and the mirror level 0 (256^2), + 2 border texels, 8 bytes each
has "single: L_spec levels read (258^2 + 66^2) x 8" lspec_plan_bytes 567360
# L_ms from one 32^2 map (its one kernel), padded to 34^2, f16 RGB in 8 bytes: no SH with maps
has "single: one L_ms map, 34^2 x 8" diffuse_map_plan_bytes 9248
has "single: no SH with maps" sh_plan_bytes 0
J --scene "$S/single.scene" --path si-fixed
has "single si-fixed: dense u16 slices 6 x 32 x 2" d_1d_bytes 384

# dielectric.scene: g = 0 everywhere, r = 0.04 everywhere; 3 of 4 materials have rho > 0
J --scene "$S/dielectric.scene" --path si-f32
has "dielectric: no conductor" conductor 0
has "dielectric: diffuse in 3 materials" d 3
# E_ss^F collapses to (mu, s): 32 x 32 f32; F_avg(r, g) to one value
if grep -A40 '"table": "Ess"' "$T/plan.json" | grep -q -E '"bytes_scene": 4096$'; then pass "dielectric: Ess is (mu, s) 32 x 32 x 4 bytes"; else fail "dielectric: Ess is (mu, s)"; fi
if grep -A40 '"table": "Favg"' "$T/plan.json" | grep -q -E '"bytes_scene": 4$'; then pass "dielectric: Favg is one value"; else fail "dielectric: Favg is one value"; fi
# f32: N floats per slice; 4 ss + 4 ms + 3 d lobes, x 3 channels = 33 slices
has "dielectric: f32 1D bytes 33 x 32 x 4" d_1d_bytes 4224

# chart: 49 materials, 7 rows of s = k/6 (7 levels, all read), 7 columns g = 0 .. 0.9, rho = 0 in column 6
J --scene chart
has "chart: 42 with diffuse (rho > 0)" d 42
has "chart: 42 with ms (s > 0)" ms 42
has "chart: 42 conductors (g > 0)" conductor 42
has "chart: (49 + 42 + 42) x 3 slices" slices 399
# the plan's total for today's bake is what the si build reports: lutra render's table line
"$LUTRA" render --scene chart --size 32x18 -o "$T/c.exr" >"$T/r.out" 2>&1
kb=$(sed -n 's/^tables: \([0-9.]*\) KB.*/\1/p' "$T/r.out")
tot=$(sed -n 's/.*"total_si_bytes": \([0-9]*\).*/\1/p' "$T/plan.json")
if [ -n "$kb" ] && [ -n "$tot" ] && [ "$(awk -v a="$kb" -v b="$tot" 'BEGIN { d = a * 1024 - b; print (d < 60 && d > -60) ? 1 : 0 }')" = 1 ]; then
  pass "chart: total_si_bytes matches the si build's own count"
else fail "chart: total_si_bytes matches the si build's own count" "render says $kb KB, plan $tot bytes"; fi

expect_fail "plan refuses a non-si path" "not an si path" "$LUTRA" tables plan --path is
expect_fail "plan names a missing scene" "nosuch" "$LUTRA" tables plan --scene "$T/nosuch.scene"
