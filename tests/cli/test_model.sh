# lutra eval, tables build|info|dump|error|fg and furnace.
. "$(dirname "$0")/lib.sh"

expect_out "eval E at mu=1, s=1 is 1 - ln 2 = 0.3069" '^0\.3069$' "$LUTRA" eval E --mu 1 --roughness 1 --format ref
expect_out "eval Eavg at s=1 is (4/3)(1 - ln 2)" '^0\.40913709$' "$LUTRA" eval Eavg --roughness 1 --digits 8
expect_out "eval E from an f32 table" '^0\.3069$' "$LUTRA" eval E --mu 1 --roughness 1 --format f32 --res 8
expect_out "eval Ess at the mirror is F(mu)" '^0\.0400$' "$LUTRA" eval Ess --mu 1 --roughness 0 --r 0.04 --g 0
expect_fail "eval --mu out of range names the flag" "bad value '2' for --mu" "$LUTRA" eval E --mu 2
expect_fail "eval unknown option" "unknown option '--mux'.*" "$LUTRA" eval E --mux 1
expect_fail "eval unknown quantity" "unknown quantity 'Q'" "$LUTRA" eval Q
expect_fail "eval needs a quantity" "expected one quantity" "$LUTRA" eval
expect_fail "eval bad format" "bad value 'f64' for --format" "$LUTRA" eval E --format f64
expect_fail "eval bad --res" "bad value '1x9' for --res" "$LUTRA" eval E --format f32 --res 1x9

expect_ok "tables build" "$LUTRA" tables build --res 8 --only E,Eavg,Favg --format f32,u8 -o "$T/tb"
expect_out "tables info names the table" 'table: +E$' "$LUTRA" tables info "$T/tb/E.u8.lut"
expect_out "tables info gives the sample positions" 'mu +8 samples, square' "$LUTRA" tables info "$T/tb/E.f32.lut"
a=$("$LUTRA" eval E --mu 0.37 --roughness 0.41 --format u8 --res 8 --digits 7)
b=$("$LUTRA" eval E --mu 0.37 --roughness 0.41 --format u8 --tables "$T/tb" --digits 7)
[ -n "$a" ] && [ "$a" = "$b" ] && pass "table file round trip: same value as baking ($a)" || fail "table file round trip" "$a vs $b"
expect_ok "tables build a (mu, s) slice" "$LUTRA" tables build --res 6 --only Ess --fixed r=0.04,g=0 -o "$T/slice"
expect_out "the slice is 2D" 'dims: +2' "$LUTRA" tables info "$T/slice/Ess.f32.lut"
expect_out "the slice records its fixed r" 'fixed: +r = 0.04' "$LUTRA" tables info "$T/slice/Ess.f32.lut"

cp "$T/tb/E.f32.lut" "$T/bad.lut"
printf 'X' | dd of="$T/bad.lut" bs=1 seek=200 conv=notrunc 2>/dev/null
expect_fail "a corrupt table file fails with the reason" "data checksum mismatch" "$LUTRA" tables info "$T/bad.lut"
head -c 100 "$T/tb/E.f32.lut" > "$T/short.lut"
expect_fail "a truncated table file fails" "truncated" "$LUTRA" tables info "$T/short.lut"
expect_fail "a missing table file fails" "No such file" "$LUTRA" tables info "$T/none.lut"
expect_fail "a bad table file given to eval fails" "--tables: .*checksum" sh -c "cp '$T/bad.lut' '$T/tb/E.f32.lut' && '$LUTRA' eval E --format f32 --tables '$T/tb'"

"$LUTRA" tables dump E --csv --res 4 > "$T/e.csv" 2>"$T/err"
[ "$(wc -l < "$T/e.csv")" -eq 17 ] && head -1 "$T/e.csv" | grep -q '^mu,s,E$' && pass "tables dump E --csv" || fail "tables dump E --csv"
expect_fail "tables dump unknown name" "unknown table 'Z'" "$LUTRA" tables dump Z --csv
expect_fail "tables unknown subverb" "unknown subverb 'bild'" "$LUTRA" tables bild

expect_out "tables fbound: the compiled-in table is current" "compiled-in table: identical" "$LUTRA" tables fbound
expect_ok "tables fg: 1 - g <= f(g)" "$LUTRA" tables fg --res 5 -o "$T/fg"
[ -s "$T/fg/fg.csv" ] && grep -q '<svg' "$T/fg/fg.svg" && [ "$(wc -l < "$T/fg/fg.csv")" -eq 22 ] && pass "tables fg writes fg.csv and fg.svg" \
  || fail "tables fg writes fg.csv and fg.svg"
expect_out "furnace passes and states its tolerance" 'tolerance: total albedo <= 1 \+ 0\.002' "$LUTRA" furnace --res 16 --grid 7
expect_out "furnace reports every diffuse variant" '^albedo +max 1\.0000' "$LUTRA" furnace --res 16 --grid 7
# issue 19's table: original 1.00, reduced 0.72 at (mu 0.7, s 0.6, r 0.5, g 0.5) (the double model)
expect_out "furnace's double-model table reproduces issue 19" '^ +0\.7 +0\.6 +0\.5 +0\.5 +1\.0000 +0\.72' "$LUTRA" furnace --res 8 --grid 3 --model reduced
expect_fail "furnace bad --points" "--points '0.7,0.6': point 1 needs 4 numbers" "$LUTRA" furnace --points 0.7,0.6
expect_fail "furnace fails when the tolerance is exceeded" "exceeds 1 \+" "$LUTRA" furnace --format u8 --res 4 --grid 9 --tol 0.00001
expect_out "tables error prints LSB columns" '^E +u8 +8x8 ' "$LUTRA" tables error --res-list 8 --format u8 --only E,Favg --samples 200
expect_fail "tables error bad --res-list" "bad value '8,x' for --res-list" "$LUTRA" tables error --res-list 8,x
