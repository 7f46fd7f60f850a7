"""Plots of the work–precision study (docs/PERFORMANCE.md, "Work–precision and scaling").

Reads the JSON written by `cargo run --release --example work_precision -- FILE.json` and
writes three SVG figures (log–log, the default marked, the efficient frontier drawn):

- work_precision_integrator.svg: trajectory error against RHS evaluations per simulated
  second (top) and measured µs per simulated second (bottom), calm water and waves + wind:
  the rtol, atol and maxStep sweeps at the default 1 ms communication step, and the rtol
  sweep at 20 ms steps without a maxStep bound with the maxStep sweep at 20 ms;
- work_precision_resolution.svg: trajectory error against the relative cost of one RHS
  evaluation (`Plant::evaluation_cost`) over hull slices and wing strips, calm and waves +
  wind; the wave load's error against the same cost; the trajectory error against the
  measured µs per evaluation;
- work_precision_step.svg: RHS evaluations and measured µs per simulated second, and the
  error, against the communication step, one line per maxStep.

The frontier of a set of (cost, error) points: the points that no other point beats in both.

    .venv/bin/python tools/plot_work_precision.py docs/data/work_precision.json docs/img
"""

from __future__ import annotations

import argparse
import json
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

plt.rcParams.update({
    "svg.fonttype": "none",  # text as text: small files
    "svg.hashsalt": "uaav-work-precision",  # stable ids: a rerun on the same data is the same file
    "font.family": "sans-serif",
    "font.sans-serif": ["DejaVu Sans"],  # one name in each SVG text style, not a list of 12
    "font.size": 8,
    "axes.titlesize": 9,
    "legend.fontsize": 6.5,
    "lines.markersize": 4,
})

TITLES = {"calm": "calm water", "waves_wind": "waves + wind"}
STRIP_COLORS = ["#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02"]
MAX_STEP_COLORS = {1e-3: "#1b9e77", 2e-3: "#d95f02", 5e-3: "#7570b3", 1e-2: "#e7298a", 1.0: "#666666"}


FORMAT = "svg"


def save(fig, out, stem):
    """Write `fig` as out/stem.FORMAT without a creation date (reproducible files)."""
    meta = {"Date": None} if FORMAT == "svg" else {"Software": None}
    fig.savefig(out / f"{stem}.{FORMAT}", metadata=meta, dpi=110)


def frontier(points):
    """The (cost, error) pairs of `points` that no other point beats in both, by cost."""
    out, best = [], float("inf")
    for c, e in sorted(points):
        if e < best:
            out.append((c, e))
            best = e
    return out


def draw_frontier(ax, points, label="frontier", color="0.45"):
    f = frontier([p for p in points if p[1] > 0])
    if f:
        xs, ys = zip(*f)
        ax.step(xs, ys, where="post", color=color, lw=0.9, ls="--", label=label, zorder=1)


def mark_default(ax, x, y, label="default"):
    ax.plot([x], [y], marker="*", ms=12, color="gold", mec="black", mew=0.7, ls="none",
            label=label, zorder=5)


def log_axes(ax, xlabel, ylabel=None):
    """Log–log axes with a light grid, minor ticks on x unlabelled and none on y (each tick
    is an SVG group of its own: fewer ticks, smaller files)."""
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.yaxis.set_minor_locator(matplotlib.ticker.NullLocator())
    lo, hi = ax.get_xlim()
    if hi > 30 * lo:  # two major ticks or more: the minor ones add little
        ax.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
    ax.grid(True, which="major", lw=0.3, alpha=0.5)
    ax.set_xlabel(xlabel)
    if ylabel:
        ax.set_ylabel(ylabel)


def short(v):
    return f"{v:.0e}".replace("e-0", "e-")


ERROR_LABEL = "max. displacement error of the vehicle, m"


