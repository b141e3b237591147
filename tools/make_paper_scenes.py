#!/usr/bin/env python3
"""Writes scenes/paper_f8.gltf and scenes/paper_f9.gltf, the paper's test scenes (section 6,
figure 6): F8 intersects one triangle, F9 renders 22 triangles lit by one light.

The paper gives no coordinates, so F9 is a Cornell-like room (10 triangles: floor, ceiling,
back wall, red left wall, green right wall; the front is open) holding a 12-triangle box,
seen through the open front by a square-image camera and lit by one point light under the
ceiling. Materials carry the paper's Phong parameters in extras.raio (docs/materials.md)
plus metallic-roughness factors that other viewers can show. Each file is self-contained:
its one buffer is a base64 data URI. Standard library only; run from anywhere:

    python3 tools/make_paper_scenes.py
"""
import base64
import json
import math
import pathlib
import struct

SCENES = pathlib.Path(__file__).resolve().parent.parent / "scenes"
FLOAT, USHORT = 5126, 5123


class Builder:
    """The smallest glTF writer that suffices: one buffer, one accessor pair per primitive."""

    def __init__(self):
        self.data = bytearray()
        self.doc = {
            "asset": {"version": "2.0", "generator": "raio tools/make_paper_scenes.py"},
            "extensionsUsed": ["KHR_lights_punctual"],
            "extensions": {"KHR_lights_punctual": {"lights": []}},
            "scene": 0, "scenes": [{"nodes": []}], "nodes": [], "meshes": [],
            "materials": [], "cameras": [], "accessors": [], "bufferViews": [],
        }

    def _view(self, blob, target):
        while len(self.data) % 4:
            self.data.append(0)
        self.doc["bufferViews"].append({"buffer": 0, "byteOffset": len(self.data),
                                        "byteLength": len(blob), "target": target})
        self.data += blob
        return len(self.doc["bufferViews"]) - 1

    def primitive(self, positions, triangles, material):
        flat = [c for p in positions for c in p]
        view = self._view(struct.pack("<%df" % len(flat), *flat), 34962)
        lo = [min(p[i] for p in positions) for i in range(3)]
        hi = [max(p[i] for p in positions) for i in range(3)]
        self.doc["accessors"].append({"bufferView": view, "componentType": FLOAT,
                                      "count": len(positions), "type": "VEC3",
                                      "min": lo, "max": hi})
        idx = [i for t in triangles for i in t]
        iview = self._view(struct.pack("<%dH" % len(idx), *idx), 34963)
        self.doc["accessors"].append({"bufferView": iview, "componentType": USHORT,
                                      "count": len(idx), "type": "SCALAR"})
        n = len(self.doc["accessors"])
        return {"attributes": {"POSITION": n - 2}, "indices": n - 1, "material": material}

    def material(self, name, diffuse, ambient, specular=(0.0, 0.0, 0.0), shininess=1.0,
                 mirror=(0.0, 0.0, 0.0)):
        self.doc["materials"].append({
            "name": name,
            # The paper's renderer culls nothing: every face is seen from both sides.
            "doubleSided": True,
            "pbrMetallicRoughness": {"baseColorFactor": list(diffuse) + [1.0],
                                     "metallicFactor": 0.0,
                                     "roughnessFactor": 0.4 if any(specular) else 1.0},
            "extras": {"raio": {"ambient": list(ambient), "diffuse": list(diffuse),
                                "specular": list(specular), "shininess": shininess,
                                "mirror": list(mirror)}},
        })
        return len(self.doc["materials"]) - 1

    def node(self, **fields):
        self.doc["nodes"].append(fields)
        self.doc["scenes"][0]["nodes"].append(len(self.doc["nodes"]) - 1)

    def mesh(self, name, primitives, **node_fields):
        self.doc["meshes"].append({"name": name, "primitives": primitives})
        self.node(name=name, mesh=len(self.doc["meshes"]) - 1, **node_fields)

    def camera(self, name, eye, yfov):
        self.doc["cameras"].append({"name": name, "type": "perspective", "perspective": {
            "yfov": yfov, "aspectRatio": 1.0, "znear": 0.01}})
        self.node(name=name, camera=len(self.doc["cameras"]) - 1, translation=list(eye))

    def point_light(self, name, position, intensity):
        lights = self.doc["extensions"]["KHR_lights_punctual"]["lights"]
        lights.append({"name": name, "type": "point", "color": [1.0, 1.0, 1.0],
                       "intensity": intensity})
        self.node(name=name, translation=list(position),
                  extensions={"KHR_lights_punctual": {"light": len(lights) - 1}})

    def text(self):
        self.doc["buffers"] = [{"byteLength": len(self.data), "uri":
                                "data:application/octet-stream;base64," +
                                base64.b64encode(bytes(self.data)).decode("ascii")}]
        out = json.dumps(self.doc, indent=1) + "\n"
        assert ')raio_scene"' not in out  # the raw-string delimiter of embed_scenes.cmake
        return out


