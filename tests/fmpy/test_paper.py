"""The main job, `uaav paper`, end to end: it writes the results, a summary
with the paper's numbers and every figure, for each scenario."""

import csv
import json
import subprocess
import tempfile

import numpy as np
import pytest

from conftest import ROOT, target_dir

# README "Reproducing the paper": nose out, fully out (s), and max |e_x|,
# |e_z| (m), |e_theta| (rad) after 0.5 s with the paper's observer.
SCENARIO_CLAIMS = {
    "default": (0.899, 1.801, (0.40e-3, 2.9e-3, 1.8e-4)),
    "physical": (0.864, 1.821, (8.3e-3, 3.4e-3, 4.3e-3)),
    "mismatch": (0.899, 1.801, (0.23e-3, 3.2e-3, 2.2e-4)),
}
MODEL_ERROR_CLAIMS = {
    "physical": {"X": 29.05, "Y": 213.67, "Z": 37.86, "M": 12.17},
    "mismatch": {"X": 19.48, "Y": 0.116, "Z": 2729.08, "M": 1.55},
}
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
    # Every scenario crosses the surface at README's times (grid points of
    # the 1 ms step) and tracks within twice README's max |e| after 0.5 s.
    nose, out, track = SCENARIO_CLAIMS[scenario]
    assert abs(s["nose_out_s"] - nose) < 5e-4 and abs(s["fully_out_s"] - out) < 5e-4
    for axis, claim in zip(["x", "z", "theta"], track):
        assert s["tracking"][axis]["max_abs_after"] < 2 * claim, (axis, s["tracking"][axis])
    # README "Reproducing the paper": order 1's relative errors against disturbance.*
    # in the two other scenarios, which measure model error; within 2x both ways.
    # The caveat goes with them.
    for c, claim in MODEL_ERROR_CLAIMS.get(scenario, {}).items():
        err = s["observer"][c]["relative_error"]
        assert claim / 2 < err < 2 * claim, (c, err, claim)
    assert (s["scenario_caveat"] is None) == (scenario == "default")


def test_default_scenario_reproduces_the_paper_numbers():
    """README's table of the default scenario, each number within twice (or
    the paper's 3 % for order 2's observer, or one grid step for times)."""
    out, s = paper("default")
    o1, o2 = s["observer"], s["order2"]["observer"]
    # Relative observer error: order 1 11.4, 11.6, 6.1 % (its lag, >= 3 %),
    # order 2 1.7, 1.4, 1.1 %; Z 61 % and 110 % (reported, guarded).
    for c, readme in {"X": 0.017, "Y": 0.014, "M": 0.011}.items():
        assert o2[c]["relative_error"] < min(0.03, 2 * readme), c
    for c, readme in {"X": 0.114, "Y": 0.116, "M": 0.061}.items():
        assert 0.03 < o1[c]["relative_error"] < min({"X": 0.15, "Y": 0.17, "M": 0.10}[c], 2 * readme), c
    assert o1["Z"]["relative_error"] < 1.22 and o2["Z"]["relative_error"] < 2.2
    # Settle time (3 % band): order 1 never, 2.47 s, 2.36 s; order 2 0.031 s,
    # 0.010 s, 0.001 s.
    assert o1["X"]["settle_time_s"] is None
    assert 2.4 < o1["Y"]["settle_time_s"] < 2.5 and 2.3 < o1["M"]["settle_time_s"] < 2.42
    assert o2["X"]["settle_time_s"] <= 0.062 and o2["Y"]["settle_time_s"] <= 0.02
    assert o2["M"]["settle_time_s"] <= 0.002
    # Tracking after 0.5 s: 0.40 / 0.33 mm, 2.9 / 2.8 mm, 1.8e-4 rad; RMS over
    # the run 1.1 mm, 7.0 mm, 5.6e-5 / 5.0e-5 rad.
    for summary, after, rms in [(s, (0.40e-3, 2.9e-3, 1.8e-4), (1.1e-3, 7.0e-3, 5.6e-5)),
                                (s["order2"], (0.33e-3, 2.8e-3, 1.8e-4), (1.1e-3, 7.0e-3, 5.0e-5))]:
        for axis, a, r in zip(["x", "z", "theta"], after, rms):
            assert summary["tracking"][axis]["max_abs_after"] < 2 * a, axis
            assert summary["tracking"][axis]["rms"] < 2 * r, axis
    # max |tau| X, Y, Z, M: 667 N, 3.1 N (order 2: 3.0 N), 1280 N, 212 N.m.
    for summary, y in [(s, 3.1), (s["order2"], 3.0)]:
        tau = summary["max_abs_tau"]
        assert np.isfinite([tau[c] for c in "XYZM"]).all()
        for c, readme in {"X": 667.0, "Y": y, "Z": 1280.0, "M": 212.0}.items():
            assert tau[c] < 2 * readme, (c, tau[c])
    # README: the climb goes from 2 m depth to 6.7 m height.
    with open(f"{out}/results.csv") as f:
        rows = list(csv.DictReader(f))
    assert float(rows[0]["plant.height"]) == -2.0
    assert abs(float(rows[-1]["plant.height"]) - 6.7) < 0.05