def integrator_figure(doc, out):
    fig, axes = plt.subplots(3, 2, figsize=(8.6, 9.6))
    for col, sc in enumerate(doc["scenarios"]):
        pts = sc["integrator"]
        title = TITLES.get(sc["name"], sc["name"])
        steps = [p for p in sc["step_size"] if abs(p["h"] - 2e-2) < 1e-12]
        default = next(p for p in pts if p["default"])
        d20 = next(p for p in steps if p["max_step"] == doc["defaults"]["maxStep"])
        for row in range(3):
            ax = axes[row][col]
            at_1ms = row == 0
            measured = row == 2

            def cost(p):
                if at_1ms:
                    return p["evaluations_per_step"]
                return (p["us_per_step"] if measured else p["evaluations_per_step"]) / p["h"]

            def step_cost(p):
                return p["us_per_second"] if measured else p["evaluations_per_second"]

            def sweep(name, annotate=None, **kw):
                sel = [p for p in pts if p["sweep"] == name]
                xs = [cost(p) for p in sel]
                ys = [p["errors"]["max_body_m"] for p in sel]
                ax.plot(xs, ys, **kw)
                if annotate is not None:
                    for p, x, y in zip(sel, xs, ys):
                        ax.annotate(short(p[annotate]), (x, y), fontsize=5.5, xytext=(3, -1),
                                    textcoords="offset points", color=kw.get("color"))
                return list(zip(xs, ys))

            ann = not measured
            one = sweep("rtol", "rtol" if ann else None, marker="o", color="#1f77b4", lw=0.9,
                        label="1 ms steps: rtol (atol = rtol/100)")
            one += sweep("atol", "atol" if at_1ms else None, marker="s", mfc="none",
                         color="#2ca02c", ls="none", label="1 ms steps: atol (rtol 1e-6)")
            one += sweep("max_step", marker="x", color="#d62728", ls="none", ms=6,
                         label="1 ms steps: maxStep 1e-3..1 (rtol 1e-6; all alike)")
            mark_default(ax, cost(default), default["errors"]["max_body_m"],
                         "default numerics, 1 ms steps")
            draw_frontier(ax, one, "frontier at 1 ms steps")
            if not at_1ms:
                free = sweep("rtol_free", "rtol" if ann else None, marker="^", color="#9467bd",
                             lw=0.9, label="20 ms steps, no maxStep: rtol (atol = rtol/100)")
                sx = [step_cost(p) for p in steps]
                sy = [p["errors"]["max_body_m"] for p in steps]
                ax.plot(sx, sy, marker="D", mfc="none", color="#8c564b", ls="none",
                        label="20 ms steps: maxStep 1e-3..1 (rtol 1e-6)")
                for p, x, y in zip(steps, sx, sy):
                    if ann:
                        ax.annotate(f"{p['max_step']:g}", (x, y), fontsize=5.5, xytext=(3, 2),
                                    textcoords="offset points", color="#8c564b")
                draw_frontier(ax, free + list(zip(sx, sy)), "frontier at 20 ms steps", "0.7")
                ax.plot([step_cost(d20)], [d20["errors"]["max_body_m"]], marker="*", ms=11,
                        mfc="none", mec="black", ls="none", label="default numerics, 20 ms steps",
                        zorder=5)
            if at_1ms:
                log_axes(ax, "RHS evaluations per 1 ms communication step", ERROR_LABEL)
                ax.set_xscale("linear")
                ax.set_title(f"{title}: the sweeps at the default 1 ms step")
            elif measured:
                log_axes(ax, "µs per simulated second (measured)", ERROR_LABEL)
                ax.set_title(f"{title}: measured time")
            else:
                log_axes(ax, "RHS evaluations per simulated second", ERROR_LABEL)
                ax.set_title(f"{title}: 1 ms and 20 ms steps")
    handles, labels = axes[1][0].get_legend_handles_labels()
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    fig.legend(handles, labels, loc="lower center", ncol=3, framealpha=0.9)
    save(fig, out, "work_precision_integrator")
    plt.close(fig)


