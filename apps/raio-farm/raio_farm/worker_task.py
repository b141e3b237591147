"""What runs on a Dask worker: one tile of one frame through the worker's own `raio`.

The client pickles this module by value (cloudpickle), so a worker needs Dask and a `raio`
binary, not this package. State that must outlive one task (the raio version seen, the
resident raio processes) lives on a module object in sys.modules, because every task may
unpickle its own copy of these functions and their globals.

Every function returns plain dicts and raises nothing the client must recognise by class:
exception classes pickled by value would not be the client's classes.
"""

import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import types
from concurrent.futures import ThreadPoolExecutor

STATE_MODULE = "_raio_farm_worker_state"
# A resident raio idle this long is ended (its frame is over, or its client died).
IDLE_SECONDS = float(os.environ.get("RAIO_FARM_IDLE_SECONDS", "120"))
MAX_IDLE_RESIDENTS = 2


def _state():
    st = sys.modules.get(STATE_MODULE)
    if st is None:
        st = types.ModuleType(STATE_MODULE)
        st.lock = threading.Lock()
        st.versions = {}  # raio path -> version line
        st.idle = []  # [(key, Resident)], most recently used last
        # Residents are started from this one long-lived thread: PR_SET_PDEATHSIG ends a
        # child when the thread that forked it exits, and this thread lives as long as the
        # worker process (so a killed worker takes its raio processes with it).
        st.spawner = ThreadPoolExecutor(max_workers=1, thread_name_prefix="raio-farm-spawn")
        st.reaper = None
        sys.modules[STATE_MODULE] = st
    return st


def _die_with_parent():
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except Exception:
        pass


def _worker():
    from distributed import get_worker

    return get_worker()


def _worker_address():
    try:
        return _worker().address
    except Exception:
        return "pid %d" % os.getpid()


def _work_root():
    """A folder of this worker's own: its Dask local directory (RAIO_FARM_CACHE overrides)."""
    root = os.environ.get("RAIO_FARM_CACHE")
    if not root:
        try:
            root = os.path.join(_worker().local_directory, "raio-farm")
        except Exception:
            root = os.path.join(tempfile.gettempdir(), "raio-farm-%d" % os.getuid())
    os.makedirs(root, exist_ok=True)
    return root


def choose_raio(worker_raio, client_raio):
    """The raio this worker runs: --worker-raio, else $RAIO_FARM_RAIO on the worker, else the
    client's path when it exists here, else `raio` on PATH."""
    for cand in (worker_raio, os.environ.get("RAIO_FARM_RAIO"), client_raio):
        if cand and os.path.isfile(cand) and os.access(cand, os.X_OK):
            return cand
    found = shutil.which("raio")
    if found:
        return found
    raise FileNotFoundError("no raio executable on this worker (set RAIO_FARM_RAIO or put raio on PATH)")


def raio_version(raio):
    st = _state()
    with st.lock:
        if raio in st.versions:
            return st.versions[raio]
    out = subprocess.run([raio, "--version"], capture_output=True, text=True, timeout=60)
    line = out.stdout.strip().splitlines()[0] if out.stdout.strip() else ""
    if out.returncode != 0 or not line:
        raise RuntimeError("'%s --version' failed: %s" % (raio, (out.stderr or out.stdout).strip()))
    with st.lock:
        st.versions[raio] = line
    return line


def host_info():
    """For the client's thread table: this worker's address, process and cores."""
    return {"address": _worker_address(), "pid": os.getpid(), "cores": len(os.sched_getaffinity(0))}


def worker_info(worker_raio, client_raio):
    """For the client's start-up check: which raio this worker runs, its version, its cores."""
    info = {"address": _worker_address(), "pid": os.getpid(), "cores": len(os.sched_getaffinity(0))}
    try:
        info["raio"] = choose_raio(worker_raio, client_raio)
        info["version"] = raio_version(info["raio"])
    except Exception as e:
        info["error"] = str(e)
    return info


