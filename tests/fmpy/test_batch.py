"""uaav-batch (batch/, docs/batch.md): study files, the fmpy closed loop
against `uaav run`, the metrics against `uaav paper`, reuse by fmi2Reset,
serial = local cluster = scheduler with two workers, failures, resume, plots."""

import csv
import json
import math
import os
import pathlib
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import warnings

import numpy as np
import pyarrow.parquet as pq
import pytest

from conftest import FMU_DIR, ROOT, target_dir
from uaav_batch import ClosedLoop, LoopError, StudyError, parse
from uaav_batch.execute import execute
from uaav_batch.metrics import flatten, summarize
from uaav_batch.plot import plot
from uaav_batch.study import load

PLANT, CONTROLLER = FMU_DIR / "UaavPlant.fmu", FMU_DIR / "UaavController.fmu"
EXAMPLES = ROOT / "batch" / "examples"
UAAV = target_dir() / "release" / "uaav"


@pytest.fixture(scope="module")
def loop():
    loop = ClosedLoop(PLANT, CONTROLLER)
    yield loop
    loop.close()


def uaav_run(scheme: str, *sets) -> dict:
    out = pathlib.Path(tempfile.mkdtemp())
    try:
        args = [str(UAAV), "run", str(FMU_DIR / "UaavClosedLoop.ssp"), "--scheme", scheme, "--out", str(out), "-q"]
        for s in sets:
            args += ["--set", s]
        subprocess.run(args, check=True)
        with open(out / "results.csv") as f:
            rows = list(csv.DictReader(f))
    finally:
        shutil.rmtree(out)
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def study(text: str, tmp_path):
    path = tmp_path / "study.toml"
    path.write_text(text)
    return load(path)


# --- study files ---------------------------------------------------------------


def test_a_study_expands_grid_times_samples_reproducibly(tmp_path):
    s = study("""
[grid]
"controller.observer.c" = [20, 50]
"controller.observer.order" = [1, 2]
[montecarlo]
samples = 3
seed = 7
"plant.vehicle.mass" = { normal = [32.5, 1.6] }
"plant.waves.heading" = { choice = [0.0, 1.57] }
""", tmp_path)
    runs = s.runs()
    assert len(runs) == 2 * 2 * 3 and [r["run"] for r in runs] == list(range(12))
    # Grid-major, the same samples at every grid point.
    assert runs[0]["values"]["controller.observer.c"] == 20 and runs[11]["values"]["controller.observer.c"] == 50
    masses = [r["values"]["plant.vehicle.mass"] for r in runs]
    assert masses[:3] == masses[3:6] == masses[9:12]
    assert s.runs() == runs and study(s.source, tmp_path).runs() == runs
    assert all(r["values"]["plant.waves.heading"] in (0.0, 1.57) for r in runs)
    assert s.plant == PLANT.resolve() and s.stop == 2.5 and s.step == 1e-3 and s.scheme == "gauss-seidel"


@pytest.mark.parametrize("text, message", [
    ("[grid]\n\"observer.c\" = [1]\n", "expected plant.VARIABLE or controller.VARIABLE"),
    ("[grid]\n\"controller.observer.c\" = []\n", "non-empty list"),
    ("[montecarlo]\nsamples = 3\n\"plant.vehicle.mass\" = { gauss = [1, 2] }\n", "unknown distribution 'gauss'"),
    ("[montecarlo]\nsamples = 0\n\"plant.vehicle.mass\" = { normal = [1, 2] }\n", "samples = 0"),
    ("[montecarlo]\nsamples = 3\n\"plant.vehicle.mass\" = { uniform = [2, 1] }\n", "low <= high"),
    ("[study]\nscheme = \"parallel\"\n", "scheme = 'parallel'"),
    ("[study]\nstop = -1.0\n", "stop > start"),
    ("[study]\nplant = \"nowhere.fmu\"\n", "no such file"),
    ("[study]\ncolour = 1\n", "unknown key(s) ['colour']"),
    ("[fixed]\n\"plant.vehicle.mass\" = 30\n[grid]\n\"plant.vehicle.mass\" = [31]\n", "more than one"),
    ("[nonsense]\n", "unknown table"),
    ("study = 3\n", "study = 3: expected a table [study]"),
    ("[output]\nseries = \"plant.eta.z\"\n", "expected a list"),
    ("[study]\ndiverge = 0\n", "diverge = 0.0: expected a distance > 0 m"),
    ("[grid]\n\"controller.observer.cc\" = [1]\n", "has no variable 'observer.cc'"),
    ("[fixed]\n\"plant.eta.z\" = 1\n", "only parameters and inputs can be set, it is an output"),
    ("[grid]\n\"controller.observer.order\" = [1, 1.5]\n", "is Integer: 1.5 does not fit"),
    ("[montecarlo]\nsamples = 2\n\"controller.observer.order\" = { uniform = [1, 2] }\n",
     "draw it with choice"),
    ("[fixed]\n\"plant.waves.enabled\" = 2\n", "is Boolean: 2 does not fit"),
    ("[output]\nseries = [\"plant.eta.zz\"]\n", "series 'plant.eta.zz'"),
    ("[study]\nassume_no_feedthrough = [\"vehicle\"]\n",
     "assume_no_feedthrough = ['vehicle']: expected a list of components (plant, controller)"),
])
def test_a_bad_study_is_refused_naming_the_key(text, message, tmp_path):
    with pytest.raises(StudyError, match=None) as e:
        study(text, tmp_path)
    assert message in str(e.value), str(e.value)


