"""The paper's numbers in every FMI master the suite knows (masters.py):
the default scenario, observer order 1 and 2, through `uaav run` (both
orders of exchange), fmpy's `simulate_ssp` and OSP's libcosim on the shipped
SSP, and the Python master of master.py (both orders of exchange).

Bounds, for every master:
- order 1 (the paper's NDO) within the first-order lag bound: X <= 15 %,
  Y <= 17 %, M <= 10 %; order 2 <= 3 % on X, Y and M;
- tracking at the millimetre level after 0.5 s: |e_x| < 0.8 mm,
  |e_z| < 5.7 mm, |e_theta| < 3.8e-4 rad (about twice the measured values);
- nose out at 0.899 s, fully out at 1.801 s (the 1 ms grid point).
fmpy's `simulate_ssp` sets every connector to 0.0 before its first step, so
the controller's first sample is an all-zero state (a -5 kN surge command):
for it the observer is measured after 0.5 s and the tracking after 1.0 s.

README's table "The paper's numbers in every master" is these measurements:
`test_readme_table_is_what_the_masters_measure` compares it digit by digit.
"""

import re

import numpy as np
import pytest

import masters as M
from conftest import ROOT

MASTERS = {
    "uaav run, Gauss-Seidel": lambda order: M.uaav_run("gauss-seidel", order),
    "uaav run --scheme jacobi": lambda order: M.uaav_run("jacobi", order),
    "fmpy simulate_ssp": M.fmpy_simulate_ssp,
    "libcosim (libcosimpy)": M.libcosim,
    "master.py, Gauss-Seidel": lambda order: M.python_master("gauss-seidel", order),
    "master.py, Jacobi": lambda order: M.python_master("jacobi", order),
}
ZERO_START = {"fmpy simulate_ssp"}
ORDER1_BOUND = {"X": 0.15, "Y": 0.17, "M": 0.10}
ORDER2_BOUND = 0.03
TRACKING_BOUND = {"x": 0.8e-3, "z": 5.7e-3, "theta": 3.8e-4}

_cache = {}


def loop(name, order):
    key = (name, order)
    if key not in _cache:
        _cache[key] = MASTERS[name](order)
    return _cache[key]


def figures(name, order):
    """(observer window start, relative errors, tracking window start, tracking, phases)."""
    res = loop(name, order)
    obs_after, track_after = (0.5, 1.0) if name in ZERO_START else (0.05, 0.5)
    return (obs_after, M.relative_errors(res, obs_after), track_after,
            M.tracking(res, track_after), M.phase_times(res))


CASES = [(name, order) for name in MASTERS for order in (1, 2)]


@pytest.mark.parametrize("name,order", CASES)
def test_observer_keeps_its_accuracy(name, order):
    after, err, _, _, _ = figures(name, order)
    print(f"{name}, order {order}, t >= {after} s:", {c: f"{100 * v:.2f} %" for c, v in err.items()})
    for c in ("X", "Y", "M"):
        bound = ORDER1_BOUND[c] if order == 1 else ORDER2_BOUND
        assert err[c] <= bound, (c, err[c])


@pytest.mark.parametrize("name,order", CASES)
def test_tracking_is_at_the_millimetre_level(name, order):
    _, _, after, e, _ = figures(name, order)
    print(f"{name}, order {order}, max |e| after {after} s:", {a: f"{v:.3e}" for a, v in e.items()})
    for a, bound in TRACKING_BOUND.items():
        assert e[a] < bound, (a, e[a])


@pytest.mark.parametrize("name,order", CASES)
def test_phases_are_the_papers(name, order):
    nose, out = figures(name, order)[4]
    assert abs(nose - 0.899) < 5e-4 and abs(out - 1.801) < 5e-4, (nose, out)


@pytest.mark.parametrize("other", ["libcosim (libcosimpy)", "master.py, Jacobi"])
@pytest.mark.parametrize("order", [1, 2])
def test_parallel_masters_agree_with_uaav_run_jacobi(other, order):
    """Two implementations of the same Jacobi exchange: the same loop to 1e-9."""
    ref, res = loop("uaav run --scheme jacobi", order), loop(other, order)
    assert np.allclose(res.time, ref.time, atol=1e-12, rtol=0)
    worst = max(float(np.max(np.abs(res.plant[v] - ref.plant[v]))) for v in M.PLANT_OUTPUTS)
    print(f"{other} vs uaav run --scheme jacobi, order {order}: {worst:.1e}")
    assert worst < 1e-9


@pytest.mark.parametrize("order", [1, 2])
def test_python_gauss_seidel_master_agrees_with_uaav_run(order):
    ref, res = loop("uaav run, Gauss-Seidel", order), loop("master.py, Gauss-Seidel", order)
    worst = max(float(np.max(np.abs(res.plant[v] - ref.plant[v]))) for v in M.PLANT_OUTPUTS)
    print(f"master.py vs uaav run, Gauss-Seidel, order {order}: {worst:.1e}")
    assert worst < 1e-9


def readme_rows():
    """The rows of README's table, as {(master, order): [numbers]}."""
    text = (ROOT / "README.md").read_text()
    section = text.split("### The paper's numbers in every master", 1)[1].split("\n#", 1)[0]
    rows = {}
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 11 or cells[1] not in ("1", "2"):
            continue
        name = re.sub(r"[`*]", "", cells[0])
        rows[(name, int(cells[1]))] = cells[2:10]
    return rows


def test_readme_table_is_what_the_masters_measure():
    rows = readme_rows()
    assert set(rows) == set(CASES), sorted(set(rows) ^ set(CASES))
    for (name, order), cells in rows.items():
        _, err, _, e, (nose, out) = figures(name, order)
        measured = [100 * err["X"], 100 * err["Y"], 100 * err["M"],
                    1e3 * e["x"], 1e3 * e["z"], e["theta"], nose, out]
        for text, value in zip(cells, measured):
            number = re.search(r"-?\d+(\.\d+)?(e-?\d+)?", text)
            assert number, (name, order, text)
            shown = number.group(0)
            digits = len(shown.split("e")[0].split(".")[1]) if "." in shown.split("e")[0] else 0
            scale = 10 ** int(shown.split("e")[1]) if "e" in shown else 1.0
            assert abs(float(shown) - value) <= 0.5 * 10 ** -digits * scale * 1.0001, \
                (name, order, text, value)
