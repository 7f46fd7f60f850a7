"""Every command README.md and docs/*.md show runs as written.

- Each line of a ```sh block (continuations joined, comments dropped), and
  each complete command in backquotes in the text (`cargo …`, `.venv/bin/…`,
  `tools/…`, `target/release/…`; a synopsis with placeholders is not one),
  runs from the repository root with bash and must exit 0. Outputs the commands
  write under `out/`, and the files they regenerate in `docs/data/` and
  `docs/img`, go to a temporary folder instead, and `target/` means the
  cargo target directory of this run. Commands that cannot run inside the
  test suite are listed in SKIP with the reason; a pytest command of this
  suite's files only collects, a cargo test or bench command only builds
  (tests/run runs those tests), the batch benchmark runs 2 runs once,
  `uaav bench` one round of 200 steps and the work–precision study times
  each point once.
- The ```python block of README "Use it from Python" runs and prints the
  height `uaav run` computes for the same settings.
- Every `--set COMPONENT.VARIABLE=VALUE` the text shows names a parameter or
  input of that component's FMU, and every parameter of README's parameter
  tables is one of the FMU's parameters: a renamed variable fails here, not
  in the reader's shell.
"""

import json
import os
import re
import subprocess
import sys

import pytest
from fmpy import read_model_description

from conftest import FMU_DIR, ROOT, target_dir

