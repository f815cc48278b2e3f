"""Semantic checks of a merged scenario against the components' declarations.

The schema has already checked the shape of each file. Here every name is looked up (component
types, FMU files, instances, variables), values are checked against their declarations, wiring
is checked (output to input, one writer per input, sizes, units) and expressions are parsed.
Each problem is a ScenarioError at the place it was written.

A value may name a robot-card value instead of retyping its number: ``{card: NAME}`` stands for
``components.card.robot.NAME`` (its exact number, or its tuple for a vector), as a whole value
or as one element of a list, wherever a parameter or an input is given (params, inputs, a
phase's ``set``, ``--set``).
"""
from __future__ import annotations

import fnmatch
from pathlib import Path
from typing import Any, Iterable

from components.base import INPUT, OUTPUT, PARAMETER, Variable, coerce_parameter, variable_names
from components.card import robot
from components.card.quantity import plain
from components.registry import component_types
from runner import expressions, limits, units
from runner.checks import metric_reference
from components.documents.errors import Location, did_you_mean
from components.documents.paths import named_file
from runner.fmu import FmuError, check_seed, fmu_variables
from runner.parameters import check_values, in_given_order, settle_alternatives
from runner.physical import robot_values
from runner.scenario import ComponentEntry, Draft
from runner.schema import METRIC_KINDS
from runner.signals import SignalRef, parse_signal
from runner.specs import ComponentSpec, ConnectionSpec, MetricSpec, PhaseSpec, Scenario
from components.documents.yamlfile import LocatedDocument

