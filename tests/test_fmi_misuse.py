"""The FMI boundary under misuse (issue 9): every case of tests/fmi2_misuse_cases.py in its own
process, so that a crash fails that case and not the suite. Each expects fmi2Error (or a NULL
instance) with a message naming the function and the argument, and an instance still usable
after it (an earlier FMU state restored, fmi2Reset, fmi2FreeInstance)."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from orbiflex import build
from orbiflex.controller_fmus import build_controller_fmu
from physics import fmu_for

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from fmi2_misuse_cases import CASES  # noqa: E402

#: The FMUs the cases use, built with the core in ORBIFLEX_CORE_DIR (the sanitizer build too).
CONFIGS = ("fel", "ng_satellite", "chan_mss", "insat2")


@pytest.fixture(scope="module")
def fmu_dir():
    directory = build.CORE_DIR / "misuse_fmus"
    for name in CONFIGS:
        fmu_for(build.REPO / "configs" / f"{name}.yaml", directory)
    flt = directory / "insat2_flt.fmu"
    if not flt.exists() or flt.stat().st_mtime < build.core_binary("orbiflex.so").stat().st_mtime:
        build_controller_fmu(build.REPO / "configs" / "insat2.yaml", "flt", flt)
    return directory


def run_case(name: str, directory: Path, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(HERE / "fmi2_misuse_cases.py"), name, str(directory)],
                          capture_output=True, text=True, timeout=300, env=env)


@pytest.mark.parametrize("name", sorted(CASES))
def test_fmi2_misuse(name, fmu_dir):
    proc = run_case(name, fmu_dir, {**os.environ, "PYTHONPATH": str(build.REPO / "python_harness")})
    assert proc.returncode == 0 and proc.stdout.strip().endswith("ok"), \
        f"{name}: exit {proc.returncode}\n{proc.stdout}\n{proc.stderr[-3000:]}"
