"""The shipped closed loop, target/fmu/UaavClosedLoop.ssp, in two other
masters, each against the project's own master (`uaav run`):

- fmpy's SSP runner (`simulate_ssp`): a Jacobi-type scheme whose row k is
  the state after k + 1 exchanges, that ignores ParameterBindings (the
  package has none) and sets every connector to 0.0 before the first step
  (fmpy 0.3.32, ssp/simulation.py), so its first step drives the controller
  with an all-zero state (-5.4 kN of surge command, decaying with the
  observer's 1/c).
  Compared with `uaav run --scheme jacobi`: the difference is that initial
  kick, which the closed loop damps out (asserted as a decaying bound).
- a single container FMU made from the SSP by fmu-manipulation-toolbox's
  `fmucontainer`, run by `simulate_fmu`. Asked for sequential mode, it builds
  a parallel (Jacobi) container for an SSP input; compared with `uaav run`
  in both schemes.
(master.py against `uaav run`, both orders, is in test_any_master.py.)
"""

import csv
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.ssp.simulation import simulate_ssp

import master
from conftest import FMU_DIR, ROOT, target_dir

SSP = FMU_DIR / "UaavClosedLoop.ssp"
POSITION = ["eta.x", "eta.z", "eta.theta"]


def uaav_run(scheme: str) -> dict:
    out = pathlib.Path(tempfile.mkdtemp())
    exe = target_dir() / "release" / "uaav"
    subprocess.run([str(exe), "run", str(SSP), "--scheme", scheme, "--out", str(out), "-q"], check=True)
    with open(out / "results.csv") as f:
        rows = list(csv.DictReader(f))
    shutil.rmtree(out)
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


@pytest.fixture(scope="module")
def gauss_seidel():
    return uaav_run("gauss-seidel")


@pytest.fixture(scope="module")
def jacobi():
    return uaav_run("jacobi")


def max_difference(t, values, ref, name, shift=0.0, after=0.0):
    b = np.interp(t + shift, ref["time"], ref["plant." + name])
    m = (t >= after) & (t + shift <= ref["time"][-1] + 1e-12)
    return float(np.max(np.abs(values[m] - b[m])))


def test_the_package_holds_both_fmus_and_every_connection():
    names = zipfile.ZipFile(SSP).namelist()
    assert {"SystemStructure.ssd", "resources/UaavPlant.fmu", "resources/UaavController.fmu"} <= set(names)
    ssd = zipfile.ZipFile(SSP).read("SystemStructure.ssd").decode()
    for v in master.PLANT_TO_CONTROLLER:
        assert f'startElement="plant" startConnector="{v}" endElement="controller" endConnector="{v}"' in ssd
    for v in master.TAU:
        assert f'startElement="controller" startConnector="{v}" endElement="plant" endConnector="{v}"' in ssd
    # README: the 24 connections of the interface, nothing else.
    assert ssd.count("<ssd:Connection ") == 24


