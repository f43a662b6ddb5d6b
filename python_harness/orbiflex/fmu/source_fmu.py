"""The FMU's ``sources/``: everything that compiles its binary with only a C++17 and a C compiler.

Layout (``sources/`` is the one include directory)::

    *.cpp *.hpp, model/          the FMI entry points, components, controllers and physics
    fmi2*.h fmi3*.h              the FMI headers (as fmpy ships them)
    Eigen/, nlohmann/            Eigen's and nlohmann json's headers (Debian's libeigen3-dev, nlohmann-json3-dev)
    sundials/ cvode/ nvector/ sunmatrix/ sunlinsol/ sunnonlinsol/
                                 SUNDIALS' public headers, with our sundials/sundials_config.h
    sundials_src/                CVODE 6.4.1's C files and private headers (serial vector, dense solver)

The compilation units are every ``.c`` in ``sundials_src/`` and every ``.cpp`` at the top and in
``model/`` (:func:`compilation_units`). The Windows binary of every FMU is cross-compiled from this
same tree once (:func:`main`, run by build.sh) and reused, as the Linux one is.
"""
from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from .paths import REPO, fmi_headers
from ..errors import BuildError

#: CVODE's C subset laid out as in sources/ (build.sh extracts it from Debian's sundials source package).
SUNDIALS_DIR = Path(os.environ.get("ORBIFLEX_SUNDIALS_DIR", REPO / "build" / "sundials"))
#: Debian's Eigen and nlohmann json headers.
EIGEN_DIR = Path("/usr/include/eigen3/Eigen")
NLOHMANN_DIR = Path("/usr/include/nlohmann")
#: Where the Windows binary is cross-compiled (``orbiflex.dll`` and the digest of the sources it came from).
WIN64_DIR = REPO / "build" / "win64"
#: The solver that CVODE builds carry (the Linux binary compiles the same sources, fmu_src/CMakeLists.txt).
SOLVER = "SUNDIALS CVODE 6.4.1"

#: Compiler flags of a source build (``{cc}``/``{cxx}`` is the compiler; mingw-w64's for Windows).
C_FLAGS = ["-std=c99", "-O2", "-DNDEBUG"]
CXX_FLAGS = ["-std=c++17", "-O2", "-DNDEBUG"]
TOOLCHAINS = {
    "linux64": {"cc": "gcc", "cxx": "g++", "pic": ["-fPIC"], "suffix": ".so",
                "link": ["-shared", "-static-libstdc++", "-static-libgcc"]},
    "win64": {"cc": "x86_64-w64-mingw32-gcc", "cxx": "x86_64-w64-mingw32-g++", "pic": [], "suffix": ".dll",
              "link": ["-shared", "-static", "-s"]},
}


def _tree(directory: Path, prefix: str) -> dict[str, Path]:
    if not directory.is_dir():
        raise BuildError(f"{directory} is missing: run ./build.sh (it installs the headers and fetches "
                         f"CVODE's sources)")
    return {prefix + p.relative_to(directory).as_posix(): p for p in sorted(directory.rglob("*"))
            if p.is_file() and not p.name.startswith(".")}


def source_files() -> dict[str, Path]:
    """``{path inside sources/: file on this machine}`` of everything sources/ holds."""
    files: dict[str, Path] = {}
    for directory, prefix in ((REPO / "fmu_src", ""), (REPO / "controllers", ""), (REPO / "fmu_src" / "model", "model/")):
        for path in sorted(directory.glob("*.[ch]pp")):
            if prefix + path.name in files:
                raise BuildError(f"{path} and {files[prefix + path.name]} would both be sources/{prefix}{path.name}")
            files[prefix + path.name] = path
    for path in sorted(fmi_headers().glob("fmi[23]*.h")):
        files[path.name] = path
    files.update(_tree(EIGEN_DIR, "Eigen/"))
    files.update(_tree(NLOHMANN_DIR, "nlohmann/"))
    files.update(_tree(SUNDIALS_DIR, ""))
    return files


def compilation_units(files) -> list[str]:
    """The files of :func:`source_files` that are compiled: the C ones first, then the C++ ones."""
    c = [f for f in files if f.startswith("sundials_src/") and f.endswith(".c")]
    cxx = [f for f in files if f.endswith(".cpp") and "/" not in f.removeprefix("model/")]
    return sorted(c) + sorted(cxx)


