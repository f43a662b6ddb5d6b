"""A portable FMU: a self-contained Linux binary exporting only the FMI functions, a modelIdentifier
per spacecraft, so that several orbiflex FMUs run side by side in one process."""
from __future__ import annotations

import re
import subprocess
import zipfile

import numpy as np
from fmpy import read_model_description, simulate_fmu

from orbiflex.fmu.build import core_binary
from orbiflex.fmu import build_controller_fmu
from orbiflex.fmu import PlantFunction
from physics import CONFIGS, fmu_for


def test_the_linux_binary_needs_neither_libstdcxx_nor_libgcc():
    needed = subprocess.run(["readelf", "-d", str(core_binary("orbiflex.so"))], capture_output=True, text=True,
                            check=True).stdout
    libraries = re.findall(r"\(NEEDED\)\s+Shared library: \[(.*)\]", needed)
    assert libraries and not [lib for lib in libraries if lib.startswith(("libstdc++", "libgcc_s"))], libraries
    ldd = subprocess.run(["ldd", str(core_binary("orbiflex.so"))], capture_output=True, text=True, check=True).stdout
    assert "libstdc++" not in ldd and "libgcc_s" not in ldd, ldd


def test_the_linux_binary_exports_only_fmi_functions():
    symbols = subprocess.run(["nm", "-D", "--defined-only", str(core_binary("orbiflex.so"))], capture_output=True,
                             text=True, check=True).stdout.split("\n")
    names = [line.split()[-1] for line in symbols if line.strip()]
    assert "fmi2GetDerivatives" in names and "fmi2Instantiate" in names
    assert [n for n in names if not n.startswith(("fmi2", "fmi3"))] == []


def test_each_fmu_has_its_own_model_identifier_naming_its_binary(tmp_path):
    fel = fmu_for(CONFIGS / "fel.yaml")
    flt = build_controller_fmu(CONFIGS / "insat2.yaml", "flt", tmp_path / "insat2_flt.fmu")
    for fmu, identifier in ((fel, "orbiflex_fel"), (flt, "orbiflex_insat2_flt")):
        assert read_model_description(str(fmu)).modelExchange.modelIdentifier == identifier
        binaries = [n for n in zipfile.ZipFile(fmu).namelist() if n.startswith("binaries/linux64/")]
        assert binaries == [f"binaries/linux64/{identifier}.so"]


def test_two_spacecraft_fmus_run_in_one_process():
    """fel and pmc loaded at once: their instances interleave and each gives what it gives alone."""
    fel_fmu, pmc_fmu = fmu_for(CONFIGS / "fel.yaml"), fmu_for(CONFIGS / "pmc.yaml")
    alone = {}
    for fmu in (fel_fmu, pmc_fmu):
        with PlantFunction(fmu) as plant:
            alone[fmu] = plant.derivatives(plant.x0 + 1e-3, t=10.0)
    with PlantFunction(fel_fmu) as fel, PlantFunction(pmc_fmu) as pmc:
        assert fel.nx != pmc.nx
        for _ in range(3):
            assert np.array_equal(fel.derivatives(fel.x0 + 1e-3, t=10.0), alone[fel_fmu])
            assert np.array_equal(pmc.derivatives(pmc.x0 + 1e-3, t=10.0), alone[pmc_fmu])
        runs = [simulate_fmu(str(f), stop_time=100.0, output_interval=10.0, output=["pitch"]) for f in (fel_fmu,
                                                                                                          pmc_fmu)]
    assert all(len(r) == 11 and np.all(np.isfinite(r["pitch"])) for r in runs)
    assert not np.array_equal(runs[0]["pitch"], runs[1]["pitch"])

