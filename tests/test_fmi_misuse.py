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

from orbiflex.fmu import build
from orbiflex.fmu import build_controller_fmu

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from fmi2_misuse_cases import CASES  # noqa: E402
from fmi3_misuse_cases import CASES as CASES3  # noqa: E402

#: The FMUs the cases use, built with the core in ORBIFLEX_CORE_DIR (the sanitizer build too).
CONFIGS = ("fel", "ng_satellite", "chan_mss", "insat2")


def _fmus(version: int) -> Path:
    """The FMUs of CONFIGS and insat2's flt controller for one FMI version, rebuilt when the core is newer."""
    directory = build.CORE_DIR / f"misuse_fmus{version}"
    directory.mkdir(parents=True, exist_ok=True)
    core = max(build.core_binary(b).stat().st_mtime for b in ("orbiflex.so", "orbiflex-describe"))
    for name in (*CONFIGS, "insat2_flt"):
        out = directory / f"{name}.fmu"
        if out.exists() and out.stat().st_mtime >= core:
            continue
        if name == "insat2_flt":
            build_controller_fmu(build.REPO / "configs" / "insat2.yaml", "flt", out, fmi_version=version)
        else:
            build.build_fmu(build.REPO / "configs" / f"{name}.yaml", out, fmi_version=version)
    return directory


@pytest.fixture(scope="module")
def fmu_dir():
    return _fmus(2)


@pytest.fixture(scope="module")
def fmu3_dir():
    return _fmus(3)


def run_case(driver: str, name: str, directory: Path) -> None:
    proc = subprocess.run([sys.executable, str(HERE / driver), name, str(directory)], capture_output=True, text=True,
                          timeout=300, env={**os.environ, "PYTHONPATH": str(build.REPO / "python_harness")})
    assert proc.returncode == 0 and proc.stdout.strip().endswith("ok"), \
        f"{name}: exit {proc.returncode}\n{proc.stdout}\n{proc.stderr[-3000:]}"


@pytest.mark.parametrize("name", sorted(CASES))
def test_fmi2_misuse(name, fmu_dir):
    run_case("fmi2_misuse_cases.py", name, fmu_dir)


@pytest.mark.parametrize("name", sorted(CASES3))
def test_fmi3_misuse(name, fmu3_dir):
    run_case("fmi3_misuse_cases.py", name, fmu3_dir)
