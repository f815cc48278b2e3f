"""Resolved scenario data: plain, picklable records the master builds a simulation from."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

from components.base import Variable
from components.documents.errors import Location
from runner.expressions import Expression
from runner.signals import SignalRef, parse_signal


@dataclass(frozen=True)
class ComponentSpec:
    """A resolved component: what to instantiate, with which values, at which rate."""

    name: str
    type_name: str
    fmu: str | None
    params: Mapping[str, Any]
    inputs: Mapping[str, Any]
    every: int
    feedthrough: Mapping[str, tuple[str, ...]] | None
    variables: tuple[Variable, ...]
    location: Location


@dataclass(frozen=True)
class ConnectionSpec:
    """A resolved connection from an output to an input."""

    source: SignalRef
    target: SignalRef
    location: Location


@dataclass(frozen=True)
class PhaseSpec:
    """A resolved phase: assignments at its start and its end (duration, or until+timeout)."""

    name: str
    assignments: tuple[tuple[SignalRef, Any, Location], ...]
    duration: float | None
    until: Expression | None
    timeout: float | None
    location: Location

    @property
    def longest(self) -> float:
        """The longest the phase can last."""
        return self.duration if self.duration is not None else self.timeout


@dataclass(frozen=True)
class MetricReference:
    """What a metric's value is read against, in the metric's report unit: the bound it must keep
    (``at_least``, ``at_most``, either or both), the prototype's figure and a note for the
    reader. Only the bound is checked; the prototype's figure and the note are printed beside
    the value."""

    at_least: float | None = None
    at_most: float | None = None
    prototype: float | None = None
    note: str = ""

    @property
    def bounded(self) -> bool:
        """True when the metric has a bound to keep."""
        return self.at_least is not None or self.at_most is not None

    @property
    def given(self) -> bool:
        """True when the scenario gave the metric any reference at all."""
        return self.bounded or self.prototype is not None or bool(self.note)


@dataclass(frozen=True)
class MetricSpec:
    """A resolved metric: kind, expression, report unit and factor, optional phase and filter
    (``when``: only the samples at which that condition holds count) and ``average``: the
    trailing mean over that many seconds reduced instead of the raw values; ``reference``: its
    bound, the prototype's figure and a note."""

    name: str
    kind: str
    expression: Expression
    unit: str
    factor: float
    phase: str | None
    location: Location
    when: Expression | None = None
    average: float | None = None
    reference: MetricReference = MetricReference()

    @property
    def expressions(self) -> tuple[Expression, ...]:
        """Every expression the metric reads."""
        return (self.expression,) if self.when is None else (self.expression, self.when)


@dataclass(frozen=True)
class Scenario:
    """A validated scenario, ready for the master."""

    name: str
    description: str
    file: str
    step: float
    stop: float
    seed: int
    algorithm: str
    loops: str
    loop_tolerance: float
    loop_iterations: int
    fuse: bool  # the master fuses the compiled laws into one C loop per macro step
    components: Mapping[str, ComponentSpec]
    connections: tuple[ConnectionSpec, ...]
    phases: tuple[PhaseSpec, ...]
    record_signals: tuple[str, ...]
    record_every: int
    metrics: tuple[MetricSpec, ...]
    stop_source: str = ""  # where the stop time came from (file:line, or the phases' sum)
    warnings: tuple[str, ...] = ()  # what check and run print before they go on

    def units(self, signals: tuple[str, ...] | list[str]) -> dict[str, str]:
        """The SI unit of each signal (``inst.var`` or ``inst.var[k]``; '' for an FMU's
        variable that declares none), ``time`` first: what labels a results.csv column."""
        units = {"time": "s"}
        for signal in signals:
            ref = parse_signal(signal)
            declared = {v.name: v for v in self.components[ref.instance].variables}
            units[signal] = declared[ref.variable].unit
        return units
