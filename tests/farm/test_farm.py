"""raio-farm on a LocalCluster of 2 worker processes: its images equal raio render's bit for
bit (EXR with AOVs, PNG, any tile size, crops, several cameras); the scene reaches workers that
share no files with the client; a worker killed mid-frame, a failing or flaky worker and a
worker with another raio version; checkpoints after a crash."""

import json
import os
import signal
import stat
import subprocess
import time

import pytest

from farm_support import FARM, RAIO, assert_one_line_error, farm, raio, read, same_bits, write_scene

AOVS = "depth,z,normal,albedo,primid"


def farm_ok(cluster, *args):
    p = farm(*args, "--scheduler", cluster.address)
    assert p.returncode == 0, p.stderr
    return p


def stats_of(path):
    with open(path) as f:
        return json.load(f)


def assert_same_image(a, b):
    pa, na, da, wa = read(a)
    pb, nb, db, wb = read(b)
    assert na == nb
    assert (da, wa) == (db, wb)
    assert same_bits(pa, pb)


def test_exr_with_every_aov_equals_raio_render(cluster, tmp_path):
    common = ["paper:f9", "--width", "101", "--height", "67", "--spp", "3", "--aov", AOVS, "--backend", "cpu"]
    raio(*common, "-o", tmp_path / "ref.exr", "-q")
    farm_ok(cluster, "render", *common, "--tile", "24", "-o", tmp_path / "farm.exr", "--stats", tmp_path / "s.json")
    assert_same_image(tmp_path / "ref.exr", tmp_path / "farm.exr")
    s = stats_of(tmp_path / "s.json")
    assert s["tiles_total"] == 5 * 3 and s["tiles_submitted"] == 15  # 24 divides neither side
    assert sum(w["tiles"] for w in s["workers"].values()) == 15
    assert sum(w["pixels"] for w in s["workers"].values()) == 101 * 67
    assert sorted(os.listdir(tmp_path)) == ["farm.exr", "ref.exr", "s.json"]


@pytest.mark.parametrize("tile,per_tile", [(7, False), (1000, False), (16, True)])
def test_png_equals_raio_render_for_any_tile_size(cluster, tmp_path, tile, per_tile):
    common = ["paper:f9", "--width", "64", "--height", "45", "--spp", "2", "--backend", "cpu"]
    raio(*common, "-o", tmp_path / "ref.png", "-q")
    extra = ["--process-per-tile"] if per_tile else []
    farm_ok(cluster, "render", *common, "--tile", tile, *extra, "-o", tmp_path / "farm.png")
    assert_same_image(tmp_path / "ref.png", tmp_path / "farm.png")


def copy_of(worker_dir, scene_hash, files):
    """Whether the worker's cached scene scene_hash holds exactly these {relative path: bytes}."""
    folder = os.path.join(worker_dir, "raio-farm", "scenes", scene_hash)
    try:
        return all(open(os.path.join(folder, rel), "rb").read() == data for rel, data in files.items())
    except FileNotFoundError:
        return False


def test_gltf_scene_reaches_workers_that_share_no_files(cluster, tmp_path):
    scene = write_scene(str(tmp_path / "client-scene"))
    common = [scene, "--width", "90", "--height", "70", "--camera", "1", "--backend", "cpu"]
    raio(*common, "-o", tmp_path / "ref.png", "-q")
    farm_ok(cluster, "render", *common, "--tile", "32", "-o", tmp_path / "farm.png", "--stats", tmp_path / "s.json")
    assert_same_image(tmp_path / "ref.png", tmp_path / "farm.png")
    dirs = cluster.local_dirs()
    assert len(set(dirs.values())) == 2  # one folder per worker
    client_dir = os.path.realpath(tmp_path / "client-scene")
    want = {rel: open(os.path.join(client_dir, rel), "rb").read() for rel in ("scene.gltf", "buffers/geo metry.bin")}
    for addr, d in dirs.items():
        # Each worker holds its own copy, in a folder named by the content hash.
        assert any(copy_of(d, h, want) for h in os.listdir(os.path.join(d, "raio-farm", "scenes")))
    tasks = stats_of(tmp_path / "s.json")["tasks"]
    assert tasks
    for t in tasks:
        # Every tile was rendered from the worker's own copy, never from the client's folder.
        assert os.path.realpath(t["scene_path"]).startswith(os.path.realpath(dirs[t["worker"]]) + os.sep)
        assert not os.path.realpath(t["scene_path"]).startswith(client_dir)


