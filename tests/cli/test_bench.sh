# lutra bench: a tiny raster run, and its argument errors.
. "$(dirname "$0")/lib.sh"
expect_out "bench raster tiny" '^chart8 +2352 scalar +32 +1 ' \
  "$LUTRA" bench --stage raster --scenes chart8 --backends scalar --tiles 32 --threads 1 --frames 1 --warmup 0 --size 64x48
expect_out "bench header" 'Mtri/s +Mpix/s' \
  "$LUTRA" bench --stage raster --scenes chart8 --backends scalar --tiles 64 --threads 2 --frames 2 --warmup 0 --size 96x64
expect_fail "bench bad tile" 'tile size \(expected 32 or 64\)' "$LUTRA" bench --stage raster --tiles 48
expect_fail "bench bad scene" "unknown scene 'teapot'" "$LUTRA" bench --stage raster --scenes teapot
expect_fail "bench odd segments" "chartN needs an even N" "$LUTRA" bench --stage raster --scenes chart7
expect_fail "bench bad stage" 'stage' "$LUTRA" bench --stage nope
expect_fail "bench bad backend" 'backends' "$LUTRA" bench --stage raster --backends mmx
if [ -r "$DATA/meshes/dragon_100k.obj" ]; then
  expect_out "bench dragon" '^dragon +100000 ' \
    "$LUTRA" bench --stage raster --scenes dragon --backends scalar --tiles 64 --threads 1 --frames 1 --warmup 0 --size 64x48 --data "$DATA"
else
  skip "bench dragon" "no $DATA/meshes/dragon_100k.obj"
fi
