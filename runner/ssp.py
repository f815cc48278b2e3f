"""SSP export: a scenario's system as an SSP 1.0 archive that other FMI masters run.

The archive holds ``SystemStructure.ssd`` and the components' FMUs under ``resources/``. The
system description says, in SSP 1.0 terms:

- each component as an FMU ``Component``; an imported FMU (``fmu:``) is copied as it is, a
  native type as its exported FMU (``fmu_of`` builds it);
- each connection, scalar by scalar: vector ports are the FMI structured names ``x[1]``..``x[n]``;
- each component's parameter values and its inputs' start values (``inputs:``) as an inline
  ``ParameterBinding`` whose names are the component's own variables, as libcosim reads them; a
  native type's FMU gets the scenario's ``seed`` too (an imported FMU never did: the native
  master does not set it);
- a ``DefaultExperiment`` with start 0 and the scenario's stop, the communication step as the
  OSP ``FixedStepAlgorithm`` annotation and a rate (``every: N``) as an OSP ``StepSizeHint`` of
  N steps (libcosim reads both; a tool that does not ignores them, as SSP allows).

Connectors: every output and every connected input. An unconnected input has none, so that a
master which drives every input connector (fmpy's ``simulate_ssp`` starts them all at 0) keeps
the start value the binding gave it.

What SSP cannot say (phases, metrics, the record, Gauss-Seidel, loop iteration, feedthrough
overrides) is named by ``unexpressed``, one line per kind of element, never dropped silently.
The XML uses the prefixes ``ssd``, ``ssc``, ``ssv`` and ``osp``: libcosim matches elements by
their prefixed names.
"""
from __future__ import annotations

import os
import tempfile
import zipfile
from pathlib import Path
from typing import Any, Callable, Iterable, Iterator
from xml.etree import ElementTree as ET

from components.base import INPUT, OUTPUT, PARAMETER, Variable, variable_names
from components.documents.errors import Location
from components.scalars import FMI_TYPES, SEED
from runner.outputs import OutputError, prepare_folder
from runner.signals import SignalRef

Scalar = tuple[str, str]  # (instance, scalar variable name: ``x`` or ``x[k]``)
from runner.specs import ComponentSpec, Scenario

NAMESPACES = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}
OSP_ANNOTATION = "com.opensimulationplatform"
SSD_NAME = "SystemStructure.ssd"

for _prefix, _uri in NAMESPACES.items():
    ET.register_namespace(_prefix, _uri)


def _tag(name: str) -> str:
    """``ssd:System`` as ElementTree's ``{uri}System``."""
    prefix, local = name.split(":")
    return f"{{{NAMESPACES[prefix]}}}{local}"


def _child(parent: ET.Element, tag: str, **attributes: str) -> ET.Element:
    return ET.SubElement(parent, _tag(tag), attributes)


# ----- the archive ---------------------------------------------------------------------------
def export_ssp(scenario: Scenario, out: Path, fmu_of: Callable[[ComponentSpec, Path], Path],
               given_at: Location) -> tuple[str, ...]:
    """Write the scenario's system to the SSP archive ``out``; the lines that name what SSP
    cannot say. ``fmu_of(spec, folder)`` gives a component's FMU file (building it in
    ``folder`` if it must); ``given_at`` is where ``out`` was named, for a bad-input error
    when it cannot be written (checked before any FMU is built)."""
    _check_writable(out, given_at)
    with tempfile.TemporaryDirectory(prefix="triflap-ssp-") as work:
        sources = _resources(scenario, lambda spec: fmu_of(spec, Path(work)))
        seeded = {name for name, spec in scenario.components.items() if spec.fmu is None}
        ssd = ET.tostring(system_description(scenario, {n: r for n, (r, _) in sources.items()},
                                             seeded), encoding="UTF-8", xml_declaration=True)
        _write_archive(out, ssd, dict(sources.values()))
    return unexpressed(scenario)


def _write_archive(out: Path, ssd: bytes, fmus: dict[str, Path]) -> None:
    """The zip beside ``out``, moved over it once whole; OutputError when it cannot be."""
    partial = out.with_name(f".{out.name}.partial")
    try:
        with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as archive:
            archive.writestr(SSD_NAME, ssd)
            for resource, fmu in fmus.items():
                archive.write(fmu, resource, compress_type=zipfile.ZIP_STORED)  # zips already
        os.replace(partial, out)
    except OSError as error:
        partial.unlink(missing_ok=True)
        raise OutputError(f"cannot write the archive {out}: "
                          f"{error.strerror or error}") from None


