"""A closed loop as an SSP 1.0 archive: the plant and its controller FMUs, connected by name.

The System Structure & Parameterization standard (SSP 1.0) is how co-simulation
masters exchange a system of FMUs: ``SystemStructure.ssd`` names the components
(``resources/*.fmu``, used through their Co-Simulation interface), their
connectors and the connections between them; a parameter set
(``resources/parameters.ssv``, bound at the system level, names relative to the
system such as ``insat2_flt.kp.pitch``) carries the parameter values.

The connections are exactly those the closed loop of
:func:`orbiflex.control.closed_loop.simulate_closed_loop` makes
(:class:`~orbiflex.control.loop_blocks.ControllerFmu`): every controller input
reads a plant output, every controller output drives a plant input. A master
couples them at its communication step; a loop sampled at that step is the
closest ``orbiflex control`` run (``--sample-time``).
"""
from __future__ import annotations

import tempfile
import zipfile
from pathlib import Path
from xml.sax.saxutils import quoteattr

from ..errors import SimulationError
from ..fmu.plant import PlantFunction
from .loop_blocks import ControllerFmu

__all__ = ["export_ssp", "PARAMETERS_RESOURCE"]

#: Where the archive keeps its parameter set.
PARAMETERS_RESOURCE = "resources/parameters.ssv"
_NS = ('xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" '
       'xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"')
_SSV_NS = ('xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" '
           'xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"')
_BASE_UNITS = ("kg", "m", "s", "A", "K", "mol", "cd", "rad", "factor", "offset")


def export_ssp(plant_fmu, controllers, path, *, parameters=None, stop_time=1.0, record=(), name=None):
    """Write the loop of ``plant_fmu`` and its controller FMUs as an SSP 1.0 archive.

    Parameters
    ----------
    plant_fmu : path-like
        The spacecraft FMU (it must declare Co-Simulation, as every orbiflex FMU does).
    controllers : ControllerFmu or list of ControllerFmu
        The controller FMUs with their connections and parameter values, as for
        :func:`~orbiflex.control.closed_loop.simulate_closed_loop`.
    path : path-like
        The ``.ssp`` file to write; an existing file is replaced only once the new one is complete.
    parameters : dict, optional
        Plant parameters and start values (SI), written into the parameter set.
    stop_time : float, optional
        The DefaultExperiment's stop time [s].
    record : sequence of str, optional
        Further plant outputs to expose as connectors (the attitude and its rates always are).
    name : str, optional
        The system's name (default: the file's stem).

    Returns
    -------
    pathlib.Path

    Raises
    ------
    SimulationError
        A controller that is not an FMU (a python-control system or a callable has no FMU to
        ship), an FMU without Co-Simulation, a controller input that reads a plant variable
        that is not an output, a name that is not a plant output, a non-finite value.
    """
    controllers = list(controllers) if isinstance(controllers, (list, tuple)) else [controllers]
    for c in controllers:
        if not isinstance(c, ControllerFmu):
            raise SimulationError(f"SSP export needs controller FMUs; {type(c).__name__} is not one (build it "
                                  "with orbiflex build CONFIG --controller ...)")
    if not controllers:
        raise SimulationError("SSP export needs at least one controller FMU")
    if not (isinstance(stop_time, (int, float)) and stop_time > 0 and stop_time < float("inf")):
        raise SimulationError(f"stop_time must be finite and > 0 s (got {stop_time!r})")
    path = Path(path)
    parameters = dict(parameters or {})
    with PlantFunction(plant_fmu, parameters=parameters) as plant:
        components = [_Component(plant, "plant")]
        for c in controllers:
            fresh = ControllerFmu(c.path, connections=c.connections, outputs=c.output_map, parameters=c.parameters)
            try:
                fresh.bind(plant)
                components.append(_Component(fresh.fmu, fresh.name, reads=fresh.reads, writes=fresh.writes,
                                             output_map=fresh.output_map, parameters=fresh.parameters))
            finally:
                fresh.close()
        components[0].parameters = parameters
        _wire(components, record)
    names = [c.name for c in components]
    if len(set(names)) != len(names):
        raise SimulationError(f"SSP export: two components share a name ({', '.join(names)})")
    ssd = _ssd(name or path.stem, components, stop_time)
    ssv = _ssv(components)
    path.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.NamedTemporaryFile(dir=path.parent, suffix=".ssp", delete=False) as tmp:
        partial = Path(tmp.name)
    try:
        with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as archive:
            archive.writestr("SystemStructure.ssd", ssd)
            if ssv is not None:
                archive.writestr(PARAMETERS_RESOURCE, ssv)
            for c in components:
                archive.write(c.fmu_path, c.source)
        _check(partial)
        partial.replace(path)
    finally:
        partial.unlink(missing_ok=True)
    return path


class _Component:
    """One element of the system: its FMU, connectors, units and parameter values."""

    def __init__(self, function, name, *, reads=(), writes=(), output_map=None, parameters=None):
        self.fmu_path = function.path
        self.name = name
        self.source = f"resources/{function.path.name}"
        self.variables = function.variables
        self.units = {u.name: u for u in function.description.unitDefinitions}
        if function.description.coSimulation is None:
            raise SimulationError(f"{function.path.name} does not declare Co-Simulation: rebuild it with this "
                                  "orbiflex")
        self.inputs = list(function.input_names) if reads else []
        self.reads = list(reads)          # the plant output each input reads
        self.output_map = dict(output_map or {})
        self.writes = list(writes)        # the plant input each output drives
        self.outputs = list(self.output_map)
        self.parameters = dict(parameters or {})


