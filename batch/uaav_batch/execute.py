"""Running a study: serially in this process, on a local Dask cluster (the
default: one worker process per core) or on an existing Dask scheduler.

The runs go out in chunks; every finished chunk is written at once as one
Parquet file under `DIR/parts/` (written to a temporary name and renamed, so a
part is either whole or absent), and `DIR/results.parquet` is rebuilt from the
parts at the end, also after Ctrl-C or an error. `--resume` reads the parts
and runs only what is missing; the study must be the same (its digest: FMU
contents, experiment, every run's values).

Workers keep one ClosedLoop per FMU pair (instantiated once, fmi2Reset
between runs). With a scheduler, the FMUs are shipped as bytes to every
worker once (`Client.scatter(..., broadcast=True)`), or, with
`shared_path=True`, opened from the same path on every worker.
"""

from __future__ import annotations

import hashlib
import json
import os
import pathlib
import shutil
import tempfile
import time
import traceback

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from .loop import ClosedLoop, LoopError
from .metrics import summarize
from .study import Study

PARTS = "parts"
SERIES = "series"
RESULTS = "results.parquet"
META = "study.json"

# Per process: the closed loops already built, by FMU contents.
_LOOPS: dict = {}
_FILES: dict = {}


def _fmu_file(ref) -> str:
    """A path to the FMU `ref`: a path string as it is, bytes written once to
    a temporary file named by their digest."""
    if isinstance(ref, str):
        return ref
    digest = hashlib.sha256(ref).hexdigest()
    if digest not in _FILES:
        folder = pathlib.Path(tempfile.gettempdir()) / "uaav-batch-fmus"
        folder.mkdir(exist_ok=True)
        path = folder / f"{digest[:24]}.fmu"
        if not path.exists():
            tmp = path.with_suffix(f".{os.getpid()}.tmp")
            tmp.write_bytes(ref)
            tmp.replace(path)
        _FILES[digest] = str(path)
    return _FILES[digest]


def closed_loop(plant_ref, controller_ref, record=()) -> ClosedLoop:
    """This process's ClosedLoop of the two FMUs (built on first use)."""
    key = (_fmu_file(plant_ref), _fmu_file(controller_ref), tuple(record))
    if key not in _LOOPS:
        _LOOPS[key] = ClosedLoop(key[0], key[1], record=record)
    return _LOOPS[key]


def run_chunk(specs: list, plant_ref, controller_ref, experiment: dict, fixed: dict,
              series: list, decimate: int) -> list:
    """Runs `specs` ({"run", "values"}) and returns one (row, series) per run.
    A failed run gives a row with status "failed" and its error."""
    loop = closed_loop(plant_ref, controller_ref, series)
    out = []
    for spec in specs:
        t0 = time.perf_counter()
        row = {"run": spec["run"], **spec["values"]}
        kept = None
        try:
            result = loop.run({**fixed, **spec["values"]}, **experiment)
            row.update(summarize(result.time, result.columns))
            row.update(status="ok", error="", setup_s=result.setup_s, loop_s=result.loop_s)
            if series:
                idx = np.unique(np.r_[np.arange(0, result.time.size, decimate), result.time.size - 1])
                kept = {"time": result.time[idx], **{s: result.columns[s][idx] for s in series}}
        except LoopError as e:
            row.update(status="failed", error=str(e))
        except Exception as e:  # an unexpected failure of one run must not end the study
            row.update(status="failed", error=f"{type(e).__name__}: {e} "
                                              f"({traceback.format_exc(limit=2).strip()})")
        row["wall_time_s"] = time.perf_counter() - t0
        out.append((row, kept))
    return out


def _table(rows: list) -> pa.Table:
    columns: dict = {}
    for r in rows:
        for k in r:
            columns.setdefault(k, None)
    data = {}
    for k in columns:
        values = [r.get(k) for r in rows]
        if k in ("status", "error"):
            data[k] = pa.array(["" if v is None else str(v) for v in values], pa.string())
        elif k == "run":
            data[k] = pa.array(values, pa.int64())
        else:
            data[k] = pa.array([None if v is None else float(v) for v in values], pa.float64())
    return pa.table(data)