def _check_writable(out: Path, given_at: Location) -> None:
    if out.suffix != ".ssp":
        raise given_at.error(f"expected a file name ending in .ssp, got '{out}' (masters such "
                             "as libcosim tell an archive by its extension)")
    if out.is_dir():
        raise given_at.error(f"cannot write the archive {out}: it is a folder")
    prepare_folder(out.parent, given_at)


def _resources(scenario: Scenario, fmu_of: Callable[[ComponentSpec], Path]
               ) -> dict[str, tuple[str, Path]]:
    """For each instance, its FMU's name in the archive and its file; one FMU per file, so
    instances of one type share it."""
    by_file: dict[Path, str] = {}
    sources = {}
    for name, spec in scenario.components.items():
        fmu = fmu_of(spec).resolve()
        if fmu not in by_file:
            taken = set(by_file.values())
            resource = f"resources/{fmu.name}"
            by_file[fmu] = resource if resource not in taken else f"resources/{name}_{fmu.name}"
        sources[name] = (by_file[fmu], fmu)
    return sources


def copy_or_export(export_type: Callable[[str, Path], Path]) -> Callable[[ComponentSpec, Path],
                                                                         Path]:
    """An ``fmu_of`` for export_ssp: an imported FMU's own file, or the type exported once
    with ``export_type(type_name, folder)``."""
    exported: dict[str, Path] = {}

    def fmu_of(spec: ComponentSpec, folder: Path) -> Path:
        if spec.fmu is not None:
            return Path(spec.fmu)
        if spec.type_name not in exported:
            exported[spec.type_name] = export_type(spec.type_name, folder)
        return exported[spec.type_name]
    return fmu_of


# ----- the system description ----------------------------------------------------------------
def system_description(scenario: Scenario, sources: dict[str, str],
                       seeded: Iterable[str] = ()) -> ET.Element:
    """The ``ssd:SystemStructureDescription`` of a scenario; ``sources`` gives each instance's
    FMU in the archive, ``seeded`` the instances whose FMU takes the scenario's seed."""
    root = ET.Element(_tag("ssd:SystemStructureDescription"),
                      {"version": "1.0", "name": scenario.name})
    system = _child(root, "ssd:System", name=scenario.name)
    if scenario.description:
        system.set("description", scenario.description.strip())
    connections = list(scalar_connections(scenario))
    fed = {target for _, target in connections}
    elements = _child(system, "ssd:Elements")
    seeded = set(seeded)
    for name, spec in scenario.components.items():
        extra = {SEED.name: scenario.seed} if name in seeded else {}
        elements.append(_component(spec, sources[name], fed, extra, scenario.step))
    if connections:
        wires = _child(system, "ssd:Connections")
        for (start, output), (end, input_) in connections:
            _child(wires, "ssd:Connection", startElement=start, startConnector=output,
                   endElement=end, endConnector=input_)
    _default_experiment(root, scenario)
    return root


def scalar_connections(scenario: Scenario) -> Iterator[tuple[Scalar, Scalar]]:
    """Every connection as (output, input) pairs of scalars, in the scenario's order."""
    for connection in scenario.connections:
        source, target = connection.source, connection.target
        for output, input_ in zip(_scalars(scenario, source), _scalars(scenario, target)):
            yield (source.instance, output), (target.instance, input_)


def _scalars(scenario: Scenario, ref: SignalRef) -> list[str]:
    if ref.element is not None:
        return [f"{ref.variable}[{ref.element}]"]
    spec = scenario.components[ref.instance]
    return variable_names(next(v for v in spec.variables if v.name == ref.variable))


def _component(spec: ComponentSpec, source: str, fed: set[Scalar],
               extra: dict[str, Any], step: float) -> ET.Element:
    component = ET.Element(_tag("ssd:Component"), {
        "name": spec.name, "type": "application/x-fmu-sharedlibrary", "source": source})
    connectors = _child(component, "ssd:Connectors")
    for var in spec.variables:
        for scalar in variable_names(var):
            if var.causality == OUTPUT or (spec.name, scalar) in fed:
                connector = _child(connectors, "ssd:Connector", name=scalar, kind=var.causality)
                _child(connector, "ssc:Real")
    values = [*_values(spec.variables, {**spec.params, **spec.inputs}), *extra.items()]
    if values:
        _bindings(component, spec.name, values, spec.variables)
    if spec.every != 1:
        annotation = _child(_child(component, "ssd:Annotations"), "ssc:Annotation",
                            type=OSP_ANNOTATION)
        _child(annotation, "osp:StepSizeHint", value=repr(spec.every * step))
    return component


