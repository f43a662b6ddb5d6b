"""The Windows x86-64 binary in every FMU (cross-compiled from sources/ with mingw-w64): it exports
only the FMI functions, needs no mingw runtime DLL, and under wine64 a Windows driver gives the
states the Linux binary gives for the same loop."""
from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from fmu_driver import compile_driver, run, state_references, unzip
from orbiflex.fmu.build import REPO, build_fmu
from orbiflex.fmu.source_fmu import build_windows_binary
from physics import CONFIGS

WINE = Path("/usr/lib/wine/wine64")   # Debian's wine64
OBJDUMP = "x86_64-w64-mingw32-objdump"

pytestmark = [
    pytest.mark.skipif(shutil.which("x86_64-w64-mingw32-g++") is None,
                       reason="no mingw-w64 cross compiler (Debian g++-mingw-w64-x86-64-win32; ./build.sh installs it)"),
]


@pytest.fixture(scope="module")
def fel(tmp_path_factory):
    """fel's FMU with a Windows binary built from the current sources, unzipped."""
    build_windows_binary()
    tmp = tmp_path_factory.mktemp("windows")
    fmu = build_fmu(CONFIGS / "fel.yaml", tmp / "fel.fmu")
    return fmu, unzip(fmu, tmp / "fel")


def test_the_fmu_carries_a_windows_binary_exporting_only_fmi_functions(fel):
    fmu, directory = fel
    dll = directory / "binaries" / "win64" / "orbiflex_fel.dll"
    assert dll.exists()
    dump = subprocess.run([OBJDUMP, "-p", str(dll)], capture_output=True, text=True, check=True).stdout
    table = dump[dump.index("[Ordinal/Name Pointer] Table"):].split("\n\n")[0].splitlines()[1:]
    exported = [line.split()[-1] for line in table]
    assert "fmi2DoStep" in exported and "fmi2GetDerivatives" in exported
    assert [name for name in exported if not name.startswith(("fmi2", "fmi3"))] == []
    imported = sorted(set(re.findall(r"DLL Name: (\S+)", dump)))
    assert not [d for d in imported if re.match(r"(?i)lib(stdc\+\+|gcc|winpthread)", d)], imported


@pytest.mark.skipif(not WINE.exists(), reason="no wine64 (Debian wine64; ./build.sh installs it)")
@pytest.mark.parametrize("mode, step, steps", [("me", 0.01, 300), ("cs", 30.0, 10)])
def test_the_windows_binary_under_wine_gives_the_linux_states(fel, tmp_path, mode, step, steps):
    """fel, the same driver loop run on the Linux binary natively and on the Windows binary under wine64.

    ME (classical Runge-Kutta at a fixed step, the FMU only evaluates derivatives): the same to
    round-off, 1e-12 of the largest state of each kind (measured: 4e-16 of it at most). CS (each binary's own CVODE, Debian's library against the
    sources compiled by mingw-w64, with different libm): the same trajectory to the issue's 1e-6 rad
    and 1e-6 m (measured: at most 5.4e-8, on stinger.Q1_rate in m/s)."""
    fmu, directory = fel
    guid, names, refs = state_references(fmu)
    loop = dict(guid=guid, mode=mode, step=step, steps=steps, references=refs)
    linux = run([str(compile_driver("linux64", tmp_path))], binary=str(directory / "binaries/linux64/orbiflex_fel.so"),
                resources=(directory / "resources").as_uri(), **loop)
    env = dict(os.environ, WINEPREFIX=str(REPO / "build" / "wine"), WINEDEBUG="-all")
    windows = run([str(WINE), str(compile_driver("win64", tmp_path))],
                  binary="Z:" + str(directory / "binaries/win64/orbiflex_fel.dll"),
                  resources="file:///Z:" + (directory / "resources").as_posix(), env=env, **loop)
    assert linux.shape == windows.shape == (steps, 1 + len(names))
    assert np.array_equal(linux[:, 0], windows[:, 0])
    x, difference = linux[:, 1:], np.max(np.abs(windows[:, 1:] - linux[:, 1:]), axis=0)
    assert np.all(np.isfinite(x)) and np.all(np.max(np.abs(x), axis=0) > 0)
    print(f"{mode}: max |windows - linux| = {difference.max():.3g} ({names[difference.argmax()]}) over {steps} "
          f"steps of {step} s")
    if mode == "me":
        # Round-off (the two libm's sin/cos differ in the last bit) scales with the largest terms of the
        # coupled equations, not with a state that stays tiny (fel's pitch rate: 6e-12 rad/s beside a yaw
        # rate of 5e-8): each state against the largest of its kind (attitude or modal, value or rate).
        kind = [(n.removesuffix("_rate") in ("pitch", "roll", "yaw"), n.endswith("_rate")) for n in names]
        size = np.max(np.abs(x), axis=0)
        scale = np.array([max(s for s, k in zip(size, kind) if k == mine) for mine in kind])
        assert np.all(difference <= 1e-12 * scale)
    else:
        assert np.all(difference <= 1e-6)