SETTING_DEFAULTS = {"description": "", "seed": 0, "algorithm": "gauss-seidel",
                    "loops": "error", "loop_tolerance": 1e-10, "loop_iterations": 50}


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
            check_seed(spec.name, spec.variables, spec.params, settings.get("seed", 0),
                       draft.settings["seed"][1] if "seed" in draft.settings else top)
    table = SignalTable(components)
    connections = tuple(_connection(s, t, loc, table) for s, t, loc in draft.connections.values())
    _check_one_writer(connections, table)
    fed = {(c.target.instance, c.target.variable) for c in connections}
    phases = tuple(_phase(*item, table, fed) for item in (draft.phases or []))
    _check_unique([p.name for p in phases], [p.location for p in phases], "phase")
    step = _setting(draft, "step")
    stop, stop_source = _stop(draft, phases, top)
    if stop < step:
        raise draft.settings["stop"][1].error(f"stop {stop} is shorter than step {step}")
    steps = limits.run_steps(step, draft.settings["step"][1], stop,
                             _stop_location(draft, phases), str(draft.file))
    record_signals, record_every = _record(draft, table, step)
    metrics = tuple(_metric(name, spec, doc, table, phases)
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
        where = entry.location.child("fmu")
        try:
            return f"fmu:{entry.fmu.name}", fmu_variables(entry.fmu)
        except FmuError as error:
            raise where.error(f"{entry.fmu}: {error}") from None
    types = component_types()
    if entry.type_name not in types:
        raise entry.location.child("type").error(
            f"unknown component type '{entry.type_name}'{did_you_mean(entry.type_name, types)}; "
            "'triflap list' shows the known types")
    return entry.type_name, types[entry.type_name].variables


def _component(entry: ComponentEntry, type_name: str, variables: tuple[Variable, ...],
               robot_params: dict[str, tuple[Any, Location]]) -> ComponentSpec:
    by_name = {v.name: v for v in variables}
    inherited = {k: v for k, v in entry.inherited_params.items()
                 if k in by_name and by_name[k].causality == PARAMETER}
    command_line, inputs = {}, dict(entry.inputs)
    for name, (value, location) in entry.command_line.items():
        var = _variable(by_name, name, location, entry.name, type_name)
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


def _variable(by_name: dict[str, Variable], name: str, location: Location, instance: str,
              type_name: str) -> Variable:
    if name not in by_name:
        raise location.error(f"{instance} ({type_name}) has no variable '{name}'"
                             f"{did_you_mean(name, by_name)}; 'triflap describe {type_name}' "
                             "lists them")
    return by_name[name]


def _value(by_name: dict[str, Variable], name: str, value: Any, location: Location,
           entry: ComponentEntry, type_name: str, causality: str) -> Any:
    var = _variable(by_name, name, location, entry.name, type_name)
    if var.causality == OUTPUT:
        raise location.error(f"'{name}' is an output of {type_name}: a scenario does not set "
                             "outputs (a connection, a record or a metric reads them)")
    if var.causality != causality:
        where = "params" if var.causality == PARAMETER else "inputs"
        raise location.error(f"'{name}' is {_article(var.causality)} of {type_name}, "
                             f"not {_article(causality)} (it belongs under '{where}')")
    value = card_references(value, location)
    try:
        coerced = (_input_value(var, value) if causality == INPUT
                   else coerce_parameter(var, value))
    except ValueError as error:
        raise location.error(str(error)) from None
    if var.is_path:
        coerced = str(named_file(coerced, Path(location.file).parent, location,
                                 "file not found").resolve())
    return coerced


def _input_value(var: Variable, value: Any, element: int | None = None) -> Any:
    """A value for an input (or one element of it): of the input's shape and type (a number, a
    whole number, true or false, a text), in its range."""
    start = var.start[element - 1] if element else var.start
    return coerce_parameter(Variable(PARAMETER, start, var.unit, valid=var.valid), value)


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


# ----- signals and wiring ---------------------------------------------------------------------
class SignalTable:
    """Look-up of instance variables by signal reference, with errors that suggest names."""

    def __init__(self, components: dict[str, ComponentSpec]) -> None:
        self.components = components
        self.variables = {name: {v.name: v for v in spec.variables}
                          for name, spec in components.items()}

    def lookup(self, ref: SignalRef, location: Location) -> Variable:
        """The variable a reference names; the element must exist for a vector."""
        if ref.instance not in self.variables:
            raise location.error(f"unknown instance '{ref.instance}'"
                                 f"{did_you_mean(ref.instance, self.variables)}")
        spec = self.components[ref.instance]
        var = _variable(self.variables[ref.instance], ref.variable, location, ref.instance,
                        spec.type_name)
        if ref.element is not None and ref.element > var.size:
            raise location.error(f"'{ref}': {ref.variable} has {var.size or 'no'} elements")
        return var

    def scalar(self, name: str, location: Location) -> Variable:
        """A value read by an expression: an input, output or numeric parameter (one element)."""
        try:
            ref = parse_signal(name)
        except ValueError as error:
            raise location.error(f"{error}; expressions read signals and 'time'") from None
        var = self.lookup(ref, location)
        if var.causality == PARAMETER and var.kind not in (float, int):
            raise location.error(f"'{name}' is not a numeric parameter")
        if var.causality != PARAMETER and not var.in_arrays:
            raise location.error(f"'{name}' is a String {var.causality}; expressions read numbers")
        if var.size and ref.element is None:
            raise location.error(f"'{name}' is a vector of {var.size}; name an element, "
                                 f"like {name}[1]")
        return var

    def signal_names(self, causalities: Iterable[str] = (OUTPUT, INPUT)) -> list[tuple[str, list[str]]]:
        """(port name, its scalar names) for every input/output, in declaration order."""
        names = []
        for instance, spec in self.components.items():
            for var in spec.variables:
                if var.causality in causalities and var.in_arrays:
                    scalars = [f"{instance}.{n}" for n in variable_names(var)]
                    names.append((f"{instance}.{var.name}", scalars))
        return names


def _connection(source: SignalRef, target: SignalRef, location: Location,
                table: SignalTable) -> ConnectionSpec:
    src = table.lookup(source, location.child(0))
    dst = table.lookup(target, location.child(1))
    if src.causality != OUTPUT:
        raise location.child(0).error(f"'{source}' is {_article(src.causality)}; a connection "
                                      "goes from an output to an input")
    if dst.causality == OUTPUT:
        raise location.child(1).error(f"output wired to output: '{target}' is an output; "
                                      "a connection goes from an output to an input")
    if dst.causality != INPUT:
        raise location.child(1).error(f"'{target}' is a parameter; connections feed inputs")
    for end, ref, var in ((0, source, src), (1, target, dst)):
        if not var.in_arrays:
            raise location.child(end).error(
                f"'{ref}' is a String {var.causality}: a connection carries numbers; set a String "
                "input under the component's inputs or in a phase's set")
    widths = [1 if ref.element else var.width for ref, var in ((source, src), (target, dst))]
    if widths[0] != widths[1]:
        raise location.error(f"size mismatch: '{source}' has {widths[0]} elements, "
                             f"'{target}' has {widths[1]}")
    if not units.same_unit(src.unit, dst.unit):
        raise location.error(f"unit mismatch: '{source}' is in {src.unit}, "
                             f"'{target}' in {dst.unit}")
    return ConnectionSpec(source, target, location)


def _check_one_writer(connections: tuple[ConnectionSpec, ...], table: SignalTable) -> None:
    writer: dict[tuple[str, str, int], ConnectionSpec] = {}
    for connection in connections:
        target = connection.target
        var = table.variables[target.instance][target.variable]
        elements = [target.element] if target.element else range(1, var.width + 1)
        for element in elements:
            key = (target.instance, target.variable, element)
            if key in writer:
                first = writer[key].location
                raise connection.location.error(
                    f"input wired twice: '{target}' is already fed from "
                    f"'{writer[key].source}' ({first.file}:{first.line})")
            writer[key] = connection


# ----- phases, record, metrics -------------------------------------------------------------
def _phase(phase: dict, document: LocatedDocument, index: int, table: SignalTable,
           fed: set[tuple[str, str]]) -> PhaseSpec:
    at = lambda *keys: document.at("phases", index, *keys)  # noqa: E731
    assignments = []
    for name, value in (phase.get("set") or {}).items():
        assignments.append((_assignment(name, value, at("set", name), table, fed)))
    until = None
    if "until" in phase:
        until = _expression(phase["until"], at("until"), table)
    return PhaseSpec(name=phase["name"], assignments=tuple(assignments),
                     duration=phase.get("duration"), until=until,
                     timeout=phase.get("timeout"), location=at())


def _assignment(name: str, value: Any, location: Location, table: SignalTable,
                fed: set[tuple[str, str]]) -> tuple[SignalRef, Any, Location]:
    ref = parse_signal(name)
    var = table.lookup(ref, location)
    if var.causality == OUTPUT:
        raise location.error(f"'{name}' is an output; a phase sets inputs and tunable parameters")
    if var.causality == PARAMETER and (not var.tunable or ref.element):
        raise location.error(f"parameter '{name}' is not tunable during a run; "
                             "set it under the component's params")
    if var.causality == INPUT and (ref.instance, ref.variable) in fed:
        raise location.error(f"input '{name}' is connected; a phase sets only unconnected inputs")
    value = card_references(value, location)
    try:
        coerced = (_input_value(var, value, ref.element) if var.causality == INPUT
                   else coerce_parameter(var, value))
    except ValueError as error:
        raise location.error(str(error)) from None
    return ref, coerced, location


def _expression(text: Any, location: Location, table: SignalTable) -> expressions.Expression:
    try:
        expression = expressions.parse(text)
    except expressions.ExpressionError as error:
        raise location.error(str(error)) from None
    for name in expression.signals:
        if name not in expressions.CLOCKS:
            table.scalar(name, location)
    return expression


def _record(draft: Draft, table: SignalTable, step: float) -> tuple[tuple[str, ...], int]:
    if draft.record is None:
        ports = table.signal_names((OUTPUT,))
        return tuple(s for _, scalars in ports for s in scalars), 1
    record, document = draft.record
    chosen: list[str] = []
    ports = table.signal_names()
    for index, pattern in enumerate(record.get("signals", ["*"])):
        matched = [s for port, scalars in ports for s in scalars if _matches(pattern, port, s)]
        if not matched:
            raise document.at("record", "signals", index).error(
                f"'{pattern}' matches no input or output")
        chosen.extend(matched)
    every = record.get("every", step)
    if every / step > limits.MAX_STEPS:
        raise document.at("record", "every").error(
            f"expected at most {limits.MAX_STEPS} steps of {step:g} s, got {every:g} s")
    steps = round(every / step)
    if steps < 1 or abs(steps * step - every) > 1e-9 * every:
        raise document.at("record", "every").error(
            f"expected a whole multiple of the step {step}, got {every}")
    return tuple(dict.fromkeys(chosen)), steps


def _matches(pattern: str, port: str, scalar: str) -> bool:
    """A record pattern names a scalar exactly (``x.v[2]``), or globs ports and scalars."""
    if pattern in (port, scalar):
        return True
    return "[" not in pattern and (fnmatch.fnmatchcase(port, pattern)
                                   or fnmatch.fnmatchcase(scalar, pattern))


def _metric(name: str, spec: dict, document: LocatedDocument, table: SignalTable,
            phases: tuple[PhaseSpec, ...]) -> MetricSpec:
    at = lambda *keys: document.at("metrics", name, *keys)  # noqa: E731
    kind = next(k for k in spec if k in METRIC_KINDS)
    expression = _expression(spec[kind], at(kind), table)
    when = _expression(spec["when"], at("when"), table) if "when" in spec else None
    unit, factor = spec.get("unit", ""), 1.0
    if unit:
        try:
            si_unit, factor = units.conversion(unit)
        except KeyError as error:
            raise at("unit").error(error.args[0]) from None
        measured = "s" if kind == "time_until" else _bare_unit(expression, table, at(kind))
        if measured is not None and not units.same_unit(measured, si_unit):
            raise at("unit").error(f"cannot report {measured or '1'} in {unit} "
                                   f"(expected a value in {si_unit})")
    phase = spec.get("phase")
    if phase is not None and phase not in {p.name for p in phases}:
        raise at("phase").error(f"unknown phase '{phase}'"
                                f"{did_you_mean(phase, [p.name for p in phases])}")
    average = spec.get("average")
    if average is not None and kind == "time_until":
        raise at("average").error("time_until takes no average (it looks for a condition)")
    return MetricSpec(name, kind, expression, unit, factor, phase, at(), when, average,
                      metric_reference(spec, at))


def _bare_unit(expression: expressions.Expression, table: SignalTable,
               location: Location) -> str | None:
    """The unit of an expression that is a single signal (None for anything else)."""
    if len(expression.signals) == 1 and expression.text.strip() == expression.signals[0]:
        name = expression.signals[0]
        return "s" if name in expressions.CLOCKS else table.scalar(name, location).unit
    return None


# ----- card references -----------------------------------------------------------------------
def card_references(value: Any, location: Location) -> Any:
    """``value`` with each ``{card: NAME}`` (whole, or an element of a list) replaced by the
    robot card's value NAME; ScenarioError at ``location`` for an unknown name."""
    if isinstance(value, list):
        return [card_references(v, location.child(i)) for i, v in enumerate(value)]
    if not isinstance(value, dict) or "card" not in value:
        return value
    name = value["card"]
    if len(value) != 1 or not isinstance(name, str):
        raise location.error("a card reference is {card: NAME}, NAME a robot card value")
    values = robot.values()
    if name not in values:
        raise location.error(f"unknown card value '{name}'{did_you_mean(name.upper(), values)}; "
                             "the robot card (components/card/) lists them")
    return plain(values[name])


# ----- helpers -----------------------------------------------------------------------------
def _article(causality: str) -> str:
    return {"input": "an input", "output": "an output", "parameter": "a parameter"}[causality]


def _check_unique(names: list[str], locations: list[Location], what: str) -> None:
    seen: set[str] = set()
    for name, location in zip(names, locations):
        if name in seen:
            raise location.error(f"duplicate {what} name '{name}'")
        seen.add(name)
