"""Benchmark of uaav-batch on the default 2.5 s scenario (docs/batch.md):

- where one run's time goes, in one process: instantiating a pair (once per
  worker), fmi2Reset + start values + initialization, the communication
  loop split into the two FMUs' fmi2DoStep and the rest (the exchange through
  fmpy: fmi2GetReal/fmi2SetReal and the Python loop), the metrics; and the
  FMU compute of the same loop in Rust (`uaav run`'s loop_time_s) for scale;
- throughput in runs/s: serially in this process, and on one local Dask
  cluster of two workers with the runs on one worker and on both, in turn
  (steady state: every worker has built its loop before the clock starts;
  the cluster's start-up is reported apart), and the parallel efficiency
  rate(2) / (2 rate(1)), paired per repeat (serial, 1 worker, 2 workers in
  turn); and what the efficiency loses to: a run's own time when both cores
  compute, against the share of the workers' time spent outside runs.

    .venv/bin/python batch/bench.py [--runs 60] [--repeats 5] [--json]
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

from uaav_batch.execute import balanced_chunks, run_chunk  # noqa: E402
from uaav_batch.loop import ClosedLoop  # noqa: E402
from uaav_batch.metrics import summarize  # noqa: E402
from uaav_batch.study import repository_fmu_dir  # noqa: E402

EXPERIMENT = {"start": 0.0, "stop": 2.5, "step": 1e-3, "scheme": "gauss-seidel"}


def split(plant, controller, repeats: int) -> dict:
    t0 = time.perf_counter()
    loop = ClosedLoop(plant, controller, time_steps=True)
    instantiate = time.perf_counter() - t0
    rows = []
    for i in range(repeats):
        t0 = time.perf_counter()
        r = loop.run({"controller.observer.order": 1 + i % 2})
        t1 = time.perf_counter()
        summarize(r.time, r.columns)
        t2 = time.perf_counter()
        rows.append((t2 - t0, r.setup_s, r.loop_s, r.step_s, t2 - t1))
    loop.close()
    med = [statistics.median(x[j] for x in rows) for j in range(5)]
    return {"instantiate_s": instantiate, "run_s": med[0], "setup_s": med[1], "loop_s": med[2],
            "do_step_s": med[3], "exchange_s": med[2] - med[3], "metrics_s": med[4]}


def rust_loop_s(ssp: pathlib.Path) -> float:
    uaav = ssp.parent.parent / "release" / "uaav"
    times = []
    for _ in range(5):
        out = tempfile.mkdtemp()
        subprocess.run([str(uaav), "run", str(ssp), "--out", out, "-q"], check=True, capture_output=True)
        times.append(json.load(open(f"{out}/summary.json"))["loop_time_s"])
    return statistics.median(times)


def specs(n: int) -> list:
    return [{"run": i, "values": {"controller.observer.order": 1 + i % 2}} for i in range(n)]


def serial_rate(plant, controller, n: int) -> float:
    run_chunk(specs(1), str(plant), str(controller), EXPERIMENT, {}, [], 10)  # build the loop
    t0 = time.perf_counter()
    for chunk in range(0, n, 8):
        run_chunk(specs(n)[chunk:chunk + 8], str(plant), str(controller), EXPERIMENT, {}, [], 10)
    return n / (time.perf_counter() - t0)


def cluster_rates(plant, controller, n: int, repeats: int) -> dict:
    """One local cluster of 2 workers; `repeats` times, n runs on one worker,
    then n runs on both: medians of the rates and of the paired efficiency
    (pairing keeps the ratio meaningful on a machine whose speed drifts)."""
    import logging
    from dask.distributed import Client, LocalCluster, wait
    t0 = time.perf_counter()
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                           dashboard_address=None, silence_logs=logging.ERROR)
    client = Client(cluster)
    start_up = time.perf_counter() - t0
    try:
        p = client.scatter(plant.read_bytes(), broadcast=True)
        c = client.scatter(controller.read_bytes(), broadcast=True)
        names = list(client.scheduler_info()["workers"])
        wait([client.submit(run_chunk, specs(1), p, c, EXPERIMENT, {}, [], 10, pure=False, workers=[w])
              for w in names])

        def rate(workers: list) -> float:
            t0 = time.perf_counter()
            # Both workers: no restriction, as `uaav-batch run` submits.
            only = workers if len(workers) < len(names) else None
            futures = [client.submit(run_chunk, chunk, p, c, EXPERIMENT, {}, [], 10,
                                     pure=False, workers=only)
                       for chunk in balanced_chunks(specs(n), len(workers))]
            wait(futures)
            elapsed = time.perf_counter() - t0
            rows = [row for f in futures for row, _ in f.result()]
            assert all(row["status"] == "ok" for row in rows)
            busy = sum(row["wall_time_s"] for row in rows)
            # rate, mean time of one run inside the workers, share of the
            # workers' time spent running (the rest: dispatch, idle tail)
            return n / elapsed, busy / n, busy / (elapsed * len(workers))

        one, two, alone = [], [], []
        for _ in range(repeats):
            alone.append(serial_rate(plant, controller, n))
            one.append(rate(names[:1]))
            two.append(rate(names))
    finally:
        client.close()
        cluster.close()
    eff = [b[0] / (2 * a[0]) for a, b in zip(one, two)]
    med = lambda xs, j: statistics.median(x[j] for x in xs)  # noqa: E731
    return {"serial_runs_per_s": statistics.median(alone),
            "cluster1_runs_per_s": med(one, 0), "cluster2_runs_per_s": med(two, 0),
            "parallel_efficiency": statistics.median(eff), "efficiency_spread": [min(eff), max(eff)],
            "run_s_1_worker": med(one, 1), "run_s_2_workers": med(two, 1),
            "busy_1_worker": med(one, 2), "busy_2_workers": med(two, 2),
            "cluster_start_s": start_up}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=60, help="runs per throughput measurement")
    parser.add_argument("--repeats", type=int, default=5, help="paired 1-worker / 2-worker measurements")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    fmus = repository_fmu_dir()
    plant, controller = fmus / "UaavPlant.fmu", fmus / "UaavController.fmu"
    out = {"machine_cores": os.cpu_count(), "runs": args.runs}
    out["split"] = split(plant, controller, 15)
    out["rust_loop_s"] = rust_loop_s(fmus / "UaavClosedLoop.ssp")
    out.update(cluster_rates(plant, controller, args.runs, args.repeats))
    r1, r2 = out["cluster1_runs_per_s"], out["cluster2_runs_per_s"]
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
    s = out["split"]
    print(f"one run, default scenario, in one process (medians of 15): {1e3 * s['run_s']:.1f} ms")
    print(f"  reset, start values, initialization  {1e3 * s['setup_s']:6.1f} ms")
    print(f"  fmi2DoStep of both FMUs              {1e3 * s['do_step_s']:6.1f} ms "
          f"(uaav run's Rust loop, both FMUs: {1e3 * out['rust_loop_s']:.1f} ms)")
    print(f"  exchange through fmpy (get/set, loop) {1e3 * s['exchange_s']:5.1f} ms")
    print(f"  metrics                              {1e3 * s['metrics_s']:6.1f} ms")
    print(f"  instantiating the pair (once per worker): {1e3 * s['instantiate_s']:.1f} ms")
    print(f"throughput, {args.runs} runs: serial {out['serial_runs_per_s']:.1f} runs/s; "
          f"local cluster 1 worker {r1:.1f} runs/s, 2 workers {r2:.1f} runs/s "
          f"(parallel efficiency {100 * out['parallel_efficiency']:.0f} %, paired over {args.repeats} repeats: "
          f"{100 * out['efficiency_spread'][0]:.0f}-{100 * out['efficiency_spread'][1]:.0f} %); "
          f"cluster start-up {out['cluster_start_s']:.1f} s")
    print(f"  one run inside a worker: {1e3 * out['run_s_1_worker']:.1f} ms alone, "
          f"{1e3 * out['run_s_2_workers']:.1f} ms with both cores busy; workers busy "
          f"{100 * out['busy_1_worker']:.0f} % (1 worker), {100 * out['busy_2_workers']:.0f} % (2 workers), "
          f"the rest dispatch and the idle tail")
    return 0


if __name__ == "__main__":
    sys.exit(main())
