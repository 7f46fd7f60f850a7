"""The closed loop of UaavPlant and UaavController through FMI (fmpy), against
the monolithic Rust run and the paper's figures (docs/design.md §7).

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
import masters
from conftest import ROOT, cargo_release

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
        example = cargo_release("--example", "closed_loop") / "examples" / "closed_loop"
        subprocess.run([str(example), "--order", str(order), "--out", f.name], cwd=ROOT, check=True)
        with open(f.name) as fh:
            rows = list(csv.DictReader(fh))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def relative_errors(res):
    return masters.relative_errors(res, T_TRANSIENT)


def test_gauss_seidel_master_reproduces_the_monolithic_run(gs1):
    """The FMI loop against the same loop without FMI (examples/closed_loop.rs),
    both stepping over t_{k+1} - t_k: the same numbers, bit for bit (README),
    for the state, tau, the disturbance, its estimate and the immersion."""
    mono = monolithic(1)
    assert np.array_equal(mono["time"], gs1.time)
    pairs = [(n, gs1.plant) for n in master.STATE + ["immersion"]]
    pairs += [(n, gs1.plant) for n in mono if n.startswith("disturbance.")]
    pairs += [(n, gs1.controller) for n in mono if n.startswith(("tau.", "disturbanceEstimate."))]
    differ = {n: float(np.max(np.abs(mono[n] - side[n]))) for n, side in pairs
              if not np.array_equal(mono[n], side[n])}
    print(f"{len(pairs)} columns compared; differing: {differ}")
    assert len(pairs) == 12 + 1 + 6 + 6 + 4
    assert not differ


def test_phase_timings_match_the_paper(gs1):
    nose, out = masters.phase_times(gs1)
    print(f"nose out at {nose:.3f} s, fully out at {out:.3f} s")
    # README: 0.899 s and 1.801 s, grid points of the 1 ms step.
    assert abs(nose - 0.899) < 5e-4
    assert abs(out - 1.801) < 5e-4
    phase = gs1.plant["immersion"]
    assert phase[0] == 1.0 and phase[-1] == 0.0


# README's max |e| after 0.5 s, order 1 / order 2: e_x 0.40 / 0.33 mm,
# e_z 2.9 / 2.8 mm, e_theta 1.8e-4 rad; Jacobi 0.41 / 0.33 mm, 2.86 / 2.81 mm,
# 1.9e-4 rad. Bounds: about twice each; e_y (docs/controller.md: 8.6e-5 m,
# order 2 8.8e-6 m) and roll and yaw (3.3e-5 rad) likewise.
TRACKING = {
    "gs1": {"x": 0.8e-3, "y": 1.8e-4, "z": 5.8e-3, "theta": 3.7e-4},
    "gs2": {"x": 0.66e-3, "y": 1.8e-5, "z": 5.7e-3, "theta": 3.7e-4},
    "jacobi": {"x": 0.82e-3, "y": 1.9e-4, "z": 5.8e-3, "theta": 3.8e-4},
}


@pytest.mark.parametrize("name", ["gs1", "gs2", "jacobi"])
def test_tracking_after_half_a_second(name, request):
    res = request.getfixturevalue(name)
    after = res.time >= 0.5
    e = {c: float(np.max(np.abs(res.plant["eta." + c] - res.controller["reference." + c])[after]))
         for c in ("x", "y", "z", "theta")}
    print(name, "max |e| after 0.5 s:", {c: f"{v:.2e}" for c, v in e.items()})
    for c, bound in TRACKING[name].items():
        assert e[c] < bound, (c, e[c], bound)
    # Roll and yaw stay in the longitudinal plane.
    worst = max(np.max(np.abs(res.plant["eta.phi"])), np.max(np.abs(res.plant["eta.psi"])))
    print(name, f"max |phi|, |psi| {worst:.1e} rad")
    assert worst < 7e-5


def test_observer_errors_per_channel(gs1, gs2):
    r1, r2 = relative_errors(gs1), relative_errors(gs2)
    print("relative observer error (t >= 0.05 s):")
    for c in CHANNELS:
        print(f"  {c}: order 1 {100 * r1[c]:.2f} %, order 2 {100 * r2[c]:.2f} %")
    # The paper's first-order NDO sits at its lag (README 11.4, 11.6, 6.1 %),
    # order 2 below 3 % (README 1.7, 1.4, 1.1 %) and at least 5x better.
    for c, bound in {"X": 0.15, "Y": 0.17, "M": 0.10}.items():
        assert 0.03 < r1[c] < bound, (c, r1[c])
        assert r2[c] < 0.03, (c, r2[c])
        assert r2[c] < r1[c] / 5, (c, r1[c], r2[c])


def test_control_peaks_are_the_readme_values(gs1, gs2):
    """README: max |tau| X, Y, Z, M = 667 N, 3.1 N, 1280 N, 212 N.m with order 1,
    667 N, 3.0 N, 1280 N, 212 N.m with order 2; asserted within twice each,
    and X, Z, M of the two orders equal within 0.1 % (measured 0.01 %)."""
    names = ["tau.X", "tau.Y", "tau.Z", "tau.M"]
    peak = {o: np.array([np.max(np.abs(r.controller[n])) for n in names]) for o, r in ((1, gs1), (2, gs2))}
    print("max |tau|:", dict(zip(names, np.round(peak[1], 1))), "order 2:", dict(zip(names, np.round(peak[2], 1))))
    assert np.all(np.isfinite(peak[1]))
    assert np.all(peak[1] < 2 * np.array([667.0, 3.1, 1280.0, 212.0]))
    assert np.all(peak[2] < 2 * np.array([667.0, 3.0, 1280.0, 212.0]))
    same = [0, 2, 3]
    assert np.all(np.abs(peak[2] - peak[1])[same] <= 1e-3 * peak[1][same])
