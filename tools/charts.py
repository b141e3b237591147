#!/usr/bin/env python3
"""Charts for the JSON `raio profile` writes (--json), one kind per mode:

  profile    stacked bars: median ms per stage, one bar per backend configuration
  suite      the paper's Figure 7: time per test per processor (log) and speed-up
  accuracy   frame time against RMSE, one marker per method/accel, Pareto front joined
  stability  failure counts per case, one bar per method and backend

Usage: tools/charts.py RESULT.json -o CHART.png|.svg
Needs matplotlib (Debian: python3-matplotlib). The caption names the device and the date.
"""
import argparse
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def caption(fig, j):
    devices = j.get("devices") or {c["label"]: c["device"] for c in j.get("configs", [])}
    lines = [f"{k}: {v}" for k, v in devices.items()]
    lines.append(f"host: {j.get('host', '?')}; {j.get('date', '?')}; raio profile --{j['mode']}")
    fig.text(0.01, 0.01, "\n".join(lines), fontsize=7, va="bottom", ha="left", color="#444")
    fig.subplots_adjust(bottom=0.12 + 0.035 * len(lines))


def chart_profile(j):
    fig, ax = plt.subplots(figsize=(8, 5))
    labels = [c["label"] for c in j["configs"]]
    stages = []
    for c in j["configs"]:
        for s in c["stages"]:
            if s["name"] not in stages:
                stages.append(s["name"])
    bottom = [0.0] * len(labels)
    for st in stages:
        vals = [next((s["median_ms"] for s in c["stages"] if s["name"] == st), 0.0) for c in j["configs"]]
        ax.bar(labels, vals, bottom=bottom, label=st)
        bottom = [b + v for b, v in zip(bottom, vals)]
    for i, c in enumerate(j["configs"]):
        ax.text(i, bottom[i], f"{c['frame']['median_ms']:.2f} ms\n{c['frame']['mrays_per_s']:.1f} Mrays/s",
                ha="center", va="bottom", fontsize=8)
    ax.set_ylabel("median time per frame (ms)")
    ax.set_xlabel("backend configuration")
    ax.set_title(f"Per-stage time, {j['scene']} {j['width']}x{j['height']} {j['spp']} spp "
                 f"(median of {j['runs']} runs)")
    ax.legend(title="stage")
    caption(fig, j)
    return fig


def chart_suite(j):
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 5))
    tests = [t["test"] for t in j["tests"]]
    labels = [c["label"] for c in j["tests"][0]["configs"]]
    w = 0.8 / len(labels)
    for k, lab in enumerate(labels):
        ms = [t["configs"][k]["frame"]["median_ms"] for t in j["tests"]]
        sp = [t["configs"][k]["speedup"] for t in j["tests"]]
        xs = [i + (k - (len(labels) - 1) / 2) * w for i in range(len(tests))]
        ax.bar(xs, ms, w, label=lab)
        ax2.bar(xs, sp, w, label=lab)
    for a in (ax, ax2):
        a.set_xticks(range(len(tests)))
        a.set_xticklabels(tests)
        a.set_xlabel("test (F5/F6 fill, F7 ray directions, F8 one triangle, F9 22 triangles)")
    ax.set_yscale("log")
    ax.set_ylabel("median frame time (ms, log scale)")
    ax.set_title("Time per test per processor")
    ax2.axhline(1.0, color="k", lw=0.8)
    ax2.set_ylabel(f"speed-up relative to {j['baseline']} (x)")
    ax2.set_title("Speed-up")
    ax.legend()
    fig.suptitle(f"The paper's suite (Figure 7 shape), {j['width']}x{j['height']}, median of {j['runs']} runs")
    caption(fig, j)
    return fig


def chart_accuracy(j):
    fig, ax = plt.subplots(figsize=(8, 6))
    pts = j["points"]
    floor = max(j["reference"]["noise_rmse"], 1e-6)
    markers = {"watertight": "o", "mt-epsilon": "x"}
    colours = {}
    for p in pts:
        key = (p["config"], p["accel"], p["method"])
        colours.setdefault((p["config"], p["accel"]), f"C{len(colours)}")
    done = set()
    for p in pts:
        key = (p["config"], p["accel"], p["method"])
        lab = f"{p['config']} {p['accel']} {p['method']}" if key not in done else None
        done.add(key)
        ax.scatter(p["median_ms"], max(p["rmse"], floor), marker=markers[p["method"]],
                   color=colours[(p["config"], p["accel"])], label=lab, s=30)
        ax.annotate(str(p["spp"]), (p["median_ms"], max(p["rmse"], floor)), fontsize=6,
                    xytext=(3, 3), textcoords="offset points")
    front = sorted((p for p in pts if p["pareto"]), key=lambda p: p["median_ms"])
    ax.plot([p["median_ms"] for p in front], [max(p["rmse"], floor) for p in front], "k--", lw=1,
            label="Pareto front")
    ax.axhline(floor, color="grey", lw=0.8, ls=":", label="reference noise")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("median frame time (ms, log scale)")
    ax.set_ylabel("RMSE against the reference (linear radiance, log scale)")
    ax.set_title(f"Speed against accuracy: {j['scene']} ({j['triangles']} triangles), "
                 f"{j['width']}x{j['height']}; numbers are spp")
    ax.legend(fontsize=7)
    caption(fig, j)
    return fig


def chart_stability(j):
    fig, axes = plt.subplots(2, 1, figsize=(12, 7.5), sharex=True)
    cases = [c["case"] for c in j["cases"]]
    series = []
    for c in j["cases"]:
        for r in c["results"]:
            if (r["method"], r["config"]) not in series:
                series.append((r["method"], r["config"]))
    w = 0.8 / len(series)
    panels = [(axes[0], lambda r: r["holes"] + r["acne"], "holes + acne (pixels, log)"),
              (axes[1], lambda r: max(r["double_hits"], 0), "double hits, C++ ray set (pixels, log)")]
    for ax, value, label in panels:
        for k, (m, cfg) in enumerate(series):
            xs, ys = [], []
            for i, c in enumerate(j["cases"]):
                r = next((r for r in c["results"] if r["method"] == m and r["config"] == cfg), None)
                if r is None:
                    continue
                xs.append(i + (k - (len(series) - 1) / 2) * w)
                ys.append(value(r))
            # Bars start at 0.5 on the log axis, so a count of 0 draws nothing.
            ax.bar(xs, ys, w, bottom=0.5, label=f"{m} on {cfg}", hatch="//" if m == "mt-epsilon" else None)
        ax.set_yscale("log")
        ax.set_ylim(0.5, None)
        ax.set_ylabel(label)
    axes[1].set_xticks(range(len(cases)))
    axes[1].set_xticklabels(cases, rotation=30, ha="right", fontsize=8)
    axes[1].set_xlabel("failure case (no bar: 0 failures)")
    axes[0].set_title(f"Stability: failures per case, {j['width']}x{j['height']} pixels per case")
    axes[0].legend(fontsize=8)
    caption(fig, j)
    return fig


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("json")
    ap.add_argument("-o", "--output", required=True)
    a = ap.parse_args()
    with open(a.json) as f:
        j = json.load(f)
    draw = {"profile": chart_profile, "suite": chart_suite, "accuracy": chart_accuracy,
            "stability": chart_stability}.get(j.get("mode"))
    if draw is None:
        sys.exit(f"charts.py: {a.json}: unknown mode {j.get('mode')!r}")
    fig = draw(j)
    fig.savefig(a.output, dpi=110)


if __name__ == "__main__":
    main()
