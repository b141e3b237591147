"""Shared by the farm tests: the binaries under test, running them, reading images, and a
small glTF scene with external files (a buffer in a subfolder, an image) and two cameras."""

import base64
import json
import os
import struct
import subprocess

import numpy as np
import OpenImageIO as oiio

RAIO = os.environ.get("RAIO_EXE", "raio")
FARM = os.environ.get("RAIO_FARM", "raio-farm")


def run(cmd, timeout=300, env=None):
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)


def raio(*args):
    p = run([RAIO, "render", *map(str, args)])
    assert p.returncode == 0, p.stderr
    return p


def farm(*args, env=None):
    return run([FARM, *map(str, args)], env=env)


def read(path):
    """(pixels h x w x c as the file's own type, channel names, data window, display window)."""
    inp = oiio.ImageInput.open(str(path))
    assert inp, oiio.geterror()
    spec = inp.spec()
    fmt = "uint8" if spec.format == oiio.UINT8 else "float"
    px = np.asarray(inp.read_image(0, 0, 0, spec.nchannels, fmt)).reshape(spec.height, spec.width, spec.nchannels)
    inp.close()
    data = (spec.x, spec.y, spec.width, spec.height)
    display = (spec.full_x, spec.full_y, spec.full_width, spec.full_height)
    return px, tuple(spec.channelnames), data, display


def same_bits(a, b):
    """Bit-for-bit equality of two pixel arrays (NaN included, -0.0 told from 0.0)."""
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    if a.dtype == np.float32:
        return np.array_equal(a.view(np.uint32), b.view(np.uint32))
    return np.array_equal(a, b)


def assert_one_line_error(p, *words):
    assert p.returncode != 0, p.stderr
    lines = [l for l in p.stderr.splitlines() if l.strip()]
    assert len(lines) == 1, p.stderr
    assert "error" in lines[0], lines[0]
    for w in words:
        assert w in lines[0], (w, lines[0])
    return lines[0]


def write_scene(folder):
    """A floor, a box and a mirror-free scene with two cameras and a point light; vertex data
    in buffers/geo metry.bin (URI percent-encoded), an unused texture image beside it."""
    os.makedirs(os.path.join(folder, "buffers"), exist_ok=True)
    pos = [(-2, 0, -2), (2, 0, -2), (2, 0, 2), (-2, 0, 2)]
    idx = [0, 2, 1, 0, 3, 2]
    b = 0.5
    cube = [(x, y, z) for x in (-b, b) for y in (0.0, 2 * b) for z in (-b, b)]
    base = len(pos)
    pos += cube
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    for a, c, d, e in faces:
        idx += [base + a, base + c, base + d, base + a, base + d, base + e]
    vbytes = b"".join(struct.pack("<3f", *p) for p in pos)
    ibytes = b"".join(struct.pack("<I", i) for i in idx)
    data = vbytes + ibytes
    with open(os.path.join(folder, "buffers", "geo metry.bin"), "wb") as f:
        f.write(data)
    with open(os.path.join(folder, "unused.png"), "wb") as f:
        f.write(base64.b64decode(
            "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR4nGP4z8DwHwAFAAH/iZk9HQAAAABJRU5ErkJggg=="))
    lo = [min(p[i] for p in pos) for i in range(3)]
    hi = [max(p[i] for p in pos) for i in range(3)]
    doc = {
        "asset": {"version": "2.0"},
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 80.0}]}},
        "scene": 0,
        "scenes": [{"nodes": [0, 1, 2, 3]}],
        "nodes": [
            {"mesh": 0},
            {"camera": 0, "translation": [0.0, 1.5, 5.0]},
            {"camera": 1, "translation": [2.2, 1.6, 2.2], "rotation": [-0.1564, 0.3772, 0.0648, 0.9106]},
            {"extensions": {"KHR_lights_punctual": {"light": 0}}, "translation": [1.0, 3.0, 2.0]},
        ],
        "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.05}},
                    {"type": "perspective", "perspective": {"yfov": 0.9, "znear": 0.05}}],
        "materials": [{"doubleSided": True, "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.6, 0.4, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.5, "baseColorTexture": {"index": 0}}}],
        "textures": [{"source": 0}],
        "images": [{"uri": "unused.png"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
        "buffers": [{"uri": "buffers/geo%20metry.bin", "byteLength": len(data)}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(vbytes)},
                        {"buffer": 0, "byteOffset": len(vbytes), "byteLength": len(ibytes)}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": len(pos), "type": "VEC3", "min": lo, "max": hi},
            {"bufferView": 1, "componentType": 5125, "count": len(idx), "type": "SCALAR"},
        ],
    }
    path = os.path.join(folder, "scene.gltf")
    with open(path, "w") as f:
        json.dump(doc, f)
    return path
