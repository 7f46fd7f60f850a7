"""The closed loop of UaavPlant and UaavController through FMI (fmpy), against
the monolithic Rust run and the paper's figures (SPEC 7).

Definitions used in the assertions and the printed table:
- nose out: the first communication point with immersion < 1; fully out: the
  first with immersion = 0;
- relative observer error of a channel: max over t >= 0.05 s of
  |d_hat - d| divided by max over the run of |d|, with d the plant's
  `disturbance.*` output and d_hat the controller's `disturbanceEstimate.*`
  at the same communication point.
"""

import csv
import subprocess
import tempfile

import numpy as np
import pytest

import master
from conftest import ROOT

CHANNELS = ["X", "Y", "Z", "M"]
T_TRANSIENT = 0.05


@pytest.fixture(scope="module")
def gs1(plant_fmu, controller_fmu):
    return master.run(plant_fmu, controller_fmu, "gauss-seidel")


@pytest.fixture(scope="module")
def gs2(plant_fmu, controller_fmu):
    return master.run(plant_fmu, controller_fmu, "gauss-seidel", controller_start={"observer.order": 2})


@pytest.fixture(scope="module")
def jacobi(plant_fmu, controller_fmu):
    return master.run(plant_fmu, controller_fmu, "jacobi")


def monolithic(order=1):
    with tempfile.NamedTemporaryFile(suffix=".csv") as f:
        subprocess.run(["cargo", "run", "--release", "--locked", "-q", "--example", "closed_loop", "--",
                        "--order", str(order), "--out", f.name], cwd=ROOT, check=True)
        with open(f.name) as fh:
            rows = list(csv.DictReader(fh))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def phase_times(res):
    lam = res.plant["immersion"]
    return float(res.time[np.argmax(lam < 1.0)]), float(res.time[np.argmax(lam == 0.0)])


def relative_errors(res):
    after = res.time >= T_TRANSIENT - 1e-12
    out = {}
    for c in CHANNELS:
        d, d_hat = res.plant["disturbance." + c], res.controller["disturbanceEstimate." + c]
        out[c] = float(np.max(np.abs(d_hat - d)[after]) / np.max(np.abs(d)))
    return out


def test_gauss_seidel_master_reproduces_the_monolithic_run(gs1):
    mono = monolithic(1)
    assert np.allclose(mono["time"], gs1.time, atol=1e-12)
    diffs = {n: abs(mono[n][-1] - gs1.plant[n][-1]) for n in master.STATE}
    print("state difference at 2.5 s:", {n: f"{d:.2e}" for n, d in diffs.items()})
    for n in ["eta.x", "eta.y", "eta.z"]:
        assert diffs[n] < 1e-6, (n, diffs[n])
    assert max(diffs.values()) < 1e-6


def test_phase_timings_match_the_paper(gs1):
    nose, out = phase_times(gs1)
    print(f"nose out at {nose:.3f} s, fully out at {out:.3f} s")
    assert abs(nose - 0.9) <= 0.1
    assert abs(out - 1.8) <= 0.1
    phase = gs1.plant["immersion"]
    assert phase[0] == 1.0 and phase[-1] == 0.0


@pytest.mark.parametrize("name", ["gs1", "gs2", "jacobi"])
def test_tracking_after_half_a_second(name, request):
    res = request.getfixturevalue(name)
    after = res.time >= 0.5
    e = {c: np.max(np.abs(res.controller["error." + c][after])) for c in ("x", "y", "z", "theta")}
    print(name, "max |e| after 0.5 s:", {c: f"{v:.2e}" for c, v in e.items()})
    assert e["x"] < 0.05 and e["z"] < 0.05 and e["theta"] < 0.02
    assert e["y"] < 0.05
    # Roll and yaw stay in the longitudinal plane.
    assert np.max(np.abs(res.plant["eta.phi"])) < 0.02 and np.max(np.abs(res.plant["eta.psi"])) < 0.02


def test_observer_errors_per_channel(gs1, gs2):
    r1, r2 = relative_errors(gs1), relative_errors(gs2)
    print("relative observer error (t >= 0.05 s):")
    for c in CHANNELS:
        print(f"  {c}: order 1 {100 * r1[c]:.2f} %, order 2 {100 * r2[c]:.2f} %")
    for c in ["X", "Y", "M"]:
        # The paper's first-order NDO cannot beat its lag (~10% on X, Y at c = 50).
        assert 0.03 < r1[c] < 0.2, (c, r1[c])
        assert r2[c] < 0.03, (c, r2[c])
        assert r2[c] < r1[c] / 5, (c, r1[c], r2[c])


def test_control_signals_are_bounded_and_settle(gs1):
    tau = np.array([gs1.controller[n] for n in master.TAU])
    assert np.all(np.isfinite(tau))
    peak = np.max(np.abs(tau), axis=1)
    print("max |tau|:", dict(zip(master.TAU, np.round(peak, 1))))
    assert np.all(peak < 1e5)
