"""The sweep file: which scenario, which parameters over which values, which seeds and metrics.

    scenario: ../hover.yaml        # the base scenario, relative to the sweep file (required)
    description: text
    stop: 20                       # s; replaces the scenario's stop time (optional)
    timeout: 300                   # s of wall time a point may take (default DEFAULT_TIMEOUT_S)
    grid:                          # every combination of the values ...
      se3.integral_gain: [[0, 0, 0], [1, 1, 1]]
    samples:                       # ... or seeded random samples
      count: 64
      seed: 1
      parameters:
        robot.lift_factor: {uniform: [0.95, 1.05], size: 3}
        imu.mounting_angles: {normal: [0.0, 1.0], bounds: [-2.5, 2.5], size: 3}
        robot.aero_vibration: {log_uniform: [2.0e-4, 8.0e-4]}
    seeds: [0, 1, 2]               # Monte Carlo over the scenario's seed (optional)
    metrics: [roll_rmse_deg]       # of the scenario's metrics, collected per point (required)

A parameter is named as ``--set`` names it (``instance.variable`` or ``robot.NAME``). A
distribution's numbers may name robot-card values (``{card: NAME}``), so a range can carry its
source. ``size: n`` draws a vector of n independent values. The file is read and checked like a
scenario file (``components.documents``): the first problem is one ScenarioError naming the
file, line and key.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from components.documents import yamlfile
from components.documents.errors import Location
from components.documents.paths import named_file
from components.documents.validation import Validator, first_violation
from components.documents.yamlfile import LocatedDocument
from runner.schema import pattern_hint
from runner.values import card_references

DEFAULT_TIMEOUT_S = 600.0
DISTRIBUTIONS = ("uniform", "normal", "log_uniform")
MAX_POINTS = 100_000  # a sweep beyond it is refused before anything runs

_number = {"oneOf": [{"type": "number", "finite": True},
                     {"type": "object", "required": ["card"], "additionalProperties": False,
                      "properties": {"card": {"type": "string"}}}]}
_pair = {"type": "array", "items": _number, "minItems": 2, "maxItems": 2}
_distribution = {
    "type": "object", "additionalProperties": False,
    "properties": {**{kind: _pair for kind in DISTRIBUTIONS}, "bounds": _pair,
                   "size": {"type": "integer", "minimum": 1, "maximum": 64}},
    "oneOf": [{"required": [kind]} for kind in DISTRIBUTIONS],
}
PARAMETER_NAME = r"^[A-Za-z_][A-Za-z0-9_]*\.[A-Za-z_][A-Za-z0-9_]*$"
_names = {"pattern": PARAMETER_NAME}
SWEEP_SCHEMA: dict[str, Any] = {
    "type": "object", "additionalProperties": False, "required": ["scenario", "metrics"],
    "properties": {
        "scenario": {"type": "string", "minLength": 1},
        "description": {"type": "string"},
        "stop": {"type": "number", "exclusiveMinimum": 0, "finite": True},
        "timeout": {"type": "number", "exclusiveMinimum": 0, "finite": True},
        "grid": {"type": "object", "propertyNames": _names, "minProperties": 1,
                 "additionalProperties": {"type": "array", "minItems": 1}},
        "samples": {"type": "object", "additionalProperties": False,
                    "required": ["count", "parameters"],
                    "properties": {"count": {"type": "integer", "minimum": 1,
                                             "maximum": MAX_POINTS},
                                   "seed": {"type": "integer", "minimum": 0},
                                   "parameters": {"type": "object", "propertyNames": _names,
                                                  "minProperties": 1,
                                                  "additionalProperties": _distribution}}},
        "seeds": {"type": "array", "minItems": 1, "items": {"type": "integer", "minimum": 0}},
        "metrics": {"type": "array", "minItems": 1,
                    "items": {"type": "string", "pattern": r"^[A-Za-z_][A-Za-z0-9_]*$"}},
    },
    "not": {"required": ["grid", "samples"]},
}
_VALIDATOR = Validator(SWEEP_SCHEMA)


@dataclass(frozen=True)
class Distribution:
    """One sampled parameter: kind, its two numbers (low/high, or mean/std), optional bounds
    (a normal draw outside them is drawn again), and the vector size (0: a scalar)."""

    kind: str
    arguments: tuple[float, float]
    bounds: tuple[float, float] | None
    size: int
    location: Location


@dataclass(frozen=True)
class SweepFile:
    """A validated sweep file."""

    file: str
    scenario: Path
    description: str
    stop: float | None
    timeout: float
    grid: dict[str, tuple[Any, ...]] = field(default_factory=dict)
    sample_count: int = 0
    sample_seed: int = 0
    distributions: dict[str, Distribution] = field(default_factory=dict)
    seeds: tuple[int, ...] | None = None
    metrics: tuple[str, ...] = ()
    locations: dict[str, Location] = field(default_factory=dict)  # parameter or metric name

    @property
    def parameters(self) -> tuple[str, ...]:
        """The swept parameters, in the file's order."""
        return tuple(self.grid) or tuple(self.distributions)


