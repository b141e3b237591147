"""raio-farm's command line: `render` (one frame's tiles over the cluster) and `frames` (a list
of cameras, each a frame). Every failure ends in one line, a non-zero exit and no output."""

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

from raio_farm import raio_options
from raio_farm.errors import FarmError, one_line
from raio_farm.raio_exe import find_client_raio
from raio_farm.scene_bundle import bundle_scene
from raio_farm.tiles import Rect, parse_crop, parse_crop_window

MAX_TILE = 32768


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise FarmError("", message + " (see %s --help)" % self.prog)


def _int_at_least(low):
    def conv(text):
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError("'%s' is not an integer" % text) from None
        if v < low:
            raise argparse.ArgumentTypeError("%d is out of range (at least %d)" % (v, low))
        return v

    return conv


def _seconds(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError("'%s' is not a number" % text) from None
    if not v > 0:
        raise argparse.ArgumentTypeError("%s must be more than 0" % text)
    return v


def _add_common(p, frames):
    p.add_argument("scene", help="glTF/GLB file, paper:f8, paper:f9, gen:sphere:N or gen:terrain:N")
    p.add_argument("-o", "--output", default="out_{camera}.exr" if frames else "raio.png",
                   help="output image, .png or .exr" + (" ('{camera}' becomes the camera index)" if frames else ""))
    p.add_argument("--tile", type=_int_at_least(1), default=256, help="tile side in pixels (default 256)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=_int_at_least(1),
                       help="start a local cluster of N single-threaded worker processes (default: one per core)")
    where.add_argument("--scheduler", help="use the Dask cluster of this scheduler, e.g. tcp://HOST:8786")
    p.add_argument("--connect-timeout", type=_seconds, default=10.0,
                   help="seconds to wait for the scheduler and its first worker (default 10)")
    p.add_argument("--checkpoint", metavar="DIR",
                   help="keep finished tiles here; a rerun renders only the missing ones")
    p.add_argument("--retries", type=_int_at_least(0), default=2,
                   help="times a failed tile is tried again elsewhere before the run fails (default 2)")
    p.add_argument("--raio", help="the client's raio (default $RAIO_FARM_RAIO, else raio on PATH)")
    p.add_argument("--worker-raio", help="path of raio on the workers (default: $RAIO_FARM_RAIO there, else the "
                                         "client's path when it exists there, else raio on PATH)")
    p.add_argument("--process-per-tile", action="store_true",
                   help="one `raio render --crop` process per tile instead of one resident raio per worker "
                        "that loads the scene once (slower; for measurements)")
    p.add_argument("--stats", help="write the run's record (per task: start-up, load, render, transfer) as JSON")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar, notes or summary")
    g = p.add_argument_group("raio render options (given to every tile)")
    for name in raio_options.PASS_VALUE:
        g.add_argument(name, dest="raio" + name.replace("-", "_"), metavar="V")
    for name in raio_options.PASS_FLAG:
        g.add_argument(name, dest="raio" + name.replace("-", "_"), action="store_true")
    for name in raio_options.PASS_FILE:
        g.add_argument(name, dest="raio" + name.replace("-", "_"), metavar="FILE")
    g.add_argument("--threads", type=_int_at_least(0),
                   help="threads of each tile's raio (default: the worker host's cores over its task slots)")
    g.add_argument("--aov", action="append", help="EXR channels depth,normal,albedo,primid")
    if not frames:
        g.add_argument("--camera", help="camera index in the file")
    g.add_argument("--crop", help="render only X0,Y0,X1,Y1 of the frame (EXR: as the data window)")
    g.add_argument("--crop-window", help="render only FX0,FX1,FY0,FY1 of the frame (pbrt's --cropwindow)")
    for name in raio_options.REFUSED:
        p.add_argument(name, dest="refused" + name.replace("-", "_"), nargs="?", const="", default=None,
                       help=argparse.SUPPRESS)


def parse_args(argv):
    p = _Parser(prog="raio-farm", description="Render raio frames over a Dask cluster, one task per tile; the "
                                              "image equals a single raio render bit for bit.")
    sub = p.add_subparsers(dest="command", metavar="{render,frames}", parser_class=_Parser)
    r = sub.add_parser("render", help="render one frame", description="Cut the frame into tiles, render each "
                       "with `raio render --crop` on a worker, stitch them into OUTPUT.")
    _add_common(r, frames=False)
    f = sub.add_parser("frames", help="render one frame per camera", description="Render the scene from several "
                       "of its cameras, every frame's tiles spread over the cluster.")
    _add_common(f, frames=True)
    f.add_argument("--cameras", required=True, help="all, or camera indices such as 0,2,5")
    opts = p.parse_args(argv)
    if not opts.command:
        raise FarmError("", "a command is required: render or frames (see raio-farm --help)")
    for name, why in raio_options.REFUSED.items():
        if getattr(opts, "refused" + name.replace("-", "_")) is not None:
            raise FarmError(name, why)
    if opts.crop is not None and opts.crop_window is not None:
        raise FarmError("--crop", "give --crop or --crop-window, not both")
    if opts.tile > MAX_TILE:
        raise FarmError("--tile", "%d is out of range (1..%d)" % (opts.tile, MAX_TILE))
    return opts


# --- checks before any work ------------------------------------------------------------------


def _aovs(opts):
    names = []
    for a in opts.aov or []:
        names += [x for x in a.split(",") if x]
    return names


def check_output(path, aovs):
    ext = os.path.splitext(path)[1].lower()
    if ext not in (".png", ".exr"):
        raise FarmError(path, "unsupported output format '%s' (use .png or .exr)" % ext)
    if aovs and ext != ".exr":
        raise FarmError(path, "AOV channels need an .exr output")
    folder = os.path.dirname(path) or "."
    if not os.path.exists(folder):
        raise FarmError(path, "output folder '%s' does not exist" % folder)
    if not os.path.isdir(folder):
        raise FarmError(path, "output folder '%s' is not a folder" % folder)
    if os.path.isdir(path):
        raise FarmError(path, "is a folder")
    try:
        fd, probe = tempfile.mkstemp(prefix=".raio-farm-probe-", dir=folder)
        os.close(fd)
        os.unlink(probe)
    except OSError:
        raise FarmError(path, "cannot create files in folder '%s'" % folder) from None
    return ext


def pass_args(opts, bundle=None):
    """The raio render options every tile gets (not --threads, --camera, --crop: per task).
    With a bundle, files named by options are added to it and named as the worker's copy."""
    args = []
    for name in raio_options.PASS_FILE:
        v = getattr(opts, "raio" + name.replace("-", "_"))
        if v is not None:
            args += [name, bundle.add_option_file(name, v) if bundle is not None else v]
    for name in raio_options.PASS_VALUE:
        v = getattr(opts, "raio" + name.replace("-", "_"))
        if v is not None:
            args += [name, v]
    for name in raio_options.PASS_FLAG:
        if getattr(opts, "raio" + name.replace("-", "_")):
            args.append(name)
    aovs = _aovs(opts)
    if aovs:
        args += ["--aov", ",".join(aovs)]
    return args


def _raio_error(stderr, status):
    # CLI11's parse errors end with a hint line for raio's own help: not raio-farm's.
    lines = [l.strip() for l in stderr.splitlines() if l.strip() and not l.startswith("Run with --help")]
    errs = [l[len("raio: error: "):] for l in lines if l.startswith("raio: error: ")]
    return errs[-1] if errs else (lines[-1] if lines else "raio exited with status %d" % status)


class Preflight:
    """Two one-pixel raio runs on the client, side by side: the options on a one-triangle scene
    (every value checked as raio checks it, before any worker sees it) and the scene with the
    cheapest settings (it loads, the camera exists, how many cameras it has)."""

    def __init__(self, raio, opts, args, ext):
        self.dir = tempfile.mkdtemp(prefix="raio-farm-preflight-")
        self.t0 = time.time()
        opt_cmd = [raio, "render", "paper:f8", *args, "--crop", "0,0,1,1", "--threads", "1", "-q",
                   "-o", os.path.join(self.dir, "options" + ext)]
        size = []
        for name in ("--width", "--height"):
            v = getattr(opts, "raio" + name.replace("-", "_"))
            if v is not None:
                size += [name, v]
        camera = getattr(opts, "camera", None)
        scene_cmd = [raio, "render", opts.scene, *size, *(["--camera", camera] if camera is not None else []),
                     "--accel", "list", "--spp", "1", "--depth", "0", "--backend", "cpu", "--crop", "0,0,1,1",
                     "--threads", "1", "-o", os.path.join(self.dir, "scene.png"),
                     "--stats", os.path.join(self.dir, "scene.json")]
        self.procs = [subprocess.Popen(c, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
                      for c in (opt_cmd, scene_cmd)]
        self.raio = raio
        self.version_proc = subprocess.Popen([raio, "--version"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                             text=True)

    def version(self):
        """The client raio's version line, which every worker's raio must print too."""
        out, err = self.version_proc.communicate()
        line = out.strip().splitlines()[0] if out.strip() else ""
        if self.version_proc.returncode != 0 or not line:
            raise FarmError(self.raio, "'--version' failed: %s" % one_line(err or out))
        return line

    def result(self):
        """(width, height, cameras in the scene, raio's warnings and notes on the scene)."""
        errs = [p.communicate()[1] for p in self.procs]
        self.ms = (time.time() - self.t0) * 1e3
        for p, err in zip(self.procs, errs):
            if p.returncode != 0:
                raise FarmError("", _raio_error(err, p.returncode))
        with open(os.path.join(self.dir, "scene.json")) as f:
            scene = json.load(f)
        notes = [l.strip() for l in errs[1].splitlines()
                 if l.startswith("raio: warning:") or (l.startswith("raio: note:") and "acceleration:" not in l)]
        return scene["image"]["width"], scene["image"]["height"], scene["cameras"], notes

    def close(self):
        for p in self.procs + [self.version_proc]:
            if p.poll() is None:
                p.kill()
                p.wait()
        shutil.rmtree(self.dir, ignore_errors=True)


def _cameras(opts, count):
    if not hasattr(opts, "cameras"):
        return [int(opts.camera)] if opts.camera is not None else [None]
    if opts.cameras == "all":
        if count == 0:
            raise FarmError("--cameras", "%s has no cameras" % opts.scene)
        return list(range(count))
    out = []
    for part in opts.cameras.split(","):
        if not part.isdigit():
            raise FarmError("--cameras", "'%s' is not a camera index (all, or indices such as 0,2,5)" % part)
        c = int(part)
        if c >= count:
            raise FarmError("--cameras", "%d is out of range: %s has %d camera(s)" % (c, opts.scene, count))
        if c not in out:
            out.append(c)
    if len(out) > 1 and "{camera}" not in opts.output:
        raise FarmError(opts.output, "several cameras need '{camera}' in the output name")
    return out


def run(opts):
    t_start = time.time()
    raio = find_client_raio(opts.raio)
    aovs = _aovs(opts)
    ext = check_output(opts.output.replace("{camera}", "0"), aovs)
    if hasattr(opts, "cameras") and opts.cameras == "all" and "{camera}" not in opts.output:
        raise FarmError(opts.output, "--cameras all needs '{camera}' in the output name")
    if opts.checkpoint:
        parent = os.path.dirname(os.path.abspath(opts.checkpoint))
        if not os.path.isdir(parent):
            raise FarmError(opts.checkpoint, "checkpoint folder's parent '%s' does not exist" % parent)
    if opts.stats and not os.path.isdir(os.path.dirname(os.path.abspath(opts.stats))):
        raise FarmError(opts.stats, "folder '%s' does not exist" % os.path.dirname(opts.stats))
    bundle = bundle_scene(opts.scene)
    args = pass_args(opts, bundle)  # for the workers
    local_args = pass_args(opts)  # for the client's own preflight

    preflight = Preflight(raio, opts, local_args, ext)
    farm = None
    log = {"scene": opts.scene, "scene_bytes": bundle.size()}
    try:
        # Dask's import (about a second of CPU) overlaps the preflight's raio processes.
        from raio_farm.cluster import Farm
        from raio_farm.farm import make_frames, render_frames

        # Every mistake in the options or the scene is found here, before any cluster work.
        version = preflight.version()
        width, height, ncams, notes = preflight.result()
        log["version"] = version
        log["preflight_ms"] = preflight.ms
        if opts.crop is not None:
            region = parse_crop(opts.crop, width, height)
        elif opts.crop_window is not None:
            region = parse_crop_window(opts.crop_window, width, height)
        else:
            region = Rect(0, 0, width, height)
        cameras = _cameras(opts, ncams)
        for cam in cameras:
            if cam is not None:
                check_output(opts.output.replace("{camera}", str(cam)), aovs)
        if not opts.quiet:
            for n in notes:
                print(n, file=sys.stderr)

        workers = opts.workers
        if not opts.scheduler and not workers:
            workers = max(1, len(os.sched_getaffinity(0)))
        farm = Farm(workers=workers, scheduler=opts.scheduler, connect_timeout=opts.connect_timeout)
        log["cluster_ms"] = farm.started_ms
        t0 = time.time()
        threads_by_worker = farm.check_workers(version, opts.worker_raio, raio)
        log["check_ms"] = (time.time() - t0) * 1e3
        sent, sent_bytes, ship_ms = farm.ship_scene(bundle)
        log["scene_ship"] = {"workers": sent, "bytes": sent_bytes, "ms": ship_ms}

        request = {"scene": bundle.task_ref(), "args": args, "version": version, "worker_raio": opts.worker_raio,
                   "client_raio": raio, "threads": opts.threads, "threads_by_worker": threads_by_worker,
                   "resident": not opts.process_per_tile}
        job = {"scene": bundle.identity(), "version": version, "args": args, "image": [width, height],
               "tile": opts.tile, "ext": ext}
        frames = make_frames(opts, cameras, width, height, region, ext, job)
        render_frames(farm, opts, frames, request, bundle, log)
        farm.close_residents()
        log["total_ms"] = (time.time() - t_start) * 1e3
        if opts.stats:
            _write_stats(opts.stats, log, opts, width, height, region)
        if not opts.quiet:
            _summary(log, frames, opts, width, height, time.time() - t_start)
        return 0
    finally:
        preflight.close()
        if farm is not None:
            farm.close()


def _write_stats(path, log, opts, width, height, region):
    log = dict(log, image={"width": width, "height": height}, region=region.crop_arg(), tile=opts.tile,
               resident=not opts.process_per_tile)
    tmp = path + ".tmp"
    try:
        with open(tmp, "w") as f:
            json.dump(log, f, indent=2, sort_keys=True)
            f.write("\n")
        os.replace(tmp, path)
    except OSError as e:
        raise FarmError(path, "cannot write the stats file: %s" % e.strerror) from None


def _summary(log, frames, opts, width, height, seconds):
    outs = ", ".join(f.output for f in frames)
    nw = len(log.get("workers", {}))
    n = log["tiles_total"]
    print("raio-farm: %d tile%s (%d from checkpoint, %d retried) of %d frame%s %dx%d on %d worker%s in %.2f s -> %s"
          % (n, "s" if n != 1 else "", log["tiles_from_checkpoint"], log.get("retried", 0), len(frames),
             "s" if len(frames) > 1 else "", width, height, nw, "s" if nw != 1 else "", seconds, outs),
          file=sys.stderr)
    for addr, w in sorted(log.get("workers", {}).items()):
        print("raio-farm:   %s: %d tile%s, %d pixels, %.2f s rendering"
              % (addr, w["tiles"], "s" if w["tiles"] != 1 else "", w["pixels"], w["render_ms"] / 1e3), file=sys.stderr)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    try:
        return run(parse_args(argv))
    except FarmError as e:
        print("raio-farm: error: %s" % e, file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("raio-farm: error: interrupted", file=sys.stderr)
        return 130
    except SystemExit:
        raise
    except Exception as e:
        if os.environ.get("RAIO_FARM_DEBUG"):
            raise
        print("raio-farm: error: %s: %s" % (type(e).__name__, one_line(e)), file=sys.stderr)
        return 1
