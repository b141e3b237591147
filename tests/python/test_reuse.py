"""One load, many renders: the same settings give the same bits every time, whatever ran in
between and whichever thread renders; settings that differ give a different image."""

import threading

import numpy as np

import raio
from python_support import AOVS, same_bits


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