def _wire(components, record):
    """The plant's connectors: the outputs its controllers read, the inputs they drive, and ``record``."""
    plant, controllers = components[0], components[1:]
    outputs = [n for n in ("pitch", "roll", "yaw", "pitch_rate", "roll_rate", "yaw_rate") if n in plant.variables]
    for name in record:
        if name not in plant.variables or plant.variables[name].causality != "output":
            raise SimulationError(f"SSP export: record name {name!r} is not an output of {plant.fmu_path.name}")
        outputs.append(name)
    for c in controllers:
        for n, source in zip(c.inputs, c.reads):
            if plant.variables[source].causality != "output":
                raise SimulationError(f"SSP export: {c.name}.{n} reads {source!r}, which is not an output of "
                                      f"{plant.fmu_path.name} ({plant.variables[source].causality}); a master "
                                      "connects outputs to inputs only")
            outputs.append(source)
    plant.outputs = list(dict.fromkeys(outputs))
    plant.inputs = list(dict.fromkeys(w for c in controllers for w in c.writes))


def _connector(component, name, kind):
    unit = component.variables[name].unit
    attribute = f" unit={quoteattr(unit)}" if unit else ""
    return f'        <ssd:Connector name={quoteattr(name)} kind="{kind}"><ssc:Real{attribute}/></ssd:Connector>'


def _ssd(system, components, stop_time):
    """SystemStructure.ssd (SSP 1.0): components, connectors, connections, units, the parameter binding."""
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             f'<ssd:SystemStructureDescription {_NS} version="1.0" name={quoteattr(system)} '
             'generationTool="orbiflex">',
             f'  <ssd:System name={quoteattr(system)}>']
    if any(c.parameters for c in components):
        lines += ['    <ssd:ParameterBindings>',
                  f'      <ssd:ParameterBinding source="{PARAMETERS_RESOURCE}"/>',
                  '    </ssd:ParameterBindings>']
    lines.append('    <ssd:Elements>')
    for c in components:
        lines.append(f'      <ssd:Component name={quoteattr(c.name)} type="application/x-fmu-sharedlibrary" '
                     f'source={quoteattr(c.source)}>')
        lines.append('        <ssd:Connectors>')
        lines += [_connector(c, n, "input") for n in c.inputs]
        lines += [_connector(c, n, "output") for n in c.outputs]
        lines += ['        </ssd:Connectors>', '      </ssd:Component>']
    lines += ['    </ssd:Elements>', '    <ssd:Connections>']
    plant = components[0]
    for c in components[1:]:
        for n, source in zip(c.inputs, c.reads):
            lines.append(f'      <ssd:Connection startElement={quoteattr(plant.name)} startConnector={quoteattr(source)} '
                         f'endElement={quoteattr(c.name)} endConnector={quoteattr(n)}/>')
        for out, dest in c.output_map.items():
            lines.append(f'      <ssd:Connection startElement={quoteattr(c.name)} startConnector={quoteattr(out)} '
                         f'endElement={quoteattr(plant.name)} endConnector={quoteattr(dest)}/>')
    lines += ['    </ssd:Connections>', '  </ssd:System>']
    units = {}
    for c in components:
        for n in (*c.inputs, *c.outputs):
            unit = c.variables[n].unit
            if unit and unit not in units:
                units[unit] = c.units.get(unit)
    if units:
        lines.append('  <ssd:Units>')
        for unit, definition in units.items():
            base = getattr(definition, "baseUnit", None)
            attributes = "".join(f" {k}=\"{getattr(base, k)!r}\"" for k in _BASE_UNITS
                                 if base is not None and getattr(base, k, None) not in (None, 0, 0.0)
                                 and not (k == "factor" and getattr(base, k) == 1.0))
            lines.append(f'    <ssc:Unit name={quoteattr(unit)}><ssc:BaseUnit{attributes}/></ssc:Unit>')
        lines.append('  </ssd:Units>')
    lines += [f'  <ssd:DefaultExperiment startTime="0.0" stopTime="{float(stop_time)!r}"/>',
              '</ssd:SystemStructureDescription>', '']
    return "\n".join(lines)


def _ssv(components):
    """The parameter set (SSP 1.0 .ssv), names relative to the system: ``<component>.<variable>``."""
    entries = []
    for c in components:
        for variable, value in c.parameters.items():
            if variable not in c.variables:
                raise SimulationError(f"SSP export: {c.fmu_path.name} has no variable {variable!r}")
            value = float(value)
            if value != value or value in (float("inf"), float("-inf")):
                raise SimulationError(f"SSP export: {c.name}.{variable} = {value} is not finite")
            unit = c.variables[variable].unit
            attribute = f" unit={quoteattr(unit)}" if unit else ""
            entries.append(f'    <ssv:Parameter name={quoteattr(c.name + "." + variable)}>'
                           f'<ssv:Real value="{value!r}"{attribute}/></ssv:Parameter>')
    if not entries:
        return None
    return "\n".join(['<?xml version="1.0" encoding="UTF-8"?>',
                      f'<ssv:ParameterSet {_SSV_NS} version="1.0" name="parameters">',
                      '  <ssv:Parameters>', *entries, '  </ssv:Parameters>', '</ssv:ParameterSet>', ''])


def _check(archive):
    """Read the archive back with fmpy's SSP reader, validating against the SSP 1.0 schemas."""
    from fmpy.ssp.ssd import read_ssd

    try:
        read_ssd(str(archive), validate=True)
    except Exception as exc:   # an export that a master would refuse is a bug here: say so
        raise SimulationError(f"the SSP archive does not validate against the SSP 1.0 schema: {exc}") from None