def test_frames_renders_every_camera(cluster, tmp_path):
    scene = write_scene(str(tmp_path / "scene"))
    common = ["--width", "48", "--height", "40", "--backend", "cpu", "--aov", "primid"]
    for cam in (0, 1):
        raio(scene, *common, "--camera", cam, "-o", tmp_path / ("ref_%d.exr" % cam), "-q")
    farm_ok(cluster, "frames", scene, *common, "--cameras", "all", "--tile", "20", "-o", str(tmp_path / "out_{camera}.exr"))
    for cam in (0, 1):
        assert_same_image(tmp_path / ("ref_%d.exr" % cam), tmp_path / ("out_%d.exr" % cam))
    p = farm("frames", scene, *common, "--cameras", "0,7", "-o", str(tmp_path / "bad_{camera}.exr"), "--scheduler",
             cluster.address)
    assert_one_line_error(p, "--cameras", "7 is out of range", "2 camera(s)")
    assert not any(n.startswith("bad_") for n in os.listdir(tmp_path))


def test_crop_through_the_farm_is_raio_renders_crop(cluster, tmp_path):
    common = ["paper:f9", "--width", "80", "--height", "60", "--crop", "13,7,71,50", "--aov", "depth", "--backend", "cpu"]
    raio(*common, "-o", tmp_path / "ref.exr", "-q")
    farm_ok(cluster, "render", *common, "--tile", "16", "-o", tmp_path / "farm.exr")
    assert_same_image(tmp_path / "ref.exr", tmp_path / "farm.exr")
    _, _, data, display = read(tmp_path / "farm.exr")
    assert data == (13, 7, 58, 43) and display == (0, 0, 80, 60)


# A frame long enough (48 tiles of 20 x 20 at 512 spp) to catch a worker in the middle of it.
SLOW = ["paper:f9", "--width", "160", "--height", "120", "--spp", "512", "--backend", "cpu"]


def processing_tile(cluster, timeout=60):
    """(worker address, key) of a tile task running now."""
    end = time.time() + timeout
    while time.time() < end:
        for addr, keys in cluster.client.processing().items():
            for k in keys:
                if str(k).startswith("raio-tile-"):
                    return addr, k
        time.sleep(0.02)
    raise AssertionError("no tile was ever running")


def test_worker_killed_mid_frame_and_the_frame_still_completes(cluster, tmp_path):
    cluster.wait_for_two()
    raio(*SLOW, "-o", tmp_path / "ref.exr", "-q")
    p = subprocess.Popen([FARM, "render", *SLOW, "--tile", "20", "-o", str(tmp_path / "farm.exr"),
                          "--stats", str(tmp_path / "s.json"), "--scheduler", cluster.address],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    addr, key = processing_tile(cluster)
    pid = cluster.pids()[addr]
    os.kill(pid, signal.SIGKILL)
    out, err = p.communicate(timeout=300)
    assert p.returncode == 0, err
    with pytest.raises(ProcessLookupError):
        os.kill(pid, 0)  # that worker process is really gone
    assert_same_image(tmp_path / "ref.exr", tmp_path / "farm.exr")
    s = stats_of(tmp_path / "s.json")
    assert sum(w["tiles"] for w in s["workers"].values()) == 48
    assert addr not in s["workers"] or s["workers"][addr]["tiles"] < 48
    cluster.wait_for_two()  # the nanny restarts it for the next tests


def wrapper(tmp_path, name, body):
    path = tmp_path / name
    path.write_text("#!/bin/sh\n" + body)
    path.chmod(path.stat().st_mode | stat.S_IXUSR)
    return str(path)


def test_checkpoint_resume_renders_only_the_missing_tiles(cluster, tmp_path):
    # One process per tile, each started 0.2 s late: 24 tiles take long enough to crash the
    # client in the middle of them.
    slow = wrapper(tmp_path, "raio-slow", 'sleep 0.2\nexec %s "$@"\n' % RAIO)
    frame = ["paper:f9", "--width", "120", "--height", "80", "--spp", "16", "--backend", "cpu"]
    ck = tmp_path / "ck"
    out = tmp_path / "farm.exr"
    args = [FARM, "render", *frame, "--tile", "20", "-o", str(out), "--checkpoint", str(ck), "--process-per-tile",
            "--worker-raio", slow, "--scheduler", cluster.address]
    p = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)

    def tiles_kept():
        return [n for d in (ck.iterdir() if ck.exists() else []) if d.is_dir() for n in os.listdir(d)
                if n.startswith("tile-")]

    end = time.time() + 120
    while len(tiles_kept()) < 3 and time.time() < end and p.poll() is None:
        time.sleep(0.02)
    p.send_signal(signal.SIGKILL)  # the client crashes mid-frame
    p.wait()
    assert not out.exists()
    kept = len(tiles_kept())
    assert 3 <= kept < 24
    raio(*frame, "-o", tmp_path / "ref.exr", "-q")
    r = farm_ok(cluster, *args[1:], "--stats", tmp_path / "s.json")
    s = stats_of(tmp_path / "s.json")
    assert s["tiles_from_checkpoint"] == kept
    assert s["tiles_submitted"] == 24 - kept == len(s["tasks"])
    assert_same_image(tmp_path / "ref.exr", out)
    assert "(%d from checkpoint" % kept in r.stderr
    # Nothing is missing any more: a third run renders nothing.
    farm_ok(cluster, *args[1:], "--stats", tmp_path / "s2.json")
    assert stats_of(tmp_path / "s2.json")["tiles_submitted"] == 0
    assert_same_image(tmp_path / "ref.exr", out)


