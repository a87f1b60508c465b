#!/usr/bin/env python3
"""A framebuffer-dump reader that knows nothing of lutra: it reads FILE.raw by FILE.raw.json
alone (each pixel a little-endian word of bytes_per_pixel bytes, each channel (word >> shift)
& mask, unorm or float16, rows top-down or bottom-up, stride bytes apart) and checks the
pixels against `lutra dump pattern`'s definition, tone-mapped with the sidecar's own tone-curve
parameters. Prints PASS/FAIL lines for tests/run.sh.

usage: fb_read.py FILE.raw NAME
"""
import json, math, struct, sys

raw_path, name = sys.argv[1], sys.argv[2]
side = json.load(open(raw_path + ".json"))
data = open(raw_path, "rb").read()
W, H, S, B = side["width"], side["height"], side["stride"], side["bytes_per_pixel"]
assert side["byte_order"] == "little-endian"
assert len(data) == S * H, (len(data), S, H)
chans = {c["name"]: c for c in side["channels"]}
for c in chans.values():
    assert c["mask"] == ((1 << c["bits"]) - 1) << c["shift"], c
    assert c["shift"] + c["bits"] <= 8 * B, c
is_half = side["component_type"] == "float16"


def pixel(x, y):
    row = H - 1 - y if side["row_order"] == "bottom-up" else y
    off = row * S + x * B
    word = int.from_bytes(data[off:off + B], "little")
    out = {}
    for n, c in chans.items():
        v = (word & c["mask"]) >> c["shift"]
        out[n] = struct.unpack("<e", struct.pack("<H", v))[0] if is_half else v
    return out


def f32(v):
    return struct.unpack("f", struct.pack("f", v))[0]


def pattern(x, y):
    r = 8.0 * x / (W - 1) if W > 1 else 0.0
    g = y / (H - 1) if H > 1 else 0.0
    b = 0.18 if ((x // 16 + y // 16) & 1) else 0.0
    return [f32(r), f32(g), f32(b), 1.0]


def display_q(v):
    t = side["tone_curve"]
    A, Bc, C, D, E, F = (t[k] for k in "ABCDEF")
    x = v * 2.0 ** t["exposure"]
    if x <= 0:
        f = 0.0
    else:
        u = t["exposure_bias"] * x
        h = (u * (A * u + C * Bc) + D * E) / (u * (A * u + Bc) + D * F) - E / F
        f = h / (1 - E / F)
    f = min(max(f, 0.0), 1.0)
    s = 12.92 * f if f <= 0.0031308 else 1.055 * f ** (1 / 2.4) - 0.055
    return math.floor(255 * s + 0.5)


worst, off_by_one, n = 0, 0, 0
for y in range(H):
    for x in range(W):
        got, want = pixel(x, y), pattern(x, y)
        for k, cn in enumerate("RGBA"):
            if cn not in chans:
                continue
            n += 1
            if is_half:
                exp = struct.unpack("<e", struct.pack("<e", want[k]))[0]
                if got[cn] != exp:
                    worst = max(worst, 99)
                    print("  %s (%d, %d) %s: %r, expected %r" % (name, x, y, cn, got[cn], exp))
                continue
            m = (1 << chans[cn]["bits"]) - 1
            q = 255 if cn == "A" else display_q(want[k])
            exp = (q * m + 127) // 255
            d = abs(got[cn] - exp)
            worst = max(worst, d)
            off_by_one += d == 1
if worst <= 1 and off_by_one <= max(1, n // 100):
    print("PASS %s read from its sidecar alone (%s, %s, %d values, %d off by one)" %
          (name, side["drm_fourcc"], side["row_order"], n, off_by_one))
else:
    print("FAIL %s read from its sidecar alone: worst difference %d, %d of %d off by one" % (name, worst, off_by_one, n))
