"""Checks every FMU of the project must pass, whatever its model."""

import pathlib
import shutil
import subprocess
import tempfile
import zipfile

import fmpy
from fmpy.validation import validate_fmu

XSD = pathlib.Path(fmpy.__file__).parent / "schema" / "fmi2" / "fmi2ModelDescription.xsd"


def fmpy_problems(fmu: pathlib.Path) -> list:
    return validate_fmu(str(fmu))


def xsd_check(fmu: pathlib.Path) -> subprocess.CompletedProcess:
    with tempfile.TemporaryDirectory() as tmp:
        with zipfile.ZipFile(fmu) as z:
            z.extract("modelDescription.xml", tmp)
        return subprocess.run(
            ["xmllint", "--noout", "--schema", str(XSD), str(pathlib.Path(tmp) / "modelDescription.xml")],
            capture_output=True,
            text=True,
        )


def fmutool_check(fmu: pathlib.Path) -> subprocess.CompletedProcess:
    exe = pathlib.Path(shutil.which("fmutool") or pathlib.Path(__import__("sys").executable).parent / "fmutool")
    return subprocess.run([str(exe), "-input", str(fmu), "-check"], capture_output=True, text=True)


def exported_symbols(fmu: pathlib.Path, identifier: str) -> list:
    with tempfile.TemporaryDirectory() as tmp:
        with zipfile.ZipFile(fmu) as z:
            so = z.extract(f"binaries/linux64/{identifier}.so", tmp)
        out = subprocess.run(["nm", "-D", "--defined-only", so], capture_output=True, text=True, check=True)
    return [line.split()[-1] for line in out.stdout.splitlines() if line.strip()]
