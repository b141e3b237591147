"""raio render --crop / --crop-window: pieces pasted together are the full render bit for
bit (beauty and every AOV), for odd image sizes and cuts that do not divide the image; the
normalised window follows pbrt's rule; bad crops are one-line errors that write nothing."""

import os

import numpy as np
import pytest

from farm_support import RAIO, assert_one_line_error, raio, read, run, same_bits, write_scene

AOVS = "depth,z,normal,albedo,primid"


def render_pieces(tmp_path, scene, width, height, xs, ys, ext, extra):
    full = tmp_path / ("full" + ext)
    raio(scene, "--width", width, "--height", height, "-o", full, "-q", *extra)
    want, names, _, _ = read(full)
    got = np.zeros_like(want)
    covered = np.zeros(want.shape[:2], dtype=int)
    for y0, y1 in zip(ys, ys[1:]):
        for x0, x1 in zip(xs, xs[1:]):
            piece = tmp_path / ("piece-%d-%d%s" % (x0, y0, ext))
            raio(scene, "--width", width, "--height", height, "--crop", "%d,%d,%d,%d" % (x0, y0, x1, y1),
                 "-o", piece, "-q", *extra)
            px, pnames, data, display = read(piece)
            assert pnames == names
            assert px.shape[:2] == (y1 - y0, x1 - x0)
            if ext == ".exr":
                # The crop is the data window inside the full display window.
                assert data == (x0, y0, x1 - x0, y1 - y0)
                assert display == (0, 0, width, height)
            got[y0:y1, x0:x1] = px
            covered[y0:y1, x0:x1] += 1
    assert (covered == 1).all()
    return want, got


def test_exr_pieces_with_every_aov_equal_the_full_render(tmp_path):
    # 97 x 61 cut at uneven places, 3 jittered samples per pixel, every AOV channel.
    want, got = render_pieces(tmp_path, "paper:f9", 97, 61, [0, 1, 30, 64, 97], [0, 17, 18, 61], ".exr",
                              ["--spp", "3", "--aov", AOVS, "--backend", "cpu"])
    assert same_bits(want, got)
    assert np.isfinite(want[..., :3]).all() and want[..., :3].max() > 0.1  # a real image, not black


def test_png_pieces_of_a_gltf_scene_equal_the_full_render(tmp_path):
    scene = write_scene(str(tmp_path / "scene"))
    want, got = render_pieces(tmp_path, scene, 83, 57, [0, 40, 41, 83], [0, 29, 57], ".png",
                              ["--spp", "2", "--camera", "1", "--backend", "cpu"])
    assert same_bits(want, got)
    assert len(np.unique(want)) > 20


def test_crop_window_uses_pbrts_rule(tmp_path):
    w, h = 97, 61
    fx0, fx1, fy0, fy1 = 0.1, 0.55, 0.2, 0.9
    # pbrt: pixel bounds ceil(res * window), computed in float.
    c = lambda side, t: int(np.ceil(np.float32(side) * np.float32(t)))
    box = (c(w, fx0), c(h, fy0), c(w, fx1), c(h, fy1))
    assert box == (10, 13, 54, 55)
    a, b = tmp_path / "window.exr", tmp_path / "crop.exr"
    raio("paper:f9", "--width", w, "--height", h, "--crop-window", "%g,%g,%g,%g" % (fx0, fx1, fy0, fy1), "-o", a, "-q")
    raio("paper:f9", "--width", w, "--height", h, "--crop", "%d,%d,%d,%d" % box, "-o", b, "-q")
    pa, _, da, _ = read(a)
    pb, _, db, _ = read(b)
    assert da == db == (10, 13, 44, 42)
    assert same_bits(pa, pb)


@pytest.mark.parametrize("flag,value,words", [
    ("--crop", "1,2,3", ["--crop", "four comma-separated"]),
    ("--crop", "a,0,4,4", ["--crop", "'a' is not a non-negative integer"]),
    ("--crop", "-1,0,4,4", ["--crop", "'-1'"]),
    ("--crop", "1.5,0,4,4", ["--crop", "'1.5'"]),
    ("--crop", "5,0,5,10", ["--crop", "empty or reversed"]),
    ("--crop", "9,0,5,10", ["--crop", "empty or reversed"]),
    ("--crop", "0,0,65,10", ["--crop", "outside the 64x48 image"]),
    ("--crop", "0,40,10,49", ["--crop", "outside the 64x48 image"]),
    ("--crop", "", ["--crop"]),
    ("--crop-window", "0.5,0.1,0,1", ["--crop-window", "empty or reversed"]),
    ("--crop-window", "0,1.5,0,1", ["--crop-window", "outside [0, 1]"]),
    ("--crop-window", "x,1,0,1", ["--crop-window", "'x' is not a number"]),
    ("--crop-window", "0,1,0", ["--crop-window", "four comma-separated"]),
    ("--crop-window", "0.501,0.51,0,1", ["--crop-window", "holds no pixel"]),
])
def test_bad_crop_is_a_one_line_error_and_writes_nothing(tmp_path, flag, value, words):
    out = tmp_path / "out.png"
    p = run([RAIO, "render", "paper:f9", "--width", "64", "--height", "48", flag, value, "-o", str(out)])
    assert_one_line_error(p, *words)
    assert os.listdir(tmp_path) == []


