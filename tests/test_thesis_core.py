"""The thesis's system-level numbers for the core (issue: the dynamics core, item 5):
FEL equilibrium and stability parameters (§4.2), PMC stability parameters
(§4.3), and the chan_mss mode-convergence study (§3.6, Fig. 3-11)."""
from __future__ import annotations

import numpy as np
import pytest
import yaml
from fmpy import simulate_fmu

from orbiflex.control.equilibrium import find_equilibrium
from orbiflex.fmu import PlantFunction
from physics import CONFIGS, fmu_for


def system_inertia(config):
    names = [f"system_inertia.{c}" for c in ("xx", "yy", "zz", "xy", "xz", "yz")]
    with PlantFunction(fmu_for(config)) as plant:
        plant.derivatives(plant.x0 * 0)
        xx, yy, zz, xy, xz, yz = plant.get(names)
    return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])


def stability_parameters(inertia):
    ixx, iyy, izz = np.diag(inertia)
    return (izz - ixx) / iyy, (ixx - iyy) / izz


@pytest.mark.parametrize("name, k1, k2", [("fel", "0.91", "-0.84"), ("pmc", "0.94", "-0.961")])
def test_stability_parameters(name, k1, k2):
    """K1 = (Izz - Ixx)/Iyy, K2 = (Ixx - Iyy)/Izz, to the decimals the thesis prints."""
    got1, got2 = stability_parameters(system_inertia(CONFIGS / f"{name}.yaml"))
    for got, printed in ((got1, k1), (got2, k2)):
        decimals = len(printed.split(".")[1])
        assert abs(got - float(printed)) <= 0.5 * 10.0**-decimals, (got, printed)


def test_fel_equilibrium_is_074_degrees_from_the_design_orientation():
    eq = find_equilibrium(fmu_for(CONFIGS / "fel.yaml"))
    pitch, roll, yaw = eq["attitude_deg"]
    # The product I_xz couples the boom axis (orbit normal X) with the local
    # horizontal Z: the offset is a rotation about the local vertical Y, which
    # is yaw in our pitch-roll-yaw sequence (the thesis calls it roll).
    assert abs(yaw) == pytest.approx(0.74, abs=0.05)
    assert abs(pitch) < 1e-6 and abs(roll) < 1e-6
    inertia = system_inertia(CONFIGS / "fel.yaml")
    principal = np.degrees(0.5 * np.arctan2(2 * inertia[0, 2], inertia[2, 2] - inertia[0, 0]))
    assert abs(yaw) == pytest.approx(abs(principal), abs=0.01)  # the rigid value; flexibility moves it little


def test_chan_mss_libration_converges_with_the_number_of_modes(tmp_path):
    data = yaml.safe_load((CONFIGS / "chan_mss.yaml").read_text())
    histories = {}
    for modes in (1, 2, 3, 4):
        for body in data["bodies"]:
            if body["kind"] == "beam":
                body["modes"] = modes
        path = tmp_path / f"chan_mss_{modes}.yaml"
        path.write_text(yaml.safe_dump(data))
        result = simulate_fmu(str(fmu_for(path, tmp_path)), fmi_type="ModelExchange", relative_tolerance=1e-9,
                              output=["pitch", "roll", "yaw"])
        histories[modes] = np.column_stack([result[a] for a in ("pitch", "roll", "yaw")])
    gap = {m: np.max(np.abs(histories[m] - histories[4])) for m in (1, 2, 3)}
    assert np.max(np.abs(histories[4])) > 0
    assert gap[1] > gap[2] > gap[3]  # Fig. 3-11a: each added mode moves the libration less
