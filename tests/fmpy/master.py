"""A small FMI 2.0 co-simulation master on fmpy's low-level API, for the
closed loop of UaavPlant and UaavController (SPEC 5 wiring).

Gauss–Seidel: at t_k the plant's outputs go to the controller, whose τ
(direct feedthrough) is read and given to the plant, then both step.
Jacobi: every output is read first (the controller's τ is then the one of
its last committed sample), then every input is set, then both step.
Communication points are t_k = start + k·h.
"""

from dataclasses import dataclass, field

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

STATE = ["eta.x", "eta.y", "eta.z", "eta.phi", "eta.theta", "eta.psi",
         "nu.u", "nu.v", "nu.w", "nu.p", "nu.q", "nu.r"]
TAU = ["tau.X", "tau.Y", "tau.Z", "tau.K", "tau.M", "tau.N"]
PLANT_RECORD = STATE + ["height", "immersion"] + ["disturbance." + c for c in "XYZKMN"]
CONTROLLER_RECORD = TAU + ["disturbanceEstimate." + c for c in "XYZM"] + \
    ["error." + c for c in ("x", "y", "z", "theta")] + \
    ["reference." + c for c in ("x", "y", "z", "theta")] + ["lyapunov"]


class Component:
    """One FMU instance with name → value-reference lookup."""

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
    plant = Component(plant_fmu, "plant")
    ctrl = Component(controller_fmu, "controller")
    try:
        plant.set_start(plant_start or {})
        ctrl.set_start(controller_start or {})
        for c in (plant, ctrl):
            c.fmu.setupExperiment(startTime=0.0, stopTime=stop)
            c.fmu.enterInitializationMode()
        # Initial exchange: the controller sees the plant's initial state.
        y_vr, x_vr = plant.refs(STATE), ctrl.refs(STATE)
        ctrl.fmu.setReal(x_vr, plant.fmu.getReal(y_vr))
        for c in (plant, ctrl):
            c.fmu.exitInitializationMode()

        tau_out, tau_in = ctrl.refs(TAU), plant.refs(TAU)
        prec, crec = plant.refs(PLANT_RECORD), ctrl.refs(CONTROLLER_RECORD)
        n = int(round(stop / step))
        times = np.arange(n + 1) * step
        prow = np.empty((n + 1, len(prec)))
        crow = np.empty((n + 1, len(crec)))
        for k in range(n + 1):
            t = k * step
            y = plant.fmu.getReal(y_vr)
            if scheme == "gauss-seidel":
                ctrl.fmu.setReal(x_vr, y)
                tau = ctrl.fmu.getReal(tau_out)
            elif scheme == "jacobi":
                tau = ctrl.fmu.getReal(tau_out)
                ctrl.fmu.setReal(x_vr, y)
            else:
                raise ValueError(scheme)
            plant.fmu.setReal(tau_in, tau)
            prow[k] = plant.fmu.getReal(prec)
            crow[k] = ctrl.fmu.getReal(crec) if scheme == "gauss-seidel" else [*tau, *ctrl.fmu.getReal(crec[6:])]
            if k == n:
                break
            plant.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
            ctrl.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        return Result(times, dict(zip(PLANT_RECORD, prow.T)), dict(zip(CONTROLLER_RECORD, crow.T)))
    finally:
        plant.close()
        ctrl.close()
