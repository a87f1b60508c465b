#!/usr/bin/env python3
"""Writes a horizontal cube-map cross (4:3, 16-texel faces) as a flat Radiance .hdr, each face one
colour, laid out as io/env_cube.h says (+Y over -X +Z +X -Z over -Y), for tests/cli/test_outputs.sh.

usage: cube_cross.py OUT.hdr
"""
import math, sys
N = 16
cols = {"PX": (1.0, 0.1, 0.1), "NX": (0.1, 1.0, 0.1), "PY": (0.9, 0.9, 0.9), "NY": (0.05, 0.05, 0.05), "PZ": (0.2, 0.4, 0.8), "NZ": (0.8, 0.4, 0.2)}
pos = {"PX": (2, 1), "NX": (0, 1), "PY": (1, 0), "NY": (1, 2), "PZ": (1, 1), "NZ": (3, 1)}
W, H = 4 * N, 3 * N
img = [[(0.0, 0.0, 0.0)] * W for _ in range(H)]
for f, (bx, by) in pos.items():
    for y in range(N):
        for x in range(N):
            img[by * N + y][bx * N + x] = cols[f]
def rgbe(c):
    v = max(c)
    if v < 1e-32: return bytes(4)
    m, e = math.frexp(v)
    s = m * 256.0 / v
    return bytes([int(c[0] * s), int(c[1] * s), int(c[2] * s), e + 128])
with open(sys.argv[1], "wb") as o:
    o.write(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y %d +X %d\n" % (H, W))
    for row in img:
        for c in row: o.write(rgbe(c))
