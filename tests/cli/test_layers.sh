# The include-layering check passes on the tree and catches a planted violation.
. "$(dirname "$0")/lib.sh"
SRC=$(cd "$(dirname "$0")/../.." && pwd)
expect_ok "layering of the source tree" sh "$SRC/scripts/check_layers.sh" "$SRC"
mkdir -p "$T/tree/platform" "$T/tree/raster"
printf '#include "shading/model.h"\n' > "$T/tree/raster/x.c"
printf '#include <openexr.h>\n' > "$T/tree/platform/y.c"
if sh "$SRC/scripts/check_layers.sh" "$T/tree" > "$T/l.out" 2>&1; then fail "layering catches raster->shading"
else
  grep -q 'raster/x.c includes shading' "$T/l.out" && pass "layering catches raster->shading" || fail "layering catches raster->shading"
  grep -q 'platform/y.c includes a host library' "$T/l.out" && pass "layering catches host header in core" || fail "layering catches host header in core"
fi