class Output:
    """The output folder: parts, series, the consolidated results."""

    def __init__(self, folder: pathlib.Path, study: Study, resume: bool):
        self.dir = pathlib.Path(folder)
        self.parts = self.dir / PARTS
        self.study = study
        meta = {"digest": study.digest(), "name": study.name, "runs": len(study.runs()),
                "grid": list(study.grid), "montecarlo": list(study.distributions),
                "fixed": study.fixed, "scheme": study.scheme,
                "assume_no_feedthrough": study.assume_no_feedthrough, "diverge": study.diverge, "start": study.start,
                "stop": study.stop, "step": study.step, "plant": str(study.plant),
                "controller": str(study.controller), "units": study.units}
        existing = self.dir / META
        if existing.exists() and any(self.parts.glob("*.parquet")):
            old = json.loads(existing.read_text())
            if not resume:
                raise SystemExit(f"uaav-batch: {self.dir} already holds results of study "
                                 f"{old.get('name')!r}: give --resume to continue it, or another --out")
            if old.get("digest") != meta["digest"]:
                raise SystemExit(f"uaav-batch: {self.dir} holds another study (its FMUs, experiment or "
                                 f"runs differ): --resume continues only the same study")
        self.parts.mkdir(parents=True, exist_ok=True)
        if study.series:
            (self.dir / SERIES).mkdir(exist_ok=True)
        existing.write_text(json.dumps(meta, indent=2) + "\n")
        (self.dir / "study.toml").write_text(study.source)

    def done(self) -> set:
        """Runs already written."""
        runs = set()
        for part in self.parts.glob("*.parquet"):
            runs.update(pq.read_table(part, columns=["run"]).column("run").to_pylist())
        return runs

    def write(self, results: list) -> int:
        """Writes one finished chunk; returns its number of failed runs."""
        rows = [r for r, _ in results]
        first = min(r["run"] for r in rows)
        path = self.parts / f"part-{first:08d}.parquet"
        tmp = path.with_suffix(".tmp")
        pq.write_table(_table(rows), tmp)
        tmp.replace(path)
        for row, kept in results:
            if kept is not None:
                s = self.dir / SERIES / f"run-{row['run']:08d}.parquet"
                pq.write_table(pa.table({k: pa.array(v) for k, v in kept.items()}), s)
        return sum(r["status"] != "ok" for r in rows)

    def consolidate(self) -> pa.Table | None:
        """results.parquet (and results.csv when asked) from every part, by run."""
        parts = sorted(self.parts.glob("*.parquet"))
        if not parts:
            return None
        table = pa.concat_tables([pq.read_table(p) for p in parts], promote_options="default")
        table = table.sort_by("run")
        front = ["run"] + [v for v in self.study.varied if v in table.column_names] + \
            ["status", "error", "wall_time_s"]
        order = front + [c for c in table.column_names if c not in front]
        table = table.select(order)
        tmp = self.dir / (RESULTS + ".tmp")
        pq.write_table(table, tmp)
        tmp.replace(self.dir / RESULTS)
        if self.study.csv:
            import pyarrow.csv as pcsv
            pcsv.write_csv(table, self.dir / "results.csv")
        return table


MAX_CHUNK = 16


def _chunks(specs: list, size: int) -> list:
    return [specs[i:i + size] for i in range(0, len(specs), size)]


def balanced_chunks(specs: list, workers: int) -> list:
    """Tasks for `workers` workers: a multiple of `workers` chunks (at least
    four per worker, at most MAX_CHUNK runs each) whose sizes differ by at
    most one, so that no worker is left with a long last chunk while the
    others idle. Order is kept: chunk i holds consecutive runs."""
    n = len(specs)
    if n == 0:
        return []
    per_worker = max(4, -(-n // (MAX_CHUNK * workers)))
    count = min(n, workers * per_worker)
    base, extra = divmod(n, count)
    out, i = [], 0
    for j in range(count):
        size = base + (j < extra)
        out.append(specs[i:i + size])
        i += size
    return out


def execute(study: Study, out, workers: int | None = None, scheduler: str | None = None,
            resume: bool = False, serial: bool = False, shared_path: bool = False,
            progress: bool = True, chunk: int | None = None) -> pa.Table | None:
    """Runs `study` into folder `out` (module doc) and returns the results table."""
    output = Output(pathlib.Path(out), study, resume)
    done = output.done() if resume else set()
    pending = [s for s in study.runs() if s["run"] not in done]
    total = len(study.runs())
    experiment = {"start": study.start, "stop": study.stop, "step": study.step, "scheme": study.scheme,
                  "diverge": study.diverge, "assume_no_feedthrough": tuple(study.assume_no_feedthrough)}
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=total, initial=total - len(pending), unit="run", dynamic_ncols=True,
                   desc=study.name, smoothing=0.1)
    failed = 0
    client = cluster = None

    def finished(results):
        nonlocal failed
        failed += output.write(results)
        if bar is not None:
            bar.update(len(results))
            bar.set_postfix(failed=failed, refresh=False)

    try:
        if not pending:
            pass
        elif serial:
            size = chunk or 8
            for specs in _chunks(pending, size):
                finished(run_chunk(specs, str(study.plant), str(study.controller), experiment,
                                   study.fixed, study.series, study.decimate))
        else:
            import logging
            from dask.distributed import Client, LocalCluster, as_completed
            if scheduler:
                client = Client(scheduler)
            else:
                n = workers or os.cpu_count() or 1
                # No dashboard; the scheduler's HTTP server (health, metrics)
                # on a free port: its default, 8787, may be another cluster's,
                # which would only cost a warning, but a warning all the same.
                cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                       dashboard_address=None, silence_logs=logging.ERROR,
                                       scheduler_kwargs={"dashboard": False,
                                                         "dashboard_address": ":0"})
                client = Client(cluster)
            n_workers = max(1, len(client.scheduler_info().get("workers", {})) or (workers or 1))
            tasks = _chunks(pending, chunk) if chunk else balanced_chunks(pending, n_workers)
            if shared_path:
                plant_ref, ctrl_ref = str(study.plant), str(study.controller)
            else:
                plant_ref = client.scatter(study.plant.read_bytes(), broadcast=True)
                ctrl_ref = client.scatter(study.controller.read_bytes(), broadcast=True)
            futures = [client.submit(run_chunk, specs, plant_ref, ctrl_ref, experiment, study.fixed,
                                     study.series, study.decimate, pure=False)
                       for specs in tasks]
            for future in as_completed(futures):
                finished(future.result())
    finally:
        if bar is not None:
            bar.close()
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
        table = output.consolidate()
    return table


def clean(folder) -> None:
    """Removes a study's output folder (parts, series, results)."""
    shutil.rmtree(folder, ignore_errors=True)
