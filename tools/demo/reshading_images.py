#!/usr/bin/env python3
"""Images of docs/RESHADING.md: a room (floor, back wall, three boxes) written as glTF, baked once
with `penumbra-bake reshade` (the red box and the floor editable), drawn by `penumbra-render` at the
baked albedos and with the red box edited to green through the re-shading expression
(--set-albedo, no re-bake), next to the same room re-baked with `penumbra-bake prt` from a file
that has the green box. Standard library only.

usage: reshading_images.py BUILD_DIR OUT_DIR
"""
import base64
import json
import os
import struct
import subprocess
import sys
import tempfile


def quad(origin, u, v, n, pos, nrm, idx):
    # An n×n grid, front side along u × v.
    cx = u[1] * v[2] - u[2] * v[1]
    cy = u[2] * v[0] - u[0] * v[2]
    cz = u[0] * v[1] - u[1] * v[0]
    ln = (cx * cx + cy * cy + cz * cz) ** 0.5
    normal = (cx / ln, cy / ln, cz / ln)
    base = len(pos)
    for j in range(n + 1):
        for i in range(n + 1):
            pos.append(tuple(origin[k] + u[k] * i / n + v[k] * j / n for k in range(3)))
            nrm.append(normal)
    for j in range(n):
        for i in range(n):
            a = base + j * (n + 1) + i
            idx += [a, a + 1, a + n + 2, a, a + n + 2, a + n + 1]


def box(lo, hi, n):
    pos, nrm, idx = [], [], []
    dx, dy, dz = (hi[0] - lo[0], 0, 0), (0, hi[1] - lo[1], 0), (0, 0, hi[2] - lo[2])
    add = lambda a, b: tuple(a[k] + b[k] for k in range(3))
    quad(lo, dy, dx, n, pos, nrm, idx)
    quad(add(lo, dz), dx, dy, n, pos, nrm, idx)
    quad(lo, dz, dy, n, pos, nrm, idx)
    quad(add(lo, dx), dy, dz, n, pos, nrm, idx)
    quad(lo, dx, dz, n, pos, nrm, idx)
    quad(add(lo, dy), dz, dx, n, pos, nrm, idx)
    return pos, nrm, idx


def room(red):
    parts = []
    pos, nrm, idx = [], [], []
    quad((-3, 0, 3), (6, 0, 0), (0, 0, -6), 24, pos, nrm, idx)
    parts.append(("floor", (pos, nrm, idx), (0.7, 0.7, 0.7)))
    pos, nrm, idx = [], [], []
    quad((-3, 0, -3), (6, 0, 0), (0, 6, 0), 24, pos, nrm, idx)
    parts.append(("wall", (pos, nrm, idx), (0.75, 0.75, 0.75)))
    parts.append(("red_box", box((-1.6, 0.01, -1.2), (-0.4, 1.6, 0.0), 6), red))
    parts.append(("white_box", box((0.4, 0.01, -1.4), (1.6, 1.0, -0.2), 6), (0.8, 0.8, 0.8)))
    parts.append(("grey_box", box((-0.3, 0.01, 0.6), (0.5, 0.6, 1.4), 4), (0.5, 0.5, 0.5)))
    return parts


def write_gltf(path, parts):
    blob = bytearray()
    doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": []}], "nodes": [],
           "meshes": [], "materials": [], "accessors": [], "bufferViews": []}

    def accessor(data, fmt, count, ctype, atype, extra=None):
        while len(blob) % 4:
            blob.append(0)
        off = len(blob)
        blob.extend(data)
        doc["bufferViews"].append({"buffer": 0, "byteOffset": off, "byteLength": len(data)})
        a = {"bufferView": len(doc["bufferViews"]) - 1, "componentType": ctype, "count": count,
             "type": atype}
        a.update(extra or {})
        doc["accessors"].append(a)
        return len(doc["accessors"]) - 1

    for name, (pos, nrm, idx), rgb in parts:
        p = accessor(b"".join(struct.pack("<3f", *v) for v in pos), "", len(pos), 5126, "VEC3",
                     {"min": [min(v[k] for v in pos) for k in range(3)],
                      "max": [max(v[k] for v in pos) for k in range(3)]})
        n = accessor(b"".join(struct.pack("<3f", *v) for v in nrm), "", len(nrm), 5126, "VEC3")
        i = accessor(struct.pack("<%dI" % len(idx), *idx), "", len(idx), 5125, "SCALAR")
        doc["materials"].append({"pbrMetallicRoughness": {"baseColorFactor": list(rgb) + [1.0],
                                                          "metallicFactor": 0.0}})
        doc["meshes"].append({"primitives": [{"attributes": {"POSITION": p, "NORMAL": n},
                                              "indices": i,
                                              "material": len(doc["materials"]) - 1}]})
        doc["nodes"].append({"name": name, "mesh": len(doc["meshes"]) - 1})
        doc["scenes"][0]["nodes"].append(len(doc["nodes"]) - 1)
    doc["buffers"] = [{"byteLength": len(blob), "uri": "data:application/octet-stream;base64," +
                       base64.b64encode(bytes(blob)).decode()}]
    with open(path, "w") as f:
        json.dump(doc, f)


def run(cmd):
    print("+", " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True)


def main():
    build, out = sys.argv[1], sys.argv[2]
    bake = os.path.join(build, "bake/cli/penumbra-bake")
    render = os.path.join(build, "tools/render/penumbra-render")
    env = "/usr/share/blender/datafiles/studiolights/world/forest.exr"
    os.makedirs(out, exist_ok=True)
    green = (0.1, 0.7, 0.15)
    common = ["--order", "4", "--bounces", "2", "--rays", "512", "--quiet"]
    view = ["--env", env, "--width", "320", "--height", "240", "--background", "grey",
            "--camera", "eye=2.2,3.2,6.5;target=0,0.8,-0.6;fov=45"]
    with tempfile.TemporaryDirectory() as tmp:
        write_gltf(os.path.join(tmp, "room.gltf"), room((0.8, 0.1, 0.08)))
        write_gltf(os.path.join(tmp, "green.gltf"), room(green))
        run([bake, "reshade", os.path.join(tmp, "room.gltf"), "--editable", "red_box,floor",
             "-o", os.path.join(tmp, "room.pnb"), "--report", os.path.join(tmp, "report.json")]
            + common)
        run([bake, "prt", os.path.join(tmp, "green.gltf"), "--mode", "interreflected", "--rgb",
             "-o", os.path.join(tmp, "green.pnb")] + common)
        run([render, "--pack", os.path.join(tmp, "room.pnb"), "-o",
             os.path.join(out, "baked.png")] + view)
        run([render, "--pack", os.path.join(tmp, "room.pnb"), "--set-albedo",
             "red_box=%g,%g,%g" % green, "-o", os.path.join(out, "edited.png")] + view)
        run([render, "--pack", os.path.join(tmp, "green.pnb"), "-o",
             os.path.join(out, "rebaked.png")] + view)


if __name__ == "__main__":
    main()
