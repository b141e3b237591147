#!/usr/bin/env python3
"""A ridged heightfield of about N triangles lit by two directional lights, one grazing (5
degrees above the horizon), with a camera looking across it: a benchmark scene unlike the
paper's rooms (long shadow rays, incoherent secondary rays). Writes one self-contained .gltf
(buffer as a data URI).

    tools/make_terrain_gltf.py terrain.gltf --triangles 100000
"""
import argparse
import base64
import json
import math
import struct


def height(x, z):
    h, amp, freq, weight = 0.0, 0.8, 0.15, 1.0
    for o in range(6):
        n = 1.0 - abs(math.sin(x * freq * 1.7 + 17.0 * o) * math.cos(z * freq * 1.3 - 5.0 * o))
        n = n * n * weight
        weight = min(1.0, n * 2.0)
        h += n * amp
        amp *= 0.45
        freq *= 2.1
    return h - 0.04 * z


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("output")
    ap.add_argument("--triangles", type=int, default=100000)
    ap.add_argument("--half", type=float, default=10.0, help="half the side of the square terrain")
    a = ap.parse_args()
    k = max(2, round(math.sqrt(a.triangles / 2)))
    verts = []
    for j in range(k + 1):
        for i in range(k + 1):
            x = -a.half + 2 * a.half * i / k
            z = -a.half + 2 * a.half * j / k
            verts.append((x, height(x, z), z))
    idx = []
    for j in range(k):
        for i in range(k):
            p, q, r, s = j * (k + 1) + i, j * (k + 1) + i + 1, (j + 1) * (k + 1) + i, (j + 1) * (k + 1) + i + 1
            if (i + j) % 2 == 0:
                idx += [p, r, s, p, s, q]
            else:
                idx += [p, r, q, q, r, s]
    vb = b"".join(struct.pack("<3f", *v) for v in verts)
    ib = b"".join(struct.pack("<I", i) for i in idx)
    data = vb + ib
    lo = [min(v[c] for v in verts) for c in range(3)]
    hi = [max(v[c] for v in verts) for c in range(3)]

    def rot_towards(d):  # quaternion turning -Z (a glTF light's direction) onto unit vector d
        ax = (d[1], -d[0], 0.0)  # (-Z) x d
        c = -d[2]
        s = math.sqrt(max(0.0, (1 + c) / 2))
        n = math.sqrt(sum(t * t for t in ax)) or 1.0
        f = math.sqrt(max(0.0, (1 - c) / 2)) / n
        return [ax[0] * f, ax[1] * f, ax[2] * f, s]

    def direction(elev_deg, azim_deg):
        e, z = math.radians(elev_deg), math.radians(azim_deg)
        return (-math.cos(e) * math.sin(z), -math.sin(e), -math.cos(e) * math.cos(z))

    gltf = {
        "asset": {"version": "2.0", "generator": "raio tools/make_terrain_gltf.py"},
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": {"KHR_lights_punctual": {"lights": [
            {"type": "directional", "color": [1.0, 0.95, 0.85], "intensity": 3.0},
            {"type": "directional", "color": [0.8, 0.85, 1.0], "intensity": 2.0}]}},
        "scene": 0,
        "scenes": [{"nodes": [0, 1, 2, 3]}],
        "nodes": [
            {"mesh": 0},
            {"extensions": {"KHR_lights_punctual": {"light": 0}}, "rotation": rot_towards(direction(50, 30))},
            {"extensions": {"KHR_lights_punctual": {"light": 1}}, "rotation": rot_towards(direction(5, -60))},
            {"camera": 0, "translation": [0.0, 4.5, a.half * 1.4], "rotation": [-0.2164, 0.0, 0.0, 0.9763]},
        ],
        "cameras": [{"type": "perspective", "perspective": {"yfov": 0.9, "znear": 0.01}}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.55, 0.5, 0.42, 1.0], "metallicFactor": 0.0,
                                                 "roughnessFactor": 0.8}}],
        "buffers": [{"byteLength": len(data),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(vb), "target": 34962},
                        {"buffer": 0, "byteOffset": len(vb), "byteLength": len(ib), "target": 34963}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": len(verts), "type": "VEC3", "min": lo, "max": hi},
                      {"bufferView": 1, "componentType": 5125, "count": len(idx), "type": "SCALAR"}],
    }
    with open(a.output, "w") as f:
        json.dump(gltf, f)
    print(f"{a.output}: {len(idx) // 3} triangles, 2 directional lights (50 and 5 degrees up)")


if __name__ == "__main__":
    main()
