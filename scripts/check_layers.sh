#!/bin/sh
# Lower layers never include upper ones. Order, lowest first:
#   platform < fixedpoint < shading < tables < render < io < cli, with raster beside shading and
#   tables (raster may use platform and fixedpoint only; shading and tables never see raster).
#   render/ is the core layer that joins raster and shading into frames.
# The core folders include no host library header (OpenEXR, stb, cmocka).
# Usage: scripts/check_layers.sh [ROOT]   Exits 1 and names each offending include.
root=${1:-$(dirname "$0")/..}
cd "$root" || exit 1
bad=0
allowed() {
  case "$1" in
    platform) echo "platform" ;;
    fixedpoint) echo "platform fixedpoint" ;;
    shading) echo "platform fixedpoint shading" ;;
    tables) echo "platform fixedpoint shading tables" ;;
    raster) echo "platform fixedpoint raster" ;;
    render) echo "platform fixedpoint shading tables raster render" ;;
    io) echo "platform fixedpoint shading tables raster render io" ;;
    cli) echo "platform fixedpoint shading tables raster render io cli bench" ;;
  esac
}
for dir in platform fixedpoint shading tables raster render io cli; do
  [ -d "$dir" ] || continue
  ok=$(allowed $dir)
  for f in $(find "$dir" -name '*.[ch]'); do
    for inc in $(sed -n 's/^[ \t]*#[ \t]*include[ \t]*"\([a-z_]*\)\/[^"]*".*/\1/p' "$f"); do
      case " $ok " in *" $inc "*) ;; *) echo "layering: $f includes $inc/ (a $dir/ file may include only: $ok)"; bad=1 ;; esac
    done
    case $dir in platform|fixedpoint|shading|tables|raster|render)
      if grep -q -E '^[ \t]*#[ \t]*include[ \t]*<(openexr|Imf|stb_|cmocka|png|zlib)' "$f"; then
        echo "layering: core file $f includes a host library header"; bad=1
      fi ;;
    esac
  done
done
[ $bad -eq 0 ] && echo "layering: ok"
exit $bad
