# lutra env: info on the shared maps (the issue's mean RGB), studio writes an EXR exrheader reads,
# prefilter writes every table and a manifest, bench runs, bad input fails with clear errors.
. "$(dirname "$0")/lib.sh"
E=$DATA/envmaps
if [ -d "$E" ]; then
  expect_out "env info venice piz: mean RGB" '^mean RGB: +0\.4047 0\.4162 0\.5734$' "$LUTRA" env info "$E/venice_sunset_1k_piz_half.exr"
  expect_out "env info venice zip: compression" '^compression: zip$' "$LUTRA" env info "$E/venice_sunset_1k_zip_half.exr"
  expect_out "env info venice hdr: max" '^max RGB: +6496 992 2\.48438$' "$LUTRA" env info "$E/venice_sunset_1k.hdr"
  expect_out "env info kerner: tiled mipmap" '^levels: +11 \(mipmap; level 0 read\)$' "$LUTRA" env info "$E/KernerEnvLatLong.exr"
  expect_out "env info kerner: mean" '^mean RGB: +0\.1170 0\.1550 0\.2236$' "$LUTRA" env info "$E/KernerEnvLatLong.exr"
  head -c 5000 "$E/venice_sunset_1k_zip_half.exr" > "$T/cut.exr"
  expect_fail "env info truncated exr" 'cut\.exr: truncated or corrupt EXR: scanline chunk at y=[0-9]+ is missing or outside the file' "$LUTRA" env info "$T/cut.exr"
  head -c 70000 "$E/venice_sunset_1k.hdr" > "$T/cut.hdr"
  expect_fail "env info truncated hdr" 'cut\.hdr: not a valid Radiance \.hdr: truncated in scanline' "$LUTRA" env info "$T/cut.hdr"
else
  skip "env info on shared maps" "$E absent"
fi
expect_ok "env studio writes x.exr" "$LUTRA" env studio --size 256x128 -o "$T/x.exr"
if command -v exrheader >/dev/null 2>&1; then
  expect_out "exrheader reads the studio" 'dataWindow .*\(0 0\) - \(255 127\)' exrheader "$T/x.exr"
else
  skip "exrheader reads the studio" "exrheader not installed (Debian package openexr)"
fi
expect_out "env info studio: no bad pixels" '^sanitized: +0 NaN, 0 \+Inf, 0 -Inf, 0 negative$' "$LUTRA" env info "$T/x.exr"
expect_ok "env studio --half" "$LUTRA" env studio --size 64x32 --half --compression piz -o "$T/h.exr"
expect_out "env info studio half piz" '^compression: piz$' "$LUTRA" env info "$T/h.exr"
expect_fail "env studio without -o" 'missing -o' "$LUTRA" env studio
expect_fail "env studio bad size" 'size' "$LUTRA" env studio --size 0x5 -o "$T/y.exr"
expect_fail "env studio unwritable" 'cannot|No such' "$LUTRA" env studio --size 16x8 -o "$T/no/such/dir/x.exr"
ls "$T" | grep -q 'tmp-' && fail "no temporary files left" || pass "no temporary files left"
expect_ok "env prefilter studio (small)" "$LUTRA" env prefilter studio:128x64 -o "$T/pf" --size 32 --levels 4 --samples 16 --small 8 --r-levels 2 --sh-s 3 --sh-r 2 --threads 2 --exr --quiet
for f in lspec.f32.ltlm lspec.f16.ltlm lspec.rgb9e5.ltlm lspec.rgbe8.ltlm lms.f16.ltlm ld_r1.rgbe8.ltlm sh9.txt manifest.txt lspec_3.exr; do
  [ -s "$T/pf/$f" ] && pass "prefilter wrote $f" || fail "prefilter wrote $f"
done
grep -q '^  rgb9e5 .*rel RMS' "$T/pf/manifest.txt" && pass "manifest has per-format error" || fail "manifest has per-format error"
expect_ok "env prefilter one format" "$LUTRA" env prefilter -o "$T/pf2" --format f16 --size 16 --levels 2 --samples 8 --small 4 --r-levels 2 --sh-s 2 --sh-r 2 --quiet
[ -s "$T/pf2/lspec.f16.ltlm" ] && [ ! -e "$T/pf2/lspec.f32.ltlm" ] && pass "prefilter --format f16 only" || fail "prefilter --format f16 only"
expect_fail "env prefilter bad format" "format" "$LUTRA" env prefilter -o "$T/pf3" --format f8
expect_fail "env prefilter missing file" 'nope\.exr: cannot open' "$LUTRA" env prefilter "$T/nope.exr" -o "$T/pf4"
printf 'not an image at all' > "$T/junk.exr"
expect_fail "env info junk" 'junk\.exr: not an image lutra reads' "$LUTRA" env info "$T/junk.exr"
expect_fail "env info no file" 'expected one FILE' "$LUTRA" env info
expect_fail "env unknown subverb" "unknown subverb 'nosuch'" "$LUTRA" env nosuch
expect_out "env bench types" '^   octahedral ' "$LUTRA" env bench --only types --dirs 20000
# a DWAA header whose string attribute declares 1.7 GB in a 1.8 KB file (a fuzzer's find: the
# C++ library allocated it before reading) is refused before that library sees it
expect_fail "env info EXR attribute past the end" "attribute 'lutra:envmapConvention' \(string\) declares 1701970004 bytes, more than the file holds" \
  "$LUTRA" env info "$(dirname "$0")/../fuzz/seeds/exr/attr-size-past-eof.exr"
