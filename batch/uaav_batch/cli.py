"""`uaav-batch run STUDY.toml --out DIR` and `uaav-batch plot DIR` (docs/batch.md)."""

from __future__ import annotations

import argparse
import pathlib
import sys
import time

from .study import StudyError, load


def _run(args) -> int:
    from .execute import execute
    try:
        study = load(args.study)
    except StudyError as e:
        print(f"uaav-batch: {args.study}: {e}", file=sys.stderr)
        return 2
    if args.csv:
        study.csv = True
    started = time.perf_counter()
    try:
        table = execute(study, args.out, workers=args.workers, scheduler=args.scheduler,
                        resume=args.resume, serial=args.serial, shared_path=args.shared_path,
                        progress=not args.quiet, chunk=args.chunk)
    except KeyboardInterrupt:
        kept = _kept(args.out)
        print(f"uaav-batch: {study.name}: interrupted; {kept} finished runs kept in "
              f"{args.out}/results.parquet (--resume continues the study)", file=sys.stderr)
        return 130
    wall = time.perf_counter() - started
    if table is None:
        print(f"uaav-batch: {study.name}: no run finished", file=sys.stderr)
        return 1
    status = table.column("status").to_pylist()
    failed = sum(s != "ok" for s in status)
    print(f"uaav-batch: {study.name}: {len(status)} runs in {args.out}/results.parquet "
          f"({failed} failed), {wall:.1f} s")
    return 0


def _kept(folder) -> int:
    import pyarrow.parquet as pq
    from .execute import RESULTS
    path = pathlib.Path(folder) / RESULTS
    return pq.read_metadata(path).num_rows if path.exists() else 0


def _plot(args) -> int:
    from .execute import META, RESULTS
    from .plot import plot
    if not (args.dir / META).exists() or not (args.dir / RESULTS).exists():
        print(f"uaav-batch: {args.dir}: not the folder of a study run by `uaav-batch run` "
              f"(no {META} and {RESULTS})", file=sys.stderr)
        return 2
    files = plot(args.dir)
    for f in files:
        print(f)
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="uaav-batch", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a study into a folder")
    run.add_argument("study", type=pathlib.Path, help="the study's TOML file")
    run.add_argument("--out", required=True, type=pathlib.Path, help="output folder")
    run.add_argument("--workers", type=int, help="local worker processes (default: one per core)")
    run.add_argument("--scheduler", help="address of an existing Dask scheduler, tcp://HOST:PORT")
    run.add_argument("--resume", action="store_true", help="continue a study already in --out")
    run.add_argument("--serial", action="store_true", help="run in this process, no Dask")
    run.add_argument("--shared-path", action="store_true",
                     help="workers open the FMUs at the study's paths instead of receiving them")
    run.add_argument("--chunk", type=int, help="runs per task (default: chosen from the study size)")
    run.add_argument("--csv", action="store_true", help="also write results.csv")
    run.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    plot = sub.add_parser("plot", help="draw the figures of a finished study into its folder")
    plot.add_argument("dir", type=pathlib.Path)
    args = parser.parse_args(argv)
    if args.command == "run":
        if args.workers is not None and args.workers < 1:
            parser.error("--workers must be at least 1")
        if args.serial and args.scheduler:
            parser.error("--serial and --scheduler exclude each other")
        return _run(args)
    return _plot(args)


if __name__ == "__main__":
    sys.exit(main())
