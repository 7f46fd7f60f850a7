"""UaavPortPlant (tests/thirdparty/uaav_port.py), the pythonfmu plant of `uaav bench`, computes
UaavPlant's trajectory: both FMUs under fmpy, the same constant tau from the default initial
state, 1 ms steps over 1.6 s (the default scenario: fully submerged, crossing the surface
from 0.6 s, fully in air from about 1.1 s, re-entry from about 1.4 s, so the partial-immersion
closed forms, exit and the entry momentum are all exercised).

Tolerance. Both integrate with the same Dormand-Prince 5(4) (rtol 1e-6, atol 1e-8,
maxStep 5 ms), so with the same equations they take the same internal steps and differ by
round-off only (about 1e-11 measured). The bound below is the integrator's own tolerance,
1e-6 relative with a floor of 1 in state units: what two correct implementations may differ
by even if a round-off difference flipped one step-size decision (each accepted step's local
error is below atol + rtol |x|). A wrong term moves the trajectory far more (dropping the
entry momentum, or the slices' ds^2/12 in the pitch added mass, moves the state by > 1e-4).

Isolation. A pythonfmu FMU runs its Python model in the interpreter of the process that loads
it; freeing it inside pytest's own interpreter crashed a later garbage collection (a
segmentation fault after the other test files had run). Every use of the port therefore runs in
a child Python process (this file run as a script), which reports back and ends with
os._exit, before any teardown of the model's objects.
"""

import json
import os
import subprocess
import sys

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from conftest import target_dir

PORT = target_dir() / "thirdparty" / "UaavPortPlant.fmu"
STATE = ["eta.x", "eta.y", "eta.z", "eta.phi", "eta.theta", "eta.psi",
         "nu.u", "nu.v", "nu.w", "nu.p", "nu.q", "nu.r"]
LOADS = "XYZKMN"
TAU = [200.0, 0.0, 30.0, 0.0, -100.0, 0.0]
STEP, STEPS = 1e-3, 1600
RTOL = 1e-6


def port_fmu():
    if not PORT.exists():
        pytest.fail(f"{PORT} is missing: run `.venv/bin/python tests/thirdparty/build.py` (tests/run does)")
    return PORT


class Slave:
    """One FMU instance under fmpy, its variables by name."""

    def __init__(self, path, name, log=None):
        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.dir = extract(str(path))
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate(loggingOn=True)

    def real(self, names):
        return np.array(self.fmu.getReal([self.vr[n] for n in names]))

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


OUTPUTS = STATE + ["height", "immersion"] + [f"disturbance.{c}" for c in LOADS] \
    + [f"appliedTau.{c}" for c in LOADS] + ["waveElevation"]


def trajectory(path, name):
    """Outputs at t = 0, 1 ms, ..., STEPS ms under the constant TAU (rows), and the phases."""
    s = Slave(path, name)
    f = s.fmu
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    f.exitInitializationMode()
    f.setReal([s.vr[f"tau.{c}"] for c in LOADS], TAU)
    rows, phases = [s.real(OUTPUTS)], [f.getInteger([s.vr["phase"]])[0]]
    for k in range(STEPS):
        f.doStep(k * STEP, STEP)
        rows.append(s.real(OUTPUTS))
        phases.append(f.getInteger([s.vr["phase"]])[0])
    s.close()
    return np.array(rows), np.array(phases)


def child(*args):
    """Runs this file as a script with `args` in a fresh Python process; returns its report
    (the JSON of its last line of output) and everything it printed."""
    p = subprocess.run([sys.executable, __file__, *map(str, args)], capture_output=True, text=True,
                       timeout=300)
    lines = p.stdout.strip().splitlines()
    assert p.returncode == 0 and lines, f"child {args} failed ({p.returncode}):\n{p.stdout}\n{p.stderr}"
    return json.loads(lines[-1]), p.stdout


@pytest.fixture(scope="module")
def runs(plant_fmu, tmp_path_factory):
    out = tmp_path_factory.mktemp("port") / "port.npz"
    child("trajectory", port_fmu(), out)
    with np.load(out) as port:
        return trajectory(plant_fmu, "rust"), (port["rows"], port["phases"])


def test_the_port_has_uaav_plants_interface(plant_fmu):
    rust = read_model_description(str(plant_fmu))
    port = read_model_description(str(port_fmu()))
    ours = {v.name: v for v in port.modelVariables}
    for v in rust.modelVariables:
        if v.name == "time":
            continue
        assert v.name in ours, v.name
        w = ours[v.name]
        assert (w.causality, w.type, w.unit) == (v.causality, v.type, v.unit), v.name
        if v.causality == "parameter":
            assert w.variability == v.variability, v.name
            assert float(w.start in ("true", "1") if w.type == "Boolean" else w.start) \
                == float(v.start in ("true", "1") if v.type == "Boolean" else v.start), v.name


