"""The FMI misuse tests and orbiflex-check under AddressSanitizer + UndefinedBehaviorSanitizer.

The core is built with -fsanitize=address,undefined (CMake option ORBIFLEX_SANITIZE) in
build/sanitize; the misuse cases (tests/test_fmi_misuse.py) then run against FMUs built from it,
with libasan and libstdc++ preloaded into Python (fmpy dlopens the FMU). Any sanitizer finding
aborts the process and fails the case. In the suite a representative subset runs (one case per
kind of misuse, about a minute with the build); ``./build.sh sanitize`` sets
ORBIFLEX_SANITIZE_ALL=1 and runs every case and every orbiflex-check command.
"""
from __future__ import annotations

import os
import subprocess
import sys

import pytest

from orbiflex.fmu import build

SANITIZE_DIR = build.REPO / "build" / "sanitize"
ALL = os.environ.get("ORBIFLEX_SANITIZE_ALL") == "1"
#: One case per kind: NULL arrays and out-pointers (ME, directional derivatives, FMU state, CS),
#: GUID, foreign / corrupt / forged states, the Euler singularity; FMI 2 and FMI 3.
SUBSET = {"fmi2": ("get_real_vr_null", "directional_sensitivity_null", "serialize_bytes_null", "deserialize_bytes_null",
                   "guid_null", "foreign_state_pointer", "state_bytes_trailing_garbage",
                   "restored_controller_gain_negative", "restored_plant_mass_negative", "roll_at_plus_90_deg",
                   "cs_step_nan", "cs_forged_state_refused"),
          "fmi3": ("fmi3_get_float64_refs_null", "fmi3_foreign_state_bytes", "fmi3_step_out_pointer_null")}


def _library(name: str) -> str:
    return subprocess.run(["g++", f"-print-file-name={name}"], capture_output=True, text=True, check=True).stdout.strip()


@pytest.fixture(scope="module")
def sanitized_core():
    subprocess.run(["cmake", "-S", str(build.REPO / "fmu_src"), "-B", str(SANITIZE_DIR), "-DCMAKE_BUILD_TYPE=Debug",
                    "-DORBIFLEX_SANITIZE=ON", f"-DFMI2_HEADERS={build.fmi_headers()}"], check=True, capture_output=True)
    subprocess.run(["cmake", "--build", str(SANITIZE_DIR), "-j", "2", "--target", "orbiflex_fmu", "orbiflex-describe",
                    "orbiflex-check"], check=True, capture_output=True)
    env = {**os.environ, "ORBIFLEX_CORE_DIR": str(SANITIZE_DIR),
           "PYTHONPATH": str(build.REPO / "python_harness"),
           "LD_PRELOAD": f"{_library('libasan.so')}:{_library('libstdc++.so')}",
           "ASAN_OPTIONS": "detect_leaks=0:abort_on_error=1",   # Python itself leaks by design
           "UBSAN_OPTIONS": "halt_on_error=1:print_stacktrace=1"}
    return env


def test_fmi_misuse_cases_under_sanitizers(sanitized_core):
    from fmi2_misuse_cases import CASES
    from fmi3_misuse_cases import CASES as CASES3

    cases = {"fmi2": sorted(CASES), "fmi3": sorted(CASES3)} if ALL else SUBSET
    assert set(cases["fmi2"]) <= set(CASES) and set(cases["fmi3"]) <= set(CASES3)
    module = build.REPO / "tests" / "test_fmi_misuse.py"
    ids = [f"{module}::test_{version}_misuse[{name}]" for version, names in cases.items() for name in names]
    proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *ids],
                          capture_output=True, text=True, env=sanitized_core, timeout=3000)
    assert proc.returncode == 0, proc.stdout[-6000:] + proc.stderr[-3000:]
    assert f"{len(ids)} passed" in proc.stdout, proc.stdout[-2000:]


def test_orbiflex_check_under_sanitizers(sanitized_core, tmp_path):
    from physics import normalized_json

    tool = str(SANITIZE_DIR / "orbiflex-check")
    env = {k: v for k, v in sanitized_core.items() if k != "LD_PRELOAD"}   # the tool links the sanitizers itself
    configs = ("fel", "pmc", "sfu", "insat2", "chan_mss", "ng_satellite") if ALL else ("pmc",)
    runs = [["modes"]]
    for name in configs:
        spec = str(normalized_json(build.REPO / "configs" / f"{name}.yaml", tmp_path))
        runs += [["lagrangian", spec, "2" if not ALL else "4"], ["jacobian", spec, "2"]]
    for args in runs:
        proc = subprocess.run([tool, *args], capture_output=True, text=True, env=env, timeout=1800)
        assert proc.returncode == 0, f"orbiflex-check {' '.join(args)}: {proc.stderr[-3000:]}"
        assert "ERROR: AddressSanitizer" not in proc.stderr and "runtime error" not in proc.stderr, proc.stderr[-3000:]
        assert proc.stdout.strip(), f"orbiflex-check {' '.join(args)} printed nothing"
