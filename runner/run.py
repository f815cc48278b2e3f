"""One run of a scenario: set up, initialise, step through the phases, record, terminate.

A run given a ``RowStream`` (runner.outputs) hands it the recorded rows as it goes, at least once
a second of wall time, so a run that is killed leaves the rows so far. A signal (runner.interrupts)
ends the run like a failure: the rows, metrics and phases so far are kept, and the result names
the signal and the time reached."""
from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from components.base import Component
from components.documents.errors import RunError
from runner.build import build, instantiate, master_options
from runner.checks import MetricCheck, check_metrics
from runner.expressions import CLOCKS, TIME
from runner.fusion import StepSamples
from runner.interrupts import Interrupted, polled, raise_pending
from runner.master import Simulation, System
from runner.metrics import evaluate_metrics
from runner.outputs import OutputError, RowStream
from runner.phases import PhaseClock, PhaseRecord, Signals
from runner.progress import Progress
from runner.specs import Scenario


@dataclass
class RunResult:
    """Everything a run produced; plain data, so it pickles (sweeps ship it back).

    ``ok``: the run went through every phase to its end without failing; ``checks``: the
    metrics that have a reference, read against it (``checks_ok``: no bound broken);
    ``interrupted``: the signal that ended the run ('SIGINT', 'SIGTERM'), if one did."""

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
    interrupted: str | None = None
    writing_time_s: float = 0.0  # streaming the rows (runner.outputs)

    @property
    def checks_ok(self) -> bool:
        """True when every bounded metric was measured and kept its bound (or none has one)."""
        return not any(check.failed for check in self.checks)

    @property
    def setup_time_s(self) -> float:
        """Wall time outside the stepping loop and the rows' writing: instantiation, setup,
        initialisation, the end."""
        return self.wall_time_s - self.stepping_time_s - self.writing_time_s

    @property
    def realtime_factor(self) -> float:
        """Simulated seconds per wall-clock second of the stepping loop (setup excluded)."""
        return self.stop_time / self.stepping_time_s if self.stepping_time_s > 0 else math.inf


WHOLE_STEPS = 256  # steps taken at once in C at most between two looks (signals, rows, progress)


def simulate(scenario: Scenario, progress: bool = True, make: Callable = instantiate,
             rows: RowStream | None = None) -> RunResult:
    """Run a scenario to its end; failures and signals end the run and are reported in the
    result. ``rows`` receives the recorded rows while the run goes; an OutputError of its
    files ends the run and propagates."""
    started = time.perf_counter()
    run = _Run(scenario, build(scenario, make), rows)
    error, interrupted = run.to_the_end(Progress(scenario.stop,
                                                 enabled=progress and sys.stdout.isatty()))
    run.flush()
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
                     scenario.units(run.record_names), interrupted, run.writing_time)


