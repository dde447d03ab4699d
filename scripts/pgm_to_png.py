#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
# Converts a binary PGM (P5, maxval < 256) to an 8-bit grey PNG, optionally
# scaled up by an integer factor, with the standard library only (zlib):
#   pgm_to_png.py IN.pgm OUT.png [SCALE]
import struct
import sys
import zlib


def read_pgm(path):
    data = open(path, "rb").read()
    if data[:2] != b"P5":
        sys.exit(f"{path}: not a binary PGM")
    fields, pos = [], 2
    while len(fields) < 3:
        c = data[pos:pos + 1]
        if c.isspace():
            pos += 1
        elif c == b"#":
            while data[pos:pos + 1] not in (b"\n", b"\r"):
                pos += 1
        else:
            start = pos
            while data[pos:pos + 1].isdigit():
                pos += 1
            fields.append(int(data[start:pos]))
    width, height, _ = fields
    return width, height, data[pos + 1:pos + 1 + width * height]


def chunk(kind, body):
    return (struct.pack(">I", len(body)) + kind + body +
            struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF))


def main():
    src, dst = sys.argv[1], sys.argv[2]
    scale = int(sys.argv[3]) if len(sys.argv) > 3 else 1
    width, height, pixels = read_pgm(src)
    rows = []
    for y in range(height):
        row = pixels[y * width:(y + 1) * width]
        wide = bytes(b for b in row for _ in range(scale))
        rows.extend([b"\x00" + wide] * scale)
    ihdr = struct.pack(">IIBBBBB", width * scale, height * scale, 8, 0, 0, 0, 0)
    png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) +
           chunk(b"IDAT", zlib.compress(b"".join(rows), 9)) +
           chunk(b"IEND", b""))
    open(dst, "wb").write(png)


if __name__ == "__main__":
    main()
