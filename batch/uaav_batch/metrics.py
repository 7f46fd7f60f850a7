"""The metrics of `uaav paper`'s summary.json, on one run's recorded
columns, with exactly its definitions (README "Definitions",
src/report/metrics.rs), flattened to the names of summary.json
(`observer.X.relative_error`, `tracking.z.max_abs_after`, ...), plus
`final_height`:

- nose out / fully out: the first t_k with immersion < 1 / <= 0;
- observer, per channel c of X, Y, Z, M, with d = plant `disturbance.c`,
  d̂ = controller `disturbanceEstimate.c`, e = |d̂ − d|, D = max |d|:
  `peak_abs_disturbance` D, `max_abs_error_after_skip` max e over t >= 0.05 s,
  `relative_error` that over D, `settle_time_s` the t after the last sample
  with e >= 0.03 D (t_0 if none; none if it is the last sample or D = 0);
- tracking, per axis x, y, z, theta: e = plant eta − controller reference
  (θ wrapped to (−π, π]); `rms`, `max_abs` over the run, `rms_after`,
  `max_abs_after` over t >= 0.5 s;
- `max_abs_tau.c` for each controller tau.c.

A NaN anywhere in a column makes its statistic NaN; a metric whose columns a
component does not have (a third-party plant without `disturbance.*`) is
missing (None).
"""

from __future__ import annotations

import math

import numpy as np

OBSERVER_SKIP_S = 0.05
OBSERVER_BAND = 0.03
TRACKING_AFTER_S = 0.5
CHANNELS = ("X", "Y", "Z", "M")
AXES = ("x", "y", "z", "theta")
TAU = ("X", "Y", "Z", "K", "M", "N")
TAU_ = 2.0 * math.pi


def max_abs(values: np.ndarray) -> float:
    """max |v|; NaN if any value is NaN; 0 for no value."""
    if values.size == 0:
        return 0.0
    if np.isnan(values).any():
        return math.nan
    return float(np.max(np.abs(values)))


def rms(values: np.ndarray):
    """Root mean square; None for no value."""
    if values.size == 0:
        return None
    return float(math.sqrt(float(np.dot(values, values)) / values.size))


def wrap(a: np.ndarray) -> np.ndarray:
    """Angles to (−π, π] as Rust's rem_euclid does (fmod, then + 2π if negative)."""
    w = np.fmod(a, TAU_)
    w = np.where(w < 0.0, w + TAU_, w)
    return np.where(w > math.pi, w - TAU_, w)


def first_time(time: np.ndarray, mask: np.ndarray):
    idx = np.flatnonzero(mask)
    return float(time[idx[0]]) if idx.size else None


def observer(time, d, d_hat) -> dict:
    peak = max_abs(d)
    err = np.abs(d_hat - d)
    late = err[time >= OBSERVER_SKIP_S]
    after = max_abs(late) if late.size else None
    if after is None:
        relative = None
    elif peak > 0.0:
        relative = after / peak
    elif math.isnan(peak):
        relative = math.nan
    else:
        relative = None
    settle = None
    if peak > 0.0:
        bad = np.flatnonzero((err >= OBSERVER_BAND * peak) | np.isnan(err))
        if bad.size == 0:
            settle = float(time[0])
        elif bad[-1] + 1 < time.size:
            settle = float(time[bad[-1] + 1])
    return {"peak_abs_disturbance": peak, "max_abs_error_after_skip": after,
            "relative_error": relative, "settle_time_s": settle}


def tracking(time, e) -> dict:
    late = e[time >= TRACKING_AFTER_S]
    r = rms(e)
    return {"rms": math.nan if r is None else r, "max_abs": max_abs(e), "rms_after": rms(late),
            "max_abs_after": max_abs(late) if late.size else None}


def summarize(time: np.ndarray, columns: dict) -> dict:
    """The flattened metrics of one run (module doc)."""
    col = columns.get
    out = {"samples": int(time.size), "start_time_s": float(time[0]), "stop_time_s": float(time[-1])}
    lam = col("plant.immersion")
    out["nose_out_s"] = first_time(time, lam < 1.0) if lam is not None else None
    out["fully_out_s"] = first_time(time, lam <= 0.0) if lam is not None else None
    for c in CHANNELS:
        d, d_hat = col(f"plant.disturbance.{c}"), col(f"controller.disturbanceEstimate.{c}")
        if d is None or d_hat is None:
            continue
        for key, value in observer(time, d, d_hat).items():
            out[f"observer.{c}.{key}"] = value
    for a in AXES:
        eta, ref = col(f"plant.eta.{a}"), col(f"controller.reference.{a}")
        if eta is None or ref is None:
            continue
        e = wrap(eta - ref) if a == "theta" else eta - ref
        for key, value in tracking(time, e).items():
            out[f"tracking.{a}.{key}"] = value
    for c in TAU:
        tau = col(f"controller.tau.{c}")
        if tau is not None:
            out[f"max_abs_tau.{c}"] = max_abs(tau)
    height = col("plant.height")
    if height is None and col("plant.eta.z") is not None:
        height = -col("plant.eta.z")
    out["final_height"] = float(height[-1]) if height is not None else None
    return out


def flatten(summary: dict, prefix: str = "") -> dict:
    """summary.json's nested objects as `a.b.c` keys (numbers and nulls only)."""
    out = {}
    for key, value in summary.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten(value, name + "."))
        elif value is None or isinstance(value, (int, float)) and not isinstance(value, bool):
            out[name] = value
    return out
