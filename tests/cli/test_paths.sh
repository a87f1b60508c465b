#!/bin/sh
# Every shading path through the one path contract (render/path.h) renders the very bytes it
# rendered before the contract existed: the FNV-1a 64 of the float framebuffer and of the depth,
# normal and id AOVs (`lutra render --hash`), for every path and x86-64 SIMD backend, against the
# hashes recorded at 5003483 (the last commit with the per-path frame code). The float paths
# differ between backends by design (FMA, rsqrt; docs/render.md), so each backend has its own.
# A change that alters an image on purpose records the new hashes here and says why in its
# commit.
. "$(dirname "$0")/lib.sh"
case "$("$LUTRA" cpu 2>/dev/null)" in
  *x86_64*|*x86-64*) ;;
  *) skip "path hashes" "recorded on x86-64 only (the float paths' bits depend on the target's SIMD)"; exit 0 ;;
esac
check() { # scene path backend expected-line
  got=$("$LUTRA" render --scene "$1" --path "$2" --spp 2 --size 160x90 --simd "$3" --threads 2 \
        --aov depth,normal,id --hash -o "$T/h.exr" --quiet 2>"$T/err" | grep '^hash' | awk '{print $2"="$3}' | tr '\n' ' ')
  if [ "$got" = "$4 " ]; then pass "$1 $2 $3 unchanged"
  else fail "$1 $2 $3 unchanged" "got: $got"; echo "  want: $4"; sed 's/^/  | /' "$T/err" | head -3; fi
}
check chart is scalar "rgba=346d9ebebab308a8 depth=94a53e58dd44c833 normal=bdb40285332d9fe8 id=d80a822180874c43"
check chart is sse2 "rgba=346d9ebebab308a8 depth=94a53e58dd44c833 normal=bdb40285332d9fe8 id=d80a822180874c43"
check chart is avx2 "rgba=34dea45c61571fe0 depth=94a53e58dd44c833 normal=bdb40285332d9fe8 id=d80a822180874c43"
check chart fis scalar "rgba=7da419a89a30073c depth=94a53e58dd44c833 normal=bdb40285332d9fe8 id=d80a822180874c43"
check chart fis sse2 "rgba=7da419a89a30073c depth=94a53e58dd44c833 normal=bdb40285332d9fe8 id=d80a822180874c43"
check chart fis avx2 "rgba=63df87c4c9dede30 depth=94a53e58dd44c833 normal=bdb40285332d9fe8 id=d80a822180874c43"
check chart si-f32 scalar "rgba=7f82e4de610dbaf2 depth=94a53e58dd44c833 normal=bdb40285332d9fe8 id=d80a822180874c43"
check chart si-f32 sse2 "rgba=ff8f71e14998d41e depth=94a53e58dd44c833 normal=bdb40285332d9fe8 id=d80a822180874c43"
check chart si-f32 avx2 "rgba=ee348ef62ee06c8c depth=94a53e58dd44c833 normal=bdb40285332d9fe8 id=d80a822180874c43"
check chart si-f16 scalar "rgba=4c1b9af7fb1b1a1a depth=94a53e58dd44c833 normal=bdb40285332d9fe8 id=d80a822180874c43"
check chart si-f16 sse2 "rgba=0dbb2978a9fd6ec3 depth=94a53e58dd44c833 normal=bdb40285332d9fe8 id=d80a822180874c43"
check chart si-f16 avx2 "rgba=c716007817a92e3e depth=94a53e58dd44c833 normal=bdb40285332d9fe8 id=d80a822180874c43"
check chart si-u16 scalar "rgba=69ccbd1c108c1a01 depth=94a53e58dd44c833 normal=bdb40285332d9fe8 id=d80a822180874c43"
check chart si-u16 sse2 "rgba=17262c9820cf1d25 depth=94a53e58dd44c833 normal=bdb40285332d9fe8 id=d80a822180874c43"
check chart si-u16 avx2 "rgba=eba9f15af962d872 depth=94a53e58dd44c833 normal=bdb40285332d9fe8 id=d80a822180874c43"
check chart si-u8 scalar "rgba=fd7ddae0a7533462 depth=94a53e58dd44c833 normal=bdb40285332d9fe8 id=d80a822180874c43"
check chart si-u8 sse2 "rgba=4099c2ad4b2e9596 depth=94a53e58dd44c833 normal=bdb40285332d9fe8 id=d80a822180874c43"
check chart si-u8 avx2 "rgba=f7324dff6b9aa490 depth=94a53e58dd44c833 normal=bdb40285332d9fe8 id=d80a822180874c43"
check chart si-fixed scalar "rgba=b3a39b59969bd2ab depth=94a53e58dd44c833 normal=bdb40285332d9fe8 id=d80a822180874c43"
check chart si-fixed sse2 "rgba=b3a39b59969bd2ab depth=94a53e58dd44c833 normal=bdb40285332d9fe8 id=d80a822180874c43"
check chart si-fixed avx2 "rgba=b3a39b59969bd2ab depth=94a53e58dd44c833 normal=bdb40285332d9fe8 id=d80a822180874c43"
check extremes is scalar "rgba=a1e0560de2c0fef8 depth=ecbdbe84544fe034 normal=fdcd3ab366714da0 id=85e494e6ecb9cbe5"
check extremes is sse2 "rgba=a1e0560de2c0fef8 depth=ecbdbe84544fe034 normal=fdcd3ab366714da0 id=85e494e6ecb9cbe5"
check extremes is avx2 "rgba=4da9cf94f43aa24a depth=ecbdbe84544fe034 normal=fdcd3ab366714da0 id=85e494e6ecb9cbe5"
check extremes si-u16 scalar "rgba=eb3935df4e5084d6 depth=ecbdbe84544fe034 normal=fdcd3ab366714da0 id=85e494e6ecb9cbe5"
check extremes si-u16 sse2 "rgba=4aed33af6358bd72 depth=ecbdbe84544fe034 normal=fdcd3ab366714da0 id=85e494e6ecb9cbe5"
check extremes si-u16 avx2 "rgba=fc72c881d92fe0ca depth=ecbdbe84544fe034 normal=fdcd3ab366714da0 id=85e494e6ecb9cbe5"
check extremes si-fixed scalar "rgba=9c400909393e47e3 depth=ecbdbe84544fe034 normal=fdcd3ab366714da0 id=85e494e6ecb9cbe5"
check extremes si-fixed sse2 "rgba=9c400909393e47e3 depth=ecbdbe84544fe034 normal=fdcd3ab366714da0 id=85e494e6ecb9cbe5"
check extremes si-fixed avx2 "rgba=9c400909393e47e3 depth=ecbdbe84544fe034 normal=fdcd3ab366714da0 id=85e494e6ecb9cbe5"
