# lutra budget at a tiny size: the sweep's rows, the two references wired the right way round, the
# smallest-set answer agreeing with the CSV, and bad flags.
. "$(dirname "$0")/lib.sh"

C="$T/budget.csv"
# The converged split-sum is si-f32 at the largest L_spec (64) and mu resolution (16) of the lists,
# so the sweep's own si-f32 L64 r16 row must be that image again: PSNR against it +Inf ("inf").
if "$LUTRA" budget --size 48x27 --reference-spp 2 --paths si-f32,si-fixed --lspec-list 16,64 --res-list 8,16 \
  --cache "$T/cache" --csv "$C" --threads 2 >"$T/bo" 2>"$T/be"; then
  pass "budget runs"
  rows=$(($(wc -l <"$C") - 1))
  [ "$rows" -eq 8 ] && pass "budget csv has paths x sizes x resolutions rows" || fail "budget csv rows" "$rows, want 8"
  conv=$(awk -F, '$1 == "si-f32" && $2 == 64 && $3 == 16 { print $8 }' "$C")
  case "$conv" in inf|+inf|INF) pass "budget: the converged configuration matches the converged image" ;;
    *) fail "budget converged row" "psnr_conv '$conv', want inf" ;; esac
  # a coarser L_spec is further from the converged split-sum than the finer one (same path and res)
  hi=$(awk -F, '$1 == "si-fixed" && $2 == 64 && $3 == 16 { print $8 }' "$C")
  lo2=$(awk -F, '$1 == "si-fixed" && $2 == 16 && $3 == 16 { print $8 }' "$C")
  if awk -v a="$lo2" -v b="$hi" 'BEGIN { exit !(a + 0 < b + 0) }'; then
    pass "budget: L_spec 16 is further from the converged split-sum than 64 (si-fixed $lo2 < $hi dB)"
  else fail "budget monotone in L_spec" "si-fixed L16 $lo2 dB, L64 $hi dB"; fi
  # the printed answer against the converged split-sum is the CSV's smallest row at >= 40 dB
  want=$(awk -F, 'NR > 1 && $8 >= 40 && (b == "" || $4 + 0 < b + 0) { b = $4; n = $1 " L" $2 " r" $3 } END { print n }' "$C")
  got=$(sed -n '/against the converged split-sum:/,/^$/p' "$T/bo" | awk '$1 == "any" { print $3, $4, $5 }')
  [ -n "$want" ] && [ "$got" = "$want" ] && pass "budget: smallest set agrees with the CSV ($got)" ||
    fail "budget smallest set" "printed '$got', CSV says '$want'"
  grep -q "^converged split-sum: si-f32 L_spec 64, 16 mu nodes; against the reference " "$T/bo" &&
    pass "budget prints the split-sum floor" || fail "budget floor line" "$(head -5 "$T/bo")"
  grep -q "^reference noise: seed 2 against seed 1 .* dB" "$T/bo" && pass "budget prints the reference's noise" ||
    fail "budget noise line" "$(head -5 "$T/bo")"
  grep -q "^  one reference's own noise (docs/measuring.md): linear .* dB, display .* dB, mean relative error" "$T/bo" &&
    grep -q "^  as a viewer sees it: display PSNR .* dB, mean relative error .*; the reference's noise is .* dB above it" "$T/bo" &&
    pass "budget prints display figures and the noise gap" || fail "budget display lines" "$(head -8 "$T/bo")"
  # the display columns: the converged configuration against itself is +Inf, every other row finite
  dconv=$(awk -F, '$1 == "si-f32" && $2 == 64 && $3 == 16 { print $13 }' "$C")
  nbad=$(awk -F, 'NR > 1 && !($1 == "si-f32" && $2 == 64 && $3 == 16) && ($11 + 0 <= 0 || $12 + 0 < 0 || $13 ~ /inf/) { n++ } END { print n + 0 }' "$C")
  head -1 "$C" | grep -q ",display_psnr_ref,mean_rel_error_ref,display_psnr_conv,mean_rel_error_conv$" &&
    case "$dconv" in inf|+inf|INF) true ;; *) false ;; esac && [ "$nbad" = 0 ] &&
    pass "budget csv: display columns (converged vs itself inf)" || fail "budget csv display" "'$dconv', $nbad bad rows"
else
  fail "budget runs" "exit $?: $(cat "$T/be")"
fi
# again from the cache: the references are read back, nothing is rendered before the mask is
# needed, and the noise must still be measured over the covered pixels (a finite PSNR at 2 spp)
"$LUTRA" budget --size 48x27 --reference-spp 2 --paths si-fixed --lspec-list 16 --res-list 8 --cache "$T/cache" \
  --threads 2 >"$T/bk" 2>&1
if grep -q "^reference: is 2 spp, cached" "$T/bk" && grep "^reference noise:" "$T/bk" | grep -q "cached" &&
  ! grep "^reference noise:" "$T/bk" | grep -q " inf dB"; then pass "budget from the cache measures the noise over covered pixels"
else fail "budget cached noise" "$(head -5 "$T/bk")"; fi
# clamping both images can only shrink errors: the clamped split-sum floor is never below the unclamped one
"$LUTRA" budget --size 48x27 --reference-spp 2 --paths si-fixed --lspec-list 16 --res-list 8 --cache "$T/cache" \
  --converged-lspec 64 --converged-res 16 --clamp 1 --no-noise --threads 2 >"$T/bc" 2>&1
f1=$(sed -n 's/^converged split-sum: .* against the reference \([-0-9.inf]*\) dB.*/\1/p' "$T/bo")
f2=$(sed -n 's/^converged split-sum: .* against the reference \([-0-9.inf]*\) dB.*/\1/p' "$T/bc")
if grep -q "^PSNR over radiance clamped to \[0, 1\]" "$T/bc" && [ -n "$f1" ] && [ -n "$f2" ] &&
  awk -v a="$f1" -v b="$f2" 'BEGIN { exit !(b + 0 >= a + 0) }'; then
  pass "budget --clamp 1: the split-sum floor rises or stays ($f1 -> $f2 dB)"
else fail "budget --clamp" "floor $f1 -> $f2: $(head -4 "$T/bc")"; fi
expect_fail "budget rejects a non-si path" "'is' is not a si path" "$LUTRA" budget --paths si-u16,is
expect_fail "budget rejects a tiny L_spec" "--lspec-list: '4' is not an integer in 8..4096" "$LUTRA" budget --lspec-list 4,16
expect_fail "budget rejects a bad resolution list" "--res-list: 'x' is not an integer" "$LUTRA" budget --res-list 8,x
expect_fail "budget rejects a negative target" "target-db" "$LUTRA" budget --target-db -3