def test_the_installed_binary_runs_the_package_it_is_given_or_finds(tmp_path):
    """A copy of `uaav` away from the build (and with no cargo on PATH: it builds nothing
    anyway): the package of --ssp, else the one of the working directory; --set reaches
    both runs; errors say what to do."""
    import os
    import shutil
    exe = tmp_path / "bin" / "uaav"
    exe.parent.mkdir()
    shutil.copy2(target_dir() / "release" / "uaav", exe)
    ssp = target_dir() / "fmu" / "UaavClosedLoop.ssp"
    env = {k: v for k, v in os.environ.items() if k not in ("CARGO", "CARGO_TARGET_DIR", "RUSTUP_TOOLCHAIN")}
    env["PATH"] = "/usr/bin:/bin"
    work = tmp_path / "work"
    work.mkdir()

    def run(*args):
        return subprocess.run([str(exe), "paper", "-q", *map(str, args)], cwd=work, env=env,
                              capture_output=True, text=True)

    p = run("--out", tmp_path / "none")
    assert p.returncode == 1 and "give --ssp PATH/UaavClosedLoop.ssp" in p.stderr, p.stderr
    assert "build the packages first with `cargo run --release -p fmu-build`" in p.stderr, p.stderr
    assert not (tmp_path / "none").exists()
    # UAAV_PACKAGE_DIR names the one folder looked in.
    env["UAAV_PACKAGE_DIR"] = str(ssp.parent)
    p = run("--out", tmp_path / "by-variable")
    assert p.returncode == 0, p.stderr
    assert json.load(open(tmp_path / "by-variable" / "summary.json"))["package"] == str(ssp)
    env["UAAV_PACKAGE_DIR"] = str(work)
    p = run("--out", tmp_path / "none")
    assert p.returncode == 1 and "(the folder UAAV_PACKAGE_DIR names)" in p.stderr, p.stderr
    del env["UAAV_PACKAGE_DIR"]
    p = run("--out", tmp_path / "given", "--ssp", ssp, "--set", "controller.controller.k2=5")
    assert p.returncode == 0, p.stderr
    assert "max |e_x| after 0.5 s: order 1 " in p.stdout and " mm, order 2 " in p.stdout, p.stdout
    given = json.load(open(tmp_path / "given" / "summary.json"))
    assert given["package"] == str(ssp) and given["set"] == ["controller.controller.k2=5"]
    shutil.copy2(ssp, work / "UaavClosedLoop.ssp")
    p = run("--out", tmp_path / "found")
    assert p.returncode == 0, p.stderr
    found = json.load(open(tmp_path / "found" / "summary.json"))
    assert found["package"] == "UaavClosedLoop.ssp"
    # k2 = 5 instead of 10 is another closed loop.
    assert found["tracking"]["z"]["max_abs_after"] != given["tracking"]["z"]["max_abs_after"]
    assert found["scenario_caveat"] is None
    p = run("--out", tmp_path / "bad", "--set", "controller.observer.order=2")
    assert p.returncode == 1 and "runs both observer orders" in p.stderr, p.stderr
    p = run("--out", tmp_path / "mismatch", "--scenario", "mismatch")
    assert p.returncode == 0 and "measure that model error, not observer error" in p.stdout, p.stdout
