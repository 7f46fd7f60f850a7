"""Simulate UaavPlant alone with fmpy: a constant-thrust water exit.

Usage: tools/main [--thrust N] [--stop T] [--out DIR]

Writes DIR/results.csv (every output at 1 ms) and DIR/summary.json (phase
change times, final state) and prints the summary.
"""

import argparse
import json
import os
import pathlib

import numpy as np
from fmpy import simulate_fmu
from fmpy.util import write_csv

ROOT = pathlib.Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--thrust", type=float, default=800.0, help="constant tau.X in N")
    ap.add_argument("--stop", type=float, default=4.0, help="stop time in s")
    ap.add_argument("--out", default=str(ROOT / "out" / "plant"), help="output folder")
    args = ap.parse_args()

    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    fmu = target / "fmu" / "UaavPlant.fmu"
    names = ["time"] + ["tau." + c for c in "XYZKMN"]
    row = [args.thrust, 0.0, 0.0, 0.0, 0.0, 0.0]
    inputs = np.array([(0.0, *row), (args.stop, *row)], dtype=[(n, np.float64) for n in names])
    res = simulate_fmu(str(fmu), stop_time=args.stop, output_interval=1e-3, input=inputs)

    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    write_csv(str(out / "results.csv"), res)
    t, phase = res["time"], res["phase"]

    def first(cond):
        idx = np.flatnonzero(cond)
        return float(t[idx[0]]) if idx.size else None

    summary = {
        "thrust_N": args.thrust,
        "stop_s": args.stop,
        "nose_out_s": first(phase >= 2),
        "fully_out_s": first(phase == 3),
        "final": {n: float(res[n][-1]) for n in res.dtype.names if n != "time"},
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(json.dumps({k: v for k, v in summary.items() if k != "final"}, indent=2))
    print(f"wrote {out / 'results.csv'} and {out / 'summary.json'}")


if __name__ == "__main__":
    main()
