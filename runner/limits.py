"""What a run may cost, checked before it starts: a run that could not finish is bad input.

- ``MAX_STEPS``: at most 10 000 000 communication steps (stop / step), about 14 h of simulated
  time at 5 ms steps; the longest shipped scenario, endurance_crawl, takes 180 000.
- ``MAX_STORED_VALUES``: at most 50 000 000 numbers (400 MB) kept in memory through the run:
  the recording (a row every ``record.every``, a column per recorded signal and the time) and
  the every-step samples of the signals the metrics read; the shipped scenarios keep at most
  1 400 000 (figure8_flow).
- ``MAX_RATE_PERIOD``: a component's ``every`` and the rates' common period (the least
  common multiple of the ``every`` values, over which the master lays out its schedule) at
  most 100 000 communication steps; the shipped scenarios' period is 4.

Each breach is a ScenarioError at the key to change: for the number of steps, the one of
``step`` and ``stop`` written nearer the user (the command line, then the scenario file, then
its bases; ``step`` on a tie).
"""
from __future__ import annotations

import math
from typing import Iterable

from components.documents.errors import Location
from runner.expressions import CLOCKS
from runner.draft import COMMAND_LINE
from runner.specs import MetricSpec

MAX_STEPS = 10_000_000
MAX_STORED_VALUES = 50_000_000
MAX_RATE_PERIOD = 100_000


def run_steps(step: float, step_at: Location, stop: float, stop_at: Location,
              top_file: str) -> int:
    """The number of communication steps of a run; a ScenarioError beyond ``MAX_STEPS``."""
    steps = stop / step
    if steps > MAX_STEPS:
        blamed = stop_at if _rank(stop_at, top_file) > _rank(step_at, top_file) else step_at
        raise blamed.error(f"stop {stop:g} s at step {step:g} s is {steps:.3g} communication "
                           f"steps, more than the {MAX_STEPS} a run may take: a longer step "
                           "or a shorter stop")
    return round(steps)


def _rank(location: Location, top_file: str) -> int:
    """How near the user a place is: the command line, the scenario file, a base file."""
    return 2 if location.file == COMMAND_LINE else 1 if location.file == top_file else 0


def check_stored_values(steps: int, record_every: int, record_signals: int,
                        metrics: tuple[MetricSpec, ...], location: Location) -> None:
    """Refuse a run that would keep more than ``MAX_STORED_VALUES`` numbers: its recording
    and its metrics' samples (every signal a metric reads, sampled at every step)."""
    recorded = (steps // record_every + 1) * (1 + record_signals)
    read = {s for metric in metrics for e in metric.expressions for s in e.signals} - set(CLOCKS)
    sampled = (steps + 1) * (1 + len(read)) if metrics else 0
    if recorded + sampled > MAX_STORED_VALUES:
        raise location.error(
            f"the run would keep {recorded + sampled:.3g} values ({recorded:.3g} recorded, "
            f"{sampled:.3g} sampled for the metrics), more than the {MAX_STORED_VALUES} a run "
            "may keep: record fewer signals or at a longer record.every, or a shorter run")


def check_rates(rates: Iterable[tuple[int, Location]]) -> None:
    """Refuse an ``every`` or a common period of the rates beyond ``MAX_RATE_PERIOD``."""
    period = 1
    for every, location in rates:
        period = math.lcm(period, every)
        if every > MAX_RATE_PERIOD:
            raise location.error(f"expected at most {MAX_RATE_PERIOD} communication steps, "
                                 f"got {every}")
        if period > MAX_RATE_PERIOD:
            raise location.error(f"with the other components' every, the rates repeat only "
                                 f"every {period} communication steps, more than the "
                                 f"{MAX_RATE_PERIOD} the master lays out: choose rates with "
                                 "common factors")
