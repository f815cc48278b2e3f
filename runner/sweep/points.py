"""A sweep's points and each point's resolved scenario.

A point is one assignment of the swept parameters (a grid combination or one random sample)
and one seed. Samples are drawn from one numpy Generator seeded by the sweep file's
``samples.seed``, parameter by parameter in the file's order, so the same file gives the same
points on every machine. A point's scenario is the base scenario with the point's values given
as ``--set`` would give them, its seed and the sweep's stop time: it is built and checked on the
client, so a value a parameter refuses is reported for that point before anything is sent.
"""
from __future__ import annotations

import hashlib
import itertools
import json
import math
from dataclasses import dataclass
from typing import Any, Iterator

import numpy as np

from runner.scenario import Overrides, load_scenario
from runner.specs import Scenario
from runner.sweep.sweepfile import Distribution, SweepFile

MAX_REDRAWS = 1000  # a bounded normal draw that keeps falling outside its bounds is refused


@dataclass(frozen=True)
class Point:
    """One point: its index in the sweep, the parameter values and the scenario's seed."""

    index: int
    values: tuple[tuple[str, Any], ...]
    seed: int

    @property
    def key(self) -> str:
        """A short digest of the values and seed: what a rerun recognises a done point by."""
        text = json.dumps([list(self.values), self.seed], sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def columns(self) -> dict[str, Any]:
        """The values as table columns: a vector's elements as ``name[k]``."""
        columns: dict[str, Any] = {}
        for name, value in self.values:
            if isinstance(value, (list, tuple)):
                columns.update({f"{name}[{k}]": v for k, v in enumerate(value, 1)})
            else:
                columns[name] = value
        return columns


def sweep_points(sweep: SweepFile, scenario_seed: int) -> list[Point]:
    """Every point of the sweep: the grid's combinations (or the samples) times the seeds
    (the scenario's own seed when the sweep gives none)."""
    seeds = sweep.seeds or (scenario_seed,)
    assignments = list(_assignments(sweep))
    return [Point(index, values, seed) for index, (values, seed)
            in enumerate(itertools.product(assignments, seeds))]


def _assignments(sweep: SweepFile) -> Iterator[tuple[tuple[str, Any], ...]]:
    if sweep.grid:
        names = list(sweep.grid)
        for combination in itertools.product(*sweep.grid.values()):
            yield tuple(zip(names, combination))
        return
    if not sweep.distributions:
        yield ()
        return
    rng = np.random.default_rng(sweep.sample_seed)
    drawn = {name: draw(rng, distribution, sweep.sample_count)
             for name, distribution in sweep.distributions.items()}
    for k in range(sweep.sample_count):
        yield tuple((name, values[k]) for name, values in drawn.items())


def draw(rng: np.random.Generator, distribution: Distribution, count: int) -> list[Any]:
    """``count`` draws of one distribution (each a list of ``size`` values when it has one)."""
    shape = (count, distribution.size) if distribution.size else (count,)
    values = _draw(rng, distribution, shape)
    return [row.tolist() if distribution.size else float(row) for row in values]


def _draw(rng: np.random.Generator, distribution: Distribution, shape: tuple) -> np.ndarray:
    first, second = distribution.arguments
    if distribution.kind == "uniform":
        values = rng.uniform(first, second, shape)
    elif distribution.kind == "log_uniform":
        values = np.exp(rng.uniform(math.log(first), math.log(second), shape))
    else:
        values = rng.normal(first, second, shape)
        values = _redraw_outside(rng, distribution, values)
    if distribution.bounds is not None:  # a uniform range narrower than its bounds stays
        values = np.clip(values, *distribution.bounds)
    return values


def _redraw_outside(rng: np.random.Generator, distribution: Distribution,
                    values: np.ndarray) -> np.ndarray:
    """A bounded normal: the draws outside the bounds drawn again (a truncated normal)."""
    if distribution.bounds is None:
        return values
    low, high = distribution.bounds
    for _ in range(MAX_REDRAWS):
        outside = (values < low) | (values > high)
        if not outside.any():
            return values
        values[outside] = rng.normal(*distribution.arguments, int(outside.sum()))
    raise distribution.location.error(f"the normal {list(distribution.arguments)} falls "
                                      f"outside its bounds {list(distribution.bounds)} "
                                      "almost always: widen the bounds")


def point_scenario(sweep: SweepFile, point: Point) -> Scenario:
    """The point's resolved scenario; ScenarioError when the scenario refuses a value."""
    assignments = tuple((name, json.dumps(value)) for name, value in point.values)
    return load_scenario(sweep.scenario, Overrides(assignments, sweep.stop, point.seed))


def check_against(sweep: SweepFile, scenario: Scenario) -> None:
    """Refuse metrics the scenario does not define, at their place in the sweep file."""
    known = {metric.name for metric in scenario.metrics}
    for name in sweep.metrics:
        if name not in known:
            raise sweep.locations[name].error(
                f"the scenario {sweep.scenario.name} has no metric '{name}' (it has: "
                f"{', '.join(sorted(known)) or 'none'})")
