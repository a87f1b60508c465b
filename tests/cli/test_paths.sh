#!/bin/sh
# Every shading path through the one path contract (render/path.h) renders the very bytes it
# rendered before the contract existed: the FNV-1a 64 of the float framebuffer and of the depth,
# normal and id AOVs (`lutra render --hash`), for every path and x86-64 SIMD backend, against
# recorded hashes. The contract (f9f1e9a) left all of them as they were at 5003483, the last
# commit with the per-path frame code; they were recorded again once, when io's UV sphere became
# the chart's one generator (render/chart.h: double and dmath instead of sinf/cosf, so every
# vertex moved by an ulp or so and with it every image); and the si paths' once more for issue 14
# (L_ms / L_d from small maps instead of SH9, the mirror level and background read from the
# equirect source; then the centroid direction as the default; then the lobe's width and taps,
# --reflect taps, whose --reflect centroid keeps the centroid's bytes, pinned at the end: docs/accuracy.md). The float paths
# differ between backends by design (FMA, rsqrt; docs/render.md), so each backend has its own.
# A change that alters an image on purpose records the new hashes here and says why in its
# commit. They are of --model reduced, the model they were first recorded with (the default
# became the original Imageworks diffuse with issue 19; tests/cli/test_render.sh renders every
# variant).
. "$(dirname "$0")/lib.sh"
case "$("$LUTRA" cpu 2>/dev/null)" in
  *x86_64*|*x86-64*) ;;
  *) skip "path hashes" "recorded on x86-64 only (the float paths' bits depend on the target's SIMD)"; exit 0 ;;
esac
check() { # scene path backend expected-line [render options]
  got=$("$LUTRA" render --scene "$1" --path "$2" --model reduced --spp 2 --size 160x90 --simd "$3" --threads 2 \
        --aov depth,normal,id --hash -o "$T/h.exr" --quiet $5 2>"$T/err" | grep '^hash' | awk '{print $2"="$3}' | tr '\n' ' ')
  if [ "$got" = "$4 " ]; then pass "$1 $2 $3 unchanged${5:+ ($5)}"
  else fail "$1 $2 $3 unchanged" "got: $got"; echo "  want: $4"; sed 's/^/  | /' "$T/err" | head -3; fi
}
check chart is scalar "rgba=f9726cb5cf47b739 depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43"
check chart is sse2 "rgba=f9726cb5cf47b739 depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43"
check chart is avx2 "rgba=19f72fe6ae0d4f91 depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43"
check chart fis scalar "rgba=602390e045ceede4 depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43"
check chart fis sse2 "rgba=602390e045ceede4 depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43"
check chart fis avx2 "rgba=41ba9dd904b1cb74 depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43"
check chart si-f32 scalar "rgba=ce2e224342ccb8d7 depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43"
check chart si-f32 sse2 "rgba=ecb51a2aaa8bdb20 depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43"
check chart si-f32 avx2 "rgba=268d05ecb0d9d73a depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43"
check chart si-f16 scalar "rgba=296c93e8f31589e7 depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43"
check chart si-f16 sse2 "rgba=4150835fab6d9ee4 depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43"
check chart si-f16 avx2 "rgba=7cb5fc560b5eba36 depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43"
check chart si-u16 scalar "rgba=db796fffc6973cce depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43"
check chart si-u16 sse2 "rgba=fceb8f92ac1a3459 depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43"
check chart si-u16 avx2 "rgba=5f3a2a13b92dd05a depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43"
check chart si-u8 scalar "rgba=4e8754f96a72d1ac depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43"
check chart si-u8 sse2 "rgba=bf135b93a29be2a7 depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43"
check chart si-u8 avx2 "rgba=2a59756a2fe0be0f depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43"
check chart si-fixed scalar "rgba=731065c03b81cc21 depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43"
check chart si-fixed sse2 "rgba=731065c03b81cc21 depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43"
check chart si-fixed avx2 "rgba=731065c03b81cc21 depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43"
check extremes is scalar "rgba=1a14a7e96f09a768 depth=77f464738482f4be normal=7319cba7d5eeff53 id=85e494e6ecb9cbe5"
check extremes is sse2 "rgba=1a14a7e96f09a768 depth=77f464738482f4be normal=7319cba7d5eeff53 id=85e494e6ecb9cbe5"
check extremes is avx2 "rgba=03dd927a0609a7a2 depth=77f464738482f4be normal=7319cba7d5eeff53 id=85e494e6ecb9cbe5"
check extremes si-u16 scalar "rgba=f109fa2fb68e22eb depth=77f464738482f4be normal=7319cba7d5eeff53 id=85e494e6ecb9cbe5"
check extremes si-u16 sse2 "rgba=f6a8481de1ea0f81 depth=77f464738482f4be normal=7319cba7d5eeff53 id=85e494e6ecb9cbe5"
check extremes si-u16 avx2 "rgba=ec7c5db3893ee9d7 depth=77f464738482f4be normal=7319cba7d5eeff53 id=85e494e6ecb9cbe5"
check extremes si-fixed scalar "rgba=90d2ee2de1c73d7c depth=77f464738482f4be normal=7319cba7d5eeff53 id=85e494e6ecb9cbe5"
check extremes si-fixed sse2 "rgba=90d2ee2de1c73d7c depth=77f464738482f4be normal=7319cba7d5eeff53 id=85e494e6ecb9cbe5"
check extremes si-fixed avx2 "rgba=90d2ee2de1c73d7c depth=77f464738482f4be normal=7319cba7d5eeff53 id=85e494e6ecb9cbe5"
# the centroid's images (issue 14 part 3) stay as they were, through the general kernel
check chart si-u16 avx2 "rgba=935a0700051a178c depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43" "--reflect centroid"
check chart si-f32 scalar "rgba=ba4a553dea7542a0 depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43" "--reflect centroid"
check chart si-u8 sse2 "rgba=e85cba6b31fe8b70 depth=1fc992633265064d normal=c2053d83805fb255 id=d80a822180874c43" "--reflect centroid"
check extremes si-u16 sse2 "rgba=c04053740441c8a0 depth=77f464738482f4be normal=7319cba7d5eeff53 id=85e494e6ecb9cbe5" "--reflect centroid"