def test_a_tile_that_keeps_failing_ends_in_one_line_and_no_image(cluster, tmp_path):
    bad = wrapper(tmp_path, "raio-bad", 'if [ "$1" = --version ]; then exec %s --version; fi\n'
                                        'echo "raio: error: injected failure" >&2\nexit 1\n' % RAIO)
    out = tmp_path / "out" / "farm.png"
    out.parent.mkdir()
    p = farm("render", "paper:f9", "--width", "40", "--height", "30", "--tile", "20", "--retries", "1",
             "--worker-raio", bad, "-o", out, "--scheduler", cluster.address)
    line = assert_one_line_error(p, "tile", "failed 2 times", "last on worker tcp://", "injected failure")
    assert "farm.png" in line
    assert os.listdir(out.parent) == []


def raio_failing_once(tmp_path):
    """A raio that fails the first time it is started on this machine (mkdir is atomic), then
    works; and the marker its first start leaves."""
    marker = tmp_path / "failed-once"
    return marker, wrapper(tmp_path, "raio-flaky",
                           'if [ "$1" != --version ] && mkdir %s 2>/dev/null; then echo "raio: error: flake" >&2; exit 1; fi\n'
                           'exec %s "$@"\n' % (marker, RAIO))


def test_a_flaky_worker_is_retried_elsewhere(cluster, tmp_path):
    # One process per tile, so the failing start is a tile's (resident raio start in the warm-up:
    # test_a_resident_that_fails_to_start_in_the_warm_up_is_started_again).
    marker, flaky = raio_failing_once(tmp_path)
    common = ["paper:f9", "--width", "50", "--height", "40", "--backend", "cpu"]
    raio(*common, "-o", tmp_path / "ref.png", "-q")
    farm_ok(cluster, "render", *common, "--tile", "25", "--process-per-tile", "--worker-raio", flaky,
            "-o", tmp_path / "farm.png", "--stats", tmp_path / "s.json")
    assert marker.exists()
    s = stats_of(tmp_path / "s.json")
    assert s["retried"] == 1
    (failure,) = s["failures"]
    assert "flake" in failure["message"]
    (done,) = [t for t in s["tasks"] if t["tile"] == failure["tile"]]
    assert done["worker"] != failure["worker"]  # retried elsewhere
    assert_same_image(tmp_path / "ref.png", tmp_path / "farm.png")


def other_version(tmp_path):
    """A raio that names another version both ways a worker learns it: `--version` and the
    ready line of a resident (`--crops-from-stdin`)."""
    fake = "raio 0.0.9 (git 0123456789ab)"
    return wrapper(tmp_path, "raio-other",
                   'if [ "$1" = --version ]; then echo "%s"; exit 0; fi\n'
                   '%s "$@" | sed -u \'s/"version":"[^"]*"/"version":"%s"/\'\n' % (fake, RAIO, fake))


@pytest.mark.parametrize("per_tile", [False, True])
def test_a_worker_with_another_raio_version_is_refused(cluster, tmp_path, per_tile):
    other = other_version(tmp_path)
    extra = ["--process-per-tile"] if per_tile else []
    p = farm("render", "paper:f9", "--width", "40", "--height", "30", "--worker-raio", other, *extra,
             "-o", tmp_path / "farm.png", "--scheduler", cluster.address)
    assert_one_line_error(p, "worker tcp://", "raio 0.0.9 (git 0123456789ab)", "refused", "two renderer versions")
    assert not (tmp_path / "farm.png").exists()