def test_crop_and_crop_window_together_is_an_error(tmp_path):
    p = run([RAIO, "render", "paper:f9", "--crop", "0,0,4,4", "--crop-window", "0,1,0,1", "-o", str(tmp_path / "o.png")])
    assert_one_line_error(p, "not both")
    assert os.listdir(tmp_path) == []


def test_crops_from_stdin_render_each_crop_as_the_full_frame_would(tmp_path):
    # raio-farm's resident workers: one process, the scene loaded once, crop after crop.
    import json
    import subprocess

    full = tmp_path / "full.exr"
    common = ["paper:f9", "--width", "70", "--height", "50", "--spp", "2", "--aov", "depth,primid", "--backend", "cpu"]
    raio(*common, "-o", full, "-q")
    want, names, _, _ = read(full)
    crops = [(0, 0, 70, 50), (3, 4, 40, 9), (69, 49, 70, 50)]
    lines = ["%d,%d,%d,%d %s" % (*c, tmp_path / ("c%d.exr" % i)) for i, c in enumerate(crops)]
    lines.insert(1, "0,0,71,1 %s" % (tmp_path / "bad.exr"))  # outside: an error answer, the process goes on
    lines.insert(2, "nonsense")
    p = subprocess.run([RAIO, "render", *common, "-q", "--crops-from-stdin"], input="\n".join(lines) + "\n",
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    answers = [json.loads(l) for l in p.stdout.splitlines()]
    assert answers[0]["ready"] and answers[0]["width"] == 70 and answers[0]["cameras"] == 1
    assert "outside the 70x50 image" in answers[2]["error"] and "expected" in answers[3]["error"]
    assert [a.get("crop") for a in answers[1:]] == ["70x50+0+0", None, None, "37x5+3+4", "1x1+69+49"]
    for i, (x0, y0, x1, y1) in enumerate(crops):
        px, pnames, data, display = read(tmp_path / ("c%d.exr" % i))
        assert pnames == names and data == (x0, y0, x1 - x0, y1 - y0) and display == (0, 0, 70, 50)
        assert same_bits(px, want[y0:y1, x0:x1])
    assert not (tmp_path / "bad.exr").exists()
    bad = run([RAIO, "render", "paper:f9", "--crops-from-stdin", "--crop", "0,0,1,1"])
    assert_one_line_error(bad, "--crops-from-stdin")


def test_png_crops_through_exposure_and_tone_mapping_equal_the_full_render(tmp_path):
    # The display transform acts on each band of a crop as on the full frame, in raio render
    # --crop and in the crop stream raio-farm's workers use.
    import subprocess

    common = ["paper:f9", "--width", "61", "--height", "43", "--spp", "2", "--backend", "cpu"]
    shown = ["--exposure", "1.5", "--tonemap", "agx"]
    raio(*common, *shown, "-o", tmp_path / "full.png", "-q")
    raio(*common, "-o", tmp_path / "plain.png", "-q")
    want = read(tmp_path / "full.png")[0]
    assert not same_bits(want, read(tmp_path / "plain.png")[0])  # the transform did something
    crops = [(0, 0, 61, 20), (0, 20, 33, 43), (33, 20, 61, 43)]
    raio(*common, *shown, "--crop", "%d,%d,%d,%d" % crops[0], "-o", tmp_path / "c0.png", "-q")
    lines = ["%d,%d,%d,%d %s" % (*c, tmp_path / ("c%d.png" % i)) for i, c in enumerate(crops) if i]
    p = subprocess.run([RAIO, "render", *common, *shown, "-q", "--crops-from-stdin"], input="\n".join(lines) + "\n",
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and "error" not in p.stdout, p.stdout + p.stderr
    got = np.zeros_like(want)
    for i, (x0, y0, x1, y1) in enumerate(crops):
        got[y0:y1, x0:x1] = read(tmp_path / ("c%d.png" % i))[0]
    assert same_bits(want, got)
