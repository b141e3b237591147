"""The Dask side: a LocalCluster of single-threaded worker processes (--workers N) or an existing
scheduler (--scheduler tcp://HOST:8786); the start-up checks every worker passes (same raio
version as the client), the scene shipped to workers that lack it, and the thread count each
worker's tasks give raio."""

import logging
import shutil
import tempfile
import time
import uuid
from urllib.parse import urlsplit

import cloudpickle

from raio_farm import worker_task
from raio_farm.errors import FarmError, one_line

# Workers need Dask and raio, not this package: the task code travels with each task.
cloudpickle.register_pickle_by_value(worker_task)


def _quiet_dask_logs():
    # A killed worker or a refused connection is reported by raio-farm in one line; Dask's own
    # tracebacks on the way would bury it.
    for name in ("distributed", "tornado", "asyncio"):
        logging.getLogger(name).setLevel(logging.CRITICAL)


def host_of(address):
    try:
        return urlsplit(address).hostname or address
    except ValueError:
        return address


class Farm:
    """A connected client and what the run knows about the workers."""

    def __init__(self, workers=None, scheduler=None, connect_timeout=10.0):
        from distributed import Client, LocalCluster

        _quiet_dask_logs()
        self.cluster = None
        self.local_dir = None
        self.started_ms = 0.0
        t0 = time.time()
        if scheduler:
            try:
                self.client = Client(scheduler, timeout=connect_timeout, set_as_default=False)
            except (OSError, TimeoutError) as e:
                raise FarmError("--scheduler " + scheduler, "cannot connect (%s)" % one_line(e)) from None
            except ValueError as e:
                raise FarmError("--scheduler " + scheduler, one_line(e)) from None
            try:
                self.client.wait_for_workers(1, timeout=connect_timeout)
            except (TimeoutError, OSError):
                self.close()
                raise FarmError("--scheduler " + scheduler,
                                "no worker joined within %g s (start some with: dask worker %s --nthreads 1)"
                                % (connect_timeout, scheduler)) from None
        else:
            self.local_dir = tempfile.mkdtemp(prefix="raio-farm-")
            try:
                self.cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                            dashboard_address=None, silence_logs=logging.CRITICAL,
                                            local_directory=self.local_dir)
                self.client = Client(self.cluster, set_as_default=False)
            except Exception as e:
                self.close()
                raise FarmError("--workers %d" % workers, "cannot start a local cluster: %s" % one_line(e)) from None
        self.started_ms = (time.time() - t0) * 1e3
        self.refused = set()

    def close(self):
        client = getattr(self, "client", None)
        if client is not None:
            try:
                client.close()
            except Exception:
                pass
        if self.cluster is not None:
            try:
                self.cluster.close()
            except Exception:
                pass
        if self.local_dir:
            shutil.rmtree(self.local_dir, ignore_errors=True)

    def workers(self):
        """Address -> Dask's worker info, as the scheduler sees them now."""
        return dict(self.client.scheduler_info().get("workers", {}))

    def thread_table(self):
        """{address: threads for raio} for the workers connected now: the cores of each host
        shared over the task slots of every worker on it."""
        infos = self.client.run(worker_task.host_info)
        slots = {}
        for addr, w in self.workers().items():
            slots[host_of(addr)] = slots.get(host_of(addr), 0) + int(w.get("nthreads", 1))
        return {addr: max(1, info["cores"] // max(1, slots.get(host_of(addr), 1))) for addr, info in infos.items()}

    def warm_up(self, request, addresses):
        """One warm_up task pinned to each worker (they run before any tile queued behind
        them): each starts its resident raio while the client is still busy."""
        return {a: self.client.submit(worker_task.warm_up, request, workers=[a], allow_other_workers=False,
                                      pure=False, key="raio-warm-up-%s" % uuid.uuid4().hex[:12])
                for a in addresses}

    def check_versions(self, warm, version):
        """Every worker's raio must print the client's version line: a frame stitched from two
        renderer versions is wrong. warm: the warm_up futures; returns their answers. A worker
        that left meanwhile is skipped (Dask runs its tiles elsewhere)."""
        answers = {}
        for addr, fut in sorted(warm.items()):
            try:
                info = fut.result()
            except Exception:
                continue
            answers[addr] = info
            if "error" in info:
                raise FarmError("worker " + addr, info["error"])
            if info.get("status") == "scene_missing":
                continue  # its tiles ask for the scene again
            if info["version"] != version:
                raise FarmError("worker " + addr,
                                "runs '%s' (%s) but the client runs '%s': refused, an image stitched from two renderer "
                                "versions would be wrong (install the same raio on every worker)"
                                % (info["version"], info["raio"], version))
        return answers

    def ship_scene(self, bundle, workers=None):
        """Installs the scene on the workers (all, or those named) that lack it; returns
        (workers it was sent to, bytes, ms)."""
        if bundle.builtin:
            return [], 0, 0.0
        t0 = time.time()
        has = self.client.run(worker_task.has_scene, bundle.hash, workers=workers)
        lacking = sorted(a for a, ok in has.items() if not ok)
        if lacking:
            # The client sends the files once, straight to one worker; every other worker
            # fetches them from a worker that already holds them (Dask's peer-to-peer
            # transfers), so the client's link carries one copy, not one per worker.
            (files,) = self.client.scatter([bundle.files], workers=lacking[:1], direct=True, hash=False)
            installs = [self.client.submit(worker_task.install_scene, bundle.hash, files, workers=[a],
                                           allow_other_workers=False, pure=False) for a in lacking]
            try:
                self.client.gather(installs)
            except Exception as e:
                raise FarmError("scene " + bundle.spec, "cannot install it on the workers: %s" % one_line(e)) from None
            del files
        return lacking, bundle.size(), (time.time() - t0) * 1e3

    def close_residents(self):
        try:
            self.client.run(worker_task.close_residents)
        except Exception:
            pass
