"""UaavController through fmpy: the FMU as an FMI tool sees it."""

from fmpy import read_model_description

from master import STATE, TAU


def test_interface_contract_and_feedthrough(controller_fmu):
    md = read_model_description(str(controller_fmu))
    assert md.coSimulation.modelIdentifier == "UaavController"
    by_name = {v.name: v for v in md.modelVariables}
    for name in STATE:
        assert by_name[name].causality == "input", name
    for name in TAU + ["disturbanceEstimate." + c for c in "XYZM"] + \
            ["reference." + c for c in ("x", "y", "z", "theta")] + \
            ["error." + c for c in ("x", "y", "z", "theta")] + ["lyapunov"]:
        assert by_name[name].causality == "output", name
    for name, start in [("observer.c", 50.0), ("controller.k1", 10.0), ("controller.k2", 10.0),
                        ("reference.thetaD", 0.698)]:
        assert float(by_name[name].start) == start, name
    assert by_name["observer.order"].type == "Integer" and int(by_name["observer.order"].start) == 1
    deps = {o.variable.name: {d.name for d in o.dependencies} for o in md.outputs}
    for name in ["tau.X", "tau.Z", "tau.M"]:
        assert set(STATE) <= deps[name], name
