"""Build an FMI 2.0 (default) or 3.0 FMU, Model Exchange and Co-Simulation, from a spacecraft configuration.

One generic shared library serves every spacecraft (DESIGN §1): the FMU is
that library, the normalized configuration in ``resources/spacecraft.json``
and a ``modelDescription.xml`` rendered from the core's own variable table.
"""
from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

from ..config import Spacecraft, write_normalized_json
from ..errors import BuildError
from . import source_fmu
from .paths import CORE_DIR, REPO, fmi_headers

sys.path.insert(0, str(REPO))
from model_description.generate import render  # noqa: E402  (repository module)


def build_core(*, jobs: int = 2, quiet: bool = True) -> Path:
    """Configure and compile the C++ core with CMake; return the build directory."""
    CORE_DIR.mkdir(parents=True, exist_ok=True)
    out = subprocess.DEVNULL if quiet else None
    try:
        subprocess.run(["cmake", "-S", str(REPO / "fmu_src"), "-B", str(CORE_DIR), "-DCMAKE_BUILD_TYPE=Release",
                        f"-DFMI2_HEADERS={fmi_headers()}"], check=True, stdout=out)
        subprocess.run(["cmake", "--build", str(CORE_DIR), "-j", str(jobs)], check=True, stdout=out)
    except (OSError, subprocess.CalledProcessError) as exc:
        raise BuildError(f"building the C++ core in {CORE_DIR} failed: {exc}") from exc
    return CORE_DIR


def core_binary(name: str) -> Path:
    """Path of a built core artefact, building the core first if it is missing."""
    path = CORE_DIR / name
    if not path.exists():
        build_core()
    if not path.exists():
        raise BuildError(f"{path} was not produced by the core build")
    return path


def variable_table(resources: Path) -> dict:
    """The variable table of an FMU's resources directory, from ``orbiflex-describe``.

    The directory holds ``spacecraft.json`` (the normalized configuration) and,
    for a controller FMU, ``controller.json``.
    """
    proc = subprocess.run([str(core_binary("orbiflex-describe")), str(resources)], capture_output=True, text=True)
    if proc.returncode != 0:
        raise BuildError(proc.stderr.strip().replace(str(resources).rstrip("/") + "/", ""))
    return json.loads(proc.stdout)


#: Where each FMI version keeps the x86-64 binaries, Linux and Windows.
BINARY_DIRECTORY = {2: {"linux": "binaries/linux64", "windows": "binaries/win64"},
                    3: {"linux": "binaries/x86_64-linux", "windows": "binaries/x86_64-windows"}}

#: zlib's level for the FMU's entries: the fastest. Against the default (6), an insat2 FMU takes
#: 0.24 s instead of 0.48 s to package and 4.1 MB instead of 3.6 MB, and unpacks in the same 0.10 s.
FMU_COMPRESSION = 1


def model_identifier(cfg: dict, controller: dict | None = None) -> str:
    """The FMU's modelIdentifier, unique per spacecraft and controller type: ``orbiflex_<name>`` or
    ``orbiflex_<name>_<controller type>`` (its binaries are named after it, so that FMUs of different
    spacecraft load side by side in one process)."""
    return f"orbiflex_{cfg['name']}" + (f"_{controller['type']}" if controller is not None else "")


def generation_tool(windows: bool) -> str:
    """The modelDescription's generationTool: orbiflex, and the Co-Simulation solver each binary carries."""
    return (f"orbiflex; Co-Simulation solver {source_fmu.SOLVER}: the Linux binary"
            + (", the Windows binary" if windows else "") + " and sources/ compile its C sources (sources/sundials_src)")


