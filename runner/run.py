"""One run of a scenario: set up, initialise, step through the phases, record, terminate."""
from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from components.base import Component, PARAMETER
from components.documents.errors import RunError
from components.registry import component_types
from runner.checks import MetricCheck, check_metrics
from runner.expressions import CLOCKS, PHASE_TIME, TIME
from runner.fmu import FmuComponent
from runner.master import MasterOptions, Simulation, System
from runner.metrics import evaluate_metrics
from runner.progress import Progress
from runner.specs import ComponentSpec, PhaseSpec, Scenario


@dataclass
class PhaseRecord:
    """How a phase went: start and end times, whether it met its end, and how it ended."""

    name: str
    start: float | None = None
    end: float | None = None
    ok: bool = False
    reason: str = "not reached"


@dataclass
class RunResult:
    """Everything a run produced; plain data, so it pickles (sweeps ship it back).

    ``ok``: the run went through every phase to its end without failing; ``checks``: the
    metrics that have a reference, read against it (``checks_ok``: no bound broken)."""

    scenario: str
    stop_time: float
    wall_time_s: float
    ok: bool
    error: str | None
    phases: list[PhaseRecord]
    record_names: list[str]
    record: np.ndarray
    metrics: dict[str, float | None] = field(default_factory=dict)
    seed: int = 0
    algorithm: str = "gauss-seidel"
    stepping_time_s: float = 0.0
    checks: tuple[MetricCheck, ...] = ()
    units: dict[str, str] = field(default_factory=dict)  # results.csv column -> SI unit

    @property
    def checks_ok(self) -> bool:
        """True when every bounded metric was measured and kept its bound (or none has one)."""
        return not any(check.failed for check in self.checks)

    @property
    def setup_time_s(self) -> float:
        """Wall time outside the stepping loop: instantiation, setup, initialisation, the end."""
        return self.wall_time_s - self.stepping_time_s

    @property
    def realtime_factor(self) -> float:
        """Simulated seconds per wall-clock second of the stepping loop (setup excluded)."""
        return self.stop_time / self.stepping_time_s if self.stepping_time_s > 0 else math.inf


def instantiate(spec: ComponentSpec, seed: int) -> Component:
    """A component from its resolved spec (native type or FMU)."""
    if spec.fmu is not None:
        return FmuComponent(spec.name, dict(spec.params), seed, fmu=spec.fmu)
    return component_types()[spec.type_name](spec.name, dict(spec.params), seed)


def _make(make: Callable, spec: ComponentSpec, seed: int) -> Component:
    """Instantiate; a component refusing its parameters is bad input at its entry."""
    try:
        return make(spec, seed)
    except (ValueError, TypeError) as error:
        raise spec.location.error(f"{spec.type_name} refused its parameters: {error}") from None


def master_options(scenario: Scenario) -> MasterOptions:
    """The scenario's communication step, algorithm and loop settings."""
    return MasterOptions(scenario.step, scenario.algorithm, scenario.loops,
                         scenario.loop_tolerance, scenario.loop_iterations)


def build(scenario: Scenario, make: Callable = instantiate) -> System:
    """The System of a scenario (through the one builder); an algebraic loop is a
    ScenarioError at the connection that closes it."""
    specs = scenario.components.values()
    system = System([_make(make, spec, scenario.seed) for spec in specs],
                    [(c.source, c.target) for c in scenario.connections],
                    {spec.name: spec.every for spec in specs},
                    {spec.name: spec.feedthrough for spec in specs if spec.feedthrough})
    if scenario.loops == "error" and system.loops():
        loop = system.loops()[0]
        inside = [c for c in scenario.connections
                  if f"{c.source.instance}.{c.source.variable}" in loop
                  and f"{c.target.instance}.{c.target.variable}" in loop]
        raise inside[0].location.error(
            f"algebraic loop {' -> '.join(loop)}: break it with a component without direct "
            "feedthrough, or set 'loops: iterate'")
    return system


class Signals:
    """Reads of the store by signal name, for conditions and recording."""

    def __init__(self, system: System, clock: list[float]) -> None:
        self.system = system
        self.clock = clock
        self.phase_start = [0.0]  # set by the PhaseClock as each phase begins

    def reader(self, name: str) -> Callable[[], Any]:
        """A zero-argument reader of one signal (``time`` included)."""
        if name == TIME:
            return lambda: self.clock[0]
        if name == PHASE_TIME:
            return lambda: self.clock[0] - self.phase_start[0]
        if name not in self.system.index:
            return self.system.parameter_reader(name)
        store, index = self.system.store, self.system.index[name]
        return lambda: store[index]


