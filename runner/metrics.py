"""Metrics of a run, computed from every-step samples, over the run or one phase.

Kinds: rmse, max_abs, mean, min, max, final (the last value in the window), change (the last
value less the first: what a segment used of a charge, say) and time_until (the first time,
from the window's start, at which a condition holds; null when it never does).
A metric may add ``when: condition``: only the samples at which the condition holds count; and
``average: T``: each sample's value is replaced by the mean of the expression over the trailing
T seconds (samples in (t - T, t]), and only samples with a whole trailing window in the run
count (a speed sweep's top speed is the ``max`` of a 2 s mean, not of the vibration's peaks).
Values are converted to the report unit; a metric whose window was never reached, or with no
sample left, is null.
"""
from __future__ import annotations

from typing import Any, Protocol

import numpy as np

from runner.expressions import PHASE_TIME, TIME
from runner.specs import MetricSpec, Scenario


class Samples(Protocol):
    """Every-step samples by signal name (``time`` included)."""

    def column(self, name: str) -> np.ndarray: ...


_REDUCE = {
    "rmse": lambda v: np.sqrt(np.mean(np.square(v))),
    "max_abs": lambda v: np.max(np.abs(v)),
    "mean": np.mean,
    "min": np.min,
    "max": np.max,
    "final": lambda v: v[-1],
    "change": lambda v: v[-1] - v[0],
}


def evaluate_metrics(scenario: Scenario, samples: Samples, phases: list[Any],
                     end: float) -> dict[str, float | None]:
    """Every metric of the scenario, by name."""
    windows = {p.name: (p.start, p.end) for p in phases}
    samples = _PhaseTimes(samples, [p.start for p in phases if p.start is not None])
    return {m.name: metric_value(m, samples, windows.get(m.phase, (0.0, end))
                                 if m.phase else (0.0, end)) for m in scenario.metrics}


class _PhaseTimes:
    """Samples plus the ``phase_time`` column: each sample's time since its phase began (a
    sample at a phase boundary belongs to the phase that begins there)."""

    def __init__(self, samples: Samples, starts: list[float]) -> None:
        self.samples, self.starts = samples, np.asarray(starts or [0.0], dtype=float)

    def column(self, name: str) -> np.ndarray:
        if name != PHASE_TIME:
            return self.samples.column(name)
        times = self.samples.column(TIME)
        begun = np.searchsorted(self.starts, times + 1e-12, side="right") - 1
        return times - self.starts[np.maximum(begun, 0)]


def _evaluate(expression: Any, samples: Samples, rows: Any, shape: tuple) -> np.ndarray:
    evaluate = expression.compile(lambda name: (lambda: samples.column(name)[rows]))
    return np.broadcast_to(evaluate(), shape)


def metric_value(metric: MetricSpec, samples: Samples,
                 window: tuple[float | None, float | None]) -> float | None:
    """One metric over a time window; None when the window is empty or was never reached."""
    start, end = window
    times = samples.column(TIME)
    if start is None or end is None or times.size == 0:
        return None
    inside = (times >= start - 1e-12) & (times <= end + 1e-12)
    if metric.when is not None:
        inside &= _evaluate(metric.when, samples, slice(None), times.shape).astype(bool)
    averaged = None
    if metric.average is not None:
        averaged, complete = trailing_mean(
            _evaluate(metric.expression, samples, slice(None), times.shape), times,
            metric.average)
        inside &= complete
    if not inside.any():
        return None
    values = (averaged[inside] if averaged is not None else
              _evaluate(metric.expression, samples, inside, times[inside].shape))
    if metric.kind == "time_until":
        hits = np.flatnonzero(values.astype(bool))
        value = times[inside][hits[0]] - start if hits.size else None
    else:
        value = float(_REDUCE[metric.kind](values.astype(float)))
    if value is None or not np.isfinite(value):
        return None
    return float(value) * metric.factor


def trailing_mean(values: np.ndarray, times: np.ndarray, window: float
                  ) -> tuple[np.ndarray, np.ndarray]:
    """The mean of ``values`` over samples in (t - window, t] at each sample time t, and where
    that window lies wholly inside the samples (t - window >= the first time)."""
    values = np.asarray(values, dtype=float)
    sums = np.concatenate([[0.0], np.cumsum(values)])
    first = np.searchsorted(times, times - window + 1e-12, side="left")
    counts = np.arange(1, times.size + 1) - first
    return (sums[1:] - sums[first]) / counts, times - window >= times[0] - 1e-12
