"""Semantic checks of what names signals in a scenario: the wiring (output to input, one
writer per input, sizes, units), the phases' settings and conditions, the record and the
metrics. Each problem is a ScenarioError at the place it was written.
"""
from __future__ import annotations

import fnmatch
from typing import Any, Iterable

from components.base import INPUT, OUTPUT, PARAMETER, Variable, coerce_parameter, variable_names
from components.documents.errors import Location, did_you_mean
from components.documents.yamlfile import LocatedDocument
from runner import expressions, limits, units
from runner.checks import metric_reference
from runner.draft import Draft
from runner.schema import METRIC_KINDS
from runner.signals import SignalRef, parse_signal
from runner.specs import ComponentSpec, ConnectionSpec, MetricSpec, PhaseSpec
from runner.values import article, card_references, declared_variable, input_value

GLOB = frozenset("*?")  # a record pattern with one of these globs; one without names a signal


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
        var = declared_variable(self.variables[ref.instance], ref.variable, location, ref.instance,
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


def connection_spec(source: SignalRef, target: SignalRef, location: Location,
                table: SignalTable) -> ConnectionSpec:
    src = table.lookup(source, location.child(0))
    dst = table.lookup(target, location.child(1))
    if src.causality != OUTPUT:
        raise location.child(0).error(f"'{source}' is {article(src.causality)}; a connection "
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


def check_one_writer(connections: tuple[ConnectionSpec, ...], table: SignalTable) -> None:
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


def phase_spec(phase: dict, document: LocatedDocument, index: int, table: SignalTable,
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
        coerced = (input_value(var, value, ref.element) if var.causality == INPUT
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


def record_spec(draft: Draft, table: SignalTable, step: float) -> tuple[tuple[str, ...], int]:
    if draft.record is None:
        ports = table.signal_names((OUTPUT,))
        return tuple(s for _, scalars in ports for s in scalars), 1
    record, document = draft.record
    chosen: list[str] = []
    ports = table.signal_names()
    named = {scalar: [scalar] for _, scalars in ports for scalar in scalars}
    named.update((port, scalars) for port, scalars in ports)
    for index, pattern in enumerate(record.get("signals", ["*"])):
        matched = (named.get(pattern, []) if not GLOB.intersection(pattern) else
                   [s for port, scalars in ports for s in scalars if _matches(pattern, port, s)])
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
    """A record pattern names a scalar exactly (``x.v[2]``), or globs ports and scalars (a
    pattern without ``GLOB`` characters names one port or scalar, found by name)."""
    if pattern in (port, scalar):
        return True
    return "[" not in pattern and (fnmatch.fnmatchcase(port, pattern)
                                   or fnmatch.fnmatchcase(scalar, pattern))


def metric_spec(name: str, spec: dict, document: LocatedDocument, table: SignalTable,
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
