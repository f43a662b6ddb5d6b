"""orbiflex: dynamics and control of orbiting flexible spacecraft as FMI 2.0 FMUs.

Subpackages, each importing only those listed after it: :mod:`.studies` (the thesis's studies),
:mod:`.sweep` (co-design sweeps), :mod:`.control` (closed loop, designs, linearization),
:mod:`.simulation`, :mod:`.fmu` (building FMUs, the plant as a function), :mod:`.config`
(the configuration); :mod:`.errors` below them all.  The most used functions are here too,
imported on first use (they pull in fmpy and python-control).
"""

import importlib

__version__ = "0.1.0"

#: ``orbiflex.<name>`` -> (the module it comes from, its name there).
_PUBLIC = {
    "build": (".fmu.build", "build_fmu"),
    "linearize": (".control.linearization", "linearize"),
    "simulate": (".simulation.simulate", "simulate"),
    "simulate_closed_loop": (".control.closed_loop", "simulate_closed_loop"),
    "PlantFunction": (".fmu.plant", "PlantFunction"),
    "Spacecraft": (".config.model", "Spacecraft"),
}


def __getattr__(name):
    """The functions of :data:`_PUBLIC`, imported on first use."""
    if name in _PUBLIC:
        module, attribute = _PUBLIC[name]
        return getattr(importlib.import_module(module, __name__), attribute)
    raise AttributeError(f"module 'orbiflex' has no attribute {name!r}")
