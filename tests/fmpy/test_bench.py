"""`uaav bench --json` (README "Performance"): the report has every figure,
each a median within its spread, the paired ratios agree with their sides,
and the ratios README states hold within a factor 2."""

import json
import os
import re
import subprocess
import sys

import pytest

from conftest import FMU_DIR, ROOT, target_dir

UAAV = target_dir() / "release" / "uaav"
THIRD = target_dir() / "thirdparty"


@pytest.fixture(scope="module")
def report():
    env = dict(os.environ, UAAV_PYTHON=sys.executable)
    env.pop("LD_PRELOAD", None)
    p = subprocess.run(
        [str(UAAV), "bench", "--json", "--repeats", "5", "--steps", "200",
         "--ssp", str(FMU_DIR / "UaavClosedLoop.ssp"), "--python", sys.executable,
         "--pythonfmu-plant", str(THIRD / "UaavPortPlant.fmu")],
        capture_output=True, text=True, env=env, cwd=ROOT)
    assert p.returncode == 0, p.stderr
    print(p.stdout)
    return json.loads(p.stdout)


def stats(report):
    """Every Stat of the report, by a dotted name."""
    out = {}
    for key, value in report.items():
        if isinstance(value, dict) and "median" in value:
            out[key] = value
        elif isinstance(value, dict):
            out.update({f"{key}.{k}": v for k, v in value.items()})
    return out


def test_every_figure_is_measured(report):
    assert report["skipped"] == []
    assert sorted(report["plant_step_ns"]) == ["all", "calm", "eq30", "waves", "wind"]
    assert sorted(report["controller_step_ns"]) == ["order0", "order1", "order2"]
    for key in ("fmi_overhead_ratio", "whole_run_ratio", "waves_over_calm", "speedup_vs_pythonfmu",
                "fmpy_loop_s", "fmi_loop_s", "monolithic_loop_s", "uaav_run_process_s",
                "uaav_run_wall_s", "monolithic_process_s", "pythonfmu_loop_step_ns",
                "fmi_loop_step_ns"):
        assert report[key] is not None, key
    assert report["rounds"] == 5
    # The speedup is against the Python port of UaavPlant (tests/fmpy/test_uaav_port.py).
    assert report["pythonfmu_plant"] == "UaavPortPlant.fmu"
    assert report["loop_steps"] == 2500


def test_each_figure_is_a_median_within_its_spread(report):
    for name, s in stats(report).items():
        assert s["n"] == 5, name
        assert 0 < s["min"] <= s["median"] <= s["max"], (name, s)


def test_the_paired_ratios_agree_with_their_sides(report):
    # A median of paired ratios lies within the spread of the ratios of the sides.
    def within(ratio, a, b):
        lo, hi = a["min"] / b["max"], a["max"] / b["min"]
        assert lo <= ratio["median"] <= hi, (ratio, a, b)
    within(report["fmi_overhead_ratio"], report["fmi_loop_s"], report["monolithic_loop_s"])
    within(report["whole_run_ratio"], report["uaav_run_process_s"], report["monolithic_process_s"])
    within(report["waves_over_calm"], report["plant_step_ns"]["waves"], report["plant_step_ns"]["calm"])
    within(report["speedup_vs_pythonfmu"], report["pythonfmu_loop_step_ns"], report["fmi_loop_step_ns"])


def test_a_run_own_wall_time_is_part_of_its_process(report):
    # summary.json's wall_time_s (package read to FMUs terminated) inside the process's time,
    # and at least its loop.
    assert report["uaav_run_wall_s"]["median"] < report["uaav_run_process_s"]["median"]
    assert report["uaav_run_wall_s"]["median"] > report["fmi_loop_s"]["min"]


def readme_number(label: str) -> float:
    """The number README's performance table states for `label`."""
    text = (ROOT / "README.md").read_text()
    m = re.search(r"\| `" + re.escape(label) + r"` \| ([0-9.]+)", text)
    assert m, f"README states no {label}"
    return float(m.group(1))


@pytest.mark.parametrize("label", ["fmi_overhead_ratio", "whole_run_ratio", "waves_over_calm"])
def test_the_cost_ratios_readme_states_hold_within_a_factor_2(report, label):
    assert report[label]["median"] <= 2 * readme_number(label), report[label]


def test_the_speedup_over_pythonfmu_readme_states_holds_within_a_factor_2(report):
    assert report["speedup_vs_pythonfmu"]["median"] >= readme_number("speedup_vs_pythonfmu") / 2


def test_a_run_touches_no_more_fresh_memory_than_readme_states_within_a_factor_2(tmp_path):
    # Minor page faults of one `uaav run` of the shipped package: each fresh page a process
    # touches is one, and on a loaded host a fault can cost 10 µs (README "Performance").
    import resource
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_minflt
    p = subprocess.run([str(UAAV), "run", str(FMU_DIR / "UaavClosedLoop.ssp"), "--out",
                        str(tmp_path / "run"), "--quiet"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    faults = resource.getrusage(resource.RUSAGE_CHILDREN).ru_minflt - before
    print(f"uaav run: {faults} minor page faults")
    assert faults <= 2 * readme_number("uaav_run_minor_faults"), faults
