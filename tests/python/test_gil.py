"""The GIL is released while a scene renders (and loads): a second Python thread keeps
running Python code through the render, measured by the timestamps it records, not assumed
from a sleep. And Ctrl-C (SIGINT) ends a render early with KeyboardInterrupt."""

import os
import signal
import threading
import time

import pytest

import raio

# Long enough (about a second on one thread) that a held GIL would leave a wide gap.
SCENE = "gen:sphere:20000"
RENDER = dict(width=256, height=192, spp=16, backend="cpu", threads=1)


class Ticker:
    """A thread that records time.perf_counter() as fast as the interpreter lets it."""

    def __init__(self):
        self.ticks = []
        self.done = threading.Event()
        self.thread = threading.Thread(target=self.run)

    def run(self):
        ticks, now = self.ticks, time.perf_counter
        while not self.done.is_set():
            ticks.append(now())

    def __enter__(self):
        self.thread.start()
        while not self.ticks:  # running before the render starts
            time.sleep(0.001)
        return self

    def __exit__(self, *exc):
        self.done.set()
        self.thread.join()

    def between(self, t0, t1):
        return [t for t in self.ticks if t0 <= t <= t1]


def test_other_threads_run_while_rendering():
    scene = raio.load(SCENE)
    with Ticker() as ticker:
        t0 = time.perf_counter()
        images, stats = scene.render(**RENDER)
        t1 = time.perf_counter()
    duration = t1 - t0
    assert duration > 0.2, f"render too short to tell ({duration:.3f} s): make RENDER bigger"
    # Leave out the edges, where the interpreter's switch interval lets the other thread in
    # even when a call holds the GIL throughout.
    inner = ticker.between(t0 + 0.1 * duration, t1 - 0.1 * duration)
    assert len(inner) > 1000, f"{len(inner)} ticks of the other thread in {0.8 * duration:.3f} s of rendering"
    # Progress throughout the render, not a burst: no gap longer than a third of it.
    gaps = [b - a for a, b in zip(inner, inner[1:])]
    assert max(gaps) < duration / 3, f"the other thread stalled {max(gaps):.3f} s of a {duration:.3f} s render"
    assert stats["frame_ms"] > 0 and images["beauty"].max() > 0


def test_other_threads_run_while_loading():
    """Loading releases the GIL too (a large glTF file takes seconds; a million generated
    triangles about a tenth of one)."""
    with Ticker() as ticker:
        t0 = time.perf_counter()
        scene = raio.load("gen:sphere:1000000")
        t1 = time.perf_counter()
    duration = t1 - t0
    assert scene.triangles > 900000 and duration > 0.03, duration
    inner = ticker.between(t0 + 0.1 * duration, t1 - 0.1 * duration)
    assert len(inner) > 100, f"{len(inner)} ticks of the other thread in {0.8 * duration:.3f} s of loading"
    gaps = [b - a for a, b in zip(inner, inner[1:])]
    assert max(gaps) < duration / 3, f"the other thread stalled {max(gaps):.3f} s of a {duration:.3f} s load"


@pytest.mark.skipif(threading.current_thread() is not threading.main_thread(), reason="signals go to the main thread")
def test_sigint_stops_the_render():
    """SIGINT mid-render: KeyboardInterrupt after the sample pass in flight, well before the
    render would end; the scene renders again afterwards."""
    scene = raio.load(SCENE)
    t0 = time.perf_counter()
    full, stats = scene.render(**RENDER)
    full_s = time.perf_counter() - t0
    many = dict(RENDER, spp=32 * RENDER["spp"])  # ~32 x full_s uninterrupted
    timer = threading.Timer(full_s / 2, lambda: os.kill(os.getpid(), signal.SIGINT))
    t0 = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        scene.render(**many)
    stopped_s = time.perf_counter() - t0
    timer.join()
    # The renderer looks at a stop request between calls of about 0.5 s of sample passes
    # (engine/renderer.cpp), and the module at Ctrl-C every 50 ms: the render ends within a
    # call and a pass of the signal.
    bound = full_s / 2 + 0.6 + 2 * full_s / RENDER["spp"] + 0.6
    assert stopped_s < bound, f"stopped after {stopped_s:.2f} s (bound {bound:.2f}); uninterrupted ~{32 * full_s:.2f} s"
    again, _ = scene.render(**RENDER)
    assert (again["beauty"] == full["beauty"]).all()