def resident_raios(cluster, word=None):
    """{pid: worker address} of the resident raio processes the workers run now (whose
    command line has word, if given)."""
    out = {}
    for addr, wpid in cluster.pids().items():
        for name in os.listdir("/proc"):
            if not name.isdigit():
                continue
            try:
                with open("/proc/%s/stat" % name) as f:
                    ppid = int(f.read().rsplit(")", 1)[1].split()[1])
                with open("/proc/%s/cmdline" % name, "rb") as f:
                    cmd = f.read().split(b"\0")
            except (OSError, ValueError):
                continue
            if ppid == wpid and b"--crops-from-stdin" in cmd and (word is None or word.encode() in cmd):
                out[int(name)] = addr
    return out


def test_residents_outlive_the_command_and_serve_the_next_one(cluster, tmp_path):
    # The second command with the same scene and options finds both workers' residents
    # started: no raio process starts, no scene is loaded again, and the image is the same.
    cluster.wait_for_two()
    common = ["paper:f9", "--width", "96", "--height", "64", "--spp", "2", "--aov", "depth", "--backend", "cpu",
              "--seed", "4711"]
    raio(*common, "-o", tmp_path / "ref.exr", "-q")
    farm_ok(cluster, "render", *common, "--tile", "32", "-o", tmp_path / "a.exr", "--stats", tmp_path / "a.json")
    first = resident_raios(cluster, "4711")
    assert sorted(first.values()) == sorted(cluster.pids())  # one per worker, kept
    farm_ok(cluster, "render", *common, "--tile", "48", "-o", tmp_path / "b.exr", "--stats", tmp_path / "b.json")
    assert resident_raios(cluster, "4711") == first
    b = stats_of(tmp_path / "b.json")
    assert all(not w["fresh_process"] for w in b["warm_up"].values())
    assert all(not t["fresh_process"] for t in b["tasks"])
    for out in ("a.exr", "b.exr"):
        assert_same_image(tmp_path / "ref.exr", tmp_path / out)


