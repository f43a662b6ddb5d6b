"""Test instruments shared by the physics tests: FMUs built once per
session, the core's C++ check tool, and a central-difference linearization
of the plant (an instrument, independent of the model's own Jacobians)."""
from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np

from orbiflex.fmu import build
from orbiflex.config import load_config, write_normalized_json
from orbiflex.fmu import PlantFunction

REPO = Path(__file__).resolve().parent.parent
CONFIGS = REPO / "configs"
DATA = Path(__file__).resolve().parent / "data"


def fmu_for(config: Path, tmp_dir: Path | None = None) -> Path:
    """The FMU of a configuration, rebuilt when the configuration or the core is newer."""
    config = Path(config)
    out = (tmp_dir or REPO / "build" / "fmus") / f"{config.stem}.fmu"
    inputs = [config, build.core_binary("orbiflex.so"), build.core_binary("orbiflex-describe"),
              REPO / "model_description" / "generate.py"]
    if not out.exists() or out.stat().st_mtime < max(p.stat().st_mtime for p in inputs):
        build.build_fmu(config, out)
    return out


def check_tool(*args: str) -> list[dict]:
    """Run ``orbiflex-check`` and parse its JSON lines."""
    tool = build.core_binary("orbiflex-check")
    proc = subprocess.run([str(tool), *args], capture_output=True, text=True, check=True)
    text = proc.stdout.strip()
    if text.startswith("["):
        return json.loads(text)
    return [json.loads(line) for line in text.splitlines()]


def assert_matches_the_lagrangian(config_json: Path, *, bound: float, samples: int = 3) -> list[dict]:
    """``orbiflex-check lagrangian`` at ``samples`` random states: the fast M, forces and
    accelerations within ``bound`` of the slow Lagrangian path's (its accelerations from a dense
    Cholesky solve), M symmetric and positive definite. Returns the rows."""
    rows = check_tool("lagrangian", str(config_json), str(samples))
    assert len(rows) == samples
    for row in rows:
        assert row["ok"]
        assert row["mass_error"] < bound, row
        assert row["force_error"] < bound, row
        assert row["acceleration_error"] < bound, row
        assert row["asymmetry"] < 1e-14, row
        assert row["min_scaled_eigenvalue"] > 0, row
    return rows


def normalized_json(config: Path, directory: Path) -> Path:
    """Write the normalized JSON of a YAML configuration into ``directory``."""
    out = directory / f"{Path(config).stem}.json"
    write_normalized_json(load_config(config), out)
    return out


def linearize(plant: PlantFunction, x0: np.ndarray, *, t: float = 0.0) -> np.ndarray:
    """State matrix A = d x_dot / d x by central differences scaled by the state nominals."""
    nominal = np.array([float(plant.variables[n].nominal or 1.0) for n in plant.state_names])
    A = np.empty((plant.nx, plant.nx))
    for j in range(plant.nx):
        h = 1e-5 * nominal[j]
        xp, xm = x0.copy(), x0.copy()
        xp[j] += h
        xm[j] -= h
        A[:, j] = (plant.derivatives(xp, t=t) - plant.derivatives(xm, t=t)) / (2 * h)
    return A


def libration_frequencies(A: np.ndarray) -> np.ndarray:
    """Sorted positive imaginary parts of the eigenvalues (rad/s)."""
    w = np.linalg.eigvals(A).imag
    return np.sort(w[w > 0])
