#!/usr/bin/python3
"""raio-farm against a single raio render, interleaved in one sitting (run it under
/work/bin/rbench or on an otherwise idle machine).

For each scene and spp: `raio render --threads T` (the reference), `raio-farm render` on a warm
LocalCluster of W single-threaded workers (--scheduler) for each tile size ("farm": the workers'
resident raio processes kept from the previous command, as a running farm has them), the same
with the residents ended first ("farm-fresh": the first command for this scene and options),
with one raio process per tile, and `raio-farm --workers W` (the cluster's start-up included).
--before FARM adds another raio-farm build (its own raio) on the same cluster and with
--workers, for a same-sitting comparison. Also the scheduler's own cost per task (no-op tasks,
and tasks returning tile-sized bytes). Wall times are of whole commands; per-task records
come from raio-farm's --stats.

  /usr/bin/python3 tools/bench_farm.py --raio build/apps/raio/raio --farm build/apps/raio-farm/raio-farm \\
      --scene paper:f9 --spp 1,16 --tiles 64,128,256,512,1024 --rounds 3 --json out.json
"""

import argparse
import json
import logging
import os
import statistics
import subprocess
import sys
import tempfile
import time


def timed(cmd, env=None):
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        sys.exit("bench_farm: %s failed: %s" % (" ".join(cmd), p.stderr.strip()[-500:]))
    return wall


def scheduler_cost(client, n=2000, payload=0):
    """ms per task through the scheduler and back to this client, tasks doing nothing."""
    data = b"x" * payload

    def task(i, d=data):
        return d

    client.gather([client.submit(task, i, pure=False) for i in range(50)])  # warm
    t0 = time.perf_counter()
    client.gather([client.submit(task, i, pure=False) for i in range(n)])
    return (time.perf_counter() - t0) * 1e3 / n


def close_idle_residents():
    """On a worker: ends its idle resident raio processes (raio-farm's worker state)."""
    st = sys.modules.get("_raio_farm_worker_state")
    if st is None:
        return 0
    with st.lock:
        idle, st.idle = st.idle, []
    for _, r in idle:
        r.close()
    return len(idle)