def quad(a, b, c, d):
    """Two counter-clockwise triangles (a, b, c), (a, c, d) of a planar quad."""
    return [(a, b, c), (a, c, d)]


def room(mirrors):
    """The F9 room and box; with mirrors, the box and the back wall reflect (mirror_room)."""
    g = Builder()
    white = g.material("white", (0.75, 0.75, 0.75), (0.1, 0.1, 0.1))
    red = g.material("red", (0.75, 0.15, 0.15), (0.1, 0.02, 0.02))
    green = g.material("green", (0.15, 0.75, 0.15), (0.02, 0.1, 0.02))
    if mirrors:
        box = g.material("box", (0.1, 0.1, 0.12), (0.0, 0.0, 0.0), (0.3, 0.3, 0.3), 60.0,
                         (0.8, 0.8, 0.8))
        back = g.material("back", (0.35, 0.35, 0.4), (0.05, 0.05, 0.05), mirror=(0.45, 0.45, 0.5))
    else:
        box = g.material("box", (0.55, 0.55, 0.7), (0.07, 0.07, 0.09), (0.3, 0.3, 0.3), 20.0)
        back = white

    # Room x, z in [-1, 1], y in [0, 2]; every wall winds counter-clockwise seen from inside.
    v = [(x, y, z) for y in (0.0, 2.0) for z in (1.0, -1.0) for x in (-1.0, 1.0)]
    # v[0..3]: floor (-1,0,1) (1,0,1) (-1,0,-1) (1,0,-1); v[4..7]: the same at y = 2.
    walls_white = quad(0, 1, 3, 2) + quad(4, 6, 7, 5)  # floor, ceiling
    back_wall = quad(2, 3, 7, 6)
    left = quad(0, 2, 6, 4)   # x = -1, facing +x
    right = quad(1, 5, 7, 3)  # x = +1, facing -x
    g.mesh("room", [g.primitive(v, walls_white + (back_wall if back == white else []), white),
                    g.primitive(v, left, red), g.primitive(v, right, green)] +
           ([g.primitive(v, back_wall, back)] if back != white else []))

    # Unit-less box of half-size 0.3 resting on the floor, turned 25 degrees about +Y.
    h = 0.3
    c = [(x, y, z) for z in (-h, h) for y in (-h, h) for x in (-h, h)]
    # Outward-facing faces: -z, +z, -x, +x, -y, +y.
    faces = (quad(0, 2, 3, 1) + quad(4, 5, 7, 6) + quad(0, 4, 6, 2) + quad(1, 3, 7, 5) +
             quad(0, 1, 5, 4) + quad(2, 6, 7, 3))
    a = math.radians(25.0)
    g.mesh("box", [g.primitive(c, faces, box)], translation=[0.3, h, -0.25],
           rotation=[0.0, math.sin(a / 2), 0.0, math.cos(a / 2)])

    # The open front (z = 1, half-height 1) seen from 2.5 away fills a 0.8 rad view.
    g.camera("front", (0.0, 1.0, 3.5), 0.8)
    g.point_light("ceiling", (0.4, 1.35, 1.1), 2.5)
    if mirrors:
        g.point_light("fill", (-0.6, 0.6, 0.8), 0.8)
    return g.text()


def f9():
    return room(mirrors=False)


def mirror_room():
    return room(mirrors=True)


def f8():
    g = Builder()
    m = g.material("orange", (0.8, 0.35, 0.1), (0.1, 0.05, 0.01))
    # Counter-clockwise seen from +z, where the camera is.
    g.mesh("triangle", [g.primitive([(-1.0, -1.0, 0.0), (1.0, -1.0, 0.0), (0.0, 1.0, 0.0)],
                                    [(0, 1, 2)], m)])
    g.camera("front", (0.0, 0.0, 3.0), 0.8)
    g.point_light("key", (0.5, 0.5, 2.0), 6.0)
    return g.text()


if __name__ == "__main__":
    for name, make in (("paper_f8.gltf", f8), ("paper_f9.gltf", f9), ("mirror_room.gltf", mirror_room)):
        (SCENES / name).write_text(make())
        print("wrote", SCENES / name)