class _Run:
    def __init__(self, scenario: Scenario, system: System, stream: RowStream | None) -> None:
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
        self._row = np.zeros(1, dtype=np.int64)  # rows recorded (the fused C loop adds too)
        self.stream = stream
        self.flushed = 0  # rows handed to the stream
        self.samples = _MetricSamples(scenario, system, self.steps)
        self.step_samples = StepSamples(
            self.samples.index if self.samples.times.size else None, self.samples.times,
            self.samples.values, self.record_index, scenario.record_every, self.rows, self._row)
        self.simulation = Simulation(system, master_options(scenario))
        self.stepping_time = 0.0
        self.writing_time = 0.0  # in flush()
        self.stepping = False

    def to_the_end(self, progress: Progress) -> tuple[str | None, str | None]:
        """Execute, then terminate; (error, signal name): what ended the run early, if any."""
        try:
            with np.errstate(all="ignore"):  # non-finite values are reported by name instead
                self.execute(progress)
        except RunError as failure:
            return str(failure), None
        except Interrupted as signal_:
            return self.interruption(signal_.name), signal_.name
        except OutputError:
            raise  # the outputs failed, not the run: the caller reports it
        except Exception as failure:  # a component failed: name it, or the NaN it was handed
            return self.failure(failure), None
        finally:
            self.simulation.terminate()
        return None, None

    def execute(self, progress: Progress) -> None:
        if self.stream is not None:
            self.stream.open(self.record_names)
        self.simulation.setup(0.0, {f"{spec.name}.{name}": value
                                    for spec in self.scenario.components.values()
                                    for name, value in spec.inputs.items()})
        self.clock.start_next(0.0)
        self.simulation.initialize()
        self._sample(0)
        every, h = self.scenario.record_every, self.scenario.step
        loop_started, written, self.stepping = time.perf_counter(), self.writing_time, True
        try:
            with polled():  # a signal ends the run between two steps, all its books kept
                self._loop(progress, every, h)
        finally:  # the rows' writing is timed apart (writing_time_s)
            self.stepping_time = (time.perf_counter() - loop_started
                                  - (self.writing_time - written))
            progress.close()

    @property
    def row(self) -> int:
        """How many rows are recorded."""
        return int(self._row[0])

    def _loop(self, progress: Progress, every: int, h: float) -> None:
        """Step to the stop time or the last phase's end. Steps no phase can end in run at once
        in C with their samples when the whole plan is fused (``Simulation.whole_steps``),
        WHOLE_STEPS at most between two looks at signals, the rows' stream and the progress."""
        step, k = self.simulation.step, 0
        while k < self.steps:
            quiet = (min(self.clock.quiet_steps(k * h, h), self.steps - k, WHOLE_STEPS)
                     if self.simulation.wholly_fused else 0)
            done, next_stepped = (self.simulation.whole_steps(k, k + quiet, self.step_samples)
                                  if quiet > 1 else (0, False))
            if done:
                k = self._took_whole_steps(k + done, h, progress)
            if done and not next_stepped:
                continue
            if not next_stepped:
                step(k, k * h)
            self.t = self.time[0] = (k + 1) * h
            self._sample(k + 1, record=(k + 1) % every == 0)
            self.clock.update(self.t)
            if self.clock.phases and self.clock.finished:
                return
            progress.update(self.t)
            raise_pending()
            k += 1
        self.clock.cut(self.t, "stop time reached")

    def _took_whole_steps(self, k: int, h: float, progress: Progress) -> int:
        """The books after steps up to k taken in C (their samples written there): the time,
        a non-finite value, the rows' stream, the progress, a waiting signal. Returns k."""
        self.t = self.time[0] = k * h
        self.samples.count = k + 1 if self.samples.times.size else 0
        if not math.isfinite(self.system.store.sum()):
            self._report_non_finite()
        if self.stream is not None and self.stream.due():
            self.flush()
        progress.update(self.t)
        raise_pending()
        return k

    def _sample(self, k: int, record: bool = True) -> None:
        store = self.system.store
        self.samples.take(k, self.t)
        if record:
            self.rows[self.row, 0] = self.t
            self.rows[self.row, 1:] = store[self.record_index]
            self._row[0] += 1
            if self.stream is not None and self.stream.due():
                self.flush()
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

    def flush(self) -> None:
        """Hand the rows recorded since the last block to the stream, if any."""
        if self.stream is not None:
            started = time.perf_counter()
            block, self.flushed = self.rows[self.flushed:self.row], self.row
            self.stream.append(block)
            self.writing_time += time.perf_counter() - started

    def interruption(self, signal_name: str) -> str:
        """The error of a run ended by a signal; the running phase is marked cut by it."""
        if not self.stepping:
            return f"interrupted by {signal_name} during setup, before the first step"
        phase = self.clock.cut(self.t, f"interrupted by {signal_name}")
        return (f"interrupted by {signal_name} at t = {self.t:.6g} s"
                + (f" in phase '{phase}'" if phase else ""))

    def recorded(self) -> np.ndarray:
        return self.rows[:self.row]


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