def test_every_example_study_parses():
    for path in sorted(EXAMPLES.glob("*.toml")):
        s = load(path)
        assert s.runs(), path


# --- the loop ------------------------------------------------------------------


@pytest.mark.parametrize("scheme", ["gauss-seidel", "jacobi"])
def test_the_loop_equals_uaav_run(loop, scheme):
    """The same FMUs, the same exchange: uaav run's table to 1e-9."""
    ref = uaav_run(scheme, "controller.observer.order=2")
    res = loop.run({"controller.observer.order": 2}, scheme=scheme)
    assert np.array_equal(res.time, ref["time"])
    worst = max(float(np.max(np.abs(v - ref[k]))) for k, v in res.columns.items())
    print(f"{scheme}: max difference to uaav run {worst:.1e} over {len(res.columns)} columns")
    assert worst < 1e-9


@pytest.mark.parametrize("order", [1, 2])
def test_the_metrics_equal_uaav_paper(loop, order):
    """README's definitions: every figure of summary.json to 1e-9."""
    out = tempfile.mkdtemp()
    try:
        subprocess.run([str(UAAV), "paper", "--out", out, "-q"], cwd=ROOT, check=True, capture_output=True)
        summary = json.load(open(f"{out}/summary.json"))
    finally:
        shutil.rmtree(out)
    ref = flatten(summary if order == 1 else summary["order2"])
    res = loop.run({"controller.observer.order": order})
    mine = summarize(res.time, res.columns)
    compared, worst = 0, 0.0
    for key, value in ref.items():
        if key.startswith("order2.") or key in ("wall_time_s", "total_wall_time_s", "observer_order",
                                                "observer_skip_s", "observer_band", "tracking_after_s",
                                                "scenario_caveat"):
            continue
        assert key in mine, key
        if value is None:
            assert mine[key] is None, key
        else:
            diff = abs(mine[key] - value) / max(1.0, abs(value))
            assert diff <= 1e-9, (key, mine[key], value)
            worst = max(worst, diff)
        compared += 1
    assert compared >= 40, compared
    print(f"order {order}: {compared} metrics, largest difference to uaav paper {worst:.1e}")
    assert abs(mine["final_height"] - res.columns["plant.height"][-1]) == 0.0


def test_a_step_is_one_get_and_one_set_per_direction(loop):
    """The exchange design (docs/batch.md, "Speed"): per communication point
    one fmi2GetReal and one fmi2SetReal on each FMU, one fmi2DoStep each."""
    calls = {}
    saved = {}
    for comp in (loop.plant, loop.ctrl):
        for attr in ("get_real", "set_real", "do_step"):
            saved[comp.name, attr] = f = getattr(comp, attr)

            def counted(*args, f=f, key=(comp.name, attr)):
                calls[key] = calls.get(key, 0) + 1
                return f(*args)
            setattr(comp, attr, counted)
    try:
        res = loop.run({}, stop=0.5)
    finally:
        for (name, attr), f in saved.items():
            setattr(loop.plant if name == "plant" else loop.ctrl, attr, f)
    n = res.time.size - 1
    assert n == 500
    for name in ("plant", "controller"):
        # n + 1 communication points and the exchange in Initialization Mode
        assert calls[name, "get_real"] == calls[name, "set_real"] == n + 2, calls
        assert calls[name, "do_step"] == n, calls


def test_reset_gives_the_results_of_a_fresh_instance(loop):
    """fmi2Reset between runs: bit for bit what a new pair of instances gives."""
    loop.run({"plant.waves.enabled": True, "plant.synthetic.scale": 2.0})
    again = loop.run({"controller.observer.order": 2})
    fresh = ClosedLoop(PLANT, CONTROLLER)
    try:
        first = fresh.run({"controller.observer.order": 2})
    finally:
        fresh.close()
    for k in first.columns:
        assert np.array_equal(first.columns[k], again.columns[k]), k


