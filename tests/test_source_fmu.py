"""The source FMU: with binaries/ removed, sources/ alone compiles the binary, by fmpy's
build_platform_binary (CMake) and by a plain compiler line, and the result gives the shipped binary's
derivatives to the last bit and its Co-Simulation trajectory to the solver's tolerance."""
from __future__ import annotations

import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.build import build_platform_binary
from fmpy.model_description import read_build_description

from fmu_driver import unzip
from orbiflex.fmu import PlantFunction
from orbiflex.fmu.source_fmu import compilation_units
from physics import CONFIGS, fmu_for

#: The plain compiler line (as in README): CVODE's C files, then the C++ files and the link.
PLAIN = ("gcc -std=c99 -O2 -DNDEBUG -fPIC -I. -c sundials_src/*.c && "
         "g++ -std=c++17 -O2 -DNDEBUG -fPIC -I. -shared -o {output} *.cpp model/*.cpp *.o")


def rezip(directory: Path, fmu: Path) -> Path:
    with zipfile.ZipFile(fmu, "w", zipfile.ZIP_DEFLATED) as z:
        for path in sorted(directory.rglob("*")):
            if path.is_file() and not path.name.endswith(".o"):
                z.write(path, path.relative_to(directory).as_posix())
    return fmu


@pytest.fixture(scope="module")
def builds(tmp_path_factory):
    """fel's FMU as shipped, and rebuilt from sources/ alone by fmpy and by the plain line (both at once)."""
    tmp = tmp_path_factory.mktemp("source_fmu")
    shipped = fmu_for(CONFIGS / "fel.yaml")
    identifier = read_model_description(str(shipped)).modelExchange.modelIdentifier
    rebuilt = {}
    plain_dir = unzip(shipped, tmp / "plain", without=("binaries/",))
    (plain_dir / "binaries" / "linux64").mkdir(parents=True)
    plain = subprocess.Popen(["sh", "-c", PLAIN.format(output=f"../binaries/linux64/{identifier}.so")],
                             cwd=plain_dir / "sources", stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    fmpy_dir = unzip(shipped, tmp / "fmpy", without=("binaries/",))
    (tmp / "cmake").mkdir()
    build_platform_binary(fmpy_dir, build_dir=tmp / "cmake")
    rebuilt["fmpy"] = rezip(fmpy_dir, tmp / "fel_fmpy.fmu")
    output, _ = plain.communicate()
    assert plain.returncode == 0, output[-3000:]
    rebuilt["plain"] = rezip(plain_dir, tmp / "fel_plain.fmu")
    return shipped, rebuilt


def test_sources_are_listed_for_fmi2_and_fmi3():
    shipped = fmu_for(CONFIGS / "fel.yaml")
    md = read_model_description(str(shipped))
    names = zipfile.ZipFile(shipped).namelist()
    units = compilation_units([n.removeprefix("sources/") for n in names if n.startswith("sources/")])
    assert md.buildConfigurations[0].sourceFileSets[0].sourceFiles == units
    assert "fmi2_api.cpp" in units and "cosimulation.cpp" in units and "sundials_src/cvode.c" in units
    assert {"sources/Eigen/Dense", "sources/nlohmann/json.hpp", "sources/fmi2Functions.h",
            "sources/sundials/sundials_config.h", "sources/sundials_src/LICENSE"} <= set(names)
    (config,) = read_build_description(str(shipped))   # validated against fmi3BuildDescription.xsd
    assert config.modelIdentifier == md.modelExchange.modelIdentifier
    assert [s.language for s in config.sourceFileSets] == ["C99", "C++17"]
    assert sum((s.sourceFiles for s in config.sourceFileSets), []) == units
    assert "SUNDIALS CVODE 6.4.1" in md.generationTool


@pytest.mark.parametrize("how", ["fmpy", "plain"])
def test_the_rebuilt_binary_gives_the_same_derivatives_to_the_last_bit(builds, how):
    shipped, rebuilt = builds
    rng = np.random.default_rng(7)
    with PlantFunction(shipped) as a, PlantFunction(rebuilt[how]) as b:
        for t in (0.0, 1234.5):
            x = a.x0 + 1e-3 * rng.standard_normal(a.nx)
            inputs = {name: float(rng.standard_normal()) for name in a.input_names}
            assert np.array_equal(a.derivatives(x, t=t, inputs=inputs), b.derivatives(x, t=t, inputs=inputs))
            assert np.array_equal(a.get(a.output_names), b.get(b.output_names))


@pytest.mark.parametrize("how", ["fmpy", "plain"])
def test_the_rebuilt_binary_gives_the_same_cosimulation_trajectory(builds, how):
    shipped, rebuilt = builds
    names = [d.variable.derivative.name for d in read_model_description(str(shipped)).derivatives]
    a, b = (simulate_fmu(str(f), fmi_type="CoSimulation", stop_time=600.0, output_interval=60.0, output=names)
            for f in (shipped, rebuilt[how]))
    difference = max(np.max(np.abs(a[n] - b[n])) for n in names)
    print(f"{how}: max |rebuilt - shipped| over fel's states, 10 CS steps of 60 s: {difference:.3g}")
    assert difference <= 1e-9   # same CVODE 6.4.1 code, compiled twice: at most round-off apart