def summarize_tasks(stats):
    keys = ("startup_ms", "spawn_ms", "load_ms", "prepare_ms", "render_ms", "write_ms", "read_ms", "roundtrip_ms",
            "task_ms", "queue_ms", "transfer_ms", "stitch_ms", "bytes")
    out = {}
    tasks = stats.get("tasks", [])
    for k in keys:
        vals = [t[k] for t in tasks if k in t]
        if vals:
            out[k] = {"median": statistics.median(vals), "max": max(vals), "sum": sum(vals), "n": len(vals)}
    fresh = [t for t in tasks if t.get("fresh_process")]
    for t in fresh:  # a resident's start-up: its spawn less the scene's load and preparation
        if "spawn_ms" in t:
            t["startup_ms"] = t["spawn_ms"] - t["load_ms"] - t["prepare_ms"]
    vals = [t["startup_ms"] for t in fresh if "startup_ms" in t]
    if vals:
        out["startup_ms"] = {"median": statistics.median(vals), "sum": sum(vals), "n": len(vals)}
    for k in ("cluster_ms", "preflight_ms", "check_ms", "run_ms", "total_ms", "frame_write_ms", "timeline_ms",
              "warm_up"):
        if k in stats:
            out[k] = stats[k]
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--raio", required=True)
    ap.add_argument("--farm", required=True)
    ap.add_argument("--scene", action="append", required=True)
    ap.add_argument("--spp", default="1,16")
    ap.add_argument("--tiles", default="64,128,256,512,1024")
    ap.add_argument("--size", type=int, default=1024, help="image width and height")
    ap.add_argument("--width", type=int, help="image width (overrides --size)")
    ap.add_argument("--height", type=int, help="image height (overrides --size)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--threads", type=int, default=2, help="threads of the reference raio render")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--per-tile", default="256", help="tile sizes also run with --process-per-tile")
    ap.add_argument("--cold", default="256", help="tile sizes also run with --workers (cluster start-up included)")
    ap.add_argument("--fresh", default="256", help="tile sizes also run with the workers' residents ended first")
    ap.add_argument("--before", help="another raio-farm launcher to compare in the same sitting (tile 256)")
    ap.add_argument("--scheduler-tasks", type=int, default=2000)
    ap.add_argument("--json", required=True)
    a = ap.parse_args()
    width, height = a.width or a.size, a.height or a.size
    spps = [int(x) for x in a.spp.split(",")]
    tiles = [int(x) for x in a.tiles.split(",")]
    per_tile = [int(x) for x in a.per_tile.split(",") if x]
    cold = [int(x) for x in a.cold.split(",") if x]
    fresh = [int(x) for x in a.fresh.split(",") if x]

    from distributed import Client, LocalCluster

    work = tempfile.mkdtemp(prefix="bench-farm-")
    cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=logging.CRITICAL, local_directory=work)
    client = Client(cluster)
    result = {"machine": {"cpus": os.cpu_count(), "load": os.getloadavg()}, "workers": a.workers,
              "threads": a.threads, "width": width, "height": height, "runs": []}
    try:
        result["scheduler_ms_per_task"] = scheduler_cost(client, a.scheduler_tasks)
        result["scheduler_ms_per_task_200KB"] = scheduler_cost(client, a.scheduler_tasks // 4, 200_000)
        runs = {}
        for rnd in range(a.rounds):
            for scene in a.scene:
                for spp in spps:
                    common = [scene, "--width", str(width), "--height", str(height), "--spp", str(spp),
                              "--backend", "cpu"]
                    out = os.path.join(work, "out.exr")
                    key = (scene, spp, "raio", 0)
                    runs.setdefault(key, []).append(
                        {"wall": timed([a.raio, "render", *common, "--threads", str(a.threads), "-q", "-o", out])})
                    # The earlier build ends every idle resident when its command ends: it goes first.
                    configs = ([("before", 256), ("before-cold", 256)] if a.before else []) + \
                              [("farm-fresh", t) for t in fresh] + [("farm", t) for t in tiles] + \
                              [("farm-per-tile", t) for t in per_tile] + [("farm-cold", t) for t in cold]
                    for kind, t in configs:
                        st = os.path.join(work, "stats.json")
                        exe = a.before if kind.startswith("before") else a.farm
                        cmd = [exe, "render", *common, "--tile", str(t), "-q", "-o", out, "--stats", st]
                        cmd += ["--workers", str(a.workers)] if kind.endswith("-cold") else ["--scheduler",
                                                                                             cluster.scheduler_address]
                        if kind == "farm-per-tile":
                            cmd.append("--process-per-tile")
                        if kind == "farm-fresh":
                            client.run(close_idle_residents)
                        wall = timed(cmd)
                        with open(st) as f:
                            stats = json.load(f)
                        runs.setdefault((scene, spp, kind, t), []).append({"wall": wall, "tasks": summarize_tasks(stats)})
                    print("round %d %s %d spp done" % (rnd, scene, spp), file=sys.stderr, flush=True)
        for (scene, spp, kind, t), rs in runs.items():
            walls = [r["wall"] for r in rs]
            entry = {"scene": scene, "spp": spp, "kind": kind, "tile": t, "walls": walls,
                     "median_s": statistics.median(walls)}
            if rs[0].get("tasks"):
                entry["tasks_last_round"] = rs[-1]["tasks"]
            result["runs"].append(entry)
    finally:
        client.close()
        cluster.close()
    ref = {(r["scene"], r["spp"]): r["median_s"] for r in result["runs"] if r["kind"] == "raio"}
    for r in result["runs"]:
        r["vs_raio"] = r["median_s"] / ref[(r["scene"], r["spp"])]
    with open(a.json, "w") as f:
        json.dump(result, f, indent=2)
    print("scheduler: %.3f ms/task (no payload), %.3f ms/task (200 KB results)"
          % (result["scheduler_ms_per_task"], result["scheduler_ms_per_task_200KB"]))
    print("| scene | spp | command | tile | median s | vs raio |")
    print("|---|---|---|---|---|---|")
    for r in result["runs"]:
        print("| %s | %d | %s | %s | %.3f | %.2f |" % (r["scene"], r["spp"], r["kind"], r["tile"] or "-",
                                                     r["median_s"], r["vs_raio"]))


if __name__ == "__main__":
    main()
