"""Shared by the module's tests: the CLI under test, its EXR files as NumPy planes named like
the module's outputs, bit-for-bit comparison, and the scenes the tests render."""

import os
import subprocess

import numpy as np
import OpenImageIO as oiio

RAIO = os.environ.get("RAIO_EXE", "raio")
SOURCE = os.environ.get("RAIO_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
# The module's aov= names: the CLI's --aov names plus alpha, which the CLI writes with --alpha.
AOVS = ["depth", "z", "normal", "albedo", "primid", "alpha"]
CLI_AOV_ARGS = ["--aov", "depth,z,normal,albedo,primid", "--alpha"]
# The EXR channels of each output (engine/image_io.cpp names them).
CHANNELS = {"beauty": ["R", "G", "B"], "albedo": ["albedo.R", "albedo.G", "albedo.B"],
            "normal": ["N.X", "N.Y", "N.Z"], "depth": ["depth"], "z": ["Z"], "primid": ["primid"], "alpha": ["A"]}


def cli(*args, timeout=300):
    return subprocess.run([RAIO, "render", *map(str, args)], capture_output=True, text=True, timeout=timeout)


def cli_error(*args):
    """raio render's one error line for bad input (it must fail, with exactly one line)."""
    p = cli(*args)
    assert p.returncode != 0, p.stdout
    lines = [l for l in p.stderr.splitlines() if l.strip()]
    assert len(lines) == 1, p.stderr
    return lines[0], p.returncode


def read_exr(path):
    """{output name: H x W (x 3) float32 plane} of an EXR raio render wrote."""
    inp = oiio.ImageInput.open(str(path))
    assert inp, oiio.geterror()
    spec = inp.spec()
    px = np.asarray(inp.read_image(0, 0, 0, spec.nchannels, "float")).reshape(spec.height, spec.width, spec.nchannels)
    inp.close()
    names = list(spec.channelnames)
    out = {}
    for output, channels in CHANNELS.items():
        if all(c in names for c in channels):
            plane = px[:, :, [names.index(c) for c in channels]]
            out[output] = plane[:, :, 0] if len(channels) == 1 else plane
    return out


def same_bits(a, b):
    """Bit-for-bit equality of two float32 arrays (NaN included, -0.0 told from 0.0)."""
    a, b = np.ascontiguousarray(a), np.ascontiguousarray(b)
    return a.shape == b.shape and a.dtype == b.dtype == np.float32 and np.array_equal(a.view(np.uint32), b.view(np.uint32))


def assert_same_as_exr(images, exr):
    """The module's arrays against the CLI's EXR channels: every output, bit for bit; primid
    is int32 in the module and float in the EXR (exact below 2^24)."""
    assert set(images) == set(exr), (sorted(images), sorted(exr))
    for name, plane in images.items():
        if name == "primid":
            assert plane.dtype == np.int32
            assert np.all(plane >= -1)
            plane = plane.astype(np.float32)
        assert same_bits(plane, exr[name]), name


def assets_dir():
    """The Khronos sample models beside the checkout (as tests/test_sample_assets.cpp finds them)."""
    if os.environ.get("RAIO_ASSETS"):
        return os.environ["RAIO_ASSETS"]
    for rel in ("../shared/assets/gltf", "../../shared/assets/gltf", "../../../shared/assets/gltf"):
        d = os.path.join(SOURCE, rel)
        if os.path.isdir(d):
            return os.path.normpath(d)
    return None


def box_textured():
    d = assets_dir()
    path = d and os.path.join(d, "BoxTextured", "glTF-Binary", "BoxTextured.glb")
    return path if path and os.path.isfile(path) else None


def write_environment(path, width=64, height=32):
    """An equirectangular EXR whose texels vary in both directions (peaks of 4, so exposure and
    tone mapping change the 8-bit codes)."""
    y, x = np.mgrid[0:height, 0:width]
    px = np.stack([0.4 * ((x * 7 + y * 3 + c * 5) % 11) for c in range(3)], axis=-1).astype(np.float32)
    out = oiio.ImageOutput.create(str(path))
    assert out and out.open(str(path), oiio.ImageSpec(width, height, 3, "float")), oiio.geterror()
    assert out.write_image(px)
    out.close()
    return path


def read_png(path):
    """The 8-bit codes of a PNG raio render wrote, H x W x 3 uint8."""
    inp = oiio.ImageInput.open(str(path))
    assert inp, oiio.geterror()
    spec = inp.spec()
    px = np.asarray(inp.read_image(0, 0, 0, 3, "uint8")).reshape(spec.height, spec.width, 3)
    inp.close()
    return px


def write_unlit_triangle(path):
    """A glTF file of one triangle, no lights and no camera: a render adds a light placed from
    the camera (engine/camera_setup.cpp), so the camera decides the scene the devices hold."""
    import base64
    import json
    import struct
    data = struct.pack("<9f", -1, -1, 0, 1, -1, 0, 0, 1, 0)
    gltf = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
            "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                           "min": [-1, -1, 0], "max": [1, 1, 0]}],
            "bufferViews": [{"buffer": 0, "byteLength": len(data)}],
            "buffers": [{"byteLength": len(data),
                         "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}]}
    path.write_text(json.dumps(gltf))
    return path
