"""scene.render() against `raio render ... -o x.exr` with every AOV: the same pixels, bit for
bit, on the CPU, on Vulkan (lavapipe, with validation) and on both at once, for the paper's F9
scene, the shipped mirror room (glTF: mirrors, a file on disk) and a Khronos sample with a
texture (when the sample models are beside the checkout)."""

import math
import os

import numpy as np
import pytest

import raio
from python_support import (AOVS, CLI_AOV_ARGS, SOURCE, assert_same_as_exr, box_textured, cli, read_exr,
                            read_png, write_environment)

MIRROR_ROOM = os.path.join(SOURCE, "scenes", "mirror_room.gltf")
SCENES = ["paper:f9", MIRROR_ROOM, pytest.param(box_textured(), marks=pytest.mark.skipif(
    box_textured() is None, reason="no Khronos sample models beside the checkout (RAIO_ASSETS)"))]
BACKENDS = ["cpu", "vulkan", "cpu,vulkan"]


def cli_exr(tmp_path, spec, backend, *args):
    out = tmp_path / "cli.exr"
    extra = ["--validation"] if "vulkan" in backend else []
    p = cli(spec, "--backend", backend, *CLI_AOV_ARGS, "-q", *extra, *args, "-o", out)
    assert p.returncode == 0, p.stderr
    return read_exr(out)


@pytest.fixture(scope="module")
def loaded():
    cache = {}

    def get(spec):
        if spec not in cache:
            cache[spec] = raio.load(spec)
        return cache[spec]
    return get


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("spec", SCENES)
def test_render_equals_cli_exr(tmp_path, loaded, spec, backend):
    size = dict(width=40, height=30, spp=3, seed=7, depth=3)
    images, stats = loaded(spec).render(**size, backend=backend, aov=AOVS, validation="vulkan" in backend)
    exr = cli_exr(tmp_path, spec, backend, "--width", 40, "--height", 30, "--spp", 3, "--seed", 7, "--depth", 3)
    assert images["beauty"].shape == (30, 40, 3) and images["beauty"].dtype == np.float32
    assert images["depth"].shape == (30, 40) and images["primid"].shape == (30, 40)
    assert_same_as_exr(images, exr)
    # Something was rendered: lit pixels, hits and misses told apart where the scene has both.
    assert images["beauty"].max() > 0.0
    assert np.any(images["primid"] >= 0)
    # Depth is the mean over the samples that hit: infinite only where none did (then sample 0,
    # whose id primid is, missed too, and the coverage is 0).
    assert not np.any(np.isinf(images["depth"]) & (images["primid"] >= 0))
    assert np.all(np.isinf(images["depth"]) == (images["alpha"] == 0))
    assert np.all(np.isinf(images["z"]) == np.isinf(images["depth"]))
    # The stats are raio render --stats's record of this render.
    assert stats["width"] == 40 and stats["height"] == 30 and stats["spp"] == 3 and stats["spp_reached"] == 3
    assert sorted(d["backend"] for d in stats["devices"]) == sorted(backend.split(","))
    assert stats["rays"]["primary"] == 40 * 30 * 3
    assert math.isclose(sum(d["share"] for d in stats["devices"]), 1.0, rel_tol=1e-9)
    assert stats["validation"] == ("vulkan" in backend)
    assert stats["validation_messages"] == 0


@pytest.mark.parametrize("backend", ["cpu", "vulkan"])
def test_camera_dict_equals_look_at_and_fov(tmp_path, loaded, backend):
    """camera={"eye", "target", "up", "fov"} is --look-at and --fov; height=None follows the
    camera's aspect as raio render without --height does (the F9 camera's is not square)."""
    camera = {"eye": (1.5, 2.0, 6.0), "target": (0.0, 1.0, 0.0), "up": (0.0, 1.0, 0.2), "fov": 35.0}
    images, stats = loaded("paper:f9").render(width=36, spp=2, backend=backend, aov=AOVS, camera=camera,
                                              validation=backend == "vulkan")
    exr = cli_exr(tmp_path, "paper:f9", backend, "--width", 36, "--spp", 2,
                  "--look-at", "1.5,2,6,0,1,0,0,1,0.2", "--fov", 35)
    assert_same_as_exr(images, exr)
    assert stats["height"] == images["beauty"].shape[0]
    # The view moved: not the scene's own camera's image.
    own, _ = loaded("paper:f9").render(width=36, spp=2, backend="cpu")
    assert own["beauty"].shape != images["beauty"].shape or not np.array_equal(own["beauty"], images["beauty"])


