#!/usr/bin/env python3
"""How much machine code of one library runs at least N times: its hot
code, which has to stay in the instruction cache.

Reads a callgrind profile written with per-instruction counts
(`valgrind --tool=callgrind --dump-instr=yes --compress-pos=no
--compress-strings=no ...`) and the library's disassembly (`objdump -d`; the
library must have its symbols: the FMUs' shipped libraries are stripped, so
profile copies of the FMUs holding the `cargo build --profile dist -p
uaav-plant -p uaav-controller` libraries, put into a package with `uaav
swap`). Prints, per function of the library, the bytes of the instructions
executed at least `--min` times and the 64-byte cache lines they occupy,
and the totals.

Usage: tools/hot_code.py PROFILE LIBRARY.so [--object NAME] [--min N] [--top K]
  The profile's object is found by file name: LIBRARY.so's, or NAME (an FMU
  loads its library under the FMU's name, e.g. UaavPlant.so for
  libuaav_plant.so).
"""

import argparse
import collections
import os
import re
import subprocess
import sys


def counts(profile, name):
    """Executions of each instruction address of the object called `name`, by function."""
    cost = collections.Counter()
    obj = fn = None
    after_call = False
    with open(profile) as f:
        for line in f:
            if line.startswith("ob="):
                obj = os.path.basename(line[3:].strip())
            elif line.startswith("fn="):
                fn = line[3:].strip()
            elif line.startswith("calls="):
                after_call = True
            elif m := re.match(r"^0x([0-9a-f]+) \d+ (\d+)", line):
                # The line after calls= is the call's inclusive cost, not the
                # instruction's own execution count.
                if not after_call and obj == name:
                    cost[(fn, int(m.group(1), 16))] += int(m.group(2))
                after_call = False
            else:
                after_call = False
    return cost


def sizes(library):
    """The length of each instruction of `library`, by address."""
    out = subprocess.run(["objdump", "-d", "--no-show-raw-insn", library],
                         capture_output=True, text=True, check=True).stdout
    addrs = [int(m.group(1), 16) for m in re.finditer(r"^\s*([0-9a-f]+):", out, re.M)]
    return {a: b - a for a, b in zip(addrs, addrs[1:])}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("profile")
    p.add_argument("library")
    p.add_argument("--min", type=int, default=2500,
                   help="executions that make an instruction hot (default 2500: once a "
                        "step of the 2500-step loop)")
    p.add_argument("--top", type=int, default=15, help="functions listed (default 15)")
    p.add_argument("--object", help="the library's file name in the profile (default: "
                                    "LIBRARY's)")
    a = p.parse_args()
    name = a.object or os.path.basename(a.library)
    cost = counts(a.profile, name)
    if not cost:
        sys.exit(f"no instruction of {name} in {a.profile} "
                 "(written with --dump-instr=yes --compress-pos=no --compress-strings=no?)")
    size = sizes(a.library)
    hot_bytes = collections.Counter()
    lines = collections.defaultdict(set)
    for (fn, addr), n in cost.items():
        if n >= a.min:
            hot_bytes[fn] += size.get(addr, 0)
            lines[fn].add(addr // 64)
    for fn, b in hot_bytes.most_common(a.top):
        print(f"{b:>7} bytes hot in {len(lines[fn]) * 64:>7} bytes of lines  {fn}")
    print(f"total: {sum(hot_bytes.values())} bytes hot in "
          f"{sum(len(v) for v in lines.values()) * 64} bytes of cache lines")


if __name__ == "__main__":
    main()