def build_description(model_identifier: str, units: list[str]) -> str:
    """The text of an FMI 3 ``sources/buildDescription.xml`` listing ``units`` (:func:`compilation_units`):
    one SourceFileSet of C99 (CVODE) and one of C++17, both with sources/ as the include directory."""
    root = ET.Element("fmiBuildDescription", fmiVersion="3.0")
    config = ET.SubElement(root, "BuildConfiguration", modelIdentifier=model_identifier,
                           description=f"the FMU's library, with {SOLVER} for Co-Simulation")
    for language, suffix in (("C99", ".c"), ("C++17", ".cpp")):
        group = ET.SubElement(config, "SourceFileSet", language=language)
        for unit in units:
            if unit.endswith(suffix):
                ET.SubElement(group, "SourceFile", name=unit)
        ET.SubElement(group, "PreprocessorDefinition", name="NDEBUG")
        ET.SubElement(group, "IncludeDirectory", name=".")
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def readme(model_identifier: str) -> str:
    """The text of ``sources/README.txt``: how to compile the binary by hand."""
    return f"""{model_identifier}: compiling this FMU's binary from sources/ (C99 and C++17 compilers, nothing else)

Linux, in sources/:
  gcc -std=c99 -O2 -DNDEBUG -fPIC -I. -c sundials_src/*.c
  g++ -std=c++17 -O2 -DNDEBUG -fPIC -I. -shared -o ../binaries/linux64/{model_identifier}.so *.cpp model/*.cpp *.o
Windows (mingw-w64):
  gcc -std=c99 -O2 -DNDEBUG -I. -c sundials_src/*.c
  g++ -std=c++17 -O2 -DNDEBUG -I. -shared -static -o ../binaries/win64/{model_identifier}.dll *.cpp model/*.cpp *.o
Or fmpy: fmpy.build.build_platform_binary(UNZIPPED_FMU).

The Co-Simulation solver is {SOLVER} (BSD-3-Clause, sundials_src/LICENSE): its C files and private
headers are in sundials_src/, its public headers in sundials/, cvode/, nvector/, sunmatrix/, sunlinsol/,
sunnonlinsol/, configured by sundials/sundials_config.h. Eigen/ (MPL-2.0) and nlohmann/ (MIT) are those
libraries' headers.
"""


def digest(files: dict[str, Path]) -> str:
    """SHA-256 over the names and contents of the sources (a binary built from them carries it)."""
    h = hashlib.sha256()
    for name in sorted(files):
        h.update(name.encode() + b"\0" + files[name].read_bytes() + b"\0")
    return h.hexdigest()


def write_sources(files: dict[str, Path], directory: Path) -> Path:
    """Copy the sources into ``directory`` (laid out as sources/)."""
    for name, path in files.items():
        (directory / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(path, directory / name)
    return directory


def compile_binary(sources: Path, output: Path, *, platform: str = "linux64", jobs: int = 2) -> Path:
    """Compile the FMU library from a sources/ directory: each unit with the platform's compiler
    (``jobs`` at a time), then one link."""
    tool = TOOLCHAINS[platform]
    objects = output.parent / (output.name + ".objects")
    objects.mkdir(parents=True, exist_ok=True)
    units = compilation_units([p.relative_to(sources).as_posix() for p in sources.rglob("*") if p.is_file()])

    def compile_unit(unit: str) -> Path:
        c = unit.endswith(".c")
        obj = objects / (unit.replace("/", "_") + ".o")
        command = [tool["cc"] if c else tool["cxx"], *(C_FLAGS if c else CXX_FLAGS), *tool["pic"],
                   "-I", str(sources), "-c", str(sources / unit), "-o", str(obj)]
        proc = subprocess.run(command, capture_output=True, text=True)
        if proc.returncode != 0:
            raise BuildError(f"compiling sources/{unit} for {platform} failed:\n{proc.stderr[-4000:]}")
        return obj

    try:
        with ThreadPoolExecutor(max_workers=jobs) as pool:
            built = list(pool.map(compile_unit, units))
        proc = subprocess.run([tool["cxx"], *tool["link"], "-o", str(output), *map(str, built)],
                              capture_output=True, text=True)
    except FileNotFoundError as exc:
        raise BuildError(f"{platform} compiler missing ({exc.filename}): ./build.sh installs it") from None
    if proc.returncode != 0:
        raise BuildError(f"linking {output} failed:\n{proc.stderr[-4000:]}")
    shutil.rmtree(objects)
    return output


def windows_binary(sources_digest: str) -> Path | None:
    """The cross-compiled Windows library if it was built from these sources, else None."""
    dll = WIN64_DIR / "orbiflex.dll"
    stamp = WIN64_DIR / "orbiflex.dll.sources-sha256"
    if dll.exists() and stamp.exists() and stamp.read_text().strip() == sources_digest:
        return dll
    return None


def build_windows_binary(*, jobs: int = 2) -> Path:
    """Cross-compile ``build/win64/orbiflex.dll`` from the sources, unless it is current."""
    files = source_files()
    sources_digest = digest(files)
    if (dll := windows_binary(sources_digest)) is not None:
        return dll
    sources = WIN64_DIR / "sources"
    shutil.rmtree(sources, ignore_errors=True)
    write_sources(files, sources)
    dll = compile_binary(sources, WIN64_DIR / "orbiflex.dll", platform="win64", jobs=jobs)
    (WIN64_DIR / "orbiflex.dll.sources-sha256").write_text(sources_digest + "\n")
    return dll


def main(argv: list[str]) -> int:
    """Cross-compile the Windows binary with JOBS parallel compilations (``argv = [JOBS]``; build.sh)."""
    try:
        print(build_windows_binary(jobs=int(argv[0]) if argv else 2))
    except BuildError as error:
        print(f"error: {error}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