class PhaseClock:
    """Walks through the phases: applies their assignments, watches their ends."""

    def __init__(self, phases: tuple[PhaseSpec, ...], system: System, signals: Signals,
                 step: float) -> None:
        self.phases = phases
        self.system = system
        self.records = [PhaseRecord(p.name) for p in phases]
        self.conditions = [p.until.compile(signals.reader) if p.until else None for p in phases]
        self.phase_start = signals.phase_start
        self.current = -1
        self.tolerance = step * 1e-6

    @property
    def finished(self) -> bool:
        """True when the last phase has ended."""
        return self.current >= len(self.phases)

    def start_next(self, t: float) -> None:
        """Begin the next phase at t and apply its assignments."""
        self.current += 1
        if self.finished:
            return
        record = self.records[self.current]
        record.start, record.reason = t, "running"
        self.phase_start[0] = t
        for ref, value, _ in self.phases[self.current].assignments:
            self._assign(ref, value)

    def _assign(self, ref: Any, value: Any) -> None:
        component = self.system.components[self.system.names.index(ref.instance)]
        if component.variable(ref.variable).causality == PARAMETER:
            component.set_parameter(ref.variable, value)
            return
        width = component.variable(ref.variable).width
        indices = self.system.scalar_indices(str(ref), width)
        self.system.store[indices] = value

    def update(self, t: float) -> None:
        """End the current phase if its end is met at t (and start the next); a timeout fails."""
        while not self.finished:
            phase, record = self.phases[self.current], self.records[self.current]
            elapsed = t - record.start
            condition = self.conditions[self.current]
            if condition is None and elapsed >= phase.duration - self.tolerance:
                self._end(t, "duration")
            elif condition is not None and bool(condition()):
                self._end(t, "condition")
            elif condition is not None and elapsed >= phase.timeout - self.tolerance:
                record.end, record.reason = t, "timeout"
                raise RunError(f"phase '{phase.name}' timed out after {phase.timeout:g} s "
                               f"waiting for: {phase.until.text}")
            else:
                return

    def _end(self, t: float, reason: str) -> None:
        record = self.records[self.current]
        record.end, record.ok, record.reason = t, True, reason
        self.start_next(t)

    def stopped(self, t: float) -> None:
        """Mark the running phase as cut short by the stop time."""
        if not self.finished and self.records[self.current].reason == "running":
            record = self.records[self.current]
            record.end, record.reason = t, "stop time reached"


def simulate(scenario: Scenario, progress: bool = True,
             make: Callable = instantiate) -> RunResult:
    """Run a scenario to its end; failures end the run and are reported in the result."""
    started = time.perf_counter()
    system = build(scenario, make)
    run = _Run(scenario, system)
    error = None
    try:
        with np.errstate(all="ignore"):  # non-finite values are reported by name instead
            run.execute(Progress(scenario.stop, enabled=progress and sys.stdout.isatty()))
    except RunError as failure:
        error = str(failure)
    except Exception as failure:  # a component failed: name it, or the NaN it was handed
        error = run.failure(failure)
    finally:
        run.terminate()
    wall = time.perf_counter() - started
    ok = error is None and all(r.ok for r in run.clock.records)
    if error is None and not ok:
        cut = next((r.name for r in run.clock.records if r.reason == "stop time reached"), None)
        error = (f"stop time {scenario.stop:g} s (from {scenario.stop_source}) reached"
                 + (f" in phase '{cut}'" if cut else "") + " before every phase met its end")
    metrics = evaluate_metrics(scenario, run.samples, run.clock.records, run.t)
    return RunResult(scenario.name, run.t, wall, ok, error, run.clock.records,
                     run.record_names, run.recorded(), metrics, scenario.seed,
                     scenario.algorithm, run.stepping_time,
                     check_metrics(scenario.metrics, metrics),
                     scenario.units(run.record_names))