def test_a_failing_run_names_function_component_and_message(loop):
    with pytest.raises(LoopError, match=r"controller: fmi2SetReal of controller.k2 = 0.4 .*outside"):
        loop.run({"controller.controller.k2": 0.4})
    with pytest.raises(LoopError, match="has no variable 'nope'"):
        loop.run({"plant.nope": 1.0})
    # A diverging case (k2 far beyond what a 1 ms loop can carry) is stopped.
    with pytest.raises(LoopError, match=r"diverged: \|plant.eta.[xyz]\| = .* m > 1000 m at t = "):
        loop.run({"controller.controller.k2": 3000.0})
    with pytest.raises(LoopError, match=r"diverged: \|plant.eta.z\| = 2 m > 1 m at t = 0 s"):
        loop.run({}, diverge=1.0)
    # The pair is usable afterwards.
    assert loop.run({}).columns["plant.eta.x"].size == 2501


# --- execution -----------------------------------------------------------------

SMALL = """
[study]
name = "small"
stop = 0.6
[grid]
"controller.observer.order" = [1, 2]
[montecarlo]
samples = 3
seed = 3
"plant.synthetic.scale" = { uniform = [0.5, 1.5] }
"controller.controller.k2" = { choice = [10.0, 0.4] }
[output]
series = ["plant.eta.z"]
decimate = 50
"""


def table(out) -> dict:
    return pq.read_table(pathlib.Path(out) / "results.parquet").to_pydict()


def comparable(t: dict) -> dict:
    return {k: v for k, v in t.items() if k not in ("wall_time_s", "setup_s", "loop_s")}


def test_serial_equals_local_cluster_and_failures_are_recorded(tmp_path):
    s = study(SMALL, tmp_path)
    serial = execute(s, tmp_path / "serial", serial=True, progress=False).to_pydict()
    local = execute(s, tmp_path / "local", workers=2, progress=False).to_pydict()
    assert comparable(serial) == comparable(local)
    assert serial["run"] == list(range(6))
    failed = [i for i, st in enumerate(serial["status"]) if st != "ok"]
    bad = [i for i, k2 in enumerate(serial["controller.controller.k2"]) if k2 == 0.4]
    assert failed == bad and failed, (failed, bad)
    assert all("controller.k2" in serial["error"][i] for i in failed)
    assert all(serial["nose_out_s"][i] is None for i in failed)
    ok = [i for i in range(6) if i not in failed]
    assert all(serial["fully_out_s"][i] is None and serial["final_height"][i] is not None for i in ok)
    series = sorted((tmp_path / "serial" / "series").glob("*.parquet"))
    assert len(series) == len(ok)
    z = pq.read_table(series[0]).to_pydict()
    assert z["time"][0] == 0.0 and abs(z["time"][-1] - 0.6) < 1e-12 and len(z["time"]) == 13