def build_fmu(config_path: str | os.PathLike | Spacecraft, output: str | os.PathLike | None = None, *,
              controller: dict | None = None, fmi_version: int = 2, reuse: bool = False) -> Path:
    """Build ``OUTPUT`` (default ``build/fmus/<name>.fmu``) from a YAML configuration or a Spacecraft.

    Parameters
    ----------
    config_path : path-like or Spacecraft
        A spacecraft YAML file in the format of DESIGN §3, or the validated model of one
        (``orbiflex.build(Spacecraft.from_yaml(path).with_body("boom", length=30.0), "x.fmu")``).
    output : path-like, optional
        Where to write the FMU.
    controller : dict, optional
        Build a controller FMU for this spacecraft instead of the spacecraft
        itself: the content of its ``resources/controller.json`` (see
        :func:`orbiflex.fmu.controllers.controller_resources`).
    fmi_version : 2 or 3
        FMI 2.0 (default) or FMI 3.0; the same binary serves both.
    reuse : bool, optional
        Keep an existing ``output`` built from the same content (the model description, resources,
        core library, sources and Windows library: their digest is the FMU's zip comment) instead
        of packaging it again.

    Returns
    -------
    pathlib.Path
        The written FMU. An existing file is replaced only once the new FMU
        is complete, so a failed build leaves it intact.
    """
    if fmi_version not in BINARY_DIRECTORY:
        raise BuildError(f"FMI version must be 2 or 3 (got {fmi_version!r})")
    spacecraft = config_path if isinstance(config_path, Spacecraft) else Spacecraft.from_yaml(config_path)
    source = Path(f"{spacecraft.name}.yaml" if isinstance(config_path, Spacecraft) else config_path)
    cfg = spacecraft.to_core()
    output = Path(output) if output else REPO / "build" / "fmus" / f"{source.stem}.fmu"
    output.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        resources = Path(tmp)
        write_normalized_json(cfg, resources / "spacecraft.json")
        if controller is not None:
            (resources / "controller.json").write_text(json.dumps(controller, indent=1))
        identifier = model_identifier(cfg, controller)
        sources = source_fmu.source_files()
        units = source_fmu.compilation_units(sources)
        windows = source_fmu.windows_binary(source_fmu.digest(sources))
        try:
            xml = render(variable_table(resources), fmi_version, model_identifier=identifier, source_files=units,
                         generation_tool=generation_tool(windows is not None))
        except BuildError as error:
            what = f"{source}" + (f" ({controller['type']} controller)" if controller is not None else "")
            raise BuildError(f"{what}: {error}") from None
        extra = {source.name: spacecraft.to_yaml().encode() if isinstance(config_path, Spacecraft)
                 else source.read_bytes()}
        key = _content_digest(xml, resources, extra, source_fmu.digest(sources), windows)
        if reuse and _zip_comment(output) == key:
            return output
        package_fmu(resources, xml, output, model_identifier=identifier, fmi_version=fmi_version, sources=sources,
                    units=units, windows=windows, extra_resources=extra, comment=key)
    return output


def _content_digest(xml: str, resources: Path, extra_resources: dict, sources_digest: str,
                    windows: Path | None) -> bytes:
    """SHA-256 over what an FMU is made of (its sources by their digest, the Windows library by
    its presence: it is built from those sources), as the FMU's zip comment."""
    h = hashlib.sha256(xml.encode())
    for name, data in [*((r.name, r.read_bytes()) for r in sorted(resources.iterdir())), *extra_resources.items()]:
        h.update(b"\0" + name.encode() + b"\0" + data)
    h.update(core_binary("orbiflex.so").read_bytes() + sources_digest.encode() + bytes([windows is not None]))
    return h.hexdigest().encode()


def _zip_comment(path: Path) -> bytes | None:
    """The zip comment of the archive ``path``, None when there is no readable one."""
    try:
        with zipfile.ZipFile(path) as z:
            return z.comment
    except (OSError, zipfile.BadZipFile):
        return None


def package_fmu(resources: Path, xml: str, output: Path, *, model_identifier: str, fmi_version: int = 2,
                sources: dict | None = None, units: list[str] = (), windows: Path | None = None,
                extra_resources: dict | None = None, comment: bytes = b"") -> Path:
    """Zip modelDescription.xml, the core library for Linux (and ``windows``, the cross-compiled one),
    named after ``model_identifier``, ``sources`` (``{path in sources/: file}``, with the build
    description of ``units``) and ``resources`` (plus ``extra_resources``, ``{name: bytes}``) into
    ``output`` with the zip comment ``comment``, replacing it only once complete."""
    partial = output.with_name(f"{output.name}.{os.getpid()}.partial")   # one per process: parallel test workers
    binaries = BINARY_DIRECTORY[fmi_version]
    with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED, compresslevel=FMU_COMPRESSION) as z:
        z.comment = comment
        z.writestr("modelDescription.xml", xml)
        z.write(core_binary("orbiflex.so"), f"{binaries['linux']}/{model_identifier}.so")
        if windows is not None:
            z.write(windows, f"{binaries['windows']}/{model_identifier}.dll")
        if sources:
            for name, path in sources.items():
                z.write(path, "sources/" + name)
            z.writestr("sources/buildDescription.xml", source_fmu.build_description(model_identifier, units))
            z.writestr("sources/README.txt", source_fmu.readme(model_identifier))
        for resource in sorted(resources.iterdir()):
            z.write(resource, "resources/" + resource.name)
        for name, data in (extra_resources or {}).items():
            z.writestr("resources/" + name, data)
    partial.replace(output)
    return output