class _Run:
    def __init__(self, scenario: Scenario, system: System) -> None:
        self.scenario = scenario
        self.system = system
        self.time = [0.0]
        self.t = 0.0
        self.clock = PhaseClock(scenario.phases, system, Signals(system, self.time),
                                scenario.step)
        self.steps = int(round(scenario.stop / scenario.step))
        self.record_names = list(scenario.record_signals)
        self.record_index = np.array([system.index[n] for n in self.record_names], dtype=np.intp)
        self.rows = np.full((self.steps // scenario.record_every + 1, 1 + self.record_index.size),
                            np.nan)
        self.row = 0
        self.samples = _MetricSamples(scenario, system, self.steps)
        self.simulation = Simulation(system, master_options(scenario))
        self.stepping_time = 0.0
        self.stepping = False  # True once the loop steps: outputs then describe t + h

    def execute(self, progress: "Progress") -> None:
        self.simulation.setup(0.0, {f"{spec.name}.{name}": value
                                    for spec in self.scenario.components.values()
                                    for name, value in spec.inputs.items()})
        self.clock.start_next(0.0)
        self.simulation.initialize()
        self._sample(0)
        every, h = self.scenario.record_every, self.scenario.step
        loop_started = time.perf_counter()
        self.stepping = True
        try:
            self._loop(progress, every, h)
        finally:
            self.stepping_time = time.perf_counter() - loop_started
        progress.close()

    def _loop(self, progress: "Progress", every: int, h: float) -> None:
        step = self.simulation.step
        for k in range(self.steps):
            step(k, k * h)
            self.t = self.time[0] = (k + 1) * h
            self._sample(k + 1, record=(k + 1) % every == 0)
            self.clock.update(self.t)
            if self.clock.phases and self.clock.finished:
                break
            progress.update(self.t)
        else:
            self.clock.stopped(self.t)

    def _sample(self, k: int, record: bool = True) -> None:
        store = self.system.store
        self.samples.take(k, self.t)
        if record:
            self.rows[self.row, 0] = self.t
            self.rows[self.row, 1:] = store[self.record_index]
            self.row += 1
        if not math.isfinite(store.sum()):
            self._report_non_finite()

    def _report_non_finite(self) -> None:
        found = self.system.first_non_finite()
        if found is not None:
            raise RunError(f"{found} at t = {self.t:.6g} s")

    def failure(self, error: Exception) -> str:
        """What a component's exception says, led by the first non-finite output when there is
        one: a component handed a NaN may raise over it, and the NaN's maker is the cause."""
        raised = f"{_failing_component(error)}: {type(error).__name__}: {error}"
        found = self.system.first_non_finite()
        if found is None:
            return raised
        t = self.t + self.scenario.step if self.stepping else self.t
        return f"{found} at t = {t:.6g} s; then {raised}"

    def recorded(self) -> np.ndarray:
        return self.rows[:self.row]

    def terminate(self) -> None:
        self.simulation.terminate()


class _MetricSamples:
    """Every-step samples of the signals the metrics read."""

    def __init__(self, scenario: Scenario, system: System, steps: int) -> None:
        read = {s for m in scenario.metrics for e in m.expressions for s in e.signals} - set(CLOCKS)
        names = sorted(read & system.index.keys())
        self.parameters = {name: system.parameter_reader(name) for name in read - set(names)}
        self.names = names
        self.index = np.array([system.index[n] for n in names], dtype=np.intp)
        self.store = system.store
        self.values = np.full((steps + 1, len(names)), np.nan) if names or scenario.metrics \
            else np.zeros((0, 0))
        self.times = np.full(steps + 1 if scenario.metrics else 0, np.nan)
        self.count = 0

    def take(self, k: int, t: float) -> None:
        if self.times.size:
            self.times[k] = t
            self.values[k] = self.store[self.index]
            self.count = k + 1

    def column(self, name: str) -> np.ndarray:
        if name == TIME:
            return self.times[:self.count]
        if name in self.parameters:
            return np.full(self.count, float(self.parameters[name]()))
        return self.values[:self.count, self.names.index(name)]


def _failing_component(error: BaseException) -> str:
    """The component whose code raised, found from the traceback's frames."""
    tb, name = error.__traceback__, "the run"
    while tb is not None:
        owner = tb.tb_frame.f_locals.get("self")
        if isinstance(owner, Component):
            name = f"component '{owner.name}'"
        tb = tb.tb_next
    return name
