"""Bad input raises the right exception with the one line raio render prints for the same
input (after "raio: error: "): raio.UsageError (a ValueError) where raio render exits 2,
raio.Error where it exits 1."""

import pytest

import raio
from python_support import cli_error


def expect_same(excinfo, cli_args, kind):
    line, code = cli_error(*cli_args)
    assert line == "raio: error: " + str(excinfo.value), (line, str(excinfo.value))
    assert type(excinfo.value) is kind
    assert code == (2 if kind is raio.UsageError else 1)


def test_missing_file(tmp_path):
    path = tmp_path / "missing.gltf"
    with pytest.raises(raio.Error) as e:
        raio.load(path)  # os.PathLike
    expect_same(e, [path, "-o", tmp_path / "x.png"], raio.Error)
    assert e.value.where == str(path)
    assert "file not found" in str(e.value)


@pytest.mark.parametrize("text", ["{ not json", '{"asset": {"version": "1.0"}}', '{"asset": {"version": "2.0"}, '
                                  '"buffers": [{"byteLength": 0}]}'])
def test_malformed_file(tmp_path, text):
    path = tmp_path / "bad.gltf"
    path.write_text(text)
    with pytest.raises(raio.Error) as e:
        raio.load(str(path))
    expect_same(e, [path, "-o", tmp_path / "x.png"], raio.Error)
    assert str(path) in str(e.value)


def test_bad_scene_name(tmp_path):
    with pytest.raises(raio.Error) as e:
        raio.load("paper:f10")
    line, _ = cli_error("paper:f10", "-o", tmp_path / "x.png")
    assert line == "raio: error: " + str(e.value)


@pytest.fixture(scope="module")
def f9():
    return raio.load("paper:f9")


# (module keywords, the same as raio render options)
BAD_RENDERS = [
    (dict(backend="gpu"), ["--backend", "gpu"]),
    (dict(backend="cpu,cpu"), ["--backend", "cpu,cpu"]),
    (dict(backend="vulkan:7"), ["--backend", "vulkan:7"]),
    (dict(backend="auto,cpu"), ["--backend", "auto,cpu"]),
    (dict(width=100000), ["--width", "100000"]),
    (dict(width=0), ["--width", "0"]),
    (dict(width=30000, height=30000), ["--width", "30000", "--height", "30000"]),
    (dict(height=40000), ["--height", "40000"]),
    (dict(spp=0), ["--spp", "0"]),
    (dict(spp=2 ** 21), ["--spp", str(2 ** 21)]),
    (dict(depth=65), ["--depth", "65"]),
    (dict(threads=5000), ["--threads", "5000"]),
    (dict(camera=5), ["--camera", "5"]),
    (dict(camera={"fov": 180}), ["--fov", "180"]),
    (dict(camera={"eye": (1, 1, 1), "target": (1, 1, 1)}), ["--look-at", "1,1,1,1,1,1"]),
    (dict(camera={"eye": (0, 0, 5), "target": (0, 0, 0), "up": (0, 0, 1)}), ["--look-at", "0,0,5,0,0,0,0,0,1"]),
    (dict(aov=["depth", "speed"]), ["--aov", "depth,speed", "-o", "{tmp}/x.exr"]),
    (dict(intersect="fast"), ["--intersect", "fast"]),
    (dict(accel="kd"), ["--accel", "kd"]),
    (dict(accel="bhv"), ["--accel", "bhv"]),  # with a suggestion
    (dict(balance="even"), ["--balance", "even"]),
    (dict(ambient=-1), ["--ambient", "-1"]),
    (dict(background=(0, -1, 0)), ["--background", "0,-1,0"]),
    (dict(time_limit=-1.0), ["--time-limit", "-1"]),
    (dict(background="red"), ["--background", "red"]),
    (dict(background="1,2"), ["--background", "1,2"]),
    (dict(ambient="env"), ["--ambient", "env"]),
    (dict(environment_scale=-1.0), ["--environment-scale", "-1"]),
    (dict(environment="{tmp}/none.exr"), ["--environment", "{tmp}/none.exr"]),
    (dict(environment="{tmp}/junk.exr"), ["--environment", "{tmp}/junk.exr"]),
    (dict(exposure=100.0), ["--exposure", "100"]),
    (dict(tonemap="filmic"), ["--tonemap", "filmic"]),
    (dict(tonemap="agx-punchy"), ["--tonemap", "agx-punchy"]),
    (dict(crop=(0, 0, 1000, 10)), ["--crop", "0,0,1000,10"]),
    (dict(crop=(5, 5, 2, 2)), ["--crop", "5,5,2,2"]),
    (dict(crop=(-1, 0, 2, 2)), ["--crop", "-1,0,2,2"]),
    (dict(crop="1,2,3"), ["--crop", "1,2,3"]),
    (dict(crop_window=(0, 2, 0, 1)), ["--crop-window", "0,2,0,1"]),
    (dict(crop=(0, 0, 4, 4), crop_window=(0, 1, 0, 1)), ["--crop", "0,0,4,4", "--crop-window", "0,1,0,1"]),
]


@pytest.mark.parametrize("kwargs,args", BAD_RENDERS, ids=[str(k) for k, _ in BAD_RENDERS])
def test_bad_render_arguments(tmp_path, f9, kwargs, args):
    (tmp_path / "junk.exr").write_text("not an image")
    kwargs = {k: v.replace("{tmp}", str(tmp_path)) if isinstance(v, str) else v for k, v in kwargs.items()}
    with pytest.raises(raio.Error) as e:
        f9.render(**kwargs)
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    if "-o" not in args:
        args += ["-o", str(tmp_path / "x.png")]
    line, code = cli_error("paper:f9", *args)
    assert line == "raio: error: " + str(e.value), (line, str(e.value))
    assert isinstance(e.value, raio.UsageError) == (code == 2)
    if code == 2:
        assert isinstance(e.value, ValueError)
    assert e.value.where.startswith("--") or e.value.where.startswith(str(tmp_path))


def test_values_the_cli_cannot_take():
    """Negative and past-32-bit integers, wrong types: refused before the engine sees them."""
    scene = raio.load("paper:f8")
    for kwargs, where in [(dict(width=-5), "--width"), (dict(spp=2 ** 40), "--spp"), (dict(seed=-1), "--seed"),
                          (dict(threads=-1), "--threads")]:
        with pytest.raises(raio.UsageError) as e:
            scene.render(**kwargs)
        assert e.value.where == where, kwargs
        assert "out of range" in str(e.value)
    for kwargs in [dict(camera="front"), dict(camera={"eye": (0, 0, 1)}), dict(camera={"lens": 3}),
                   dict(camera={"eye": (0, 0), "target": (0, 0, 1)}), dict(aov=5)]:
        with pytest.raises(raio.UsageError):
            scene.render(**kwargs)
    with pytest.raises(TypeError):
        scene.render(width="wide")
    with pytest.raises(TypeError):
        scene.render(512)  # keywords only


def test_scene_survives_errors(f9):
    with pytest.raises(raio.UsageError):
        f9.render(width=0)
    images, stats = f9.render(width=8, height=8, backend="cpu")
    assert images["beauty"].shape == (8, 8, 3) and stats["spp_reached"] == 1