def _values(variables: tuple[Variable, ...], given: dict[str, Any]
            ) -> Iterator[tuple[str, Any]]:
    """(scalar name, value) of each given parameter and input, vectors element by element."""
    for var in variables:
        if var.name in given and var.causality in (PARAMETER, INPUT):
            value = given[var.name]
            yield from zip(variable_names(var), value if var.size else (value,))


def _bindings(component: ET.Element, name: str, values: list[tuple[str, Any]],
              variables: tuple[Variable, ...]) -> None:
    binding = _child(_child(component, "ssd:ParameterBindings"), "ssd:ParameterBinding")
    parameter_set = _child(_child(binding, "ssd:ParameterValues"), "ssv:ParameterSet",
                           version="1.0", name=name)
    parameters = _child(parameter_set, "ssv:Parameters")
    kinds = {scalar: var.kind for var in variables for scalar in variable_names(var)}
    for scalar, value in values:
        kind = kinds.get(scalar, type(value))  # SSV's type names are FMI's
        _child(_child(parameters, "ssv:Parameter", name=scalar), f"ssv:{FMI_TYPES[kind]}",
               value=_text(kind(value)))


def _text(value: Any) -> str:
    """A value as SSV writes it: exact decimal for a Real, true/false for a Boolean."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value) if isinstance(value, float) else str(value)


def _default_experiment(root: ET.Element, scenario: Scenario) -> None:
    experiment = _child(root, "ssd:DefaultExperiment", startTime="0.0",
                        stopTime=repr(scenario.stop))
    annotation = _child(_child(experiment, "ssd:Annotations"), "ssc:Annotation",
                        type=OSP_ANNOTATION)
    _child(_child(annotation, "osp:Algorithm"), "osp:FixedStepAlgorithm",
           baseStepSize=repr(scenario.step))


# ----- what SSP cannot say --------------------------------------------------------------------
def unexpressed(scenario: Scenario) -> tuple[str, ...]:
    """One line per kind of scenario element the archive does not carry, saying what becomes
    of it."""
    lines = []
    if scenario.phases:
        lines.append(f"phases ({_listed(p.name for p in scenario.phases)}): SSP has no phases; "
                     "the archive runs the start values for the whole stop time")
    if scenario.metrics:
        lines.append(f"metrics ({_listed(m.name for m in scenario.metrics)}): not in SSP; "
                     "compute them from a master's results")
    if not _default_record(scenario):
        lines.append("record: SSP does not say what a master records or how often; every "
                     "output is a connector, to record as the master allows")
    rates = {name: spec.every for name, spec in scenario.components.items() if spec.every != 1}
    if rates:
        lines.append(f"every ({_listed(f'{n}: {e}' for n, e in rates.items())}): written as "
                     "OSP step size hints, which libcosim follows (it hands a slower "
                     "component's outputs on when its step ends) and other masters may ignore")
    lines.extend(_master_settings(scenario))
    overridden = [name for name, spec in scenario.components.items() if spec.feedthrough]
    if overridden:
        lines.append(f"feedthrough ({_listed(overridden)}): not in SSP (an FMU's model "
                     "description declares its dependencies); here it orders the steps and "
                     "lets the loop check pass")
    files = [f"{name}.{var.name}" for name, spec in scenario.components.items()
             for var in spec.variables if var.is_path and var.name in spec.params]
    if files:
        lines.append(f"file parameters ({_listed(files)}): written as absolute paths on this "
                     "machine; the archive runs only where those files are")
    return tuple(lines)


def _master_settings(scenario: Scenario) -> list[str]:
    lines = []
    if scenario.algorithm != "jacobi":
        lines.append(f"algorithm {scenario.algorithm}: SSP names no algorithm; libcosim's fixed "
                     "step and fmpy's simulate_ssp are Jacobi, as 'algorithm: jacobi' is here")
    if scenario.loops == "iterate":
        lines.append("loops: iterate: SSP has no fixed-point iteration of algebraic loops; "
                     "a Jacobi master breaks them by a step's delay")
    return lines


def _default_record(scenario: Scenario) -> bool:
    """True when the scenario records what it records by default: every output, every step."""
    outputs = [f"{name}.{scalar}" for name, spec in scenario.components.items()
               for var in spec.variables if var.causality == OUTPUT
               for scalar in variable_names(var)]
    return scenario.record_every == 1 and list(scenario.record_signals) == outputs


def _listed(names: Iterable[str], most: int = 4) -> str:
    names = list(names)
    shown = ", ".join(names[:most])
    return shown + (f" and {len(names) - most} more" if len(names) > most else "")
