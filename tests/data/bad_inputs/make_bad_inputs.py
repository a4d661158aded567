#!/usr/bin/env python3
"""Writes the committed bad input files of the CLI's bad-input tests (run from this folder).

The tests (tests/cli/bad_inputs.cmake) make most of their bad files themselves, by cutting
and editing a good synthetic sequence; these are the few that need bytes a shell cannot
easily write. README.md lists them. The files are committed, so the tests never run it."""
import base64
import struct
import zlib


def png_chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def png(width, height, bit_depth, colour_type, rows):
    header = struct.pack(">IIBBBBB", width, height, bit_depth, colour_type, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", header) + png_chunk(b"IDAT", zlib.compress(rows)) +
            png_chunk(b"IEND", b""))


def write(name, data):
    with open(name, "wb") as f:
        f.write(data)


# A whole, valid 16-bit grey 8x8 depth image (1 m everywhere at 0.001 m a unit): of the
# wrong size for any calibration the tests use.
row = b"\x00" + struct.pack(">H", 1000) * 8
write("depth_8x8.png", png(8, 8, 16, 0, row * 8))

# A 16-bit grey header of 60000x60000 pixels (7.2 GB of samples) over one short row: a
# reader that trusted the header would allocate it.
write("depth_huge_header.png", png(60000, 60000, 16, 0, b"\x00" + b"\x00\x00" * 16))

# An ASCII PLY whose header announces 4 000 000 000 vertices and a face, followed by three.
write("huge_count.ply", b"ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\n"
      b"property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
      b"end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")

# A glTF whose POSITION accessor claims 1 000 000 000 vertices in a 36-byte buffer (three).
triangle = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
write("huge_count.gltf", (
    '{"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],\n'
    ' "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],\n'
    ' "accessors": [{"bufferView": 0, "componentType": 5126, "count": 1000000000, "type": "VEC3",\n'
    '                "min": [0, 0, 0], "max": [1, 1, 0]}],\n'
    ' "bufferViews": [{"buffer": 0, "byteLength": 36}],\n'
    ' "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,' +
    base64.b64encode(triangle).decode() + '"}]}\n').encode())
