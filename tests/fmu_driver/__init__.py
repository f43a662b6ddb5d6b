"""The portability tests' FMI importer (fmu_driver.c): compiled for Linux or Windows, run on one FMU."""
from __future__ import annotations

import subprocess
import zipfile
from pathlib import Path

import numpy as np
from fmpy import read_model_description

from orbiflex.fmu.build import fmi_headers

SOURCE = Path(__file__).resolve().parent / "fmu_driver.c"
COMPILERS = {"linux64": ["gcc", "-ldl"], "win64": ["x86_64-w64-mingw32-gcc"]}


def compile_driver(platform: str, directory: Path) -> Path:
    """Compile the driver for ``platform`` (linux64 or win64) into ``directory``."""
    compiler, *libraries = COMPILERS[platform]
    exe = directory / ("fmu_driver.exe" if platform == "win64" else "fmu_driver")
    subprocess.run([compiler, "-std=c99", "-O2", "-I", str(fmi_headers()), str(SOURCE), "-o", str(exe), *libraries],
                   check=True)
    return exe


def unzip(fmu: Path, directory: Path, *, without=()) -> Path:
    """Unzip an FMU into ``directory``, leaving out members under the prefixes ``without``."""
    with zipfile.ZipFile(fmu) as z:
        for name in z.namelist():
            if not name.startswith(tuple(without)):
                z.extract(name, directory)
    return directory


def state_references(fmu: Path) -> tuple[str, list[str], list[int]]:
    """GUID, names and value references of the continuous states, in their order."""
    md = read_model_description(str(fmu))
    states = [d.variable.derivative for d in md.derivatives]
    return md.guid, [s.name for s in states], [s.valueReference for s in states]


def run(command: list[str], *, binary: str, resources: str, guid: str, mode: str, step: float, steps: int,
        references: list[int], env=None) -> np.ndarray:
    """Run the driver (``command`` is its invocation); rows of t and the printed variables."""
    proc = subprocess.run([*command, binary, resources, guid, mode, repr(step), str(steps), *map(str, references)],
                          capture_output=True, text=True, env=env, timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return np.array([[float(v) for v in line.split()] for line in proc.stdout.splitlines()])
