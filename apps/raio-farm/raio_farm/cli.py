"""raio-farm's command line: `render` (one frame's tiles over the cluster) and `frames` (a list
of cameras, each a frame). Every failure ends in one line, a non-zero exit and no output."""

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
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
    g.add_argument("--aov", action="append", help="EXR channels depth,z,normal,albedo,primid (as raio render)")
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
    for a in aovs:
        if a not in raio_options.AOVS:
            raise FarmError("--aov", "unknown AOV '%s' (%s)" % (a, ", ".join(raio_options.AOVS)))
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


def process_start():
    """When this process started (time.time()'s clock), from /proc: the interpreter's own
    start-up and imports are part of a command's cost."""
    try:
        with open("/proc/self/stat") as f:
            ticks = int(f.read().rsplit(")", 1)[1].split()[19])
        age = time.clock_gettime(time.CLOCK_BOOTTIME) - ticks / os.sysconf("SC_CLK_TCK")
        return time.time() - age
    except (OSError, ValueError, IndexError):
        return time.time()


class Preflight:
    """One raio process on the client, started before anything else: `raio render SCENE
    options --crops-from-stdin` checks every option exactly as each tile's raio will, loads
    the scene (with no acceleration structure unless --accel asks for one: nothing is traced)
    and answers one ready line (image size, cameras, version line); it is given no crop, so
    it renders nothing."""

    def __init__(self, raio, opts, args):
        self.t0 = time.time()
        self.raio = raio
        cmd = [raio, "render", opts.scene, *args]
        camera = getattr(opts, "camera", None)
        if camera is not None:
            cmd += ["--camera", camera]
        if opts.raio__accel is None:
            cmd += ["--accel", "list"]
        if opts.raio__backend is None and opts.raio__device is None and not opts.raio__validation:
            cmd += ["--backend", "cpu"]  # the default probes Vulkan devices; nothing here renders
        cmd += ["--threads", "1", "--crops-from-stdin"]
        self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                     text=True)
        self.answer = None

    def finished(self):
        return self.proc.poll() is not None

    def result(self):
        """(width, height, cameras in the scene, raio's warnings and notes, raio's version line)."""
        if self.answer is None:
            line = self.proc.stdout.readline()
            self.proc.stdin.close()
            err = self.proc.stderr.read()
            self.proc.wait()
            self.ms = (time.time() - self.t0) * 1e3
            try:
                ready = json.loads(line) if line.strip() else None
            except ValueError:
                ready = None
            if self.proc.returncode != 0 or not ready or not ready.get("ready"):
                raise FarmError("", _raio_error(err, self.proc.returncode))
            notes = [l.strip() for l in err.splitlines()
                     if l.startswith("raio: warning:") or (l.startswith("raio: note:") and "acceleration:" not in l)]
            version = ready.get("version") or self._version_line()
            self.answer = (ready["width"], ready["height"], ready["cameras"], notes, version)
        return self.answer

    def _version_line(self):
        # A raio whose ready line names no version (older builds).
        p = subprocess.run([self.raio, "--version"], capture_output=True, text=True)
        line = p.stdout.strip().splitlines()[0] if p.stdout.strip() else ""
        if p.returncode != 0 or not line:
            raise FarmError(self.raio, "'--version' failed: %s" % one_line(p.stderr or p.stdout))
        return line

    def close(self):
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()
        for f in (self.proc.stdin, self.proc.stdout, self.proc.stderr):
            try:
                f.close()
            except (OSError, ValueError):
                pass


class Connector:
    """The cluster side of the start, on a thread of its own while the client's preflight
    runs: connect (or start the LocalCluster), the thread table, the scene sent to the
    workers that lack it, and one warm-up task per worker that starts its resident raio."""

    def __init__(self, farm_class, opts, workers, bundle, request, warm_args):
        self.farm = None
        self.error = None
        self.times = {}
        self.thread = threading.Thread(target=self._run, name="raio-farm-connect", daemon=True,
                                       args=(farm_class, opts, workers, bundle, request, warm_args))
        self.thread.start()

    def _run(self, farm_class, opts, workers, bundle, request, warm_args):
        try:
            self.farm = farm_class(workers=workers, scheduler=opts.scheduler, connect_timeout=opts.connect_timeout)
            self.times["connected"] = time.time()
            self.table = self.farm.thread_table()
            self.ship = self.farm.ship_scene(bundle)
            self.times["scene_sent"] = time.time()
            self.request = dict(request, threads_by_worker=self.table)
            self.warm = self.farm.warm_up(dict(self.request, args=warm_args), sorted(self.table))
            self.times["warm_up_submitted"] = time.time()
        except BaseException as e:  # handed to the main thread
            self.error = e

    def result(self):
        self.thread.join()
        if self.error is not None:
            raise self.error
        return self.farm

    def abandon(self):
        """The preflight failed: wait for the thread, then drop whatever it started."""
        self.thread.join()
        if self.farm is not None:
            self.farm.close()


