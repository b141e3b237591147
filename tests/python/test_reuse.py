"""One load, many renders: the same settings give the same bits every time, whatever ran in
between and whichever thread renders; settings that differ give a different image. A render
reuses what the previous one built (the BVH, the devices, their copy of the scene) when the
settings that decide it are the same, and rebuilds it when they are not: stats["reused"],
checked against a render of a freshly loaded scene, bit for bit."""

import os
import threading
import time

import numpy as np

import raio
from python_support import AOVS, same_bits, write_environment, write_unlit_triangle


def test_render_twice_same_bits():
    scene = raio.load("gen:sphere:2000")
    a, _ = scene.render(width=48, height=40, spp=4, backend="cpu", aov=AOVS)
    other, _ = scene.render(width=20, height=20, spp=1, seed=3, backend="cpu")  # a different render between
    b, _ = scene.render(width=48, height=40, spp=4, backend="cpu", aov=AOVS)
    for name in ["beauty", "depth", "normal", "albedo"]:
        assert same_bits(a[name], b[name]), name
    assert np.array_equal(a["primid"], b["primid"])
    assert other["beauty"].shape == (20, 20, 3)
    # The seed moves the jittered samples: a render that differs shows it.
    c, _ = scene.render(width=48, height=40, spp=4, seed=1, backend="cpu")
    assert not same_bits(a["beauty"], c["beauty"])


def test_render_twice_same_bits_vulkan():
    scene = raio.load("paper:f9")
    a, s1 = scene.render(width=32, height=32, spp=2, backend="vulkan", validation=True, aov=["depth"])
    b, s2 = scene.render(width=32, height=32, spp=2, backend="cpu,vulkan", validation=True, aov=["depth"])
    assert same_bits(a["beauty"], b["beauty"]) and same_bits(a["depth"], b["depth"])
    assert s1["validation_messages"] == 0 and s2["validation_messages"] == 0


def test_concurrent_renders_of_one_scene():
    """Two Python threads render one loaded scene at once (the GIL is released): each gets the
    image a render alone gives."""
    scene = raio.load("gen:sphere:2000")
    alone, _ = scene.render(width=40, height=40, spp=2, backend="cpu", threads=1)
    results = [None, None]

    def work(i):
        results[i] = scene.render(width=40, height=40, spp=2, backend="cpu", threads=1)[0]
    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        assert r is not None and same_bits(r["beauty"], alone["beauty"])


def test_arrays_outlive_the_scene():
    """The arrays own their memory: the scene and the render gone, other renders made, they
    still hold their pixels."""
    import gc
    scene = raio.load("paper:f8")
    images, _ = scene.render(width=16, height=16, backend="cpu", aov=["depth"])
    kept = {k: v.copy() for k, v in images.items()}
    del scene
    gc.collect()
    for _ in range(3):
        raio.load("paper:f9").render(width=16, height=16, backend="cpu", seed=5, aov=AOVS)
    for k, v in kept.items():
        assert same_bits(images[k], v), k
    assert images["beauty"].max() > 0


def reused(stats):
    r = stats["reused"]
    return r["scene"], r["devices"], r["upload"]


def assert_same_images(a, b):
    assert set(a) == set(b)
    for name in a:
        if name == "primid":
            assert np.array_equal(a[name], b[name])
        else:
            assert same_bits(a[name], b[name]), name


def test_reuse_follows_the_settings_that_decide_it(tmp_path):
    """Each change rebuilds exactly its part, and every image is a fresh scene's."""
    env = write_environment(tmp_path / "env.exr")
    spec = "gen:sphere:20000"
    scene = raio.load(spec)
    base = dict(width=40, height=30, spp=2, backend="cpu", aov=AOVS)
    steps = [  # (settings over base, reused: scene, devices, upload)
        ({}, (False, False, False)),
        ({}, (True, True, True)),
        (dict(seed=3, spp=3, width=36, camera={"fov": 30}), (True, True, True)),  # the camera only
        (dict(background=(0.1, 0.2, 0.3)), (True, True, False)),  # the sky changes the upload
        (dict(background=(0.1, 0.2, 0.3)), (True, True, True)),
        (dict(environment=env, environment_rotation=20.0, ambient="env"), (True, True, False)),
        (dict(environment=env, environment_rotation=20.0, ambient="env"), (True, True, True)),
        (dict(environment=env, environment_rotation=21.0), (True, True, False)),
        ({}, (True, True, False)),
        (dict(accel="bvh"), (False, True, False)),  # another accel: fitted again
        (dict(accel="bvh", threads=1), (True, False, False)),  # another device request: new devices
        (dict(accel="bvh", threads=1), (True, True, True)),
        (dict(accel="bvh", backend="vulkan", validation=True), (True, False, False)),
        (dict(accel="bvh", backend="vulkan", validation=True), (True, True, True)),
        (dict(accel="bvh"), (True, False, False)),
    ]
    for settings, want in steps:
        images, stats = scene.render(**dict(base, **settings))
        assert reused(stats) == want, (settings, stats["reused"])
        fresh, _ = raio.load(spec).render(**dict(base, **settings))
        assert_same_images(images, fresh)
        assert stats["validation_messages"] == 0


def test_default_light_follows_the_camera(tmp_path):
    """Without lights a render adds one placed from the camera: a new camera means a new
    upload, and the image is a fresh scene's."""
    path = write_unlit_triangle(tmp_path / "tri.gltf")
    scene = raio.load(path)
    assert scene.lights == 0
    a, s1 = scene.render(width=24, height=24, backend="cpu")
    b, s2 = scene.render(width=24, height=24, backend="cpu", camera={"eye": (1, 0.5, 3), "target": (0, 0, 0)})
    c, s3 = scene.render(width=24, height=24, backend="cpu", camera={"eye": (1, 0.5, 3), "target": (0, 0, 0)})
    assert reused(s1) == (False, False, False) and reused(s2) == (True, True, False) and reused(s3) == (True, True, True)
    fresh, _ = raio.load(path).render(width=24, height=24, backend="cpu", camera={"eye": (1, 0.5, 3), "target": (0, 0, 0)})
    assert same_bits(b["beauty"], fresh["beauty"]) and same_bits(c["beauty"], fresh["beauty"])
    assert a["beauty"].max() > 0 and b["beauty"].max() > 0


def test_second_render_skips_the_build():
    """The figure issue 13 asks for: gen:sphere:1000000 at 64x48, the first render (BVH build,
    device start, upload) against the second (none of them)."""
    scene = raio.load("gen:sphere:1000000")
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        images, stats = scene.render(width=64, height=48, backend="cpu")
        times.append(time.perf_counter() - t0)
    print(f"gen:sphere:1000000 64x48 cpu: first render {times[0] * 1e3:.1f} ms, then "
          f"{times[1] * 1e3:.1f} ms and {times[2] * 1e3:.1f} ms ({times[0] / times[1]:.0f}x)")
    assert reused(stats) == (True, True, True)
    # The build alone is most of a second on this machine; the render of 3072 pixels a few ms.
    assert times[1] < times[0] / 5 and times[2] < times[0] / 5, times
    assert stats["bvh"]["build_ms"] > 0 and images["beauty"].max() > 0
