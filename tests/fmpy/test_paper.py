"""The main job, `uaav paper`, end to end: it writes the results, a summary
with the paper's numbers and every figure, for each scenario."""

import json
import subprocess
import tempfile

import numpy as np
import pytest

from conftest import ROOT, target_dir

FIGURES = ["trajectory_3d.png", "tracking_xyh.png", "tracking_theta.png", "observer_X.png",
           "observer_Y.png", "observer_Z.png", "observer_M.png", "control.png"]


def paper(scenario):
    out = tempfile.mkdtemp()
    exe = target_dir() / "release" / "uaav"
    subprocess.run([str(exe), "paper", "--out", out, "--scenario", scenario, "-q"], cwd=ROOT, check=True)
    return out, json.load(open(f"{out}/summary.json"))


@pytest.mark.parametrize("scenario", ["default", "physical", "mismatch"])
def test_paper_job_writes_results_summary_and_figures(scenario):
    out, s = paper(scenario)
    assert s["scenario"] == scenario
    for f in FIGURES:
        data = open(f"{out}/{f}", "rb").read()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 30_000, f
    header = open(f"{out}/results.csv").readline().strip().split(",")
    assert header[0] == "time" and "plant.eta.z" in header and "controller.tau.X" in header
    for key in ["nose_out_s", "fully_out_s", "wall_time_s"]:
        assert s[key] is not None, key
    for c in "XYZM":
        assert "relative_error" in s["observer"][c] and "settle_time_s" in s["observer"][c]
    for a in ["x", "y", "z", "theta"]:
        assert {"rms", "max_abs"} <= set(s["tracking"][a])
    # Every scenario crosses the surface on the paper's schedule and tracks.
    assert abs(s["nose_out_s"] - 0.9) <= 0.1 and abs(s["fully_out_s"] - 1.8) <= 0.1
    assert s["tracking"]["z"]["max_abs_after"] < 0.05 and s["tracking"]["theta"]["max_abs_after"] < 0.02


def test_default_scenario_reproduces_the_paper_numbers():
    _, s = paper("default")
    for c in "XYM":
        assert s["order2"]["observer"][c]["relative_error"] < 0.03, c
        assert s["observer"][c]["relative_error"] > 0.03, c
    assert np.isfinite([s["max_abs_tau"][c] for c in "XYZM"]).all()
