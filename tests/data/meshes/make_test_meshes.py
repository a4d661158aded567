#!/usr/bin/env python3
"""Writes the small, hand-checkable mesh files of tests/mesh (run from this folder).

Each file exercises one loader feature or one error; README.md lists them. The files are
committed, so this script only documents how they were made and remakes them."""
import base64
import json
import struct
import zlib

# A unit square in the z = 0 plane, counter-clockwise seen from +z.
SQUARE = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]
SQUARE_UV = [(0, 1), (1, 1), (1, 0), (0, 0)]


def floats(values):
    return b"".join(struct.pack("<f", v) for v in values)


class Gltf:
    """Builds a glTF document with one buffer, written as .gltf (base64) or .glb."""

    def __init__(self):
        self.doc = {"asset": {"version": "2.0"}, "accessors": [], "bufferViews": [],
                    "meshes": [], "nodes": [], "scenes": [{"nodes": []}], "scene": 0}
        self.data = b""

    def view(self, blob):
        self.data += b"\0" * (-len(self.data) % 4)
        self.doc["bufferViews"].append({"buffer": 0, "byteOffset": len(self.data),
                                        "byteLength": len(blob)})
        self.data += blob
        return len(self.doc["bufferViews"]) - 1

    def accessor(self, blob, component, kind, count, **extra):
        self.doc["accessors"].append(dict(bufferView=self.view(blob), componentType=component,
                                          type=kind, count=count, **extra))
        return len(self.doc["accessors"]) - 1

    def vec3(self, points):
        flat = [c for p in points for c in p]
        return self.accessor(floats(flat), 5126, "VEC3", len(points),
                             min=[min(p[i] for p in points) for i in range(3)],
                             max=[max(p[i] for p in points) for i in range(3)])

    def vec2(self, points):
        return self.accessor(floats([c for p in points for c in p]), 5126, "VEC2", len(points))

    def indices(self, values, component=5123):
        fmt = {5121: "<B", 5123: "<H", 5125: "<I"}[component]
        return self.accessor(b"".join(struct.pack(fmt, v) for v in values), component,
                             "SCALAR", len(values))

    def mesh(self, name, primitives):
        self.doc["meshes"].append({"name": name, "primitives": primitives})
        return len(self.doc["meshes"]) - 1

    def node(self, root=False, **fields):
        self.doc["nodes"].append(fields)
        index = len(self.doc["nodes"]) - 1
        if root:
            self.doc["scenes"][0]["nodes"].append(index)
        return index

    def finish(self):
        for key in ("accessors", "bufferViews", "meshes", "nodes"):
            if not self.doc[key]:
                del self.doc[key]
        if self.data:
            self.doc["buffers"] = [{"byteLength": len(self.data)}]
        return self.doc

    def write_gltf(self, path):
        doc = self.finish()
        if self.data:
            doc["buffers"][0]["uri"] = ("data:application/octet-stream;base64," +
                                        base64.b64encode(self.data).decode())
        with open(path, "w") as f:
            json.dump(doc, f, indent=1)

    def write_glb(self, path):
        text = json.dumps(self.finish()).encode()
        text += b" " * (-len(text) % 4)
        data = self.data + b"\0" * (-len(self.data) % 4)
        body = (struct.pack("<I4s", len(text), b"JSON") + text +
                struct.pack("<I4s", len(data), b"BIN\0") + data)
        with open(path, "wb") as f:
            f.write(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)


def png_2x2():
    """Red, green / blue, white: a texture whose every texel is checkable."""
    rows = b"\0\xff\0\0\0\xff\0" + b"\0\0\0\xff\xff\xff\xff"
    def chunk(kind, payload):
        return (struct.pack(">I", len(payload)) + kind + payload +
                struct.pack(">I", zlib.crc32(kind + payload)))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 2, 2, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))


