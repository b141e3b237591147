"""One farm run: frames cut into tiles, one Dask task per tile, retried elsewhere on failure,
gathered as they finish into each frame's image, which is written when its last tile lands."""

import os
import shutil
import sys
import tempfile
import threading
import time
import uuid

from distributed import as_completed

from raio_farm import worker_task
from raio_farm.checkpoint import Checkpoint
from raio_farm.errors import FarmError, one_line
from raio_farm.images import Canvas, preload, read_tile
from raio_farm.tiles import cut


class Frame:
    def __init__(self, camera, output, region, full_w, full_h, tile, ext, checkpoint=None):
        self.camera, self.output, self.region = camera, output, region
        self.tiles = cut(region, tile)
        self.ext = ext
        self.canvas = Canvas(region, full_w, full_h, ext)
        self.checkpoint = checkpoint
        self.left = len(self.tiles)
        self.written = False


class Task:
    def __init__(self, frame_index, tile_index):
        self.frame, self.tile = frame_index, tile_index
        self.failures = 0
        self.refusals = 0
        self.last_message = ""
        self.last_worker = ""


class Progress:
    """tqdm's bar (tiles done, rate, ETA) on a terminal; nothing otherwise or with -q."""

    def __init__(self, total, initial, enabled):
        self.bar = None
        if enabled and sys.stderr.isatty():
            from tqdm import tqdm

            self.bar = tqdm(total=total, initial=initial, unit="tile", desc="raio-farm", file=sys.stderr,
                            dynamic_ncols=True, smoothing=0.1)

    def update(self):
        if self.bar:
            self.bar.update(1)

    def close(self):
        if self.bar:
            self.bar.close()


def _say(quiet, text):
    if not quiet:
        print("raio-farm: " + text, file=sys.stderr, flush=True)


