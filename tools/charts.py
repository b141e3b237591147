#!/usr/bin/env python3
"""Charts for the JSON `raio profile` writes (--json), one kind per mode:

  profile    stacked bars: median ms per stage, one bar per backend configuration
  suite      the paper's Figure 7: time per test per processor (log) and speed-up
  accuracy   frame time against RMSE, one marker per method/accel, Pareto front joined
  stability  failure counts per case, one bar per method and backend

Usage: tools/charts.py RESULT.json -o CHART.png|.svg
Needs matplotlib (Debian: python3-matplotlib). The caption names the devices, the date and the
command that wrote RESULT.json.
"""
import argparse
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def command_of(j):
    """The command that wrote j: raio profile records its argv ("command"); older files get the
    equivalent command rebuilt from the fields they hold."""
    if j.get("command"):
        return j["command"]
    mode = j["mode"]
    words = ["raio", "profile"]
    if mode == "suite":
        words += ["--suite", j.get("suite", "paper")]
    elif mode == "stability":
        words += ["--stability"]
    else:
        words += [j.get("scene", "?")] + (["--accuracy"] if mode == "accuracy" else [])
    for k in ("width", "height", "spp", "runs", "warmup"):
        if k in j:
            words += [f"--{k}", str(j[k])]
    return " ".join(words)


def caption(fig, j, bottom=0.12):
    devices = j.get("devices") or {c["label"]: c["device"] for c in j.get("configs", [])}
    lines = [f"{k}: {v}" for k, v in devices.items()]
    lines.append(f"host: {j.get('host', '?')}; {j.get('date', '?')}")
    lines.append(f"$ {command_of(j)}")
    fig.text(0.01, 0.01, "\n".join(lines), fontsize=7, va="bottom", ha="left", color="#444")
    fig.subplots_adjust(bottom=bottom + 0.03 * len(lines))


def log_ticks(ax, axis="y"):
    """Enough labelled ticks on a log axis for a reader to read values off it (1, 2, 5 per decade)."""
    from matplotlib.ticker import FuncFormatter, LogLocator
    a = ax.yaxis if axis == "y" else ax.xaxis
    a.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    a.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    a.set_minor_locator(LogLocator(base=10, subs=tuple(range(2, 10))))


def chart_profile(j):
    fig, ax = plt.subplots(figsize=(8, 5.5))
    # Device lists ("cpu-2t+vulkan") break after each "+" so that neighbouring labels never meet.
    labels = [c["label"].replace("+", "+\n") for c in j["configs"]]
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
    # The frame's median is not the sum of the stages' medians (barriers, bookkeeping passes,
    # read-back, and medians do not add): the rest is a segment of its own, so every bar is as
    # tall as the frame time written on it.
    frame = [c["frame"]["median_ms"] for c in j["configs"]]
    rest = [max(f - b, 0.0) for f, b in zip(frame, bottom)]
    if any(r > 0 for r in rest):
        ax.bar(labels, rest, bottom=bottom, label="rest of frame", color="#ccc", hatch="..", edgecolor="#999")
    for i, c in enumerate(j["configs"]):
        top = max(frame[i], bottom[i])
        ax.text(i, top, f"{c['frame']['median_ms']:.2f} ms\n{c['frame']['mrays_per_s']:.1f} Mrays/s",
                ha="center", va="bottom", fontsize=8)
    ax.set_ylim(0, 1.22 * max(max(frame), max(bottom)))  # room for the labels under the title
    ax.set_ylabel("median time per frame (ms)")
    ax.set_xlabel("backend configuration")
    ax.set_title(f"Per-stage time, {j['scene']} {j['width']}x{j['height']} {j['spp']} spp "
                 f"(median of {j['runs']} runs)")
    ax.legend(title="stage", loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    caption(fig, j)
    fig.subplots_adjust(right=0.8)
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
    log_ticks(ax)
    ax.set_ylabel("median frame time (ms, log scale)")
    ax.set_title("Time per test per processor")
    ax2.axhline(1.0, color="k", lw=0.8)
    ax2.set_ylabel(f"speed-up relative to {j['baseline']} (x)")
    ax2.set_title("Speed-up")
    ax.legend()
    fig.suptitle(f"The paper's suite (Figure 7 shape), {j['width']}x{j['height']}, median of {j['runs']} runs")
    caption(fig, j, bottom=0.14)
    fig.subplots_adjust(top=0.86, wspace=0.25)
    return fig


def chart_accuracy(j):
    # Small multiples, one panel per backend configuration on shared axes: with every
    # configuration x accel x method in one panel (12 series on a typical run) markers hide
    # each other. The Pareto front over all of them is drawn on every panel.
    pts = j["points"]
    floor = max(j["reference"]["noise_rmse"], 1e-6)
    configs = list(dict.fromkeys(p["config"] for p in pts))
    series = list(dict.fromkeys((p["accel"], p["method"]) for p in pts))
    style = {k: (f"C{i}", {"watertight": "o", "mt-epsilon": "x"}.get(k[1], "s")) for i, k in enumerate(series)}
    ncol = min(len(configs), 3)
    nrow = (len(configs) + ncol - 1) // ncol
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol + 1.8, 3.8 * nrow + 1.2), sharex=True, sharey=True,
                             squeeze=False)
    front = sorted((p for p in pts if p["pareto"]), key=lambda p: p["median_ms"])
    for n, cfg in enumerate(configs):
        ax = axes[n // ncol][n % ncol]
        ax.plot([p["median_ms"] for p in front], [max(p["rmse"], floor) for p in front], "k--", lw=1,
                label="Pareto front (all)")
        ax.axhline(floor, color="grey", lw=0.8, ls=":", label="reference noise")
        for key in series:
            mine = sorted((p for p in pts if p["config"] == cfg and (p["accel"], p["method"]) == key),
                          key=lambda p: p["spp"])
            if not mine:
                continue
            colour, marker = style[key]
            xs, ys = [p["median_ms"] for p in mine], [max(p["rmse"], floor) for p in mine]
            ax.plot(xs, ys, color=colour, lw=0.6, alpha=0.6)
            ax.scatter(xs, ys, marker=marker, color=colour, s=30, label=f"{key[0]} {key[1]}")
            for p, x, y in zip(mine, xs, ys):
                ax.annotate(str(p["spp"]), (x, y), fontsize=6, xytext=(3, 3), textcoords="offset points")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(cfg, fontsize=10)
        ax.grid(True, which="major", lw=0.3, alpha=0.5)
    for n in range(len(configs), nrow * ncol):
        axes[n // ncol][n % ncol].set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("median frame time (ms, log)")
    for row in axes:
        row[0].set_ylabel("RMSE vs reference (log)")
    handles, labels = {}, []
    for ax in axes.flat:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in handles:
                handles[lab] = h
                labels.append(lab)
    fig.legend([handles[lab] for lab in labels], labels, loc="upper left", bbox_to_anchor=(0.83, 0.88), fontsize=8,
               title="accel, method")
    fig.suptitle(f"Speed against accuracy: {j['scene']} ({j['triangles']} triangles), "
                 f"{j['width']}x{j['height']}; numbers are spp")
    caption(fig, j, bottom=0.1)
    fig.subplots_adjust(right=0.81, top=0.88, wspace=0.08, hspace=0.25)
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
    axes[0].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    caption(fig, j, bottom=0.16)
    fig.subplots_adjust(right=0.84)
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