def test_the_window_crosses_the_surface_both_ways(runs):
    (rust, phase), _ = runs
    lam = rust[:, OUTPUTS.index("immersion")]
    assert lam[0] == 1.0 and phase[0] == 1
    assert (lam == 0.0).any(), "never fully in air"
    first_air = np.argmax(lam == 0.0)
    assert ((lam[:first_air] > 0.0) & (lam[:first_air] < 1.0)).sum() > 100, "no exit"
    assert ((lam[first_air:] > 0.0) & (lam[first_air:] < 1.0)).sum() > 100, "no re-entry"
    assert set(phase) == {1, 2, 3}


def test_the_port_computes_uaav_plants_trajectory(runs):
    (rust, rust_phase), (port, port_phase) = runs
    n = len(STATE)
    dev = np.abs(port[:, :n] - rust[:, :n])
    bound = RTOL * (1.0 + np.abs(rust[:, :n]))
    worst = np.unravel_index(np.argmax(dev / bound), dev.shape)
    print(f"max |port - UaavPlant| over {STEPS} steps: {dev.max():.3e} "
          f"({STATE[np.argmax(dev.max(axis=0))]}); worst against the bound: {STATE[worst[1]]} "
          f"at t = {worst[0] * STEP:.3f} s, {dev[worst]:.3e} of {bound[worst]:.3e}")
    assert (dev <= bound).all(), (STATE[worst[1]], worst[0] * STEP, dev[worst])
    i = OUTPUTS.index
    assert np.allclose(port[:, i("height")], -port[:, i("eta.z")], rtol=0, atol=0)
    lam_dev = np.abs(port[:, i("immersion")] - rust[:, i("immersion")])
    print(f"max immersion deviation {lam_dev.max():.3e}")
    assert lam_dev.max() <= RTOL, lam_dev.max()
    # The phase follows the immersion (1 at exactly 1, 3 at exactly 0).
    assert (port_phase == rust_phase).all()
    # eq 30 is a function of time: the same at every communication point.
    d = slice(i("disturbance.X"), i("disturbance.N") + 1)
    assert np.allclose(port[:, d], rust[:, d], rtol=1e-12, atol=1e-12)
    # appliedTau: 0 before the first step, then the tau held.
    a = slice(i("appliedTau.X"), i("appliedTau.N") + 1)
    assert (port[0, a] == 0).all() and (port[1:, a] == TAU).all() and (rust[1:, a] == TAU).all()
    assert (port[:, i("waveElevation")] == 0).all()


def refused_at_initialization(switch):
    """Child: the port with `switch` on fails fmi2ExitInitializationMode."""
    s = Slave(port_fmu(), "refused")
    f = s.fmu
    f.setBoolean([s.vr[switch]], [True])
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    try:
        f.exitInitializationMode()
        return {"refused": False}
    except Exception as e:  # fmpy raises on fmi2Error
        return {"refused": True, "error": str(e)}


def refused_after_wind_on():
    """Child: wind switched on after initialization fails the next fmi2DoStep."""
    s = Slave(port_fmu(), "wind later")
    f = s.fmu
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    f.exitInitializationMode()
    f.doStep(0.0, STEP)
    f.setBoolean([s.vr["wind.enabled"]], [True])
    try:
        f.doStep(STEP, STEP)
        return {"refused": False}
    except Exception as e:
        return {"refused": True, "error": str(e)}


@pytest.mark.parametrize("switch", ["waves.enabled", "wind.enabled"])
def test_a_feature_the_port_lacks_is_refused_at_initialization(switch):
    report, out = child("refuse", switch)
    assert report["refused"], out
    assert f"invalid parameter {switch}" in out and "not implemented by this port" in out, out


def test_wind_switched_on_after_initialization_fails_the_next_step():
    report, out = child("wind-later")
    assert report["refused"], out
    assert "wind.enabled" in out and "not implemented by this port" in out, out


def main(argv):
    """The child process: one use of the port, its report as JSON on the last line."""
    kind = argv[0]
    if kind == "trajectory":
        rows, phases = trajectory(argv[1], "port")
        np.savez(argv[2], rows=rows, phases=phases)
        report = {"rows": len(rows)}
    elif kind == "refuse":
        report = refused_at_initialization(argv[1])
    elif kind == "wind-later":
        report = refused_after_wind_on()
    else:
        raise SystemExit(f"unknown child task {kind}")
    print(json.dumps(report), flush=True)
    sys.stderr.flush()
    # No teardown of the model's Python objects (module doc).
    os._exit(0)


if __name__ == "__main__":
    main(sys.argv[1:])
