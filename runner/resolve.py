"""Semantic checks of a merged scenario against the components' declarations.

The schema has already checked the shape of each file. Here every name is looked up (component
types, FMU files, instances, variables) and values are checked against their declarations;
``runner.resolve_signals`` checks what names signals (wiring, phases, record, metrics) and
``runner.values`` what a scenario writes as a value. Each problem is a ScenarioError at the
place it was written.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

from components.base import INPUT, OUTPUT, PARAMETER, Variable, coerce_parameter
from components.documents.errors import Location, did_you_mean
from components.documents.paths import named_file
from components.registry import component_type, type_names
from runner import limits
from runner.parameters import check_values, in_given_order, settle_alternatives
from runner.physical import robot_values
from runner.resolve_signals import (SignalTable, check_one_writer, connection_spec, metric_spec,
                                    phase_spec, record_spec)
from runner.draft import ComponentEntry, Draft
from runner.specs import ComponentSpec, PhaseSpec, Scenario
from runner.values import article, card_references, declared_variable, input_value

SETTING_DEFAULTS = {"description": "", "seed": 0, "algorithm": "gauss-seidel",
                    "loops": "error", "loop_tolerance": 1e-10, "loop_iterations": 50,
                    "fuse": True}


def resolve_scenario(draft: Draft) -> Scenario:
    """Check a merged draft and turn it into a Scenario."""
    top = Location(str(draft.file), 1, "")
    settings = {key: value for key, (value, _) in draft.settings.items()}
    if not draft.components:
        raise top.error("the scenario has no components")
    declared = {name: declarations(entry) for name, entry in draft.components.items()}
    shared = robot_values(draft, {name: variables for name, (_, variables) in declared.items()})
    components = {name: _component(entry, *declared[name], shared[name])
                  for name, entry in draft.components.items()}
    for spec in components.values():
        if spec.fmu:
            from runner.fmu import check_seed  # fmpy's model reading: for a scenario with FMUs
            check_seed(spec.name, spec.variables, spec.params, settings.get("seed", 0),
                       draft.settings["seed"][1] if "seed" in draft.settings else top)
    table = SignalTable(components)
    connections = tuple(connection_spec(s, t, loc, table)
                        for s, t, loc in draft.connections.values())
    check_one_writer(connections, table)
    fed = {(c.target.instance, c.target.variable) for c in connections}
    phases = tuple(phase_spec(*item, table, fed) for item in (draft.phases or []))
    _check_unique([p.name for p in phases], [p.location for p in phases], "phase")
    step = _setting(draft, "step")
    stop, stop_source = _stop(draft, phases, top)
    if stop < step:
        raise draft.settings["stop"][1].error(f"stop {stop} is shorter than step {step}")
    steps = limits.run_steps(step, draft.settings["step"][1], stop,
                             _stop_location(draft, phases), str(draft.file))
    record_signals, record_every = record_spec(draft, table, step)
    metrics = tuple(metric_spec(name, spec, doc, table, phases)
                    for name, (spec, doc) in draft.metrics.items())
    limits.check_stored_values(steps, record_every, len(record_signals), metrics,
                               draft.record[1].at("record") if draft.record
                               else draft.settings["step"][1])
    limits.check_rates(entry.every for entry in draft.components.values() if entry.every)
    options = {key: settings.get(key, default) for key, default in SETTING_DEFAULTS.items()}
    return Scenario(name=settings["name"], file=str(draft.file), step=float(step),
                    stop=float(stop), components=components, connections=connections,
                    phases=phases, record_signals=record_signals, record_every=record_every,
                    metrics=metrics, stop_source=stop_source,
                    warnings=_stop_warnings(stop, stop_source, phases), **options)


def _setting(draft: Draft, key: str) -> Any:
    if key not in draft.settings:
        raise Location(str(draft.file), 1, "").error(f"missing required key: {key}")
    return draft.settings[key][0]


PHASES_SUM = "the sum of the phases' durations and timeouts"


def _stop(draft: Draft, phases: tuple[PhaseSpec, ...], top: Location) -> tuple[float, str]:
    """The stop time and where it came from; ``stop: null`` (or none) is the phases' sum."""
    value, where = draft.settings.get("stop", (None, None))
    if value is not None:
        return float(value), (f"{where.file}:{where.line}" if where.line
                              else f"{where.file} {where.key}")
    if not phases:
        raise top.error("missing required key: stop (or phases whose ends give the run length)")
    return sum(p.longest for p in phases), PHASES_SUM


def _stop_location(draft: Draft, phases: tuple[PhaseSpec, ...]) -> Location:
    """Where the stop time was given; for the phases' sum, the longest phase."""
    value, where = draft.settings.get("stop", (None, None))
    return where if value is not None else max(phases, key=lambda p: p.longest).location


