#!/usr/bin/env python3
"""Turns a tools/export_scene folder into one glTF 2.0 file (.gltf + .bin beside it).

    build/tools/export_scene gen:terrain:100000 --width 1024 --height 1024 -o /tmp/terrain
    python3 tools/export_gltf.py /tmp/terrain /tmp/terrain.gltf

What for: builds that predate a `gen:` scene (the baseline build of a before/after figure) can
load the same triangles, camera, lights and Phong materials from the file. Triangles keep the
exported order and exact float vertices (unshared, no indices); the camera is a node with the
look-at frame and yfov; point lights are KHR_lights_punctual (colour x intensity = Raio's
intensity); materials carry `extras.raio` so the Phong fields are exactly the exported ones.
"""
import argparse
import json
import math
import os
import struct
import sys


def read_ply(path):
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode("ascii").split("\n")
    verts = faces = 0
    normals = False
    for line in header:
        p = line.split()
        if p[:2] == ["element", "vertex"]:
            verts = int(p[2])
        elif p[:2] == ["element", "face"]:
            faces = int(p[2])
        elif p[:3] == ["property", "float", "nx"]:
            normals = True
    stride = 24 if normals else 12
    body = data[end:end + verts * stride]
    if len(body) != verts * stride or faces * 3 != verts:
        raise SystemExit(f"{path}: not an export_scene PLY ({verts} vertices, {faces} faces)")
    if not normals:
        return body, None, verts
    pos = bytearray()
    nrm = bytearray()
    for i in range(verts):
        pos += body[i * 24:i * 24 + 12]
        nrm += body[i * 24 + 12:i * 24 + 24]
    return bytes(pos), bytes(nrm), verts


def bounds(buf, count):
    xs = struct.unpack(f"<{3 * count}f", buf)
    lo = [min(xs[k::3]) for k in range(3)]
    hi = [max(xs[k::3]) for k in range(3)]
    return lo, hi


def normalize(v):
    n = math.sqrt(sum(c * c for c in v))
    return [c / n for c in v]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("folder", help="export_scene output folder (scene.json + PLY files)")
    ap.add_argument("output", help="the .gltf to write (the .bin goes beside it)")
    a = ap.parse_args()
    try:
        with open(os.path.join(a.folder, "scene.json")) as f:
            scene = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"{a.folder}/scene.json: {e}")
    bin_path = os.path.splitext(a.output)[0] + ".bin"
    blob = bytearray()
    g = {"asset": {"version": "2.0", "generator": "raio tools/export_gltf.py"}, "buffers": [],
         "bufferViews": [], "accessors": [], "meshes": [], "materials": [], "nodes": [],
         "scenes": [{"nodes": []}], "scene": 0, "extensionsUsed": ["KHR_lights_punctual"],
         "extensions": {"KHR_lights_punctual": {"lights": []}}}

    def add_view(data, count):
        g["bufferViews"].append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data), "target": 34962})
        blob.extend(data)
        lo, hi = bounds(data, count)
        g["accessors"].append({"bufferView": len(g["bufferViews"]) - 1, "componentType": 5126, "count": count,
                               "type": "VEC3", "min": lo, "max": hi})
        return len(g["accessors"]) - 1

    prims = []
    for i, m in enumerate(scene["materials"]):
        g["materials"].append({"name": f"m{i}", "pbrMetallicRoughness": {
            "baseColorFactor": m["diffuse"] + [1.0], "metallicFactor": 0.0},
            "doubleSided": True,
            "extras": {"raio": {k: m[k] for k in ("ambient", "diffuse", "specular", "shininess", "mirror") if k in m}}})
        if not m.get("triangles"):
            continue
        pos, nrm, n = read_ply(os.path.join(a.folder, m["ply"]))
        attrs = {"POSITION": add_view(pos, n)}
        if nrm is not None:
            attrs["NORMAL"] = add_view(nrm, n)
        prims.append({"attributes": attrs, "material": i, "mode": 4})
    g["meshes"].append({"primitives": prims})
    g["nodes"].append({"mesh": 0})
    c = scene["camera"]
    fwd = normalize(c["forward"])
    up = normalize(c["up"])
    right = normalize(cross(fwd, up))
    # Column-major: the camera looks down its local -Z with +Y up.
    g["nodes"].append({"camera": 0, "matrix": right + [0.0] + up + [0.0] + [-x for x in fwd] + [0.0] + c["eye"] + [1.0]})
    g["cameras"] = [{"type": "perspective", "perspective": {
        "yfov": math.radians(c["yfov_degrees"]), "aspectRatio": scene["width"] / scene["height"],
        "znear": 1e-3}}]
    for l in scene["lights"]:
        if l["type"] != "point":
            sys.exit(f"{a.folder}: only point lights are written (found {l['type']})")
        peak = max(l["intensity"]) or 1.0
        g["extensions"]["KHR_lights_punctual"]["lights"].append(
            {"type": "point", "color": [x / peak for x in l["intensity"]], "intensity": peak})
        g["nodes"].append({"translation": l["position"],
                           "extensions": {"KHR_lights_punctual": {"light": len(g["extensions"]["KHR_lights_punctual"]["lights"]) - 1}}})
    g["scenes"][0]["nodes"] = list(range(len(g["nodes"])))
    g["buffers"].append({"uri": os.path.basename(bin_path), "byteLength": len(blob)})
    with open(bin_path, "wb") as f:
        f.write(blob)
    with open(a.output, "w") as f:
        json.dump(g, f)


if __name__ == "__main__":
    main()
