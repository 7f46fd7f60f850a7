"""Shared fixtures of the fmpy suite: where the built FMUs are."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def target_dir() -> pathlib.Path:
    target = os.environ.get("CARGO_TARGET_DIR")
    if not target:
        return ROOT / "target"
    path = pathlib.Path(target)
    return path if path.is_absolute() else ROOT / path


FMU_DIR = target_dir() / "fmu"


def cargo_release(*targets: str) -> pathlib.Path:
    """Builds `targets` (cargo's target options: "--bins", "--example", "NAME")
    of the whole workspace in release and returns the release folder. The
    workspace, not one package: cargo unifies features over the packages a
    command names, so this reuses what tests/run's build made, where a
    command naming an FMU crate alone builds `uaav` again (without `cli`)."""
    subprocess.run(["cargo", "build", "--release", "--locked", "-q", "--workspace", *targets],
                   cwd=ROOT, check=True)
    return target_dir() / "release"


def fmu_path(identifier: str) -> pathlib.Path:
    path = FMU_DIR / f"{identifier}.fmu"
    if not path.exists():
        pytest.fail(f"{path} is missing: run `cargo run --release -p fmu-build` first")
    return path


@pytest.fixture(scope="session")
def plant_fmu() -> pathlib.Path:
    return fmu_path("UaavPlant")


@pytest.fixture(scope="session")
def controller_fmu() -> pathlib.Path:
    return fmu_path("UaavController")


# The file whose tests take longest (about half the suite: the documented
# commands, builds and studies among them). With tests/run's two workers, each
# taking one file at a time, it starts first so that the other files fill the
# other worker beside it instead of after it.
LONGEST_FIRST = "test_doc_commands.py"


def pytest_collection_modifyitems(items):
    items.sort(key=lambda item: item.path.name != LONGEST_FIRST)
