"""tools/charts.py on what `raio profile` writes: the frame label sits on a bar as tall as the
frame time it prints, no two titles or labels overlap, the accuracy chart keeps its legend off
the data, the suite's log axis carries enough labelled ticks, and every caption gives the
command that wrote the JSON."""
import importlib.util
import json
import os
import subprocess

import matplotlib
import pytest

matplotlib.use("Agg")

RAIO = os.environ["RAIO_EXE"]
SPEC = importlib.util.spec_from_file_location("charts", os.path.join(os.environ["RAIO_SOURCE_DIR"], "tools", "charts.py"))
charts = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(charts)


def profile_json(tmp_path, args):
    out = tmp_path / "p.json"
    r = subprocess.run([RAIO, "profile", *args.split(), "-q", "--json", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    return json.loads(out.read_text())


def extents(fig, artists):
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    return [(a, a.get_window_extent(renderer)) for a in artists if a.get_visible() and a.get_text()]


def assert_no_overlap(fig, texts):
    boxes = extents(fig, texts)
    for i, (a, ba) in enumerate(boxes):
        for b, bb in boxes[i + 1:]:
            assert not ba.overlaps(bb), f"{a.get_text()!r} overlaps {b.get_text()!r}"


def caption_text(fig):
    return "\n".join(t.get_text() for t in fig.texts)


def test_profile_bars_are_as_tall_as_the_frame_time_on_them(tmp_path):
    j = profile_json(tmp_path, "paper:f9 --backend cpu cpu,vulkan --threads 1 --runs 2 --warmup 1 --width 48 --height 32")
    fig = charts.chart_profile(j)
    ax = fig.axes[0]
    tops = {}
    for bar in ax.patches:
        x = round(bar.get_x() + bar.get_width() / 2, 6)
        tops[x] = max(tops.get(x, 0.0), bar.get_y() + bar.get_height())
    labels = [t for t in ax.texts if "ms" in t.get_text()]
    assert len(labels) == len(j["configs"]) == len(tops)
    for i, c in enumerate(j["configs"]):
        frame = c["frame"]["median_ms"]
        assert tops[round(float(i), 6)] == pytest.approx(frame, rel=1e-9, abs=1e-9)
        label = next(t for t in labels if round(t.get_position()[0], 6) == round(float(i), 6))
        assert label.get_position()[1] == pytest.approx(frame, rel=1e-9, abs=1e-9)
        assert label.get_text().startswith(f"{frame:.2f} ms")
    assert_no_overlap(fig, [ax.title, *labels, *ax.get_xticklabels()])
    assert "$ raio profile paper:f9" in caption_text(fig)


def test_suite_log_axis_has_labelled_ticks_and_titles_apart(tmp_path):
    j = profile_json(tmp_path, "--suite paper --backend cpu vulkan --threads 1 --runs 1 --warmup 0 --width 16 --height 16 "
                               "--baseline cpu-1t")
    fig = charts.chart_suite(j)
    ax = fig.axes[0]
    fig.canvas.draw()
    lo, hi = ax.get_ylim()
    shown = [t for t in ax.get_yticklabels() if t.get_text() and lo <= t.get_position()[1] <= hi]
    assert len(shown) >= 3, [t.get_text() for t in shown]
    assert_no_overlap(fig, [fig._suptitle, *(a.title for a in fig.axes)])
    assert "$ raio profile --suite paper" in caption_text(fig)


def test_accuracy_small_multiples_keep_the_legend_off_the_data(tmp_path):
    j = profile_json(tmp_path, "paper:f8 --accuracy --backend cpu vulkan --threads 1 --runs 1 --warmup 0 --width 16 "
                               "--height 16")
    series = {(p["config"], p["accel"], p["method"]) for p in j["points"]}
    assert len(series) >= 8
    fig = charts.chart_accuracy(j)
    panels = [a for a in fig.axes if a.get_visible()]
    assert sorted(a.get_title() for a in panels) == sorted({p["config"] for p in j["points"]})
    # Every point is drawn once, on its configuration's panel.
    for a in panels:
        drawn = sum(len(c.get_offsets()) for c in a.collections)
        assert drawn == sum(1 for p in j["points"] if p["config"] == a.get_title())
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    legend = fig.legends[0].get_window_extent(renderer)
    for a in panels:
        assert not legend.overlaps(a.get_window_extent(renderer)), a.get_title()
    assert_no_overlap(fig, [fig._suptitle, *(a.title for a in panels)])


def test_caption_quotes_the_recorded_command():
    j = {"mode": "stability", "command": "raio profile --stability --width 8", "width": 8, "height": 8,
         "cases": [{"case": "c", "results": [{"method": "watertight", "config": "cpu-1t", "holes": 1, "acne": 0,
                                              "double_hits": 0}]}], "devices": {"cpu-1t": "x"}}
    fig = charts.chart_stability(j)
    assert "$ raio profile --stability --width 8" in caption_text(fig)
