#!/usr/bin/env python3
"""An independent reader of lutra's .ltset files (docs/tables-format.md), written from the document
only: checks the header, the directory and every checksum, and prints one line per blob.
  ltset.py FILE            -> "blob NAME TYPE DIMS0xDIMS1 BYTES" lines, exit 1 on any damage
  ltset.py FILE --set-code TEXT OUT  -> a copy stamped with another code version (checksum redone)"""
import struct, sys

def fnv(b, h=0xcbf29ce484222325):
    for x in b:
        h = ((h ^ x) * 0x100000001b3) & 0xffffffffffffffff
    return h

def main():
    data = bytearray(open(sys.argv[1], 'rb').read())
    if data[:8] != b'LUTRASET': sys.exit('bad magic')
    ver, tag, hsize, n = struct.unpack_from('<IIII', data, 8)
    esize, = struct.unpack_from('<I', data, 52)
    if ver != 1 or tag != 0x01020304 or hsize != 256 or esize != 80: sys.exit('bad header')
    total, = struct.unpack_from('<Q', data, 136)
    if total != len(data): sys.exit('bad length')
    dir_end = 256 + n * 80
    if len(sys.argv) > 2 and sys.argv[2] == '--set-code':
        code = sys.argv[3].encode()[:63]
        data[72:136] = code + b'\0' * (64 - len(code))
        struct.pack_into('<Q', data, 248, fnv(bytes(data[:248]) + bytes(data[256:dir_end])))
        open(sys.argv[4], 'wb').write(data)
        return
    if fnv(bytes(data[:248]) + bytes(data[256:dir_end])) != struct.unpack_from('<Q', data, 248)[0]: sys.exit('header checksum')
    path = data[24:40].split(b'\0')[0].decode()
    mu, lsz, refl = struct.unpack_from('<III', data, 40)
    print('path %s mu %d lspec %d reflect %d code %s' % (path, mu, lsz, refl, data[72:136].split(b'\0')[0].decode()))
    for i in range(n):
        e = 256 + 80 * i
        name = data[e:e + 32].split(b'\0')[0].decode()
        typ, d0, d1, cnt = struct.unpack_from('<IIII', data, e + 32)
        off, ln, ck = struct.unpack_from('<QQQ', data, e + 48)
        if d0 * d1 != cnt or ln != cnt * (2 if typ == 3 else 4) or off % 64: sys.exit('bad entry ' + name)
        if fnv(bytes(data[off:off + ln])) != ck: sys.exit('data checksum ' + name)
        print('blob %s %s %dx%d %d' % (name, ['u32', 'i32', 'f32', 'u16'][typ], d0, d1, ln))

main()