def test_a_local_cluster_starts_without_a_warning_when_another_holds_the_default_port(tmp_path):
    # Dask's scheduler serves HTTP on 8787 unless told otherwise; another cluster on the
    # machine (a second test worker, a user's notebook) may hold it.
    s = study(SMALL, tmp_path)
    with socket.socket() as holder:
        try:
            holder.bind(("0.0.0.0", 8787))
            holder.listen()
        except OSError:
            pass  # already held by someone else: the same situation
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            table = execute(s, tmp_path / "local", workers=1, progress=False).to_pydict()
    assert len(table["run"]) == 6


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def test_a_scheduler_with_two_workers_gives_the_same_results(tmp_path):
    s = study(SMALL, tmp_path)
    serial = execute(s, tmp_path / "serial", serial=True, progress=False).to_pydict()
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    bindir = pathlib.Path(sys.executable).parent
    env = {**os.environ, "DASK_DISTRIBUTED__WORKER__DAEMON": "False"}
    procs = [subprocess.Popen([str(bindir / "dask"), "scheduler", "--host", "127.0.0.1", "--port", str(port),
                               "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)]
    try:
        time.sleep(2.0)
        for _ in range(2):
            procs.append(subprocess.Popen([str(bindir / "dask"), "worker", address, "--nthreads", "1",
                                           "--no-dashboard"], stdout=subprocess.DEVNULL,
                                          stderr=subprocess.DEVNULL, env=env))
        from dask.distributed import Client
        with Client(address, timeout=30) as client:
            client.wait_for_workers(2, timeout=60)
        remote = execute(s, tmp_path / "remote", scheduler=address, progress=False).to_pydict()
        shared = execute(s, tmp_path / "shared", scheduler=address, shared_path=True,
                         progress=False).to_pydict()
    finally:
        for p in procs[::-1]:
            p.terminate()
        for p in procs:
            p.wait(timeout=30)
    assert comparable(remote) == comparable(serial)
    assert comparable(shared) == comparable(serial)


def test_resume_runs_only_what_is_missing(tmp_path):
    s = study(SMALL, tmp_path)
    out = tmp_path / "out"
    full = comparable(execute(s, out, serial=True, progress=False, chunk=1).to_pydict())
    parts = sorted((out / "parts").glob("*.parquet"))
    assert len(parts) == 6
    for p in parts[2:5]:
        p.unlink()
    (out / "results.parquet").unlink()
    with pytest.raises(SystemExit, match="--resume"):
        execute(s, out, serial=True, progress=False)
    before = {p.name: p.stat().st_mtime_ns for p in (out / "parts").glob("*.parquet")}
    resumed = comparable(execute(s, out, serial=True, progress=False, resume=True, chunk=1).to_pydict())
    assert resumed == full
    after = {p.name: p.stat().st_mtime_ns for p in (out / "parts").glob("*.parquet")}
    assert all(after[k] == v for k, v in before.items()) and len(after) == 6
    # Another study is not resumed into the same folder.
    other = study(SMALL.replace("seed = 3", "seed = 4"), tmp_path)
    with pytest.raises(SystemExit, match="another study"):
        execute(other, out, serial=True, progress=False, resume=True)


def test_the_command_line_and_the_plots(tmp_path):
    path = tmp_path / "grid.toml"
    path.write_text('[study]\nname = "cli"\nstop = 0.3\n[grid]\n"controller.observer.c" = [20, 50]\n'
                    '"controller.observer.order" = [1, 2]\n')
    exe = pathlib.Path(sys.executable).parent / "uaav-batch"
    out = tmp_path / "out"
    r = subprocess.run([str(exe), "run", str(path), "--out", str(out), "--serial", "-q"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "4 runs" in r.stdout and (out / "results.parquet").exists()
    files = plot(out)
    assert any(f.name.startswith("heatmap_") for f in files) and any(f.name.startswith("grid_") for f in files)
    for f in files:
        assert f.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    bad = subprocess.run([str(exe), "run", str(tmp_path / "missing.toml"), "--out", str(out)],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "missing.toml" in bad.stderr
    mc = tmp_path / "mc.toml"
    mc.write_text('[study]\nstop = 0.3\n[montecarlo]\nsamples = 6\nseed = 1\n'
                  '"plant.vehicle.mass" = { normal = [32.5, 1.0] }\n')
    assert subprocess.run([str(exe), "run", str(mc), "--out", str(tmp_path / "mc"), "--serial", "-q",
                           "--csv"]).returncode == 0
    assert any(f.name.startswith("mc_") for f in plot(tmp_path / "mc"))
    with open(tmp_path / "mc" / "results.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 6 and rows[0]["status"] == "ok" and "plant.vehicle.mass" in rows[0]
    assert json.loads((tmp_path / "mc" / "study.json").read_text())["units"] == {"plant.vehicle.mass": "kg"}
    nothing = subprocess.run([str(exe), "plot", str(tmp_path)], capture_output=True, text=True)
    assert nothing.returncode == 2 and "not the folder of a study" in nothing.stderr


@pytest.mark.parametrize("mode", [["--serial", "--chunk", "1"], ["--workers", "2", "--chunk", "1"]])
def test_ctrl_c_keeps_every_finished_run_and_resume_completes(mode, tmp_path):
    path = tmp_path / "long.toml"
    # Whole 2.5 s runs (about 70 ms each): after the third part, the rest takes
    # seconds, so the signal lands mid-study even on a loaded machine.
    path.write_text('[study]\nstop = 2.5\n[montecarlo]\nsamples = 60\nseed = 5\n'
                    '"plant.synthetic.scale" = { uniform = [0.5, 1.5] }\n')
    exe = pathlib.Path(sys.executable).parent / "uaav-batch"
    out = tmp_path / "out"
    # Ctrl-C as a terminal delivers it: with SIGINT at its default disposition in the
    # child even when this suite runs as a background job (which ignores SIGINT, and
    # an ignored signal stays ignored across exec).
    proc = subprocess.Popen([str(exe), "run", str(path), "--out", str(out), "-q", *mode],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 60
    while len(list((out / "parts").glob("*.parquet"))) < 3 and time.monotonic() < deadline:
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    kept = table(out)
    assert 3 <= len(kept["run"]) < 60, len(kept["run"])
    assert f"{len(kept['run'])} finished runs kept" in err and "--resume" in err
    assert all(s == "ok" for s in kept["status"])
    r = subprocess.run([str(exe), "run", str(path), "--out", str(out), "-q", "--serial", "--resume"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    full = comparable(table(out))
    assert full["run"] == list(range(60))
    fresh = comparable(execute(load(path), tmp_path / "fresh", serial=True, progress=False).to_pydict())
    assert full == fresh
