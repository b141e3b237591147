#!/usr/bin/env python3
"""Races Raio's whole 1-spp frame against Mitsuba 3's `direct` integrator on the same frame.

    python3 tools/bench_mitsuba.py [SCENE...] [--threads 1 2] [--width 1024 --height 1024]
    python3 tools/bench_mitsuba.py --accuracy-only

For each scene, tools/export_scene writes what `raio render` would draw (triangles per material,
camera, lights, materials); Mitsuba 3.9.1 (`llvm_ad_rgb`, pinned with Dr.Jit in the benchmark
venv of tools/bench_venv.py, created on first use) loads it with the same camera, point lights
and diffuse BSDFs (albedo = Raio's diffuse colour). Then, per thread count and round, Raio runs
`raio profile --backend cpu --threads N` (frame = raygen + intersect + shade + occlude, its
median over --runs) and Mitsuba renders --runs frames (`mi.render(spp=1)` and the evaluation of
the image; its first frame, which JIT-compiles the kernels, is a warm-up), interleaved round by
round; the printed ratio "raio speed / mitsuba" is Mitsuba's median frame time over Raio's
(>= 1: Raio is no slower).

Mitsuba's `direct` with emitter_samples=1 takes one light sample per camera sample (one shadow
ray, the light picked at random), Raio one shadow ray per light: the images agree in
expectation, not sample for sample.

Accuracy: on a Lambert-only scene (gen:terrain by default: every material diffuse, specular 0)
both render at --accuracy-spp; printed: the mean ratio Raio / Mitsuba over all pixels and
channels, the relative RMSE between them, and the relative RMSE between two Mitsuba renders with
different seeds (the noise floor the first RMSE is to be read against).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
import bench_venv  # noqa: E402


def in_venv() -> bool:
    try:
        import mitsuba  # noqa: F401
        import drjit  # noqa: F401
    except ImportError:
        return False
    return True


def reexec_in_venv():
    venv = bench_venv.ensure()
    py = bench_venv.python_of(venv)
    os.execv(str(py), [str(py), str(Path(__file__).resolve()), *sys.argv[1:]])


def run(cmd, what):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"bench_mitsuba: {what} failed (exit {r.returncode}): {r.stderr.strip().splitlines()[-1:] or ''}")
    return r


def export(exporter: Path, spec: str, width: int, height: int, out: Path) -> dict:
    run([str(exporter), spec, "--width", str(width), "--height", str(height), "-o", str(out)], f"export_scene {spec}")
    return json.loads((out / "scene.json").read_text())


def mitsuba_scene(mi, desc: dict, folder: Path, spp: int, lambert: bool):
    cam = desc["camera"]
    eye = cam["eye"]
    target = [eye[k] + cam["forward"][k] for k in range(3)]
    d = {
        "type": "scene",
        "integrator": {"type": "direct", "emitter_samples": 1, "bsdf_samples": 0},
        "sensor": {
            "type": "perspective",
            "fov_axis": "y",
            "fov": cam["yfov_degrees"],
            "near_clip": 1e-4,
            "far_clip": 1e7,
            "to_world": mi.ScalarTransform4f().look_at(origin=eye, target=target, up=cam["up"]),
            "film": {"type": "hdrfilm", "width": desc["width"], "height": desc["height"],
                     "rfilter": {"type": "box"}, "pixel_format": "rgb"},
            "sampler": {"type": "independent", "sample_count": spp},
        },
    }
    for i, light in enumerate(desc.get("lights", [])):
        if light["type"] == "point":
            if light.get("range", 0.0) > 0.0:
                print(f"bench_mitsuba: {desc['source']}: light {i} has a range window Mitsuba lacks", file=sys.stderr)
            d[f"light_{i}"] = {"type": "point", "position": light["position"],
                               "intensity": {"type": "rgb", "value": light["intensity"]}}
        elif light["type"] == "directional":
            d[f"light_{i}"] = {"type": "directional", "direction": light["direction"],
                               "irradiance": {"type": "rgb", "value": light["intensity"]}}
        else:
            sys.exit(f"bench_mitsuba: {desc['source']}: light {i} is a {light['type']} light; only point and "
                     "directional lights are mapped")
    for m, mat in enumerate(desc["materials"]):
        if "ply" not in mat:
            continue
        if lambert and any(s > 0.0 for s in mat["specular"] + mat["mirror"]):
            sys.exit(f"bench_mitsuba: {desc['source']}: material {m} is not Lambert-only (specular or mirror)")
        d[f"mesh_{m}"] = {"type": "ply", "filename": str(folder / mat["ply"]),
                          "face_normals": not desc["vertex_normals"],
                          "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": mat["diffuse"]}}}
    return mi.load_dict(d)


def mitsuba_frame_ms(mi, dr, scene, spp: int, seed: int = 0):
    t0 = time.perf_counter()
    img = mi.render(scene, spp=spp, seed=seed)
    dr.eval(img)
    dr.sync_thread()
    return (time.perf_counter() - t0) * 1e3, img


def raio_frame_ms(raio: Path, spec: str, threads: int, width: int, height: int, runs: int, warmup: int) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "p.json"
        run([str(raio), "profile", spec, "--backend", "cpu", "--threads", str(threads), "--width", str(width),
             "--height", str(height), "--runs", str(runs), "--warmup", str(warmup), "--json", str(out), "-q"],
            f"raio profile {spec}")
        cfg = json.loads(out.read_text())["configs"][0]
        return {"frame": cfg["frame"]["median_ms"], "samples": cfg["samples_ms"],
                "stages": {s["name"]: s["median_ms"] for s in cfg["stages"]}}


def race(a, mi, dr, spec: str, tmp: Path):
    folder = tmp / spec.replace(":", "_").replace("/", "_")
    desc = export(a.exporter, spec, a.width, a.height, folder)
    scene = mitsuba_scene(mi, desc, folder, 1, lambert=False)
    print(f"\n== {spec}: {desc['triangles']} triangles, {len(desc.get('lights', []))} lights, "
          f"{a.width}x{a.height}, 1 spp")
    for threads in a.threads:
        dr.set_thread_count(threads)
        for _ in range(a.warmup + 1):  # the first frame JIT-compiles Mitsuba's kernels
            mitsuba_frame_ms(mi, dr, scene, 1)
        raio_runs, mi_runs, stages = [], [], []
        for _ in range(a.rounds):
            r = raio_frame_ms(a.raio, spec, threads, a.width, a.height, a.runs, a.warmup)
            raio_runs.append(r["frame"])
            stages.append(r["stages"])
            mi_runs.append(statistics.median(mitsuba_frame_ms(mi, dr, scene, 1)[0] for _ in range(a.runs)))
        rt, mt = statistics.median(raio_runs), statistics.median(mi_runs)
        st = {k: statistics.median(s[k] for s in stages) for k in stages[0]}
        stage_text = ", ".join(f"{k} {v:.1f}" for k, v in st.items())
        plural = "s" if threads > 1 else " "
        print(f"{threads} thread{plural} frame: raio {rt:.1f} ms ({stage_text}), mitsuba direct {mt:.1f} ms; "
              f"raio speed / mitsuba {mt / rt:.2f}x")


def accuracy(a, mi, dr, tmp: Path):
    import numpy as np
    spec = a.accuracy_scene
    w = h = a.accuracy_size
    folder = tmp / ("acc_" + spec.replace(":", "_").replace("/", "_"))
    desc = export(a.exporter, spec, w, h, folder)
    scene = mitsuba_scene(mi, desc, folder, a.accuracy_spp, lambert=True)
    dr.set_thread_count(max(a.threads))
    ref = [np.array(mitsuba_frame_ms(mi, dr, scene, a.accuracy_spp, seed)[1]) for seed in (1, 2)]
    exr = folder / "raio.exr"
    run([str(a.raio), "render", spec, "--backend", "cpu", "--width", str(w), "--height", str(h), "--spp",
         str(a.accuracy_spp), "-q", "-o", str(exr)], f"raio render {spec}")
    img = np.array(mi.Bitmap(str(exr)))[:, :, :3]
    mean_mi = float(ref[0].mean())
    ratio = float(img.mean()) / mean_mi
    rmse = float(np.sqrt(((img - ref[0]) ** 2).mean())) / mean_mi
    floor = float(np.sqrt(((ref[1] - ref[0]) ** 2).mean())) / mean_mi
    print(f"\n== accuracy: {spec}, Lambert only, {w}x{h}, {a.accuracy_spp} spp")
    print(f"raio/mitsuba mean ratio {ratio:.4f}; relative RMSE raio vs mitsuba {rmse:.4f}; "
          f"mitsuba vs mitsuba (another seed) {floor:.4f}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenes", nargs="*", default=["paper:f9", "gen:sphere:100000", "gen:terrain:100000",
                                                    "gen:terrain:1000000"])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--width", type=int, default=1024)
    ap.add_argument("--height", type=int, default=1024)
    ap.add_argument("--runs", type=int, default=5, help="timed frames per round and side")
    ap.add_argument("--warmup", type=int, default=1)
    ap.add_argument("--rounds", type=int, default=3, help="interleaved rounds (raio, then mitsuba)")
    ap.add_argument("--build", type=Path, default=ROOT / "build", help="Raio build folder")
    ap.add_argument("--accuracy-scene", default="gen:terrain:20000")
    ap.add_argument("--accuracy-spp", type=int, default=256)
    ap.add_argument("--accuracy-size", type=int, default=256)
    ap.add_argument("--accuracy-only", action="store_true")
    ap.add_argument("--no-accuracy", action="store_true")
    a = ap.parse_args()
    a.raio = a.build / "apps" / "raio" / "raio"
    a.exporter = a.build / "tools" / "export_scene"
    for exe in (a.raio, a.exporter):
        if not exe.exists():
            sys.exit(f"bench_mitsuba: {exe}: not built (cmake --build {a.build})")
    if not in_venv():
        reexec_in_venv()
    import drjit as dr
    import mitsuba as mi
    mi.set_variant("llvm_ad_rgb")
    print(f"mitsuba {mi.__version__}, drjit {dr.__version__}, variant llvm_ad_rgb; raio {a.raio}")
    with tempfile.TemporaryDirectory() as t:
        tmp = Path(t)
        if not a.accuracy_only:
            for spec in a.scenes:
                race(a, mi, dr, spec, tmp)
        if not a.no_accuracy:
            accuracy(a, mi, dr, tmp)
    return 0


if __name__ == "__main__":
    sys.exit(main())