def load_sweep(path: str | Path) -> SweepFile:
    """Read and check a sweep file; ScenarioError (file, line, key) on bad input."""
    path = Path(path)
    document = yamlfile.load(path)
    if not isinstance(document.data, dict):
        raise document.at().error("expected a mapping of sweep keys (scenario, grid or "
                                  "samples, seeds, metrics)")
    first_violation(_VALIDATOR, document, {"not": lambda e: "give either 'grid' or 'samples', "
                                                            "not both"}, _hint)
    data = document.data
    scenario = named_file(data["scenario"], path.parent, document.at("scenario"),
                          "scenario file not found").resolve()
    samples = data.get("samples", {})
    sweep = SweepFile(
        file=str(path), scenario=scenario, description=data.get("description", ""),
        stop=data.get("stop"), timeout=float(data.get("timeout", DEFAULT_TIMEOUT_S)),
        grid={name: tuple(card_references(values, document.at("grid", name)))
              for name, values in data.get("grid", {}).items()},
        sample_count=samples.get("count", 0), sample_seed=samples.get("seed", 0),
        distributions={name: _distribution_of(spec, document, ("samples", "parameters", name))
                       for name, spec in samples.get("parameters", {}).items()},
        seeds=tuple(data["seeds"]) if "seeds" in data else None,
        metrics=tuple(data["metrics"]), locations=_locations(document))
    _check_size(sweep, document)
    return sweep


def _hint(pattern: str) -> str:
    if pattern == PARAMETER_NAME:
        return "instance.variable or robot.NAME, as --set names it (a whole vector, not [k])"
    return pattern_hint(pattern)


def _distribution_of(spec: dict, document: LocatedDocument, at: tuple) -> Distribution:
    kind = next(k for k in DISTRIBUTIONS if k in spec)
    first, second = card_references(spec[kind], document.at(*at, kind))
    bounds = (tuple(card_references(spec["bounds"], document.at(*at, "bounds")))
              if "bounds" in spec else None)
    where = document.at(*at)
    if kind == "normal" and second < 0:
        raise document.at(*at, kind).error(f"a standard deviation is not negative, got {second}")
    if kind != "normal" and not first < second:
        raise document.at(*at, kind).error(f"expected [low, high] with low < high, got "
                                           f"[{first}, {second}]")
    if kind == "log_uniform" and first <= 0:
        raise document.at(*at, kind).error(f"a log-uniform range is above 0, got low {first}")
    if bounds is not None and not bounds[0] < bounds[1]:
        raise document.at(*at, "bounds").error(f"expected [low, high] with low < high, got "
                                               f"[{bounds[0]}, {bounds[1]}]")
    return Distribution(kind, (float(first), float(second)), bounds, spec.get("size", 0), where)


def _locations(document: LocatedDocument) -> dict[str, Location]:
    data = document.data
    places = {name: document.at("grid", name) for name in data.get("grid", {})}
    places.update({name: document.at("samples", "parameters", name)
                   for name in data.get("samples", {}).get("parameters", {})})
    places.update({name: document.at("metrics", i) for i, name in enumerate(data["metrics"])})
    return places


def _check_size(sweep: SweepFile, document: LocatedDocument) -> None:
    """Refuse a sweep of more than MAX_POINTS points, or one that sweeps nothing."""
    count = sweep.sample_count or 1
    for values in sweep.grid.values():
        count *= len(values)
    count *= len(sweep.seeds or (0,))
    if count > MAX_POINTS:
        raise document.at().error(f"{count} points: a sweep runs at most {MAX_POINTS}")
    if not sweep.grid and not sweep.distributions and sweep.seeds is None:
        raise document.at().error("nothing to sweep: give 'grid', 'samples' or 'seeds'")