def test_a_resident_killed_mid_tile_is_retried_and_the_frame_completes(cluster, tmp_path):
    cluster.wait_for_two()
    raio(*SLOW, "--seed", "8642", "-o", tmp_path / "ref.exr", "-q")
    p = subprocess.Popen([FARM, "render", *SLOW, "--seed", "8642", "--tile", "20", "-o", str(tmp_path / "farm.exr"),
                          "--stats", str(tmp_path / "s.json"), "--scheduler", cluster.address],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        addr, _ = processing_tile(cluster)
        end = time.time() + 60
        victims = []
        while not victims and time.time() < end:
            victims = [pid for pid, a in resident_raios(cluster, "8642").items() if a == addr]
            time.sleep(0.02)
        assert victims, "no resident raio on the worker rendering a tile"
        os.kill(victims[0], signal.SIGKILL)
        out, err = p.communicate(timeout=300)
    finally:
        if p.poll() is None:
            p.kill()
    assert p.returncode == 0, err
    assert_same_image(tmp_path / "ref.exr", tmp_path / "farm.exr")
    s = stats_of(tmp_path / "s.json")
    assert s["retried"] >= 1
    assert any(f["worker"] == addr and "status -9" in f["message"] for f in s["failures"]), s["failures"]
    assert sum(w["tiles"] for w in s["workers"].values()) == 48


def test_a_resident_that_fails_to_start_in_the_warm_up_is_started_again(cluster, tmp_path):
    # The warm-up's resident fails on one worker (the first start on this machine); its
    # tiles start their own, and nothing is lost or retried.
    _, flaky = raio_failing_once(tmp_path)
    common = ["paper:f9", "--width", "50", "--height", "40", "--backend", "cpu"]
    raio(*common, "-o", tmp_path / "ref.png", "-q")
    cluster.wait_for_two()
    farm_ok(cluster, "render", *common, "--tile", "10", "--worker-raio", flaky, "-o", tmp_path / "farm.png",
            "--stats", tmp_path / "s.json")
    s = stats_of(tmp_path / "s.json")
    (failed,) = [w for w in s["warm_up"].values() if "resident_error" in w]
    assert "flake" in failed["resident_error"]
    assert s["retried"] == 0 and sum(w["tiles"] for w in s["workers"].values()) == 20
    assert_same_image(tmp_path / "ref.png", tmp_path / "farm.png")


def test_a_worker_joining_mid_frame_is_sent_the_scene(cluster, tmp_path):
    cluster.wait_for_two()
    scene = write_scene(str(tmp_path / "scene"))
    slow = wrapper(tmp_path, "raio-slow", 'sleep 0.3\nexec %s "$@"\n' % RAIO)
    frame = [scene, "--width", "120", "--height", "80", "--backend", "cpu"]
    raio(*frame, "-o", tmp_path / "ref.png", "-q")
    p = subprocess.Popen([FARM, "render", *frame, "--tile", "20", "--process-per-tile", "--worker-raio", slow,
                          "-o", str(tmp_path / "farm.png"), "--stats", str(tmp_path / "s.json"),
                          "--scheduler", cluster.address], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        processing_tile(cluster)
        before = set(cluster.client.scheduler_info()["workers"])
        cluster.local.scale(3)
        cluster.client.wait_for_workers(3, timeout=60)
        (joined,) = set(cluster.client.scheduler_info()["workers"]) - before
        out, err = p.communicate(timeout=300)
        assert p.returncode == 0, err
    finally:
        if p.poll() is None:
            p.kill()
        cluster.local.scale(2)
        end = time.time() + 60
        while len(cluster.client.scheduler_info()["workers"]) != 2 and time.time() < end:
            time.sleep(0.1)
    assert_same_image(tmp_path / "ref.png", tmp_path / "farm.png")
    s = stats_of(tmp_path / "s.json")
    late = [t for t in s["tasks"] if t["worker"] == joined]
    assert late, "the worker that joined mid-frame rendered nothing"
    assert s["scene_sent_late"] == [joined]  # it asked for the scene once, and got it
    for t in late:  # from its own copy of the scene, sent to it when it asked
        assert "/raio-farm/scenes/" in t["scene_path"]


def test_a_file_given_to_an_option_is_sent_with_the_scene(cluster, tmp_path):
    # --environment FILE (a raio with image-based environments): the workers get their own copy.
    if "--environment" not in subprocess.run([RAIO, "render", "--help"], capture_output=True, text=True).stdout:
        pytest.skip("this raio has no --environment")
    import numpy as np
    import OpenImageIO as oiio

    env = tmp_path / "client" / "sky.exr"
    env.parent.mkdir()
    px = np.linspace(0.0, 2.0, 16 * 8 * 3, dtype=np.float32).reshape(8, 16, 3)
    out = oiio.ImageOutput.create(str(env))
    out.open(str(env), oiio.ImageSpec(16, 8, 3, oiio.FLOAT))
    out.write_image(px)
    out.close()
    common = ["paper:f9", "--width", "48", "--height", "36", "--environment", str(env), "--backend", "cpu"]
    raio(*common, "-o", tmp_path / "ref.exr", "-q")
    farm_ok(cluster, "render", *common, "--tile", "16", "-o", tmp_path / "farm.exr", "--stats", tmp_path / "s.json")
    assert_same_image(tmp_path / "ref.exr", tmp_path / "farm.exr")
    want = {"_options/environment/sky.exr": env.read_bytes()}
    for addr, d in cluster.local_dirs().items():
        assert any(copy_of(d, h, want) for h in os.listdir(os.path.join(d, "raio-farm", "scenes")))


def farm_processes():
    """pids of processes that a raio-farm command may start: resident raios, forkservers."""
    out = set()
    for name in os.listdir("/proc"):
        if not name.isdigit():
            continue
        try:
            with open("/proc/%s/cmdline" % name, "rb") as f:
                cmd = f.read()
        except OSError:
            continue
        if b"--crops-from-stdin" in cmd or b"multiprocessing.forkserver" in cmd:
            out.add(int(name))
    return out


def test_workers_starts_a_local_cluster_of_its_own_and_leaves_nothing(tmp_path):
    # --workers 2: the command's own LocalCluster (worker processes forked from a forkserver),
    # the same image as raio render, and none of its processes left once it has ended.
    common = ["paper:f9", "--width", "70", "--height", "50", "--spp", "2", "--aov", "normal", "--backend", "cpu"]
    raio(*common, "-o", tmp_path / "ref.exr", "-q")
    before = farm_processes()
    p = subprocess.Popen([FARM, "render", *common, "--tile", "32", "--workers", "2", "-o", str(tmp_path / "farm.exr"),
                          "--stats", str(tmp_path / "s.json")], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    during = set()
    while p.poll() is None:
        during |= farm_processes() - before
        time.sleep(0.05)
    out, err = p.communicate()
    assert p.returncode == 0, err
    assert during, "no resident raio or forkserver was ever seen"
    assert_same_image(tmp_path / "ref.exr", tmp_path / "farm.exr")
    s = stats_of(tmp_path / "s.json")
    assert len(s["warm_up"]) == 2  # one warm-up per worker of its own cluster
    assert sum(w["tiles"] for w in s["workers"].values()) == 3 * 2
    end = time.time() + 10
    while farm_processes() & during and time.time() < end:
        time.sleep(0.1)
    assert farm_processes() & during == set()
