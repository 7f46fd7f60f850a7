"""The shipped closed loop, target/fmu/UaavClosedLoop.ssp, in three other
masters, each against the project's own master (`uaav run`):

- fmpy's SSP runner (`simulate_ssp`): a Jacobi-type scheme whose row k is
  the state after k + 1 exchanges, that ignores ParameterBindings (the
  package has none) and sets every connector to 0.0 before the first step
  (fmpy 0.3.32, ssp/simulation.py), so its first step drives the controller
  with an all-zero state (about -5 kN of surge command for one step).
  Compared with `uaav run --scheme jacobi`: the difference is that initial
  kick, which the closed loop damps out (asserted as a decaying bound).
- a single container FMU made from the SSP by fmu-manipulation-toolbox's
  `fmucontainer` (sequential mode: the plant's outputs reach the
  controller before it steps, a Gauss-Seidel order), run by `simulate_fmu`.
  Compared with `uaav run --scheme gauss-seidel`.
- the Python Gauss-Seidel master of master.py. Compared with
  `uaav run --scheme gauss-seidel`.
"""

import csv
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
    for v in master.STATE:
        assert f'startElement="plant" startConnector="{v}" endElement="controller" endConnector="{v}"' in ssd
    for v in master.TAU:
        assert f'startElement="controller" startConnector="{v}" endElement="plant" endConnector="{v}"' in ssd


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
    # fmpy's zero-initialised connectors: its first control is computed for
    # an all-zero state, ours for the plant's initial state.
    assert res["controller.tau.X"][1] < -1000 < jacobi["controller.tau.X"][2]
    bounds = {0.5: 5e-2, 1.0: 1e-3, 1.5: 1e-5, 2.0: 1e-7}
    for after, bound in bounds.items():
        diffs = {n: max_difference(t, res["plant." + n], jacobi, n, shift=1e-3, after=after) for n in POSITION}
        print(f"simulate_ssp vs uaav run --scheme jacobi, t >= {after} s:", {k: f"{v:.1e}" for k, v in diffs.items()})
        assert max(diffs.values()) < bound, (after, diffs)


def test_container_fmu_agrees_with_uaav_run_gauss_seidel(gauss_seidel):
    with tempfile.TemporaryDirectory() as tmp:
        shutil.copy(SSP, tmp)
        tool = pathlib.Path(sys.executable).parent / "fmucontainer"
        r = subprocess.run([str(tool), "-container", "UaavClosedLoop.ssp:0.001", "-fmu-directory", tmp,
                            "-sequential"], cwd=tmp, capture_output=True, text=True)
        assert r.returncode == 0, r.stdout + r.stderr
        container = pathlib.Path(tmp) / "UaavClosedLoop.fmu"
        names = ["uaavplant." + n for n in POSITION]
        res = simulate_fmu(str(container), stop_time=2.5, output_interval=1e-3, output=names)
    t = res["time"]
    diffs = {n: max_difference(t, res["uaavplant." + n], gauss_seidel, n) for n in POSITION}
    print("container FMU vs uaav run --scheme gauss-seidel:", {k: f"{v:.2e}" for k, v in diffs.items()})
    assert max(diffs.values()) < 1e-3


def test_python_gauss_seidel_master_agrees_with_uaav_run(gauss_seidel, plant_fmu, controller_fmu):
    res = master.run(plant_fmu, controller_fmu, "gauss-seidel")
    diffs = {n: max_difference(res.time, res.plant[n], gauss_seidel, n) for n in master.STATE}
    print("master.py vs uaav run --scheme gauss-seidel:", max(diffs.values()))
    assert max(diffs.values()) < 1e-9