def _stop_warnings(stop: float, source: str, phases: tuple[PhaseSpec, ...]) -> tuple[str, ...]:
    """A warning when an explicit stop time is shorter than the phases may need."""
    need = sum(p.longest for p in phases)
    if source == PHASES_SUM or not phases or stop >= need * (1.0 - 1e-9):
        return ()
    return (f"stop {stop:g} s (from {source}) is shorter than the {need:g} s the phases may "
            "take (durations plus timeouts): a later phase may be cut; 'stop: null' gives "
            "their sum",)


# ----- components ---------------------------------------------------------------------------
def declarations(entry: ComponentEntry) -> tuple[str, tuple[Variable, ...]]:
    """The type name and variables of a component entry."""
    if entry.fmu is not None:  # a file: runner.scenario checked it where it is named
        from runner.fmu import FmuError, fmu_variables
        where = entry.location.child("fmu")
        try:
            return f"fmu:{entry.fmu.name}", fmu_variables(entry.fmu)
        except FmuError as error:
            raise where.error(f"{entry.fmu}: {error}") from None
    component = component_type(entry.type_name)
    if component is None:
        raise entry.location.child("type").error(
            f"unknown component type '{entry.type_name}'"
            f"{did_you_mean(entry.type_name, sorted(type_names()))}; "
            "'triflap list' shows the known types")
    return entry.type_name, component.variables


def _component(entry: ComponentEntry, type_name: str, variables: tuple[Variable, ...],
               robot_params: dict[str, tuple[Any, Location]]) -> ComponentSpec:
    by_name = {v.name: v for v in variables}
    inherited = {k: v for k, v in entry.inherited_params.items()
                 if k in by_name and by_name[k].causality == PARAMETER}
    command_line, inputs = {}, dict(entry.inputs)
    for name, (value, location) in entry.command_line.items():
        var = declared_variable(by_name, name, location, entry.name, type_name)
        (command_line if var.causality == PARAMETER else inputs)[name] = (value, location)
    given = settle_alternatives(
        in_given_order(inherited, robot_params, entry.params, command_line), by_name)
    params = {k: _value(by_name, k, v, loc, entry, type_name, PARAMETER)
              for k, (v, loc) in given.items()}
    check_values(type_name, variables, params, given, entry.location)
    return ComponentSpec(
        name=entry.name, type_name=type_name, fmu=str(entry.fmu) if entry.fmu else None,
        params=params,
        inputs={k: _value(by_name, k, v, loc, entry, type_name, INPUT)
                for k, (v, loc) in inputs.items()},
        every=entry.every[0] if entry.every else 1,
        feedthrough=_feedthrough(entry, by_name), variables=variables,
        location=entry.location)


def _value(by_name: dict[str, Variable], name: str, value: Any, location: Location,
           entry: ComponentEntry, type_name: str, causality: str) -> Any:
    var = declared_variable(by_name, name, location, entry.name, type_name)
    if var.causality == OUTPUT:
        raise location.error(f"'{name}' is an output of {type_name}: a scenario does not set "
                             "outputs (a connection, a record or a metric reads them)")
    if var.causality != causality:
        where = "params" if var.causality == PARAMETER else "inputs"
        raise location.error(f"'{name}' is {article(var.causality)} of {type_name}, "
                             f"not {article(causality)} (it belongs under '{where}')")
    value = card_references(value, location)
    try:
        coerced = (input_value(var, value) if causality == INPUT
                   else coerce_parameter(var, value))
    except ValueError as error:
        raise location.error(str(error)) from None
    if var.is_path:
        coerced = str(named_file(coerced, Path(location.file).parent, location,
                                 "file not found").resolve())
    return coerced


def _feedthrough(entry: ComponentEntry, by_name: dict[str, Variable]
                 ) -> dict[str, tuple[str, ...]] | None:
    if entry.feedthrough is None:
        return None
    given, location = entry.feedthrough
    for output, inputs in given.items():
        if by_name.get(output) is None or by_name[output].causality != OUTPUT:
            raise location.child(output).error(f"'{output}' is not an output of {entry.name}")
        for name in inputs:
            if by_name.get(name) is None or by_name[name].causality != INPUT:
                raise location.child(output).error(f"'{name}' is not an input of {entry.name}")
    return {output: tuple(inputs) for output, inputs in given.items()}


# ----- helpers -----------------------------------------------------------------------------


def _check_unique(names: list[str], locations: list[Location], what: str) -> None:
    seen: set[str] = set()
    for name, location in zip(names, locations):
        if name in seen:
            raise location.error(f"duplicate {what} name '{name}'")
        seen.add(name)
