"""The phases of a run, and the signal reads their conditions use: a phase applies its
assignments when it starts and ends after its duration or when its condition holds; a timeout
fails the run (docs/design.md, Master)."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

from components.base import PARAMETER
from components.documents.errors import RunError
from runner.expressions import PHASE_TIME, TIME
from runner.master import System
from runner.specs import PhaseSpec


_ANY = 1 << 62  # steps: as many as the run has


@dataclass
class PhaseRecord:
    """How a phase went: start and end times, whether it met its end, and how it ended."""

    name: str
    start: float | None = None
    end: float | None = None
    ok: bool = False
    reason: str = "not reached"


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
        self.system.set_input(ref, value)

    def quiet_steps(self, t: float, h: float) -> int:
        """How many steps of h from t surely end no phase: none while a phase waits for its
        condition (it is read after every step), a step short of its duration's end otherwise
        (every step when no phase runs)."""
        if self.finished:
            return _ANY
        phase, record = self.phases[self.current], self.records[self.current]
        if self.conditions[self.current] is not None:
            return 0
        left = record.start + phase.duration - self.tolerance - t
        return max(int(left / h) - 1, 0)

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

    def cut(self, t: float, reason: str) -> str | None:
        """Mark the running phase as cut short at t (by the stop time, by a signal); its name."""
        if self.finished or self.records[self.current].reason != "running":
            return None
        record = self.records[self.current]
        record.end, record.reason = t, reason
        return record.name
