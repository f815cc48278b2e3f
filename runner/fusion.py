"""Fused macro steps: the components of a macro step that declare a compiled law
(``components.law``) stepped in one C loop, in the master's order.

For each communication step k of the period, the master's plan lists the due components in
Gauss-Seidel order. A run of consecutive plan entries whose components return a ``Law`` for
their step size becomes one ``Segment``: an array of C structs, one per component, each with
the component's gather (target and source store indices), guards, noise rows and the pointers
its compiled law takes (``ComponentStep.addresses``). ``fused_run`` (C, below) then does for
each what the Python loop does: gather the inputs, check the guards, write the step's start
time where the law reads it, take the noise row, call the law, copy the next state. The same compiled functions run on the same arrays in the same order, so the
numbers are those of the one-by-one run, bit for bit. A guard that fails (an input out of its
interval, or NaN) hands that one step back to Python: the component's ``do_step`` runs on the
gathered inputs and the loop goes on after it. Components without a law (FMUs, pure-Python
ones), algebraic loops and Jacobi's start-of-step gather stay the master's.

The C file is built once and cached like every compiled law (``components.codegen``).
"""
from __future__ import annotations

import ctypes
import functools
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from components.base import Component
from components.codegen import build_sources, find_compiler
from components.documents.errors import RunError
from components.law import Law

SOURCE = r"""
#include <limits.h>
#include <math.h>
#include <string.h>

typedef int (*law_function)(const double **, double **, long long *, double *, int);

typedef struct {
    law_function law;
    const double **arguments;
    double **results;
    long long *integer_work;
    double *real_work;
    double *state;
    const double *next_state;
    long long states;
    long long gathers;
    const long long *targets;
    const long long *sources;
    long long guards;
    const long long *guard_at;
    const double *guard_low;
    const double *guard_high;
    long long noise_width;
    double *noise;
    const double *noise_rows;
    long long *noise_row;
    double *time;
} fused_entry;

/* Step entries [first, count): returns count when all stepped; i when entry i's guard failed
   (its inputs gathered, it not stepped); -(i + 1) when entry i's law returned an error. */
long long fused_run(double *store, const fused_entry *entries, long long first,
                    long long count, double t) {
    for (long long i = first; i < count; ++i) {
        const fused_entry *e = entries + i;
        for (long long j = 0; j < e->gathers; ++j)
            store[e->targets[j]] = store[e->sources[j]];
        for (long long j = 0; j < e->guards; ++j) {
            double value = store[e->guard_at[j]];
            if (!(value >= e->guard_low[j] && value <= e->guard_high[j]))
                return i;
        }
        if (e->time)
            e->time[0] = t;
        if (e->noise_width) {
            memcpy(e->noise, e->noise_rows + e->noise_row[0] * e->noise_width,
                   (size_t) e->noise_width * sizeof(double));
            e->noise_row[0] += 1;
        }
        if (e->law(e->arguments, e->results, e->integer_work, e->real_work, 0))
            return -(i + 1);
        memcpy(e->state, e->next_state, (size_t) e->states * sizeof(double));
    }
    return count;
}

typedef struct {
    long long period;                 /* the plan's period in steps */
    const fused_entry *const *plans;  /* per k mod period: its one segment's entries */
    const long long *counts;          /* per k mod period: how many */
    double h;
    long long store_size;
    long long sampled;                /* metrics' samples: every step, times and values */
    const long long *sample_at;
    double *sample_times;
    double *sample_values;
    long long recorded;               /* the rows: every record_every steps, time then values */
    const long long *record_at;
    long long record_every;
    double *rows;
    long long *row;
} fused_program;

/* Steps k = first .. last - 1 (from t = k h), each followed by its samples as the runner's
   loop takes them. Returns the steps completed. It stops early after a step whose store holds
   a non-finite value (that step sampled), or inside step k when an entry's guard failed or its
   law returned an error: *stopped is then fused_run's answer for that step, else -1 - count. */
long long fused_steps(double *store, const fused_program *p, long long first, long long last,
                      long long *stopped) {
    *stopped = LLONG_MIN;
    for (long long k = first; k < last; ++k) {
        long long phase = k % p->period, count = p->counts[phase];
        long long done = fused_run(store, p->plans[phase], 0, count, (double) k * p->h);
        if (done != count) {
            *stopped = done;
            return k - first;
        }
        double t = (double) (k + 1) * p->h;
        if (p->sampled >= 0) {
            p->sample_times[k + 1] = t;
            double *values = p->sample_values + (k + 1) * p->sampled;
            for (long long j = 0; j < p->sampled; ++j)
                values[j] = store[p->sample_at[j]];
        }
        if ((k + 1) % p->record_every == 0) {
            double *row = p->rows + p->row[0] * (p->recorded + 1);
            row[0] = t;
            for (long long j = 0; j < p->recorded; ++j)
                row[j + 1] = store[p->record_at[j]];
            p->row[0] += 1;
        }
        double sum = 0.0;
        for (long long j = 0; j < p->store_size; ++j)
            sum += store[j];
        if (!isfinite(sum))
            return k + 1 - first;
    }
    return last - first;
}
"""

