#!/usr/bin/env python3
"""Writes the fuzz seed corpus (tests/fuzz/corpus): the project's scenes, small Khronos sample
models from ../shared/assets/gltf (licences in tests/fuzz/corpus-licenses), and one file per
defect of issue 14. Run from the repository root; it overwrites what it writes and nothing else.
Findings of later fuzzing runs are added to corpus/ by hand, named finding-*."""
import base64
import json
import os
import shutil
import struct
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
OUT = os.path.join(ROOT, "tests", "fuzz", "corpus")
ASSETS = os.path.join(ROOT, "tests", "fuzz", "assets")
LICENSES = os.path.join(ROOT, "tests", "fuzz", "corpus-licenses")
# ../shared beside /work/main, ../../shared beside a worktree in /work/wt; or the first argument.
SHARED = next((p for p in (os.path.join(ROOT, "..", "shared", "assets", "gltf"),
                           os.path.join(ROOT, "..", "..", "shared", "assets", "gltf")) if os.path.isdir(p)), None)
if len(sys.argv) > 1:
    SHARED = sys.argv[1]

TRIANGLE = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)


def doc(nodes=None, scenes=None, buffer_uri=None, data=TRIANGLE, **extra):
    uri = buffer_uri if buffer_uri is not None else \
        "data:application/octet-stream;base64," + base64.b64encode(data).decode()
    d = {
        "asset": {"version": "2.0"},
        "scenes": scenes if scenes is not None else [{"nodes": [0]}],
        "nodes": nodes if nodes is not None else [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "buffers": [{"byteLength": len(data), "uri": uri}],
        "bufferViews": [{"buffer": 0, "byteLength": len(data)}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": len(data) // 12, "type": "VEC3"}],
    }
    d.update(extra)
    return d


def glb(d, bin_bytes=b""):
    text = json.dumps(d).encode()
    text += b" " * (-len(text) % 4)
    chunks = struct.pack("<I4s", len(text), b"JSON") + text
    if bin_bytes:
        bin_bytes += b"\0" * (-len(bin_bytes) % 4)
        chunks += struct.pack("<I4s", len(bin_bytes), b"BIN\0") + bin_bytes
    return struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks


def write(name, content):
    if isinstance(content, dict):
        content = json.dumps(content).encode()
    elif isinstance(content, str):
        content = content.encode()
    with open(os.path.join(OUT, name), "wb") as f:
        f.write(content)


def main():
    os.makedirs(OUT, exist_ok=True)
    os.makedirs(ASSETS, exist_ok=True)
    for s in ("paper_f8.gltf", "paper_f9.gltf", "mirror_room.gltf"):
        shutil.copy(os.path.join(ROOT, "scenes", s), os.path.join(OUT, "scene-" + s))
    # Khronos samples under 64 KiB (libFuzzer's -max_len here).
    samples = [
        "Box/glTF-Draco/Box.gltf", "TextureTransformTest/glTF/TextureTransformTest.gltf",
        "BoxVertexColors/glTF-Binary/BoxVertexColors.glb", "BoxTextured/glTF-Binary/BoxTextured.glb",
        "SimpleInstancing/glTF-Binary/SimpleInstancing.glb", "EmissiveStrengthTest/glTF-Binary/EmissiveStrengthTest.glb",
        "TextureCoordinateTest/glTF-Binary/TextureCoordinateTest.glb", "OrientationTest/glTF-Binary/OrientationTest.glb",
        "TextureSettingsTest/glTF-Binary/TextureSettingsTest.glb",
    ]
    os.makedirs(LICENSES, exist_ok=True)
    for s in samples:
        shutil.copy(os.path.join(SHARED, s), os.path.join(OUT, "khronos-" + os.path.basename(s)))
        model = s.split("/")[0]
        shutil.copy(os.path.join(SHARED, model, "LICENSE.md"), os.path.join(LICENSES, model + ".md"))
    for b in ("Box/glTF-Draco/Box.bin", "TextureTransformTest/glTF/TextureTransformTest.bin"):
        shutil.copy(os.path.join(SHARED, b), os.path.join(ASSETS, os.path.basename(b)))
    with open(os.path.join(ASSETS, "tri.bin"), "wb") as f:
        f.write(TRIANGLE)

    # Issue 14, one file per defect.
    write("i14-01-deep-json.gltf", '{"asset":{"version":"2.0"},"extras":' + "[" * 20000 + "]" * 20000 + "}")
    write("i14-02-node-bomb.gltf", doc(nodes=[{"children": [i + 1, i + 1]} for i in range(39)] + [{"mesh": 0}]))
    write("i14-02-two-parents.gltf", doc(nodes=[{"children": [2]}, {"children": [2]}, {"mesh": 0}],
                                         scenes=[{"nodes": [0, 1]}]))
    write("i14-02-cycle.gltf", doc(nodes=[{"mesh": 0}, {"children": [2]}, {"children": [1]}]))
    for i, uri in enumerate(["../secret/secret.bin", "../../../../etc/passwd", "%2e%2e/%2e%2e/etc/passwd",
                             "..%2f..%2fetc%2fpasswd", "/etc/passwd", "file:///etc/passwd", "tri.bin",
                             "tri%2Ebin", "sub/../tri.bin", "http://example.com/x.bin"]):
        write("i14-03-uri-%02d.gltf" % i, doc(buffer_uri=uri))
    write("i14-03-image-uri.gltf", doc(images=[{"uri": "."}, {"uri": "/dev/zero"}], textures=[{"source": 0}]))
    for i, uri in enumerate([".", "..", "/", ""]):
        write("i14-08-folder-uri-%d.gltf" % i, doc(buffer_uri=uri))
    d = doc()
    d["buffers"] = [{"byteLength": 0}]
    write("i14-09-glb-empty-buffer.glb", glb(d, TRIANGLE))
    d = doc()
    del d["buffers"][0]["uri"]
    write("i14-09-glb-ok.glb", glb(d, TRIANGLE))
    chain = [{"children": [i + 1], "translation": [0.01, 0, 0]} for i in range(1100)] + [{"mesh": 0}]
    write("i14-10-deep-chain.gltf", doc(nodes=chain))
    d = doc()
    d["accessors"][0]["byteOffset"] = -4
    write("i14-11-negative-offset.gltf", d)
    d = doc()
    d["asset"]["version"] = "3.0"
    write("i14-11-version-3.gltf", d)
    write("i14-11-camera-1e39.gltf", doc(nodes=[{"mesh": 0}, {"camera": 0}], scenes=[{"nodes": [0, 1]}],
                                         cameras=[{"type": "perspective",
                                                   "perspective": {"yfov": 0.7, "znear": 0.1, "aspectRatio": 1e39}}]))
    write("i14-11-light-1e39.gltf", doc(
        nodes=[{"mesh": 0}, {"extensions": {"KHR_lights_punctual": {"light": 0}}}], scenes=[{"nodes": [0, 1]}],
        extensionsUsed=["KHR_lights_punctual"],
        extensions={"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 1e39, "color": [1e39, 1, 1]}]}}))
    write("i14-11-phong-1e39.gltf", doc(materials=[{"extras": {"raio": {"diffuse": [1e39, 0, 0]}}}]))
    write("i14-11-degenerate.gltf", doc(data=struct.pack("<9f", 0, 0, 0, 1, 1, 1, 2, 2, 2)))


if __name__ == "__main__":
    main()