def _warm_camera(opts):
    """The --camera the first frame's tiles get (None: none), for the warm-up's resident; a
    value the preflight will refuse gets none (the warm-up is then wasted, nothing else)."""
    if hasattr(opts, "cameras"):
        first = opts.cameras.split(",")[0]
        return 0 if first == "all" else (int(first) if first.isdigit() else None)
    return int(opts.camera) if opts.camera is not None and opts.camera.isdigit() else None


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


def run(opts, t_process=None):
    t_start = time.time()
    t_process = t_process or t_start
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

    if not opts.scheduler:
        # The LocalCluster's worker processes are forked from one process that has imported
        # Dask once, instead of each starting Python and importing it again (spawn, Dask's
        # default): its start takes half the time on two cores. Read when Dask is imported.
        os.environ.setdefault("DASK_DISTRIBUTED__WORKER__MULTIPROCESSING_METHOD", "forkserver")
    preflight = Preflight(raio, opts, local_args)
    connector = None
    farm = None
    log = {"scene": opts.scene, "scene_bytes": bundle.size()}
    timeline = {"process_start": t_process, "cli_start": t_start, "preflight_started": preflight.t0}
    try:
        # Dask's import (about half a second of CPU) overlaps the preflight's raio.
        from raio_farm.cluster import Farm

        timeline["dask_imported"] = time.time()
        if preflight.finished():
            preflight.result()  # a bad option or scene: its error before any cluster work
        workers = opts.workers
        if not opts.scheduler and not workers:
            workers = max(1, len(os.sched_getaffinity(0)))
        request = {"scene": bundle.task_ref(), "args": args, "worker_raio": opts.worker_raio,
                   "client_raio": raio, "threads": opts.threads, "resident": not opts.process_per_tile}
        cam = _warm_camera(opts)
        connector = Connector(Farm, opts, workers, bundle, request,
                              args + (["--camera", str(cam)] if cam is not None else []))
        from raio_farm.farm import make_frames, render_frames

        try:
            width, height, ncams, notes, version = preflight.result()
        except FarmError:
            connector.abandon()
            connector = None
            raise
        timeline["preflight_done"] = time.time()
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

        farm = connector.result()
        timeline.update(connector.times)
        log["cluster_ms"] = farm.started_ms
        sent, sent_bytes, ship_ms = connector.ship
        log["scene_ship"] = {"workers": sent, "bytes": sent_bytes, "ms": ship_ms}
        t0 = time.time()
        log["warm_up"] = farm.check_versions(connector.warm, version)
        log["check_ms"] = (time.time() - t0) * 1e3  # waiting for the warm-ups once the preflight is done
        timeline["workers_checked"] = time.time()

        request = dict(connector.request, version=version)
        job = {"scene": bundle.identity(), "version": version, "args": args, "image": [width, height],
               "tile": opts.tile, "ext": ext}
        frames = make_frames(opts, cameras, width, height, region, ext, job)
        render_frames(farm, opts, frames, request, bundle, log)
        timeline["frames_written"] = time.time()
        if not opts.scheduler:
            farm.close_residents()  # the cluster ends with the command; a running one keeps them for the next
        log["total_ms"] = (time.time() - t_start) * 1e3
        log["timeline_ms"] = {k: (v - t_process) * 1e3 for k, v in sorted(timeline.items(), key=lambda kv: kv[1])}
        if opts.stats:
            _write_stats(opts.stats, log, opts, width, height, region)
        if not opts.quiet:
            _summary(log, frames, opts, width, height, time.time() - t_process)
        return 0
    finally:
        preflight.close()
        if farm is not None:
            farm.close()
        elif connector is not None:
            connector.abandon()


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
        return run(parse_args(argv), process_start())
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