_P = ctypes.c_void_p
_I = ctypes.c_longlong


class FusedEntry(ctypes.Structure):
    """One component's step in the C loop (the struct ``fused_entry`` above)."""

    _fields_ = [("law", _P), ("arguments", _P), ("results", _P), ("integer_work", _P),
                ("real_work", _P), ("state", _P), ("next_state", _P), ("states", _I),
                ("gathers", _I), ("targets", _P), ("sources", _P),
                ("guards", _I), ("guard_at", _P), ("guard_low", _P), ("guard_high", _P),
                ("noise_width", _I), ("noise", _P), ("noise_rows", _P), ("noise_row", _P),
                ("time", _P)]


class FusedProgram(ctypes.Structure):
    """Whole macro steps and their samples in C (the struct ``fused_program`` above)."""

    _fields_ = [("period", _I), ("plans", _P), ("counts", _P), ("h", ctypes.c_double),
                ("store_size", _I), ("sampled", _I), ("sample_at", _P), ("sample_times", _P),
                ("sample_values", _P), ("recorded", _I), ("record_at", _P),
                ("record_every", _I), ("rows", _P), ("row", _P)]


@functools.lru_cache(maxsize=None)
def _library(compiler: str) -> Any:
    """The loaded C loops (built and cached on first use)."""
    library = ctypes.CDLL(str(build_sources("fused_run", {"fused_run.c": SOURCE}, compiler)))
    library.fused_run.restype = _I
    library.fused_run.argtypes = [_P, _P, _I, _I, ctypes.c_double]
    library.fused_steps.restype = _I
    library.fused_steps.argtypes = [_P, _P, _I, _I, _P]
    return library


def available() -> bool:
    """True when the C loop can be built (a compiler is installed)."""
    return find_compiler() is not None


@dataclass
class Member:
    """A plan entry that may be fused: the component, where its inputs come from, its step."""

    component: Component
    targets: np.ndarray
    sources: np.ndarray
    size: float


def _indices(values: Sequence[int]) -> np.ndarray:
    return np.ascontiguousarray(values, dtype=np.int64)


class Segment:
    """Consecutive fused components of one macro step, stepped by one ``fused_run`` call."""

    def __init__(self, store: np.ndarray, members: list[tuple[Member, Law]]) -> None:
        self.store = store
        self.members = members
        self.entries = (FusedEntry * len(members))()
        self._kept: list[np.ndarray] = []  # the index arrays the structs point into
        for entry, (member, law) in zip(self.entries, members):
            self._fill(entry, member, law)
        self.noise = [law.noise for _, law in members if law.noise is not None]  # its rows
        self._run = _library(find_compiler()).fused_run
        self._pointers = (store.ctypes.data, ctypes.addressof(self.entries))

    def _keep(self, array: np.ndarray) -> int:
        self._kept.append(array)
        return array.ctypes.data

    def _fill(self, entry: FusedEntry, member: Member, law: Law) -> None:
        component = member.component
        inputs = component.inputs if law.inputs is None else law.inputs
        (entry.law, entry.arguments, entry.results, entry.integer_work, entry.real_work,
         entry.state, entry.next_state, entry.states) = law.step.addresses(inputs,
                                                                           component.outputs)
        entry.gathers = member.targets.size
        entry.targets, entry.sources = (self._keep(_indices(a))
                                        for a in (member.targets, member.sources))
        first_input = (component.inputs.ctypes.data - self.store.ctypes.data) // 8
        entry.guards = len(law.guards)
        entry.guard_at = self._keep(_indices([first_input + g.index for g in law.guards]))
        entry.guard_low, entry.guard_high = (
            self._keep(np.array([getattr(g, side) for g in law.guards], dtype=float))
            for side in ("low", "high"))
        if law.noise is not None:
            entry.noise_width = law.noise.width
            entry.noise = law.noise.current.ctypes.data
            entry.noise_rows = law.noise.values.ctypes.data
            entry.noise_row = law.noise.row.ctypes.data
        if law.time is not None:
            entry.time = law.time.ctypes.data

    def step(self, t: float, stopped: int | None = None) -> None:
        """Step every member from t over its own step size, in order; a member whose guard
        fails is stepped by its own do_step. ``stopped``: what ``fused_run`` answered inside
        ``fused_steps`` (the member whose guard failed, its inputs gathered, or the law that
        failed), to go on from there; None: from the first member."""
        store, entries = self._pointers
        count = len(self.members)
        at = self._run(store, entries, 0, count, t) if stopped is None else stopped
        while at != count:
            if at < 0:
                component = self.members[-at - 1][0].component
                raise RunError(f"component '{component.name}': its compiled law returned an "
                               "error")
            member = self.members[at][0]
            member.component.do_step(t, member.size)
            at = self._run(store, entries, at + 1, count, t)


