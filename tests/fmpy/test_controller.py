"""UaavController through fmpy: the FMU as an FMI tool sees it."""

import zipfile

from fmpy import read_model_description

from fmu_checks import exported_symbols, fmpy_problems, fmutool_check, xsd_check
from test_plant import STATE, TAU


def test_validate_fmu_reports_no_problem(controller_fmu):
    assert fmpy_problems(controller_fmu) == []


def test_model_description_passes_the_fmi2_xsd(controller_fmu):
    result = xsd_check(controller_fmu)
    assert result.returncode == 0, result.stderr


def test_fmutool_check_passes(controller_fmu):
    result = fmutool_check(controller_fmu)
    output = result.stdout + result.stderr
    assert result.returncode == 0, output
    levels = {line.split("|", 1)[0].strip() for line in output.splitlines() if "|" in line}
    assert levels <= {"INFO"}, output
    assert "compliant with FMI-2.0" in output and "No semantic error" in output, output


def test_archive_layout_and_symbols(controller_fmu):
    names = zipfile.ZipFile(controller_fmu).namelist()
    for required in ["modelDescription.xml", "binaries/linux64/UaavController.so", "documentation/index.html"]:
        assert required in names
    symbols = exported_symbols(controller_fmu, "UaavController")
    assert symbols and [s for s in symbols if not s.startswith("fmi2")] == []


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
