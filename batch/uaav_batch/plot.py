"""Figures of a finished study (`uaav-batch plot DIR`), PNG into DIR:

- a grid: for each metric, lines against each varied parameter (one line per
  value of a second parameter, the median over the others), and a heat map
  when two parameters vary;
- Monte Carlo: for each metric, a histogram and the empirical CDF, with the
  failure rate in the title;
- both: the grid figures of the sample medians, and one histogram panel per
  grid point is left out (the table has it all).
"""

from __future__ import annotations

import json
import pathlib

import numpy as np
import pyarrow.parquet as pq

from .execute import META, RESULTS

# (metric column, label, unit, scale to the unit)
METRICS = [
    ("observer.X.relative_error", "observer error X", "%", 100.0),
    ("observer.Y.relative_error", "observer error Y", "%", 100.0),
    ("observer.M.relative_error", "observer error M", "%", 100.0),
    ("tracking.x.max_abs_after", "max |e_x| after 0.5 s", "mm", 1e3),
    ("tracking.z.max_abs_after", "max |e_z| after 0.5 s", "mm", 1e3),
    ("tracking.theta.max_abs_after", "max |e_θ| after 0.5 s", "mrad", 1e3),
    ("max_abs_tau.Z", "max |τ_Z|", "N", 1.0),
    ("nose_out_s", "nose out", "s", 1.0),
    ("fully_out_s", "fully out", "s", 1.0),
]


def plot(folder) -> list:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder = pathlib.Path(folder)
    meta = json.loads((folder / META).read_text())
    table = pq.read_table(folder / RESULTS).to_pydict()
    n = len(table["run"])
    ok = np.array([s == "ok" for s in table["status"]])
    fail_rate = 1.0 - ok.mean() if n else 0.0
    grid, mc = meta.get("grid", []), meta.get("montecarlo", [])
    units = meta.get("units", {})

    def _unit(name: str) -> str:
        """A varied input's unit from its FMU ("" for none and for "1")."""
        unit = units.get(name, "")
        return "" if unit == "1" else unit

    def _label(name: str) -> str:
        return f"{name} [{_unit(name)}]" if _unit(name) else name
    metrics = [m for m in METRICS if m[0] in table]
    files = []

    def column(name):
        return np.array([np.nan if v is None else v for v in table[name]], dtype=float)

    def median(values):
        values = values[np.isfinite(values)]
        return float(np.median(values)) if values.size else np.nan

    # Metrics that no finished run has (e.g. fully out, for a short run) are skipped.
    metrics = [m for m in metrics if np.isfinite(column(m[0])[ok]).any()]

    def save(fig, stem):
        path = folder / f"{stem}.png"
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)
        files.append(path)

    title = f"{meta.get('name', 'study')}: {n} runs, {100 * fail_rate:.1f} % failed"
    if grid:
        for key, label, unit, scale in metrics:
            y = column(key) * scale
            fig, axes = plt.subplots(1, len(grid), figsize=(4.2 * len(grid), 3.4), squeeze=False)
            for ax, p in zip(axes[0], grid):
                x = column(p)
                others = [q for q in grid if q != p]
                series = {None: np.ones(n, bool)} if not others else \
                    {v: column(others[0]) == v for v in np.unique(column(others[0]))}
                for v, mask in series.items():
                    xs = np.unique(x[mask])
                    med = [median(y[mask & ok & (x == xv)]) for xv in xs]
                    ax.plot(xs, med, "o-", label=None if v is None else f"{others[0]} = {v:g} {_unit(others[0])}".rstrip())
                ax.set_xlabel(_label(p))
                ax.set_ylabel(f"{label} [{unit}]")
                ax.grid(alpha=0.3)
                if len(series) > 1:
                    ax.legend(fontsize=7)
            fig.suptitle(title, fontsize=9)
            save(fig, f"grid_{key.replace('.', '_')}")
        if len(grid) >= 2:
            p, q = grid[0], grid[1]
            xs, ys = np.unique(column(p)), np.unique(column(q))
            for key, label, unit, scale in metrics:
                y = column(key) * scale
                img = np.full((len(ys), len(xs)), np.nan)
                for i, yv in enumerate(ys):
                    for j, xv in enumerate(xs):
                        mask = ok & (column(p) == xv) & (column(q) == yv)
                        img[i, j] = median(y[mask])
                fig, ax = plt.subplots(figsize=(5.2, 4.0))
                im = ax.imshow(img, origin="lower", aspect="auto", cmap="viridis")
                ax.set_xticks(range(len(xs)), [f"{v:g}" for v in xs])
                ax.set_yticks(range(len(ys)), [f"{v:g}" for v in ys])
                ax.set_xlabel(_label(p))
                ax.set_ylabel(_label(q))
                for i in range(len(ys)):
                    for j in range(len(xs)):
                        if np.isfinite(img[i, j]):
                            ax.text(j, i, f"{img[i, j]:.3g}", ha="center", va="center", fontsize=7, color="w")
                fig.colorbar(im, ax=ax, label=f"{label} [{unit}]")
                ax.set_title(title, fontsize=9)
                save(fig, f"heatmap_{key.replace('.', '_')}")
    if mc:
        for key, label, unit, scale in metrics:
            y = column(key)[ok] * scale
            y = y[np.isfinite(y)]
            if y.size == 0:
                continue
            fig, (a, b) = plt.subplots(1, 2, figsize=(8.4, 3.4))
            a.hist(y, bins=max(5, min(40, int(np.sqrt(y.size)) * 2)), color="tab:blue", alpha=0.8)
            a.set_xlabel(f"{label} [{unit}]")
            a.set_ylabel("runs")
            ys = np.sort(y)
            b.step(ys, np.arange(1, ys.size + 1) / ys.size, where="post")
            b.set_xlabel(f"{label} [{unit}]")
            b.set_ylabel("empirical CDF")
            for ax in (a, b):
                ax.grid(alpha=0.3)
            fig.suptitle(title, fontsize=9)
            save(fig, f"mc_{key.replace('.', '_')}")
    return files