def render_frames(farm, opts, frames, request_base, bundle, log):
    """Renders every tile of every frame that the checkpoint lacks and writes each frame.
    request_base: the fields every task request shares (scene, args, version, ...); bundle:
    the scene's files, for workers that join without them. log: filled with the run's record
    (for --stats). Raises FarmError."""
    client = farm.client
    quiet = opts.quiet
    tmp = tempfile.mkdtemp(prefix="raio-farm-tiles-")
    tasks = []
    from_checkpoint = 0
    t_run = time.time()
    pending = {}  # future -> (task, submit time)
    restricted = {}  # future -> the workers it may run on (a retry kept off its last worker)
    stuck = set()  # restricted futures the watchdog cancelled
    lock = threading.Lock()
    stop = threading.Event()
    try:
        for fi, fr in enumerate(frames):
            for ti, rect in enumerate(fr.tiles):
                if fr.checkpoint and fr.checkpoint.has(rect, fr.ext):
                    path = fr.checkpoint.tile_path(rect, fr.ext)
                    try:
                        ch, px, _ = read_tile(path, rect.w, rect.h)
                        fr.canvas.paste(rect, ch, px)
                        fr.left -= 1
                        from_checkpoint += 1
                        continue
                    except FarmError:
                        fr.checkpoint.drop(rect, fr.ext)  # unreadable: render it again
                tasks.append(Task(fi, ti))
        log["tiles_total"] = sum(len(f.tiles) for f in frames)
        log["tiles_from_checkpoint"] = from_checkpoint
        log["tiles_submitted"] = len(tasks)
        for fr in frames:
            if fr.left == 0:
                _write_frame(fr)

        progress = Progress(log["tiles_total"], from_checkpoint, not quiet)
        ac = as_completed(loop=client.loop)
        records = log.setdefault("tasks", [])
        per_worker = log.setdefault("workers", {})
        retried = 0

        def submit(task, avoid=()):
            fr = frames[task.frame]
            rect = fr.tiles[task.tile]
            req = dict(request_base)
            req.update(frame=task.frame, tile=task.tile, crop=rect.crop_arg(), ext=fr.ext, args=fr_args(fr))
            key = "raio-tile-f%d-t%d-%s" % (task.frame, task.tile, uuid.uuid4().hex[:8])
            allowed = None
            if avoid or farm.refused:
                allowed = {a for a in farm.workers() if a not in avoid and a not in farm.refused} or None
            # A retry goes elsewhere: strictly to the other workers alive now (a loose
            # preference lets work stealing send it back). Should all of them leave, the
            # watchdog cancels it and it goes anywhere.
            fut = client.submit(worker_task.render_tile, req, key=key, pure=False,
                                workers=sorted(allowed) if allowed else None, allow_other_workers=False, retries=0)
            with lock:
                pending[fut] = (task, time.time())
                if allowed:
                    restricted[fut] = allowed
            ac.add(fut)

        def watchdog():
            while not stop.wait(0.5):
                with lock:
                    if not restricted:
                        continue
                    items = list(restricted.items())
                try:
                    alive = set(farm.workers())
                except Exception:
                    continue
                for fut, allowed in items:
                    if not allowed & alive:
                        with lock:
                            stuck.add(fut)
                        fut.cancel()

        def fr_args(fr):
            args = list(request_base["args"])
            if fr.camera is not None:
                args += ["--camera", str(fr.camera)]
            return args

        for task in tasks:
            submit(task)
        preload()  # while the first tiles render
        guard = threading.Thread(target=watchdog, name="raio-farm-watchdog", daemon=True)
        guard.start()
        for fut in ac:
            with lock:
                task, t_submit = pending.pop(fut)
                restricted.pop(fut, None)
                was_stuck = fut in stuck
                stuck.discard(fut)
            if was_stuck:
                submit(task)  # every worker it was kept to has gone: anywhere will do
                continue
            fr = frames[task.frame]
            rect = fr.tiles[task.tile]
            try:
                res = fut.result()
            except Exception as e:  # the worker died (KilledWorker), the task was lost, ...
                res = {"status": "failed", "worker": "?", "message": "%s: %s" % (type(e).__name__, one_line(e))}
            t_recv = time.time()
            status = res.get("status")
            worker = res.get("worker", "?")
            if status == "ok":
                data = res.pop("data")
                path = fr.checkpoint.save(rect, fr.ext, data) if fr.checkpoint else os.path.join(
                    tmp, "tile-%d-%d%s" % (task.frame, task.tile, fr.ext))
                if not fr.checkpoint:
                    with open(path, "wb") as f:
                        f.write(data)
                t0 = time.time()
                ch, px, _ = read_tile(path, rect.w, rect.h)
                fr.canvas.paste(rect, ch, px)
                if not fr.checkpoint:
                    os.unlink(path)
                stitch_ms = (time.time() - t0) * 1e3
                rec = dict(res.get("timing", {}))
                rec.update(frame=task.frame, tile=rect.crop_arg(), worker=worker, bytes=len(data),
                           scene_path=res.get("scene_path"),
                           queue_ms=(res["t_start"] - t_submit) * 1e3, transfer_ms=(t_recv - res["t_end"]) * 1e3,
                           stitch_ms=stitch_ms, failures=task.failures)
                records.append(rec)
                w = per_worker.setdefault(worker, {"tiles": 0, "render_ms": 0.0, "pixels": 0})
                w["tiles"] += 1
                w["render_ms"] += rec.get("render_ms", 0.0)
                w["pixels"] += rect.w * rect.h
                fr.left -= 1
                progress.update()
                if fr.left == 0:
                    _write_frame(fr)
                continue
            if status == "scene_missing":
                # A worker that joined after the start (or lost its cache): ship it the scene.
                task.refusals += 1
                if task.refusals > 5:
                    raise FarmError("tile " + rect.text(), "worker %s keeps lacking the scene" % worker)
                sent, _, _ = farm.ship_scene(bundle, workers=[worker])
                log.setdefault("scene_sent_late", []).extend(sent)
                submit(task)
                continue
            if status == "version":
                if worker not in farm.refused:
                    farm.refused.add(worker)
                    _say(quiet, "warning: refused worker %s: it %s" % (worker, res.get("message", "")))
                task.refusals += 1
                if task.refusals > 10:
                    raise FarmError("tile " + rect.text(),
                                    "no worker with the client's raio version takes it (last: %s %s)"
                                    % (worker, res.get("message", "")))
                submit(task, avoid=(worker,))
                continue
            task.failures += 1
            task.last_message = res.get("message", "failed")
            task.last_worker = worker
            log.setdefault("failures", []).append({"frame": task.frame, "tile": rect.crop_arg(), "worker": worker,
                                                   "message": task.last_message})
            if task.failures > opts.retries:
                raise FarmError("tile %s of %s" % (rect.text(), fr.output),
                                "failed %d time%s; last on worker %s: %s"
                                % (task.failures, "s" if task.failures > 1 else "", worker, task.last_message))
            retried += 1
            submit(task, avoid=(worker,) if worker != "?" else ())
        progress.close()
        log["frame_write_ms"] = [getattr(fr, "write_ms", 0.0) for fr in frames]
        log["retried"] = retried
        log["run_ms"] = (time.time() - t_run) * 1e3
    except BaseException:
        with lock:
            left = list(pending)
        for fut in left:
            fut.cancel()
        raise
    finally:
        stop.set()
        shutil.rmtree(tmp, ignore_errors=True)


def _write_frame(fr):
    t0 = time.time()
    fr.canvas.write(fr.output)
    fr.write_ms = (time.time() - t0) * 1e3
    fr.written = True
    fr.canvas.px = None  # a frame's memory goes once it is on disk


def make_frames(opts, cameras, full_w, full_h, region, ext, checkpoint_job):
    frames = []
    for cam in cameras:
        out = opts.output.replace("{camera}", str(cam)) if cam is not None else opts.output
        ck = None
        if opts.checkpoint:
            job = dict(checkpoint_job, camera=cam, region=region.crop_arg())
            ck = Checkpoint(opts.checkpoint, job)
        frames.append(Frame(cam, out, region, full_w, full_h, opts.tile, ext, ck))
    return frames