def test_the_ssd_is_valid_ssp_1_0():
    import fmpy
    xsd = pathlib.Path(fmpy.__file__).parent / "ssp" / "schema" / "SystemStructureDescription.xsd"
    with tempfile.TemporaryDirectory() as tmp:
        zipfile.ZipFile(SSP).extract("SystemStructure.ssd", tmp)
        r = subprocess.run(["xmllint", "--noout", "--schema", str(xsd), os.path.join(tmp, "SystemStructure.ssd")],
                           capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def test_fmpy_simulate_ssp_agrees_with_uaav_run_jacobi(jacobi):
    res = simulate_ssp(str(SSP), stop_time=2.5, step_size=1e-3)
    t = res["time"]
    # README's numbers, each bound about twice the measured difference:
    # 1.6e-2 m after 0.5 s, 2.0e-4 after 1 s, 1.6e-6 after 1.5 s, 1.1e-8 after 2 s.
    bounds = {0.5: 3.2e-2, 1.0: 4e-4, 1.5: 3.2e-6, 2.0: 2.2e-8}
    for after, bound in bounds.items():
        diffs = {n: max_difference(t, res["plant." + n], jacobi, n, shift=1e-3, after=after) for n in POSITION}
        print(f"simulate_ssp vs uaav run --scheme jacobi, t >= {after} s:", {k: f"{v:.1e}" for k, v in diffs.items()})
        assert max(diffs.values()) < bound, (after, diffs)


def test_fmpy_simulate_ssp_start_up_kick_is_what_readme_says(jacobi):
    """fmpy's zero-initialised connectors: the controller's first sample is
    an all-zero state, its first measurement the jump to the real one. README:
    -5.4 kN of surge command at 2 ms, more than 1 kN off `uaav run --scheme
    jacobi` until 0.07 s, more than 10 N until 0.45 s."""
    res = simulate_ssp(str(SSP), stop_time=2.5, step_size=1e-3)
    tau = res["controller.tau.X"]
    print("simulate_ssp tau.X, first rows:", np.round(tau[:4], 1))
    assert -5600 < tau[1] < -5200 and jacobi["controller.tau.X"][2] > 0
    # Row k of simulate_ssp is row k + 1 of uaav run.
    n = len(tau) - 1
    gap = np.abs(tau[:n] - jacobi["controller.tau.X"][1:n + 1])
    last = {thr: float(res["time"][np.nonzero(gap > thr)[0][-1]] + 1e-3) for thr in (1000.0, 10.0)}
    print("last time the kick exceeds 1 kN, 10 N:", last)
    assert 0.05 < last[1000.0] < 0.09 and 0.35 < last[10.0] < 0.55


def test_container_fmu_agrees_with_uaav_run(gauss_seidel, jacobi):
    """fmu_manipulation_toolbox 2.0 builds the container in parallel mode even with
    `-sequential` (its container.txt flags <MT> <Profiling> <Sequential> read 0 0 0
    for an SSP input; at run time it logs "PARALLEL mode"): a Jacobi exchange."""
    with tempfile.TemporaryDirectory() as tmp:
        shutil.copy(SSP, tmp)
        tool = pathlib.Path(sys.executable).parent / "fmucontainer"
        r = subprocess.run([str(tool), "-container", "UaavClosedLoop.ssp:0.001", "-fmu-directory", tmp,
                            "-sequential"], cwd=tmp, capture_output=True, text=True)
        assert r.returncode == 0, r.stdout + r.stderr
        log = r.stdout + r.stderr
        # Its ERROR lines are the controller's referenceInput.* (read only with
        # reference.mode = 1), left unconnected on purpose.
        errors = [line for line in log.splitlines() if line.startswith("ERROR")]
        assert len(errors) == 12 and all("UaavController.fmu/referenceInput." in e for e in errors), errors
        container = pathlib.Path(tmp) / "UaavClosedLoop.fmu"
        with zipfile.ZipFile(container) as z:
            text = z.read("resources/container.txt").decode().splitlines()
        flags = text[text.index("# Container flags <MT> <Profiling> <Sequential>") + 1]
        assert flags.split() == ["0", "0", "0"], flags
        names = ["uaavplant." + n for n in POSITION]
        res = simulate_fmu(str(container), stop_time=2.5, output_interval=1e-3, output=names)
    t = res["time"]
    for scheme, ref, bound in (("gauss-seidel", gauss_seidel, 2.5e-5), ("jacobi", jacobi, 1e-12)):
        diffs = {n: max_difference(t, res["uaavplant." + n], ref, n) for n in POSITION}
        print(f"container FMU vs uaav run --scheme {scheme}:", {k: f"{v:.2e}" for k, v in diffs.items()})
        # README: 1.05e-5 m from Gauss-Seidel, 1.1e-14 m from Jacobi, over the run.
        assert max(diffs.values()) < bound, scheme


def test_a_changed_initial_state_reaches_the_controller_before_its_first_sample():
    """`uaav run` exchanges every connection in Initialization Mode: with the
    plant started 3 m deep, the controller's first outputs (read before any
    set under Jacobi) are those for z = 3 m, not for its own start values
    (the default 2 m): the error is 3 m against the reference, and both orders
    of exchange give the plant the same first control."""
    first = {}
    for scheme in ("gauss-seidel", "jacobi"):
        out = pathlib.Path(tempfile.mkdtemp())
        exe = target_dir() / "release" / "uaav"
        subprocess.run([str(exe), "run", str(SSP), "--scheme", scheme, "--stop", "0.01", "--out", str(out),
                        "-q", "--set", "plant.initial.eta.z=3"], check=True)
        with open(out / "results.csv") as f:
            first[scheme] = {k: float(v) for k, v in next(csv.DictReader(f)).items()}
        shutil.rmtree(out)
    for scheme, row in first.items():
        assert row["plant.eta.z"] == 3.0
        assert row["controller.error.z"] == pytest.approx(3.0 - row["controller.reference.z"], abs=1e-15), scheme
    for c in master.TAU:
        assert first["jacobi"]["controller." + c] == first["gauss-seidel"]["controller." + c], c


def test_a_run_past_the_built_in_reference_is_warned_of_and_a_run_within_it_is_not():
    """The controller returns fmi2Warning from fmi2ExitInitializationMode
    when the stop time lies past eq 31's fitted range (2.5 s); `uaav run`
    switches on its `logStatusWarning` category, so the warning reaches
    stderr and summary.json with the FMU's message. The run still
    completes."""
    exe = target_dir() / "release" / "uaav"
    found = {}
    for stop in ("2.5", "2.6"):
        out = pathlib.Path(tempfile.mkdtemp())
        p = subprocess.run([str(exe), "run", str(SSP), "--stop", stop, "--out", str(out), "-q"],
                           capture_output=True, text=True, check=True)
        summary = json.loads((out / "summary.json").read_text())
        shutil.rmtree(out)
        found[stop] = (p.stderr, summary["warnings"], summary["steps"])
    stderr, warnings, steps = found["2.6"]
    assert steps == 2600
    assert len(warnings) == 1, warnings
    assert warnings[0].startswith("controller: fmi2ExitInitializationMode at t = 0 returned fmi2Warning"), warnings
    assert "t = 0 s to 2.5 s" in warnings[0] and "reference.mode = 1" in warnings[0], warnings
    assert "uaav run: warning: controller: fmi2ExitInitializationMode" in stderr, stderr
    stderr, warnings, steps = found["2.5"]
    assert steps == 2500 and warnings == [], warnings
    assert "warning" not in stderr, stderr