# --- the scene cache -------------------------------------------------------------------------


def _scene_dir(scene_hash):
    return os.path.join(_work_root(), "scenes", scene_hash)


def has_scene(scene_hash):
    return os.path.isfile(os.path.join(_scene_dir(scene_hash), ".complete"))


def install_scene(scene_hash, files):
    """files: {relative path: bytes}. Written beside, then renamed into place, so a reader
    never sees half a scene and two installs at once are harmless."""
    final = _scene_dir(scene_hash)
    if has_scene(scene_hash):
        return {"address": _worker_address(), "installed": False, "path": final}
    parent = os.path.dirname(final)
    os.makedirs(parent, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix=".incoming-", dir=parent)
    total = 0
    for rel, data in files.items():
        path = os.path.join(tmp, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "wb") as f:
            f.write(data)
        total += len(data)
    open(os.path.join(tmp, ".complete"), "w").close()
    try:
        os.rename(tmp, final)
    except OSError:
        shutil.rmtree(tmp, ignore_errors=True)  # another install won the race
    return {"address": _worker_address(), "installed": True, "path": final, "bytes": total}


# --- resident raio processes (raio render --crops-from-stdin) ---------------------------------


class Resident:
    def __init__(self, cmd, cwd):
        self.cmd = cmd
        t0 = time.time()
        self.stderr = tempfile.TemporaryFile(dir=cwd)
        self.proc = _state().spawner.submit(
            subprocess.Popen,
            cmd,
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=self.stderr,
            cwd=cwd,
            text=True,
            bufsize=1,
            preexec_fn=_die_with_parent,
        ).result()
        line = self.proc.stdout.readline()
        self.spawn_ms = (time.time() - t0) * 1e3
        try:
            self.ready = json.loads(line) if line else None
        except ValueError:
            self.ready = None
        if not self.ready or not self.ready.get("ready"):
            self.proc.wait()
            why = self.error_text() or "raio ended before it was ready (status %s)" % self.proc.returncode
            self.close()
            raise RuntimeError(why)
        # raio builds whose ready line names no version are asked with --version instead.
        self.version = self.ready.get("version")
        self.last_used = time.time()

    def error_text(self):
        try:
            self.stderr.seek(0)
            lines = [l.strip() for l in self.stderr.read().decode(errors="replace").splitlines() if l.strip()]
        except Exception:
            lines = []
        errs = [l for l in lines if l.startswith("raio: error:")]
        return (errs or lines or [""])[-1]

    def alive(self):
        return self.proc.poll() is None

    def render(self, crop, output):
        self.proc.stdin.write("%s %s\n" % (crop, output))
        self.proc.stdin.flush()
        line = self.proc.stdout.readline()
        if not line:
            self.proc.wait()
            raise RuntimeError(self.error_text() or "raio exited with status %s" % self.proc.returncode)
        return json.loads(line)

    def close(self):
        try:
            if self.proc.stdin:
                self.proc.stdin.close()
            self.proc.wait(timeout=10)
        except Exception:
            self.proc.kill()
            self.proc.wait()
        self.stderr.close()


def _reap_loop():
    st = _state()
    while True:
        time.sleep(min(IDLE_SECONDS, 10.0))
        old = []
        with st.lock:
            now = time.time()
            keep = []
            for key, r in st.idle:
                (old if now - r.last_used > IDLE_SECONDS else keep).append((key, r))
            st.idle = keep
        for _, r in old:
            r.close()


def _acquire(key, cmd, cwd):
    st = _state()
    with st.lock:
        if st.reaper is None:
            st.reaper = threading.Thread(target=_reap_loop, name="raio-farm-reaper", daemon=True)
            st.reaper.start()
        for i in range(len(st.idle) - 1, -1, -1):
            k, r = st.idle[i]
            if k == key:
                del st.idle[i]
                if r.alive():
                    return r, False
                r.close()
                break
    return Resident(cmd, cwd), True


