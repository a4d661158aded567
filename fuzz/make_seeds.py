#!/usr/bin/env python3
"""Writes the PNG seeds of fuzz/corpus/depth_png and fuzz/corpus/color_png: one small
image of every PNG kind the readers meet (16-bit grey depth, 8-bit grey, RGB, RGBA,
palette with transparency, 16-bit RGB, an Adam7-interlaced one), so that the fuzzer starts
inside each of libpng's decoding paths. Python's zlib only, no imaging library; run from
anywhere, it writes the same bytes every time."""

import pathlib
import struct
import zlib

CORPUS = pathlib.Path(__file__).resolve().parent / "corpus"


def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def png(width, height, bit_depth, color_type, rows, interlace=0, extra=b""):
    header = struct.pack(">IIBBBBB", width, height, bit_depth, color_type, 0, 0, interlace)
    # Filter type 0 (none) on every row; rows are the raw scanlines.
    raw = b"".join(b"\x00" + row for row in rows)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + extra +
            chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def adam7_rows(width, height, bytes_per_pixel, pixel):
    """The scanlines of an interlaced image, pass by pass (PNG spec, section 8.2)."""
    passes = [(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2), (0, 1, 1, 2)]
    rows = []
    for x0, y0, dx, dy in passes:
        xs = range(x0, width, dx)
        for y in range(y0, height, dy):
            if xs:
                rows.append(b"".join(pixel(x, y) for x in xs))
    return rows


def main():
    w, h = 5, 4
    depth = CORPUS / "depth_png"
    color = CORPUS / "color_png"
    depth.mkdir(parents=True, exist_ok=True)
    color.mkdir(parents=True, exist_ok=True)
    # Depth in millimetres, with a 0 (no measurement) in each row.
    depth_rows = [b"".join(struct.pack(">H", 0 if x == y else 1000 + 37 * x + 101 * y) for x in range(w))
                  for y in range(h)]
    (depth / "grey16.png").write_bytes(png(w, h, 16, 0, depth_rows))
    (depth / "grey16_interlaced.png").write_bytes(
        png(w, h, 16, 0, adam7_rows(w, h, 2, lambda x, y: struct.pack(">H", 500 + x * y)), interlace=1))
    # An 8-bit colour image, which the depth reader must refuse by its kind.
    rgb_rows = [b"".join(bytes((40 * x, 60 * y, 200)) for x in range(w)) for y in range(h)]
    (depth / "rgb8.png").write_bytes(png(w, h, 8, 2, rgb_rows))
    (color / "rgb8.png").write_bytes(png(w, h, 8, 2, rgb_rows))
    (color / "rgba8.png").write_bytes(
        png(w, h, 8, 6, [b"".join(bytes((40 * x, 60 * y, 200, 255 - 50 * x)) for x in range(w)) for y in range(h)]))
    (color / "grey8.png").write_bytes(png(w, h, 8, 0, [bytes(30 * x + 10 * y for x in range(w)) for y in range(h)]))
    (color / "grey_alpha8.png").write_bytes(
        png(w, h, 8, 4, [b"".join(bytes((30 * x, 200)) for x in range(w)) for y in range(h)]))
    palette = chunk(b"PLTE", bytes((255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255)))
    transparency = chunk(b"tRNS", bytes((255, 128)))
    # 2-bit palette indices, four pixels a byte, rows padded to whole bytes.
    palette_rows = [bytes((((x % 4) << 6) | (((x + 1) % 4) << 4) | (((x + 2) % 4) << 2) | ((x + 3) % 4))
                          for x in range(2)) for y in range(h)]
    (color / "palette2.png").write_bytes(png(w, h, 2, 3, palette_rows, extra=palette + transparency))
    (color / "rgb16.png").write_bytes(
        png(w, h, 16, 2, [b"".join(struct.pack(">HHH", 4000 * x, 9000 * y, 65535) for x in range(w)) for y in range(h)]))
    (color / "rgb8_interlaced.png").write_bytes(
        png(w, h, 8, 2, adam7_rows(w, h, 3, lambda x, y: bytes((40 * x, 60 * y, 100))), interlace=1))
    (color / "grey16.png").write_bytes(png(w, h, 16, 0, depth_rows))


if __name__ == "__main__":
    main()
