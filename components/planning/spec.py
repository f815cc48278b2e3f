"""Plan files: the YAML that says what to plan, checked with file:line messages, and solved.

    waypoints: [[x, y, z], ...]            # m, at least 2
    durations: [T1, ...]                    # s per segment; without them time is optimised
    time_weight: 5.3e3                      # m2/s8, k_T of the time allocation (no durations)
    obstacles: [{min: [x, y, z], max: [x, y, z]}, ...]   # axis-aligned boxes, m
    clearance: 0.1                          # m, kept from every obstacle
    start: {velocity: [..], acceleration: [..], jerk: [..]}   # default at rest
    end: {velocity: [..], acceleration: [..], jerk: [..]}     # default at rest
    retime: true                            # stretch the durations until feasible
    description: text

Bounds, so that solving and checking a plan stays within numbers and time: every number is
within +-``MAX_PLAN_NUMBER`` (1e4, in its SI unit), a duration at least ``MIN_SEGMENT_S``
(1 ms), ``time_weight`` within ``TIME_WEIGHTS`` (1e-9..1e12), at most ``MAX_WAYPOINTS`` (50)
waypoints and ``MAX_OBSTACLES`` (50) obstacles; a check of the solved path takes at most
``minsnap.MAX_SAMPLES`` samples.

Checked like scenario files (``components.documents.yamlfile`` keeps the lines,
``components.documents.validation`` words the schema errors); what a schema cannot say (counts,
boxes, waypoints inside obstacles) is checked here. Both the ``triflap plan`` command and the
``Reference`` component read plans this way. A plan to be flown (``flyable``) must also be
feasible for the robot, re-timed or not: ``triflap plan`` reports an infeasible plan, a run
refuses it.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from components.planning.feasibility import check, retime
from components.planning.minsnap import DEFAULT_TIME_WEIGHT, EndState, PlanningError
from components.planning.obstacles import Box, blocking, plan
from components.planning import solutions
from components.planning.trajectory import Trajectory
from components.documents import yamlfile
from components.documents.validation import Validator, first_violation
from components.documents.errors import Location

MAX_PLAN_NUMBER = 1.0e4  # m, m/s, m/s2, m/s3, s: the magnitude of every number of a plan
MIN_SEGMENT_S = 1.0e-3  # s, the shortest duration
TIME_WEIGHTS = (1.0e-9, 1.0e12)  # m2/s8, the range of time_weight
MAX_WAYPOINTS = MAX_OBSTACLES = 50  # an optimised allocation of 50 waypoints takes ~2 s

_number = {"type": "number", "finite": True, "minimum": -MAX_PLAN_NUMBER,
           "maximum": MAX_PLAN_NUMBER}
_point = {"type": "array", "items": _number, "minItems": 3, "maxItems": 3}
_end_state = {"type": "object", "additionalProperties": False,
              "properties": {"velocity": _point, "acceleration": _point, "jerk": _point}}
PLAN_SCHEMA: dict[str, Any] = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "type": "object",
    "additionalProperties": False,
    "required": ["waypoints"],
    "properties": {
        "description": {"type": "string"},
        "waypoints": {"type": "array", "items": _point, "minItems": 2,
                      "maxItems": MAX_WAYPOINTS},
        "durations": {"type": "array", "items": {"type": "number", "exclusiveMinimum": 0,
                                                 **_number, "minimum": MIN_SEGMENT_S}},
        "time_weight": {"type": "number", "exclusiveMinimum": 0, "finite": True,
                        "minimum": TIME_WEIGHTS[0], "maximum": TIME_WEIGHTS[1]},
        "obstacles": {"type": "array", "maxItems": MAX_OBSTACLES, "items": {
            "type": "object", "additionalProperties": False, "required": ["min", "max"],
            "properties": {"min": _point, "max": _point}}},
        "clearance": {**_number, "minimum": 0},
        "start": _end_state,
        "end": _end_state,
        "retime": {"type": "boolean"},
    },
}
_VALIDATOR = Validator(PLAN_SCHEMA)
AXIS_NAMES = ("x", "y", "z")


class PlanError(ValueError):
    """A plan that breaks a rule the schema cannot state: key path and what was expected."""

    def __init__(self, path: tuple, message: str) -> None:
        super().__init__(message)
        self.path, self.message = path, message


@dataclass(frozen=True)
class PlanSpec:
    """What to plan, checked: waypoints, durations or a time weight, obstacles, ends."""

    waypoints: tuple[tuple[float, float, float], ...]
    durations: tuple[float, ...] | None = None
    time_weight: float = DEFAULT_TIME_WEIGHT
    obstacles: tuple[Box, ...] = ()
    clearance: float = 0.0
    start: EndState = EndState()
    end: EndState = EndState()
    retime: bool = False


def read_plan(path: str | Path) -> PlanSpec:
    """The checked plan of a plan file; ScenarioError (file:line: key: ...) when it is bad."""
    return plan_of(yamlfile.load(Path(path)))


def parse_plan_text(text: str, where: Location) -> PlanSpec:
    """The checked plan of inline YAML or JSON text written at ``where`` (a parameter's place);
    errors name that place and the key path inside the text."""
    data = yamlfile.read_value(text, where)
    return plan_of(yamlfile.LocatedDocument(where.file, data, {}, within=where))


def plan_of(document: yamlfile.LocatedDocument) -> PlanSpec:
    """The checked plan of a parsed document; ScenarioError at the first problem."""
    if not isinstance(document.data, dict):
        raise document.at().error("expected a mapping of plan keys (waypoints, durations, ...)")
    first_violation(_VALIDATOR, document)
    try:
        return parse_plan(document.data)
    except PlanError as error:
        raise document.at(*error.path).error(error.message) from None


def parse_plan(data: dict) -> PlanSpec:
    """A PlanSpec from schema-valid data; PlanError for the rules beyond the schema."""
    waypoints = tuple(tuple(float(v) for v in point) for point in data["waypoints"])
    durations = data.get("durations")
    if durations is not None and len(durations) != len(waypoints) - 1:
        raise PlanError(("durations",), f"expected {len(waypoints) - 1} durations, one per "
                        f"segment between the {len(waypoints)} waypoints, got {len(durations)}")
    if durations is not None and "time_weight" in data:
        raise PlanError(("time_weight",), "expected either durations or time_weight (which "
                        "weighs the total time when the durations are optimised), not both")
    obstacles = tuple(_box(entry, index) for index, entry in enumerate(data.get("obstacles", [])))
    clearance = float(data.get("clearance", 0.0))
    blocked = blocking(np.array(waypoints), obstacles, clearance)
    if blocked:
        point, box = blocked[0]
        raise PlanError(("waypoints", point), f"expected a point outside obstacles[{box}] "
                        f"inflated by the clearance ({clearance:g} m), "
                        f"got {list(waypoints[point])}")
    return PlanSpec(waypoints, None if durations is None else tuple(map(float, durations)),
                    float(data.get("time_weight", DEFAULT_TIME_WEIGHT)), obstacles, clearance,
                    _end_state(data.get("start", {})), _end_state(data.get("end", {})),
                    bool(data.get("retime", False)))


def _box(entry: dict, index: int) -> Box:
    low, high = tuple(map(float, entry["min"])), tuple(map(float, entry["max"]))
    for axis, (a, b) in enumerate(zip(low, high)):
        if a > b:
            raise PlanError(("obstacles", index), f"expected min <= max on every axis, got "
                            f"min {AXIS_NAMES[axis]} {a:g} > max {AXIS_NAMES[axis]} {b:g}")
    return Box(low, high)


def _end_state(entry: dict) -> EndState:
    zero = (0.0, 0.0, 0.0)
    return EndState(*(tuple(map(float, entry.get(key, zero)))
                      for key in ("velocity", "acceleration", "jerk")))


def solve(spec: PlanSpec) -> tuple[Trajectory, float]:
    """The trajectory of a plan and the time stretch re-timing applied (1 without it)."""
    trajectory = plan(np.array(spec.waypoints), None if spec.durations is None else
                      np.array(spec.durations), spec.obstacles, spec.clearance, spec.time_weight,
                      spec.start, spec.end)
    return retime(trajectory) if spec.retime else (trajectory, 1.0)


def flyable(spec: PlanSpec, where: Location) -> tuple[Trajectory, float]:
    """``solve`` for a plan the robot is to fly; ScenarioError at ``where`` (the plan's place)
    when no path clears the obstacles or the robot's limits forbid the path (how many
    violations, the first, and what would fix it). A flyable plan's solution is kept on
    disk for the next process (``components.planning.solutions``)."""
    kept = solutions.cached(spec)
    if kept is not None:
        return kept
    try:
        trajectory, stretch = solve(spec)
        violations = check(trajectory).violations
    except PlanningError as error:
        raise where.error(f"no plan: {error}") from None
    if violations:
        count = f"{len(violations)} violation" + ("s" if len(violations) > 1 else "")
        raise where.error(f"infeasible: {count} of the robot's limits, the first at "
                          f"{violations[0].describe()}; {remedy(spec)} ('triflap plan' "
                          "lists every violation)")
    solutions.keep(spec, trajectory, stretch)
    return trajectory, stretch


def remedy(spec: PlanSpec) -> str:
    """What would make an infeasible plan feasible."""
    slower = ("lengthen the durations or drop them (the time allocation is then optimised)"
              if spec.durations is not None else "lower time_weight (it weighs the total time "
              "against the snap), which lengthens the durations")
    return f"{slower}, or add 'retime: true' to stretch every duration until it is feasible"
