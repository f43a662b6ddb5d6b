"""Where things are: the repository, the core's build directory, the FMI headers fmpy ships."""
from __future__ import annotations

import os
from pathlib import Path

#: The repository root (python_harness/orbiflex/fmu/paths.py -> repo).
REPO = Path(__file__).resolve().parents[3]
#: Where CMake builds the core; ``ORBIFLEX_CORE_DIR`` overrides it.
CORE_DIR = Path(os.environ.get("ORBIFLEX_CORE_DIR", REPO / "build" / "core"))


def fmi_headers() -> Path:
    """Directory of the FMI 2.0 and 3.0 headers that fmpy ships."""
    import fmpy

    return Path(fmpy.__file__).parent / "c-code"
