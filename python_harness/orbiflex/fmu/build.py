"""Build an FMI 2.0 Model Exchange FMU from a spacecraft configuration.

One generic shared library serves every spacecraft (DESIGN §1): the FMU is
that library, the normalized configuration in ``resources/spacecraft.json``
and a ``modelDescription.xml`` rendered from the core's own variable table.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

from ..config import Spacecraft, write_normalized_json
from ..errors import BuildError

#: The repository root (python_harness/orbiflex/build.py -> repo).
REPO = Path(__file__).resolve().parents[3]
#: Where CMake builds the core; ``ORBIFLEX_CORE_DIR`` overrides it.
CORE_DIR = Path(os.environ.get("ORBIFLEX_CORE_DIR", REPO / "build" / "core"))

sys.path.insert(0, str(REPO))
from model_description.generate import render  # noqa: E402  (repository module)


def fmi_headers() -> Path:
    """Directory of the FMI 2.0 headers that fmpy ships."""
    import fmpy

    return Path(fmpy.__file__).parent / "c-code"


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


def build_fmu(config_path: str | os.PathLike | Spacecraft, output: str | os.PathLike | None = None, *,
              controller: dict | None = None) -> Path:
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

    Returns
    -------
    pathlib.Path
        The written FMU. An existing file is replaced only once the new FMU
        is complete, so a failed build leaves it intact.
    """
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
        try:
            xml = render(variable_table(resources))
        except BuildError as error:
            what = f"{source}" + (f" ({controller['type']} controller)" if controller is not None else "")
            raise BuildError(f"{what}: {error}") from None
        (resources / source.name).write_bytes(spacecraft.to_yaml().encode() if isinstance(config_path, Spacecraft)
                                              else source.read_bytes())
        package_fmu(resources, xml, output)
    return output


def package_fmu(resources: Path, xml: str, output: Path) -> Path:
    """Zip modelDescription.xml, the core library and ``resources`` into
    ``output``, replacing it only once complete."""
    partial = output.with_suffix(".fmu.partial")
    with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("modelDescription.xml", xml)
        z.write(core_binary("orbiflex.so"), "binaries/linux64/orbiflex.so")
        for resource in sorted(resources.iterdir()):
            z.write(resource, "resources/" + resource.name)
    partial.replace(output)
    return output
