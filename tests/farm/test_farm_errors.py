"""raio-farm's bad input: every mistake is one line on stderr, a non-zero exit and no file,
found before any cluster is started where it can be (no cluster in this module), including an
unreachable scheduler. And raio-farm knows every option `raio render` has."""

import json
import os
import re

import pytest

from farm_support import RAIO, assert_one_line_error, farm, run

from raio_farm import raio_options  # noqa: E402  (the package under test, on PYTHONPATH)


def test_every_raio_render_option_is_passed_read_or_refused():
    p = run([RAIO, "render", "--help"])
    assert p.returncode == 0
    # Option names open their help lines ("  -o,--output TEXT ...", "  --spp UINT ...").
    names = set(re.findall(r"^\s+(?:-[a-z],)?(--[a-z][a-z0-9-]*)", p.stdout, re.M))
    assert "--spp" in names and "--crop" in names
    assert names - raio_options.known() == set(), "raio render options raio-farm does not know"


def test_the_farms_aov_names_are_raios():
    p = run([RAIO, "render", "paper:f8", "--aov", "no-such-aov", "-o", "/nonexistent/x.exr"])
    assert p.returncode != 0
    listed = re.search(r"unknown AOV 'no-such-aov' \(([^)]*)\)", p.stderr)
    assert listed, p.stderr
    assert tuple(listed.group(1).split(", ")) == raio_options.AOVS


# Each case is a whole raio-farm process (about a second): raio's own checks are tested in
# tests/test_cli*.cpp, so here one of each kind shows the farm passes them on as one line.
CASES = [
    (["render", "paper:f9", "--bogus"], ["unrecognized arguments: --bogus"]),
    (["render", "paper:f9", "--tile", "0"], ["--tile", "0 is out of range"]),
    (["render", "paper:f9", "--tile", "40000"], ["--tile", "out of range"]),
    (["render", "paper:f9", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"], ["not allowed with"]),
    (["render", "paper:f9", "--spp", "0"], ["--spp", "0 is out of range"]),
    (["render", "paper:f9", "--width", "0"], ["--width", "out of range"]),
    (["render", "paper:f9", "--aov", "colour", "-o", "{dir}/out.exr"], ["--aov", "colour"]),
    (["render", "paper:f9", "--aov", "depth", "-o", "{dir}/out.png"], ["AOV channels need an .exr"]),
    (["render", "paper:f9", "-o", "{dir}/out.tif"], ["unsupported output format '.tif'"]),
    (["render", "paper:f9", "-o", "{dir}/no/such/out.png"], ["output folder", "does not exist"]),
    (["render", "{dir}/missing.gltf"], ["missing.gltf", "file not found"]),
    (["render", "{dir}/broken.gltf"], ["broken.gltf"]),
    (["render", "{dir}/outside.gltf"], ["outside.gltf", "outside the scene's folder"]),
    (["render", "paper:f9", "--crop", "0,0,600,1"], ["--crop", "outside the 512x512 image"]),
    (["render", "paper:f9", "--crop", "0,0,4,4", "--crop-window", "0,1,0,1"], ["not both"]),
    (["render", "paper:f9", "--crop-window", "0,2,0,1"], ["--crop-window", "outside [0, 1]"]),
    (["render", "paper:f9", "--camera", "3"], ["--camera", "3 is out of range"]),
    (["render", "paper:f9", "--print-graph"], ["--print-graph", "not available"]),
    (["render", "paper:f9", "--allow-external-uris"], ["--allow-external-uris"]),
    (["frames", "paper:f9", "--cameras", "all", "-o", "{dir}/same.png"], ["'{camera}'"]),
    (["frames", "paper:f9"], ["--cameras"]),
    ([], ["a command is required"]),
]


@pytest.mark.parametrize("args,words", CASES, ids=[" ".join(c[0]) for c in CASES])
def test_bad_input_is_one_line_and_no_output(tmp_path, args, words):
    out = tmp_path / "out"
    out.mkdir()
    (tmp_path / "broken.gltf").write_text('{ "asset": {"version": "2.0"}, "meshes": [ ')
    (tmp_path / "outside.gltf").write_text(json.dumps({"asset": {"version": "2.0"},
                                                       "buffers": [{"uri": "../x.bin", "byteLength": 4}]}))
    args = [a.replace("{dir}", str(tmp_path)) for a in args]
    if args and "-o" not in args:
        args += ["-o", str(out / "img.png")]
    # No cluster may be started for any of these: point at one that is not there.
    if args and "--workers" not in args and "--scheduler" not in args:
        args += ["--scheduler", "tcp://127.0.0.1:1", "--connect-timeout", "1"]
    p = farm(*args)
    assert_one_line_error(p, *words)
    assert os.listdir(out) == []
    assert sorted(os.listdir(tmp_path)) == ["broken.gltf", "out", "outside.gltf"]


def test_unreachable_scheduler_is_one_line_and_no_output(tmp_path):
    out = tmp_path / "img.png"
    p = farm("render", "paper:f9", "-o", out, "--scheduler", "tcp://127.0.0.1:1", "--connect-timeout", "1")
    assert_one_line_error(p, "--scheduler tcp://127.0.0.1:1", "cannot connect")
    assert os.listdir(tmp_path) == []


def test_help_of_every_command():
    for args in (["--help"], ["render", "--help"], ["frames", "--help"]):
        p = farm(*args)
        assert p.returncode == 0 and "usage: raio-farm" in p.stdout, p.stderr