def resolution_figure(doc, out):
    fig, axes = plt.subplots(2, 2, figsize=(8.6, 6.6))
    scs = {sc["name"]: sc for sc in doc["scenarios"]}
    panels = [
        (axes[0][0], "calm", "cost", "trajectory"),
        (axes[0][1], "waves_wind", "cost", "trajectory"),
        (axes[1][0], "waves_wind", "cost", "wave_load"),
        (axes[1][1], "waves_wind", "us", "trajectory"),
    ]
    for ax, name, xkind, ykind in panels:
        pts = scs[name]["resolution"]
        strips = sorted({p["wing_strips"] for p in pts})

        def x(p):
            return p["evaluation_cost"] if xkind == "cost" else p["us_per_evaluation"]

        def y(p):
            if ykind == "trajectory":
                return p["trajectory"]["max_body_m"]
            return max(p["loads"]["wave_force_rel"], p["loads"]["wave_moment_rel"])

        for i, w in enumerate(strips):
            sel = sorted((p for p in pts if p["wing_strips"] == w and y(p) > 0),
                         key=lambda p: p["hull_slices"])
            ax.plot([x(p) for p in sel], [y(p) for p in sel], marker="o", lw=0.8, ms=3,
                    color=STRIP_COLORS[i % len(STRIP_COLORS)], label=f"{w} strips/wing",
                    ls="-" if xkind == "cost" else "none")
        for p in pts:
            if p["wing_strips"] == strips[-1] and y(p) > 0 and xkind == "cost":
                ax.annotate(str(p["hull_slices"]), (x(p), y(p)), fontsize=5.5, xytext=(2, 2),
                            textcoords="offset points", color="0.3")
        draw_frontier(ax, [(x(p), y(p)) for p in pts])
        d = next(p for p in pts if p["default"])
        mark_default(ax, x(d), y(d), "default (40 slices, 6 strips)")
        log_axes(ax, "Plant::evaluation_cost (relative cost of one RHS evaluation)"
                 if xkind == "cost" else "µs per RHS evaluation (measured)",
                 ERROR_LABEL if ykind == "trajectory"
                 else "wave load: max. relative error (force, moment)")
        what = "trajectory" if ykind == "trajectory" else "wave load"
        ax.set_title(f"{TITLES[name]}: {what} vs {'cost model' if xkind == 'cost' else 'measured time'}"
                     " (labels: hull slices)" * (xkind == "cost" and ykind == "trajectory"))
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    fig.legend(handles, labels, loc="lower center", ncol=8, framealpha=0.9)
    save(fig, out, "work_precision_resolution")
    plt.close(fig)


def step_figure(doc, out):
    from matplotlib.lines import Line2D

    fig, axes = plt.subplots(1, 3, figsize=(10.5, 3.9))
    for sc in doc["scenarios"]:
        ls = "-" if sc["name"] == "calm" else "--"
        pts = sc["step_size"]
        for ms in sorted({p["max_step"] for p in pts}):
            sel = sorted((p for p in pts if p["max_step"] == ms), key=lambda p: p["h"])
            hs = [1e3 * p["h"] for p in sel]
            c = MAX_STEP_COLORS.get(ms, "black")
            for ax, ys in zip(axes, [[p["evaluations_per_second"] for p in sel],
                                     [p["us_per_second"] for p in sel],
                                     [p["errors"]["max_body_m"] for p in sel]]):
                ax.plot(hs, ys, ls=ls, marker="o", ms=2.5, lw=0.9, color=c)
        d = next(p for p in pts if p["default"])
        for ax, v in zip(axes, [d["evaluations_per_second"], d["us_per_second"],
                                d["errors"]["max_body_m"]]):
            mark_default(ax, 1e3 * d["h"], v)
    for ax, yl in zip(axes, ["RHS evaluations per simulated second",
                             "µs per simulated second (measured)", ERROR_LABEL]):
        log_axes(ax, "communication step, ms", yl)
    axes[0].set_title("cost model (deterministic)")
    axes[1].set_title("measured time")
    axes[2].set_title("error (compared every 20 ms)")
    handles = [Line2D([], [], color=c, lw=1.2, label=f"maxStep {ms:g} s")
               for ms, c in MAX_STEP_COLORS.items()]
    handles += [Line2D([], [], color="black", ls="-", lw=0.9, label="calm water"),
                Line2D([], [], color="black", ls="--", lw=0.9, label="waves + wind"),
                Line2D([], [], marker="*", ms=10, color="gold", mec="black", ls="none",
                       label="default (1 ms, maxStep 5e-3)")]
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    fig.legend(handles=handles, loc="lower center", ncol=8, framealpha=0.9)
    save(fig, out, "work_precision_step")
    plt.close(fig)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("data", type=pathlib.Path, help="JSON of examples/work_precision")
    ap.add_argument("out", type=pathlib.Path, help="directory of the SVG figures")
    ap.add_argument("--format", choices=["svg", "png"], default="svg")
    args = ap.parse_args()
    global FORMAT
    FORMAT = args.format
    doc = json.loads(args.data.read_text())
    args.out.mkdir(parents=True, exist_ok=True)
    integrator_figure(doc, args.out)
    resolution_figure(doc, args.out)
    step_figure(doc, args.out)
    for f in sorted(args.out.glob(f"work_precision_*.{FORMAT}")):
        print(f"{f}: {f.stat().st_size // 1024} KB")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