def test_camera_index_equals_cli_camera(tmp_path, loaded):
    """camera=INDEX is --camera INDEX; the mirror room's camera 0 is its first."""
    scene = loaded(MIRROR_ROOM)
    assert len(scene.cameras) >= 1
    images, _ = scene.render(width=32, height=24, backend="cpu", aov=AOVS, camera=0)
    exr = cli_exr(tmp_path, MIRROR_ROOM, "cpu", "--width", 32, "--height", 24, "--camera", 0)
    assert_same_as_exr(images, exr)


@pytest.mark.parametrize("backend", ["cpu", "vulkan"])
def test_environment_and_crop_equal_cli_exr(tmp_path, loaded, backend):
    """environment= (rotated, scaled, lighting the ambient term) and crop= are --environment,
    --environment-rotation, --environment-scale, --ambient env and --crop: the crop's pixels
    alone, bit for bit the CLI's EXR (its data window)."""
    env = write_environment(tmp_path / "env.exr")
    look = dict(environment=env, environment_rotation=30.0, environment_scale=1.5, ambient="env")
    images, stats = loaded(MIRROR_ROOM).render(width=48, height=36, spp=2, backend=backend, aov=AOVS,
                                               validation=backend == "vulkan", crop=(5, 3, 41, 30), **look)
    assert images["beauty"].shape == (27, 36, 3)
    assert stats["crop"] == {"x0": 5, "y0": 3, "x1": 41, "y1": 30}
    exr = cli_exr(tmp_path, MIRROR_ROOM, backend, "--width", 48, "--height", 36, "--spp", 2, "--crop", "5,3,41,30",
                  "--environment", env, "--environment-rotation", 30, "--environment-scale", 1.5, "--ambient", "env")
    assert_same_as_exr(images, exr)
    # The environment is what misses see: not the black of a render without it.
    plain, _ = loaded(MIRROR_ROOM).render(width=48, height=36, spp=2, backend="cpu", crop=(5, 3, 41, 30))
    assert not np.array_equal(plain["beauty"], images["beauty"])


def test_crop_window_equals_cli_exr(tmp_path, loaded):
    images, _ = loaded("paper:f9").render(width=40, height=30, backend="cpu", aov=AOVS, crop_window=(0.1, 0.6, 0.25, 1.0))
    exr = cli_exr(tmp_path, "paper:f9", "cpu", "--width", 40, "--height", 30, "--crop-window", "0.1,0.6,0.25,1.0")
    assert_same_as_exr(images, exr)


@pytest.mark.parametrize("tonemap", ["clamp", "pbr-neutral", "agx"])
def test_display_equals_cli_png(tmp_path, loaded, tonemap):
    """exposure= and tonemap= give images["display"]: the bytes raio render's PNG holds; the
    beauty stays linear (the EXR's, whatever the tone mapping)."""
    env = write_environment(tmp_path / "env.exr")
    args = dict(width=40, height=30, spp=2, backend="cpu", environment=env, exposure=1.0)
    images, _ = loaded("paper:f9").render(**args, tonemap=tonemap)
    png = tmp_path / "cli.png"
    p = cli("paper:f9", "--backend", "cpu", "--width", 40, "--height", 30, "--spp", 2, "--environment", env,
            "--exposure", 1, "--tonemap", tonemap, "-q", "-o", png)
    assert p.returncode == 0, p.stderr
    assert images["display"].dtype == np.uint8 and images["display"].shape == (30, 40, 3)
    assert np.array_equal(images["display"], read_png(png))
    linear, _ = loaded("paper:f9").render(**dict(args, exposure=0.0))
    assert "display" not in linear and np.array_equal(linear["beauty"].view(np.uint32), images["beauty"].view(np.uint32))
    shown, _ = loaded("paper:f9").render(**dict(args, exposure=0.0), display=True)  # clamp, 0 EV: the plain PNG
    assert shown["display"].shape == (30, 40, 3) and not np.array_equal(shown["display"], images["display"])
