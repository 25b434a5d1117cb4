#!/usr/bin/env python3
"""Band energy of a light map: how strongly it varies from row to row at a scale of a few pixels.

Slice bands (one per CT slice) are horizontal stripes of a few pixels in an anterior view; this measures them
as the mean squared difference between each pixel and the 25-pixel running mean down its column, over every
tenth column of a window. Real relief counts too, so compare settings on the same view, not absolute values.

Usage: tools/band_energy.py LIGHT.png [X Y W H]
  LIGHT.png  an 8-bit grey PNG, e.g. the light.png that `siv render --dump-buffers DIR` writes
  X Y W H    the window (default 700 150 600 400: the vault of the demo's 2048 px anterior view)
Example (the README's figures):
  siv render --session siv-demo/cranium.session.json -o x.png --dump-buffers buf && tools/band_energy.py buf/light.png
"""
import struct
import sys
import zlib


def read_grey_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"{path}: not a PNG file")
    pos, idat, width, height = 8, b"", 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or colour != 0 or interlace:
                sys.exit(f"{path}: needs an 8-bit grey, non-interlaced PNG (found depth {depth}, colour type {colour})")
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    rows, prev = [], bytearray(width)
    for y in range(height):
        f, line = raw[y * (width + 1)], bytearray(raw[y * (width + 1) + 1:(y + 1) * (width + 1)])
        for x in range(width):
            a = line[x - 1] if x else 0
            b = prev[x]
            c = prev[x - 1] if x else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return width, height, rows


def main():
    if len(sys.argv) not in (2, 6):
        sys.exit(__doc__)
    width, height, rows = read_grey_png(sys.argv[1])
    x0, y0, w, h = (int(v) for v in sys.argv[2:6]) if len(sys.argv) == 6 else (700, 150, 600, 400)
    if x0 < 0 or y0 < 0 or w < 25 or h < 25 or x0 + w > width or y0 + h > height:
        sys.exit(f"{sys.argv[1]}: the window {x0} {y0} {w} {h} does not fit the {width} x {height} image")
    total, n = 0.0, 0
    for x in range(x0, x0 + w, 10):
        col = [rows[y][x] for y in range(y0, y0 + h)]
        for y in range(12, h - 12):
            mean = sum(col[y - 12:y + 13]) / 25
            total += (col[y] - mean) ** 2
            n += 1
    print(f"{sys.argv[1]}: band energy {total / n:.3f}")


if __name__ == "__main__":
    main()
