"""A small FMI 2.0 co-simulation master on fmpy's low-level API, for the
closed loop of UaavPlant and UaavController (the wiring of README's
interface tables: plant state and applied tau into the controller, the
controller's tau into the plant).

Initialization: start values, fmi2EnterInitializationMode for both, one
exchange of every connection in feedthrough order (plant outputs into the
controller, then its tau into the plant), fmi2ExitInitializationMode.

Gauss-Seidel: at t_k the plant's outputs go to the controller, whose tau
(direct feedthrough) is read and given to the plant, then both step; the
row is read after the exchange.
Jacobi: every output is read first (that is the row: the controller's
outputs are then its outputs at t_k for the inputs of t_{k-1}), then every
input is set, then both step.
Communication points are t_k = start + k*h; step k goes from t_k over
t_{k+1} - t_k (not h: the two differ in the last bit), as `uaav run` and
examples/closed_loop.rs step, so that all three compute the same numbers.

A third-party FMU in either place needs the interface's names; the
connections and records are those both FMUs have (e.g. a plant without
the optional appliedTau.* outputs, a controller without the observer).
"""

from dataclasses import dataclass, field

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

STATE = ["eta.x", "eta.y", "eta.z", "eta.phi", "eta.theta", "eta.psi",
         "nu.u", "nu.v", "nu.w", "nu.p", "nu.q", "nu.r"]
TAU = ["tau.X", "tau.Y", "tau.Z", "tau.K", "tau.M", "tau.N"]
APPLIED_TAU = ["appliedTau." + c for c in "XYZKMN"]
# Plant outputs that feed the controller, in the order of the connections.
PLANT_TO_CONTROLLER = STATE + APPLIED_TAU
PLANT_RECORD = STATE + ["height", "immersion"] + ["disturbance." + c for c in "XYZKMN"] + APPLIED_TAU
CONTROLLER_RECORD = TAU + ["disturbanceEstimate." + c for c in "XYZM"] + \
    ["error." + c for c in ("x", "y", "z", "theta")] + \
    ["reference." + c for c in ("x", "y", "z", "theta")] + ["lyapunov"]
SCHEMES = ("gauss-seidel", "jacobi")


class Component:
    """One FMU instance with name -> value-reference lookup."""

    def __init__(self, path, name):
        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.types = {v.name: v.type for v in self.md.modelVariables}
        self.dir = extract(str(path))
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName=name)
        self.fmu.instantiate()

    def refs(self, names):
        return [self.vr[n] for n in names]

    def set_start(self, values):
        for name, value in values.items():
            if name not in self.types:
                raise KeyError(f"{self.md.modelName} has no variable {name}")
            kind = self.types[name]
            if kind == "Real":
                self.fmu.setReal([self.vr[name]], [float(value)])
            elif kind == "Integer":
                self.fmu.setInteger([self.vr[name]], [int(value)])
            elif kind == "Boolean":
                self.fmu.setBoolean([self.vr[name]], [bool(value)])
            else:
                raise ValueError(f"cannot set {name} of type {kind}")

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


@dataclass
class Result:
    time: np.ndarray
    plant: dict = field(default_factory=dict)
    controller: dict = field(default_factory=dict)


def run(plant_fmu, controller_fmu, scheme="gauss-seidel", stop=2.5, step=1e-3,
        plant_start=None, controller_start=None) -> Result:
    if scheme not in SCHEMES:
        raise ValueError(f"scheme must be one of {SCHEMES}, not {scheme!r}")
    plant = Component(plant_fmu, "plant")
    ctrl = Component(controller_fmu, "controller")
    try:
        plant.set_start(plant_start or {})
        ctrl.set_start(controller_start or {})
        # The connections both ends have (a third-party FMU may lack the
        # optional appliedTau.*), and what each records of its outputs.
        wired = [n for n in PLANT_TO_CONTROLLER if n in plant.vr and n in ctrl.vr]
        y_vr, x_vr = plant.refs(wired), ctrl.refs(wired)
        tau_out, tau_in = ctrl.refs(TAU), plant.refs(TAU)
        for c in (plant, ctrl):
            c.fmu.setupExperiment(startTime=0.0, stopTime=stop)
            c.fmu.enterInitializationMode()
        # Initial exchange, in feedthrough order.
        ctrl.fmu.setReal(x_vr, plant.fmu.getReal(y_vr))
        plant.fmu.setReal(tau_in, ctrl.fmu.getReal(tau_out))
        for c in (plant, ctrl):
            c.fmu.exitInitializationMode()

        precord = [n for n in PLANT_RECORD if n in plant.vr]
        crecord = [n for n in CONTROLLER_RECORD if n in ctrl.vr]
        prec, crec = plant.refs(precord), ctrl.refs(crecord)
        n = int(round(stop / step))
        times = np.arange(n + 1) * step
        prow = np.empty((n + 1, len(prec)))
        crow = np.empty((n + 1, len(crec)))
        for k in range(n + 1):
            t = k * step
            if scheme == "gauss-seidel":
                ctrl.fmu.setReal(x_vr, plant.fmu.getReal(y_vr))
                plant.fmu.setReal(tau_in, ctrl.fmu.getReal(tau_out))
                prow[k] = plant.fmu.getReal(prec)
                crow[k] = ctrl.fmu.getReal(crec)
            else:
                prow[k] = plant.fmu.getReal(prec)
                crow[k] = ctrl.fmu.getReal(crec)
                y = plant.fmu.getReal(y_vr)
                tau = ctrl.fmu.getReal(tau_out)
                ctrl.fmu.setReal(x_vr, y)
                plant.fmu.setReal(tau_in, tau)
            if k == n:
                break
            dt = (k + 1) * step - t
            plant.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=dt)
            ctrl.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=dt)
        return Result(times, dict(zip(precord, prow.T)), dict(zip(crecord, crow.T)))
    finally:
        plant.close()
        ctrl.close()