def hierarchy():
    """Two primitives (indexed red, non-indexed green) under translated, rotated and
    scaled parents, plus a node placed by a matrix."""
    g = Gltf()
    g.doc["materials"] = [{"pbrMetallicRoughness": {"baseColorFactor": [1, 0, 0, 1]}},
                          {"pbrMetallicRoughness": {"baseColorFactor": [0, 1, 0, 0.5]}}]
    indexed = {"attributes": {"POSITION": g.vec3(SQUARE)}, "indices": g.indices([0, 1, 2, 0, 2, 3]),
               "material": 0}
    soup = [SQUARE[0], SQUARE[1], SQUARE[2]]
    plain = {"attributes": {"POSITION": g.vec3(soup)}, "material": 1}
    square = g.mesh("square", [indexed, plain])
    # child: rotation of 90 deg about z, scale 2; parent: translation (10, 0, 0).
    child = g.node(mesh=square, rotation=[0, 0, 0.7071067811865476, 0.7071067811865476],
                   scale=[2, 2, 2])
    g.node(root=True, translation=[10, 0, 0], children=[child])
    # a column-major matrix translating by (0, 0, 5)
    g.node(root=True, mesh=square, matrix=[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1])
    g.write_gltf("hierarchy.gltf")


def textured_glb():
    g = Gltf()
    g.doc["images"] = [{"bufferView": g.view(png_2x2()), "mimeType": "image/png"}]
    g.doc["textures"] = [{"source": 0}]
    g.doc["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    normals = [(0, 0, 1)] * 4
    primitive = {"attributes": {"POSITION": g.vec3(SQUARE), "NORMAL": g.vec3(normals),
                                "TEXCOORD_0": g.vec2(SQUARE_UV)},
                 "indices": g.indices([0, 1, 2, 0, 2, 3], 5121), "material": 0}
    g.node(root=True, mesh=g.mesh("textured", [primitive]))
    g.write_glb("textured_square.glb")


def strip_and_fan():
    """The unit square as a 4-vertex strip and as a 4-vertex fan."""
    g = Gltf()
    strip = {"attributes": {"POSITION": g.vec3([SQUARE[0], SQUARE[1], SQUARE[3], SQUARE[2]])},
             "mode": 5}
    fan = {"attributes": {"POSITION": g.vec3(SQUARE)}, "mode": 6}
    g.node(root=True, mesh=g.mesh("strip_and_fan", [strip, fan]))
    g.write_gltf("strip_and_fan.gltf")


def single_primitive(path, primitive_of, binary=False):
    g = Gltf()
    g.node(root=True, mesh=g.mesh("broken", [primitive_of(g)]))
    (g.write_glb if binary else g.write_gltf)(path)


def broken_files():
    single_primitive("points.gltf", lambda g: {"attributes": {"POSITION": g.vec3(SQUARE)}, "mode": 0})
    single_primitive("index_out_of_range.gltf",
                     lambda g: {"attributes": {"POSITION": g.vec3(SQUARE)},
                                "indices": g.indices([0, 1, 7])})
    nan = float("nan")
    single_primitive("nan_vertex.gltf",
                     lambda g: {"attributes": {"POSITION": g.accessor(
                         floats([0, 0, 0, 1, 0, 0, nan, 1, 0]), 5126, "VEC3", 3,
                         min=[0, 0, 0], max=[1, 1, 0])}})

    def garbage_draco(g):
        positions = {"componentType": 5126, "type": "VEC3", "count": 3, "min": [0, 0, 0],
                     "max": [1, 1, 0]}
        g.doc["accessors"].append(positions)
        g.doc["extensionsUsed"] = g.doc["extensionsRequired"] = ["KHR_draco_mesh_compression"]
        return {"attributes": {"POSITION": 0},
                "extensions": {"KHR_draco_mesh_compression": {
                    "bufferView": g.view(b"DRACO\x02\x02\x01\x01\x00" + bytes(range(40))),
                    "attributes": {"POSITION": 0}}}}
    single_primitive("broken_draco.glb", garbage_draco, binary=True)
    empty = Gltf()
    empty.write_gltf("empty.gltf")
    with open("not_json.gltf", "w") as f:
        f.write("{ this is not json\n")


def obj_files():
    # A unit cube: quads (fanned), negative indices, v/vt/vn corners, two materials.
    lines = ["# unit cube, 0..1", "mtllib cube.mtl"]
    lines += ["v %d %d %d" % (x, y, z) for z in (0, 1) for y in (0, 1) for x in (0, 1)]
    lines += ["vt 0 0", "vt 1 0", "vt 1 1", "vt 0 1"]
    lines += ["vn 0 0 -1", "vn 0 0 1", "vn 0 -1 0", "vn 0 1 0", "vn -1 0 0", "vn 1 0 0"]
    faces = [("red", [1, 3, 4, 2], 1), ("red", [5, 6, 8, 7], 2),
             ("blue", [1, 2, 6, 5], 3), ("blue", [3, 7, 8, 4], 4),
             ("blue", [1, 5, 7, 3], 5), ("blue", [2, 4, 8, 6], 6)]
    current = None
    for material, corners, normal in faces:
        if material != current:
            lines.append("usemtl " + material)
            current = material
        if normal == 2:  # the top face written with negative (relative) indices
            words = ["%d/%d/%d" % (c - 9, t - 5, -5) for t, c in enumerate(corners, 1)]
        else:
            words = ["%d/%d/%d" % (c, t, normal) for t, c in enumerate(corners, 1)]
        lines.append("f " + " ".join(words))
    with open("cube.obj", "w") as f:
        f.write("\n".join(lines) + "\n")
    with open("cube.mtl", "w") as f:
        f.write("newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n")
    with open("pentagon_no_normals.obj", "w") as f:
        f.write("v 0 0 0\nv 2 0 0\nv 3 1 0\nv 1 2 0\nv -1 1 0\nf 1 2 3 4 5\n")
    with open("bad_index.obj", "w") as f:
        f.write("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n")
    with open("bad_number.obj", "w") as f:
        f.write("v 0 0 0\nv 1 zero 0\n")


TETRA = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
TETRA_FACES = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def ply_header(fmt, uv=True, extra=""):
    text = "ply\nformat %s 1.0\ncomment tetrahedron\nelement vertex 4\n" % fmt
    text += "property float x\nproperty float y\nproperty float z\n"
    text += "property uchar red\n"  # a property the loader skips
    if uv:
        text += "property float s\nproperty float t\n"
    text += extra
    return text + "element face 4\nproperty list uchar int vertex_indices\nend_header\n"


def ply_files():
    with open("tetra_ascii.ply", "w") as f:
        f.write(ply_header("ascii"))
        for x, y, z in TETRA:
            f.write("%g %g %g 200 %g %g\n" % (x, y, z, x, y))
        for face in TETRA_FACES:
            f.write("3 %d %d %d\n" % face)
    for fmt, order in (("binary_little_endian", "<"), ("binary_big_endian", ">")):
        name = "tetra_%s.ply" % ("le" if order == "<" else "be")
        with open(name, "wb") as f:
            f.write(ply_header(fmt).encode())
            for x, y, z in TETRA:
                f.write(struct.pack(order + "fffBff", x, y, z, 200, x, y))
            for face in TETRA_FACES:
                f.write(struct.pack(order + "B3i", 3, *face))
    # A quad as one polygon, with normals, ushort-typed list items.
    with open("quad_normals_ascii.ply", "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
                "property double z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                "element face 1\nproperty list uchar ushort vertex_index\nend_header\n")
        for x, y, z in SQUARE:
            f.write("%g %g %g 0 0 1\n" % (x, y, z))
        f.write("4 0 1 2 3\n")
    with open("truncated_le.ply", "wb") as f:
        f.write(ply_header("binary_little_endian", uv=False).encode())
        f.write(struct.pack("<fffB", 0, 0, 0, 1))
    with open("bad_index.ply", "w") as f:
        f.write(ply_header("ascii", uv=False))
        for x, y, z in TETRA:
            f.write("%g %g %g 1\n" % (x, y, z))
        f.write("3 0 1 9\n3 0 1 2\n3 0 1 2\n3 0 1 2\n")
    with open("nan_vertex.ply", "w") as f:
        f.write(ply_header("ascii", uv=False))
        f.write("0 0 0 1\n1 0 0 1\nnan 1 0 1\n0 0 1 1\n")
        for face in TETRA_FACES:
            f.write("3 %d %d %d\n" % face)
    with open("model.stl", "w") as f:
        f.write("solid nothing\nendsolid nothing\n")


if __name__ == "__main__":
    hierarchy()
    textured_glb()
    strip_and_fan()
    broken_files()
    obj_files()
    ply_files()