def fused_plan(store: np.ndarray, entries: list[tuple], gather: bool) -> list[tuple]:
    """A macro step's plan with each run of lawful ``("one", ...)`` entries replaced by one
    ``("fused", Segment)`` entry; ``gather``: each gathers its inputs (Gauss-Seidel)."""
    planned: list[tuple] = []
    run: list[tuple[Member, Law]] = []
    for entry in entries:
        law = _law(entry)
        if law is not None:
            slot = entry[1]
            wiring = (slot.targets, slot.sources) if gather else (_NONE, _NONE)
            run.append((Member(slot.component, *wiring, entry[3]), law))
            continue
        if run:
            planned.append(("fused", Segment(store, run)))
            run = []
        planned.append(entry)
    if run:
        planned.append(("fused", Segment(store, run)))
    return planned


_NONE = np.zeros(0, dtype=np.intp)


def _law(entry: tuple) -> Law | None:
    if entry[0] != "one":
        return None
    law = entry[1].component.step_law(entry[3])
    return law if law is not None and law.step.compiled else None


@dataclass
class StepSamples:
    """What the runner takes after each step, where the C loop writes it: the metrics' signals
    every step (``sample_at`` store indices; their times and values at row k + 1; None: no
    metrics) and the recorded signals every ``record_every`` steps (time then ``record_at``, at
    row ``row[0]``, which it advances)."""

    sample_at: np.ndarray | None
    times: np.ndarray
    values: np.ndarray
    record_at: np.ndarray
    record_every: int
    rows: np.ndarray
    row: np.ndarray


def wholly_fused(stepped: list[list[tuple]]) -> bool:
    """True when each macro step of the period is one fused segment (or nothing): whole steps
    can then run in C, samples and all."""
    return all(not entries or (len(entries) == 1 and entries[0][0] == "fused")
               for entries in stepped)


class WholeSteps:
    """Whole macro steps of a wholly fused plan and their samples, in one ``fused_steps`` call."""

    def __init__(self, store: np.ndarray, stepped: list[list[tuple]], h: float,
                 samples: StepSamples) -> None:
        self.samples = samples
        self.segments = [entries[0][1] if entries else None for entries in stepped]
        self._plans = (_P * len(stepped))(*(ctypes.addressof(s.entries) if s else None
                                            for s in self.segments))
        self._counts = _indices([len(s.members) if s else 0 for s in self.segments])
        self._kept = [_indices(samples.sample_at if samples.sample_at is not None else []),
                      _indices(samples.record_at)]
        program = FusedProgram(len(stepped), ctypes.addressof(self._plans),
                               self._counts.ctypes.data, h, store.size)
        program.sampled = -1 if samples.sample_at is None else samples.sample_at.size
        program.sample_at, program.record_at = (a.ctypes.data for a in self._kept)
        program.sample_times, program.sample_values = (samples.times.ctypes.data,
                                                       samples.values.ctypes.data)
        program.recorded, program.record_every = samples.record_at.size, samples.record_every
        program.rows, program.row = samples.rows.ctypes.data, samples.row.ctypes.data
        self._program = program
        self._stopped = np.zeros(1, dtype=np.int64)
        self._pointers = (store.ctypes.data, ctypes.addressof(program), self._stopped.ctypes.data)
        self._steps = _library(find_compiler()).fused_steps

    def run(self, first: int, last: int) -> tuple[int, int | None]:
        """Steps first .. last - 1; (steps completed, None), or with what ``fused_run`` answered
        inside the next step when a guard or a law stopped it there (``Segment.step`` goes on)."""
        store, program, stopped = self._pointers
        done = self._steps(store, program, first, last, stopped)
        answer = int(self._stopped[0])
        return done, (None if answer == _NOT_STOPPED else answer)


_NOT_STOPPED = -(1 << 63)  # LLONG_MIN: fused_steps stopped at no entry
