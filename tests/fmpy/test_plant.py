"""UaavPlant through fmpy: the FMU as an FMI tool sees it."""

import hashlib
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from conftest import FMU_DIR, ROOT, cargo_release, target_dir
from master import STATE, TAU
DIST = ["disturbance." + c for c in "XYZKMN"]
UNITS = {"eta.x": "m", "eta.z": "m", "eta.theta": "rad", "nu.u": "m/s", "nu.q": "rad/s",
         "tau.X": "N", "tau.M": "N.m", "disturbance.X": "N", "disturbance.M": "N.m", "height": "m"}


def test_interface_contract(plant_fmu):
    md = read_model_description(str(plant_fmu))
    assert md.fmiVersion == "2.0"
    assert md.coSimulation.modelIdentifier == "UaavPlant"
    cs = md.coSimulation
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    de = md.defaultExperiment
    assert (float(de.startTime), float(de.stopTime), float(de.stepSize)) == (0.0, 2.5, 1e-3)
    by_name = {v.name: v for v in md.modelVariables}
    assert md.modelVariables[0].name == "time"
    for name in STATE + DIST + ["height", "immersion", "waveElevation", "phase"]:
        assert by_name[name].causality == "output", name
    assert by_name["phase"].type == "Integer"
    for name in TAU:
        assert by_name[name].causality == "input", name
        assert by_name[name].type == "Real"
    for name, unit in UNITS.items():
        assert by_name[name].unit == unit, name
    for v in md.modelVariables:
        if v.causality == "parameter":
            assert v.description, f"{v.name} has no description"
            if v.type == "Real":
                assert v.unit, f"{v.name} has no unit"
    # The plant's outputs are states: no direct feedthrough from tau.
    for out in md.outputs:
        assert out.dependencies == [], out.variable.name


def _sim(plant_fmu, stop, inputs=None, start_values=None, interval=1e-3):
    return simulate_fmu(str(plant_fmu), stop_time=stop, output_interval=interval,
                        input=inputs, start_values=start_values or {},
                        output=STATE + ["height", "immersion", "phase"] + DIST)


def _const_input(stop, **tau):
    """Every tau.* input held constant (the ones not given at 0)."""
    values = [float(tau.get(n, 0.0)) for n in TAU]
    dtype = [(n, np.float64) for n in ["time"] + TAU]
    return np.array([(0.0, *values), (stop, *values)], dtype=dtype)


def test_zero_thrust_stays_finite_for_10_s(plant_fmu):
    res = _sim(plant_fmu, 10.0, interval=1e-2)
    for name in STATE:
        assert np.all(np.isfinite(res[name])), name
    # A vehicle left alone in water stays near where it was (no blow-up).
    assert np.max(np.abs(res["eta.x"])) < 50 and np.max(np.abs(res["eta.z"])) < 50


def test_constant_thrust_goes_through_the_three_phases(plant_fmu):
    stop = 4.0
    res = _sim(plant_fmu, stop, inputs=_const_input(stop, **{"tau.X": 800.0}))
    phase = res["phase"]
    assert phase[0] == 1
    changes = [int(p) for i, p in enumerate(phase) if i == 0 or p != phase[i - 1]]
    assert changes == [1, 2, 3], changes
    lam = res["immersion"]
    assert lam[0] == 1.0 and lam[-1] == 0.0
    assert np.all(np.abs(np.diff(lam)) < 0.05), "immersion jumps"


def test_synthetic_disturbance_is_reported(plant_fmu):
    res = _sim(plant_fmu, 0.5)
    t = res["time"]
    expected_x = 5 * np.sin(2 * np.pi * t) + 2.5 * np.cos(np.pi * t)
    # Outputs at a communication point belong to the state at that time.
    assert np.max(np.abs(res["disturbance.X"] - expected_x)) < 1e-9


def test_invalid_parameter_is_refused(plant_fmu):
    with pytest.raises(Exception):
        _sim(plant_fmu, 0.1, start_values={"vehicle.mass": -1.0})


def test_fmu_build_is_byte_identical_when_nothing_changed(plant_fmu):
    """Both FMUs and the SSP; each FMU packs the library fmu-build linked
    against the old glibc (target/x86_64-unknown-linux-gnu/dist), not the
    host build the Rust tests use."""
    packages = [FMU_DIR / n for n in ("UaavPlant.fmu", "UaavController.fmu", "UaavClosedLoop.ssp")]
    before = [hashlib.sha256(p.read_bytes()).hexdigest() for p in packages]
    subprocess.run([str(cargo_release("--bins") / "fmu-build")], cwd=ROOT, check=True)
    after = [hashlib.sha256(p.read_bytes()).hexdigest() for p in packages]
    assert before == after
    for identifier, crate in (("UaavPlant", "uaav_plant"), ("UaavController", "uaav_controller")):
        with zipfile.ZipFile(FMU_DIR / f"{identifier}.fmu") as z:
            packed = z.read(f"binaries/linux64/{identifier}.so")
        shipped = target_dir() / "x86_64-unknown-linux-gnu" / "dist" / f"lib{crate}.so"
        assert packed == shipped.read_bytes(), identifier
