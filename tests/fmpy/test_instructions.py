"""`tools/instructions` (README "Performance"): the instructions of the FMI
loop and of the monolithic loop, counted under callgrind. A count does not move
with the machine's speed, so this is the check of the FMI layer's cost that a
timed ratio on a shared machine cannot be: the instructions the FMI loop runs
beyond the monolithic loop's, a step, stay within twice what README states."""

import json
import os
import shutil
import subprocess

from conftest import FMU_DIR, ROOT
from test_bench import readme_number


def test_the_fmi_layer_instructions_readme_states_hold_within_a_factor_2():
    assert shutil.which("valgrind"), "valgrind is missing (tests/run installs it as root)"
    env = dict(os.environ)
    env.pop("LD_PRELOAD", None)
    p = subprocess.run([str(ROOT / "tools" / "instructions"), "--json",
                        str(FMU_DIR / "UaavClosedLoop.ssp")],
                       capture_output=True, text=True, cwd=ROOT, env=env, timeout=600)
    assert p.returncode == 0, p.stderr[-3000:]
    r = json.loads(p.stdout)
    print(r)
    assert r["steps"] == 2500
    # Both loops were found and counted: the floor is the same physics, so
    # the FMI loop costs at least as much and not twice as much.
    assert 0 < r["monolithic_loop_instructions"] <= r["fmi_loop_instructions"]
    assert r["fmi_overhead_instructions_ratio"] < 2
    stated = readme_number("overhead_instructions_per_step")
    assert r["overhead_instructions_per_step"] <= 2 * stated, (r, stated)