DOCS = [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md"))
SKIP = {
    "tests/run": "the test command itself (this suite is part of it)",
    ".venv/bin/dask scheduler --port 8786": "starts a server that runs until stopped",
    ".venv/bin/dask worker tcp://SCHEDULER:8786 --nworkers auto --nthreads 1":
        "needs a scheduler on another machine (SCHEDULER is a placeholder)",
    "tools/fuzz-valgrind 8": "runs the fuzz tests under valgrind, minutes long "
        "(docs/RELIABILITY.md states its result)",
}


def blocks(lang: str):
    """(file, line of the block, text) of every fenced block of `lang`."""
    for path in DOCS:
        text = path.read_text()
        for m in re.finditer(r"^[ \t]*```" + lang + r"\n(.*?)^[ \t]*```", text, re.S | re.M):
            yield path, text[:m.start()].count("\n") + 2, m.group(1)


def commands():
    """(id, commands) of every ```sh block: its commands in order (a block is
    one session: a later command may use what an earlier one wrote)."""
    out = []
    for path, first, text in blocks("sh"):
        lines = text.splitlines()
        found, k = [], 0
        while k < len(lines):
            line = lines[k]
            while line.rstrip().endswith("\\") and k + 1 < len(lines):
                k += 1
                line = line.rstrip()[:-1] + " " + lines[k].strip()
            k += 1
            # A comment starts at a "#" after whitespace (or the line's start).
            command = re.split(r"(?:^|\s)#", line, maxsplit=1)[0].strip()
            command = " ".join(command.split())
            if command:
                found.append(command)
        if found:
            out.append((f"{path.name}:{first}", found))
    return out


INLINE = re.compile(r"`((?:cargo |\.venv/bin/|tools/|target/release/)[^`]*)`")
# Placeholders (DIR, STUDY.toml, …) mark a synopsis, not a command.
SYNOPSIS = re.compile(r"\b[A-Z]{3,}\b|…|\[")


def inline_commands():
    """(id, command) of every complete command in backquotes in the running text."""
    out, seen = [], set()
    for path in DOCS:
        text = path.read_text()
        prose = re.sub(r"^```.*?^```", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S | re.M)
        for m in INLINE.finditer(prose):
            command = " ".join(m.group(1).split())
            if SYNOPSIS.search(command) or command in seen:
                continue
            seen.add(command)
            out.append((f"{path.name}:{prose[:m.start()].count(chr(10)) + 1}", [command]))
    return out


def runnable(command: str) -> str:
    """What the suite runs for a documented command: a pytest run of this suite's
    files only collects and a cargo test or bench command only builds its targets
    (`--no-run`, without the environment it sets: tests/run runs the tests, and
    a benchmark's numbers are not a test's), the batch benchmark runs 2 runs
    once, `uaav bench` one round of 200 steps (its full report is
    test_bench.py's) and the work–precision study times each point once."""
    if " -m pytest " in command:
        return command + " --collect-only -q"
    env = re.match(r"(?:[A-Z_]+=\S* )*", command).group(0)
    if command[len(env):].startswith(("cargo test ", "cargo bench ")):
        head, sep, tail = command[len(env):].partition(" -- ")
        return head + " --no-run"
    if command.startswith(".venv/bin/python batch/bench.py"):
        return ".venv/bin/python batch/bench.py --runs 2 --repeats 1"
    if re.match(r"(cargo run --release -- |target/release/uaav )bench\b", command):
        # One round of 200 steps (tests/fmpy/test_bench.py checks a full report).
        return re.sub(r" --(repeats|steps) \S+", "", command) + " --repeats 1 --steps 200"
    if command.startswith("cargo run --release --example work_precision -- "):
        # Every point of the study, each timed once (the counts and errors are the same).
        return command.replace(" -- ", " -- --repeats 1 ", 1)
    return command


def localized(command: str, out_dir) -> str:
    """The command with its `out/` under `out_dir` and `target/` the target directory.
    What the docs regenerate in `docs/data/` and `docs/img` goes to `out_dir` too, so
    that a test run leaves the committed files as they are."""
    command = re.sub(r"(?<![\w/.])out/", f"{out_dir}/", command)
    command = re.sub(r"(?<![\w/.])docs/data/", f"{out_dir}/", command)
    command = re.sub(r"(?<![\w/.])docs/img\b", f"{out_dir}/img", command)
    return re.sub(r"(?<![\w/.=])target/", f"{target_dir()}/", command)


def unique(entries):
    """Each command once: an inline command already run in a block is left out."""
    seen, out = set(), []
    for where, cmds in entries:
        cmds = [c for c in cmds if c not in seen]
        seen.update(cmds)
        if cmds:
            out.append((where, cmds))
    return out


COMMANDS = unique(commands() + inline_commands())


def test_the_docs_show_commands():
    every = [c for _, cmds in COMMANDS for c in cmds]
    assert len(every) >= 15, COMMANDS
    assert set(SKIP) <= set(every), "a skipped command is no longer in the docs"


@pytest.mark.parametrize("where, cmds", COMMANDS, ids=[w for w, _ in COMMANDS])
def test_documented_commands_run(where, cmds, tmp_path):
    run = [c for c in cmds if c not in SKIP]
    if not run:
        pytest.skip("; ".join(SKIP[c] for c in cmds))
    env = dict(os.environ)
    env["UAAV_PYTHON"] = sys.executable
    for command in run:
        p = subprocess.run(["bash", "-o", "pipefail", "-c", localized(runnable(command), tmp_path)], cwd=ROOT,
                           capture_output=True, text=True, env=env, timeout=900)
        assert p.returncode == 0, f"{where}: {command}\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}"


def test_the_python_example_prints_what_uaav_run_computes(tmp_path):
    section = (ROOT / "README.md").read_text().split("## Use it from Python", 1)[1].split("\n## ", 1)[0]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    script = tmp_path / "example.py"
    script.write_text(localized(code, tmp_path))
    p = subprocess.run([sys.executable, str(script)], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    height = float(re.search(r"height at 2\.5 s: ([0-9.]+) m", p.stdout).group(1))
    exe = target_dir() / "release" / "uaav"
    subprocess.run([str(exe), "run", str(FMU_DIR / "UaavClosedLoop.ssp"), "--set", "controller.observer.order=2",
                    "--set", "plant.vehicle.mass=33", "--out", str(tmp_path / "run"), "-q"], check=True)
    ref = json.loads((tmp_path / "run" / "summary.json").read_text())["final"]["plant.height"]
    assert abs(height - ref) < 1e-6, (height, ref)  # printed with 6 decimals


def settable(identifier: str) -> set:
    md = read_model_description(str(FMU_DIR / f"{identifier}.fmu"))
    return {v.name for v in md.modelVariables if v.causality in ("parameter", "input")}


def expand(token: str) -> list:
    m = re.fullmatch(r"(.*)\{([^}]*)\}(.*)", token)
    return [m.group(1) + part + m.group(3) for part in m.group(2).split(",")] if m else [token]


def test_every_set_in_the_docs_names_a_settable_variable():
    names = {"plant": settable("UaavPlant"), "controller": settable("UaavController")}
    seen = 0
    for path in DOCS:
        for m in re.finditer(r"--set\s+([A-Za-z][\w.{},]*)=", path.read_text()):
            component, _, variable = m.group(1).partition(".")
            if component not in names:  # the fixtures' lag1, C.V placeholders
                continue
            for v in expand(variable):
                assert v in names[component], f"{path.name}: --set {component}.{v}: {component} has no such " \
                                               "parameter or input"
                seen += 1
    assert seen >= 8


def test_every_parameter_in_the_readme_tables_exists():
    text = (ROOT / "README.md").read_text()
    for section, identifier in (("## UaavPlant parameters", "UaavPlant"),
                                ("## UaavController parameters", "UaavController")):
        body = text.split(section, 1)[1].split("\n## ", 1)[0]
        names = settable(identifier)
        rows = re.findall(r"^\| `([A-Za-z][\w.{},]*)` \|", body, re.M)
        assert len(rows) >= 10, section
        for token in rows:
            for name in expand(token):
                assert name in names, f"{section}: `{name}` is not a parameter of {identifier}"
