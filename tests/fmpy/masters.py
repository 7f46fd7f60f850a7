"""The shipped closed loop (target/fmu/UaavClosedLoop.ssp, or the two FMUs)
run by every FMI master the suite knows, each returning the same kind of
result, and the metrics of the paper computed the same way for all of them.

Masters:
- `uaav run` (the project's master), Gauss-Seidel and Jacobi;
- fmpy's SSP runner `simulate_ssp` (fmpy 0.3.32): per component it sets
  the inputs, steps and reads the outputs, then copies every connection,
  so the exchange is parallel (Jacobi) and its row k holds the values at
  t_k + h (the row's time is shifted here). It sets every connector to 0.0
  before the first step and ignores the SSP's ParameterBindings (start
  values go in through its `parameter_set` argument);
- OSP's libcosim (`libcosimpy`), `CosimExecution.from_ssp_file` with its
  fixed-step algorithm, which exchanges in parallel (Jacobi);
- the Python master of master.py on fmpy's FMU2Slave, both orders.

Metrics (as `uaav paper`'s summary.json defines them, src/report/metrics.rs):
- relative observer error per channel: max over t >= t0 of |d_hat - d|
  divided by max |d| over the run, d = plant `disturbance.*`, d_hat =
  controller `disturbanceEstimate.*`;
- tracking error: max over t >= 0.5 s of |plant eta - controller
  reference| (the error at the same instant in every master);
- nose out / fully out: the first time with immersion < 1 / = 0.
"""

import csv
import pathlib
import shutil
import subprocess
import tempfile
from dataclasses import dataclass

import numpy as np

import master
from conftest import FMU_DIR, target_dir

SSP = FMU_DIR / "UaavClosedLoop.ssp"
STOP = 2.5
STEP = 1e-3
CHANNELS = ["X", "Y", "Z", "M"]
AXES = ["x", "z", "theta"]
# What each master needs recorded.
PLANT_OUTPUTS = ["eta." + a for a in ("x", "y", "z", "phi", "theta", "psi")] + \
    ["immersion"] + ["disturbance." + c for c in CHANNELS]
CONTROLLER_OUTPUTS = ["disturbanceEstimate." + c for c in CHANNELS] + \
    ["reference." + a for a in ("x", "y", "z", "theta")] + ["tau." + c for c in "XYZKMN"]


@dataclass
class Loop:
    """One closed-loop run: communication times and each component's outputs."""
    time: np.ndarray
    plant: dict
    controller: dict


def _split(columns: dict) -> Loop:
    plant = {k[len("plant."):]: v for k, v in columns.items() if k.startswith("plant.")}
    ctrl = {k[len("controller."):]: v for k, v in columns.items() if k.startswith("controller.")}
    return Loop(np.asarray(columns["time"]), plant, ctrl)


def uaav_run(scheme: str, order: int, extra=()) -> Loop:
    out = pathlib.Path(tempfile.mkdtemp())
    try:
        exe = target_dir() / "release" / "uaav"
        subprocess.run([str(exe), "run", str(SSP), "--scheme", scheme, "--out", str(out), "-q",
                        "--set", f"controller.observer.order={order}", *extra], check=True)
        with open(out / "results.csv") as f:
            rows = list(csv.DictReader(f))
    finally:
        shutil.rmtree(out)
    return _split({k: np.array([float(r[k]) for r in rows]) for k in rows[0]})


def fmpy_simulate_ssp(order: int) -> Loop:
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter, ParameterSet
    start = ParameterSet(parameters=[Parameter(name="controller.observer.order", type="Integer", value=order)])
    res = simulate_ssp(str(SSP), stop_time=STOP, step_size=STEP, parameter_set=start)
    columns = {name: np.asarray(res[name], dtype=float) for name in res.dtype.names}
    # Row k is recorded after the step from t_k: it holds the values at t_k + h.
    columns["time"] = columns["time"] + STEP
    return _split(columns)


def libcosim(order: int) -> Loop:
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    steps = int(round(STOP / STEP))
    ex = CosimExecution.from_ssp_file(str(SSP), step_size=int(round(STEP * 1e9)))
    index = {s.name.decode(): s.index for s in ex.slave_infos()}
    vr = {i: {v.name.decode(): v.reference for v in ex.slave_variables(i)} for i in index.values()}
    plant, ctrl = index["plant"], index["controller"]
    ex.integer_initial_value(ctrl, vr[ctrl]["observer.order"], order)
    observer = CosimObserver.create_time_series(buffer_size=steps + 10)
    ex.add_observer(observer)
    wanted = [("plant", plant, n) for n in PLANT_OUTPUTS] + [("controller", ctrl, n) for n in CONTROLLER_OUTPUTS]
    for _, slave, name in wanted:
        observer.start_time_series(slave, vr[slave][name], CosimVariableType.REAL)
    assert ex.simulate_until(int(round(STOP * 1e9))), "libcosim simulation failed"

    def series(slave, ref):
        # libcosimpy trims its buffers by counting step numbers equal to 0,
        # which also drops the last sample of a read that starts at step 0:
        # read steps 0 ... n-1, then step n alone.
        t0, _, v0 = observer.time_series_real_samples(slave, ref, from_step=0, sample_count=steps + 1)
        t1, _, v1 = observer.time_series_real_samples(slave, ref, from_step=steps, sample_count=1)
        return np.array(list(t0) + list(t1)) * 1e-9, np.array(list(v0) + list(v1))

    columns = {}
    for comp, slave, name in wanted:
        t, v = series(slave, vr[slave][name])
        columns["time"] = t
        columns[f"{comp}.{name}"] = v
    return _split(columns)


def python_master(scheme: str, order: int) -> Loop:
    r = master.run(FMU_DIR / "UaavPlant.fmu", FMU_DIR / "UaavController.fmu", scheme,
                   stop=STOP, step=STEP, controller_start={"observer.order": order})
    return Loop(r.time, r.plant, r.controller)


def relative_errors(loop: Loop, after: float) -> dict:
    """Per channel: max over t >= after of |d_hat - d| / max |d|."""
    m = loop.time >= after - 1e-9
    out = {}
    for c in CHANNELS:
        d, d_hat = loop.plant["disturbance." + c], loop.controller["disturbanceEstimate." + c]
        out[c] = float(np.max(np.abs(d_hat - d)[m]) / np.max(np.abs(d)))
    return out


def tracking(loop: Loop, after: float = 0.5) -> dict:
    """Per axis: max over t >= after of |eta - reference|."""
    m = loop.time >= after - 1e-9
    return {a: float(np.max(np.abs(loop.plant["eta." + a] - loop.controller["reference." + a])[m]))
            for a in AXES}


def phase_times(loop: Loop) -> tuple:
    lam = loop.plant["immersion"]
    return float(loop.time[np.argmax(lam < 1.0)]), float(loop.time[np.argmax(lam <= 0.0)])