def _release(key, resident):
    st = _state()
    evicted = []
    with st.lock:
        resident.last_used = time.time()
        st.idle.append((key, resident))
        while len(st.idle) > MAX_IDLE_RESIDENTS:
            evicted.append(st.idle.pop(0)[1])
    for r in evicted:
        r.close()


def close_residents():
    """Ends every idle resident raio of this worker (the client calls it when its run ends)."""
    st = _state()
    with st.lock:
        idle, st.idle = st.idle, []
    for _, r in idle:
        r.close()
    return len(idle)


# --- one tile ---------------------------------------------------------------------------------


def _threads_for(req):
    if req.get("threads"):
        return int(req["threads"])
    table = req.get("threads_by_worker") or {}
    addr = _worker_address()
    if addr in table:
        return int(table[addr])
    try:
        slots = int(_worker().state.nthreads)
    except Exception:
        try:
            slots = int(_worker().nthreads)
        except Exception:
            slots = 1
    return max(1, len(os.sched_getaffinity(0)) // max(1, slots))


def _binary_id(raio):
    """A resident outlives the command that started it: a raio rebuilt at the same path since
    is a different renderer, so the key names the file's identity, not only its path."""
    try:
        st = os.stat(raio)
        return (st.st_ino, st.st_size, st.st_mtime_ns)
    except OSError:
        return None


def _task_setup(req):
    """(raio, scene argument, raio options, threads) for req, or a reply dict (scene_missing)."""
    raio = choose_raio(req.get("worker_raio"), req.get("client_raio"))
    scene = req["scene"]
    args = list(req["args"])
    if "hash" in scene:
        if not has_scene(scene["hash"]):
            return {"status": "scene_missing"}
        folder = _scene_dir(scene["hash"])
        scene_arg = os.path.join(folder, scene["main"]) if scene.get("main") else scene["spec"]
        # Files named by options (--environment FILE) are in the bundle too.
        args = [a.replace("@raio-farm-bundle@", folder) for a in args]
    else:
        scene_arg = scene["spec"]
    return raio, scene_arg, args, _threads_for(req)


def _work_dir():
    work = os.path.join(_work_root(), "tiles")
    os.makedirs(work, exist_ok=True)
    return work


def _resident_for(raio, scene_arg, args, threads, work):
    key = (raio, _binary_id(raio), scene_arg, tuple(args), threads)
    cmd = [raio, "render", scene_arg, *args, "--threads", str(threads), "-q", "--crops-from-stdin"]
    resident, fresh = _acquire(key, cmd, work)
    return key, resident, fresh


def _resident_timing(resident, fresh):
    t = {"fresh_process": fresh}
    if fresh:
        t.update(spawn_ms=resident.spawn_ms, load_ms=resident.ready["load_ms"],
                 prepare_ms=resident.ready["prepare_ms"])
    return t


def warm_up(req):
    """Run on every worker while the client's preflight runs: starts the resident raio the
    frame's tiles will use (its scene loaded, its BVH built) and reports the worker's raio
    version (from the resident's ready line, else `raio --version`). A resident that fails
    to start is not an error here: the tiles start their own and fail or retry as tiles do."""
    t_start = time.time()
    info = {"address": _worker_address(), "pid": os.getpid()}
    try:
        setup = _task_setup(req)
        if isinstance(setup, dict):
            info["status"] = setup["status"]
            return info
        raio, scene_arg, args, threads = setup
        info["raio"] = raio
        if req.get("resident", True):
            try:
                key, resident, fresh = _resident_for(raio, scene_arg, args, threads, _work_dir())
                info.update(_resident_timing(resident, fresh))
                info["version"] = resident.version
                _release(key, resident)
            except Exception as e:
                info["resident_error"] = str(e)
        if not info.get("version"):
            info["version"] = raio_version(raio)
    except Exception as e:
        info["error"] = str(e)
    info["ms"] = (time.time() - t_start) * 1e3
    return info


def render_tile(req):
    """req: frame, tile, crop "X0,Y0,X1,Y1", scene {"spec"} or {"hash", "main"}, args (raio
    render options), ext, version (the client's raio --version line), worker_raio,
    client_raio, threads / threads_by_worker, resident. Returns a dict with "status":
    ok (and "data": the tile's image file), version, scene_missing or failed (and "message")."""
    t_start = time.time()
    addr = _worker_address()
    base = {"worker": addr, "pid": os.getpid(), "frame": req["frame"], "tile": req["tile"], "t_start": t_start}
    resident_mode = req.get("resident", True)
    try:
        setup = _task_setup(req)
    except Exception as e:
        return dict(base, status="failed", message=str(e))
    if isinstance(setup, dict):
        return dict(base, **setup)
    raio, scene_arg, args, threads = setup

    def refused(version):
        return dict(base, status="version", message="runs '%s' (%s), the client '%s'" % (version, raio, req["version"]))

    if not resident_mode:
        try:
            version = raio_version(raio)
        except Exception as e:
            return dict(base, status="failed", message=str(e))
        if version != req["version"]:
            return refused(version)

    base["scene_path"] = scene_arg
    work = _work_dir()
    fd, out = tempfile.mkstemp(prefix="tile-%s-" % req["tile"], suffix=req["ext"], dir=work)
    os.close(fd)
    os.unlink(out)  # raio writes it through its own temporary
    timing = {"threads": threads}
    try:
        if resident_mode:
            try:
                key, resident, fresh = _resident_for(raio, scene_arg, args, threads, work)
                version = resident.version or raio_version(raio)
            except Exception as e:
                return dict(base, status="failed", message=str(e))
            if version != req["version"]:
                _release(key, resident)
                return refused(version)
            timing.update(_resident_timing(resident, fresh))
            t0 = time.time()
            try:
                answer = resident.render(req["crop"], out)
            except Exception as e:
                resident.close()
                return dict(base, status="failed", message=str(e))
            _release(key, resident)
            if "error" in answer:
                return dict(base, status="failed", message="raio: error: " + answer["error"])
            timing["render_ms"] = answer["render_ms"]
            timing["write_ms"] = answer["write_ms"]
            timing["roundtrip_ms"] = (time.time() - t0) * 1e3
        else:
            stats = out + ".json"
            cmd = [raio, "render", scene_arg, *args, "--threads", str(threads), "-q",
                   "--crop", req["crop"], "-o", out, "--stats", stats]
            t0 = time.time()
            p = subprocess.run(cmd, capture_output=True, text=True, cwd=work, preexec_fn=_die_with_parent)
            wall = (time.time() - t0) * 1e3
            if p.returncode != 0:
                lines = [l for l in p.stderr.splitlines() if l.strip()]
                errs = [l for l in lines if l.startswith("raio: error:")]
                msg = (errs or lines or ["raio exited with status %d" % p.returncode])[-1]
                return dict(base, status="failed", message=msg)
            with open(stats) as f:
                pm = json.load(f)["process_ms"]
            os.unlink(stats)
            timing.update(fresh_process=True, load_ms=pm["load"], prepare_ms=pm["prepare"],
                          render_ms=pm["render"], write_ms=pm["write"], process_ms=wall)
            timing["startup_ms"] = wall - pm["load"] - pm["prepare"] - pm["render"] - pm["write"]
        t_read = time.time()
        with open(out, "rb") as f:
            data = f.read()
        timing["read_ms"] = (time.time() - t_read) * 1e3
    finally:
        if os.path.exists(out):
            os.unlink(out)
    t_end = time.time()
    timing["task_ms"] = (t_end - t_start) * 1e3
    return dict(base, status="ok", data=data, t_end=t_end, timing=timing)
