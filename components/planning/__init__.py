"""Trajectory planning with CasADi: minimum snap through waypoints, around box obstacles, checked
against the robot's limits through differential flatness.

- ``trajectory``: piecewise 7th-order polynomials in normalised time (``Trajectory``).
- ``minsnap``: the minimum-snap QP at fixed durations and the optimised time allocation.
- ``obstacles``: axis-aligned boxes with a clearance, cleared by added waypoints (``plan``).
- ``feasibility``: thrust, tilt, rates, torques and module frequencies; re-timing.
- ``spec``: plan files (YAML), checked with file:line messages, and solved.
"""
from components.planning.feasibility import Feasibility, Vehicle, Violation, check, retime
from components.planning.minsnap import (DEFAULT_TIME_WEIGHT, REST, EndState, PlanningError,
                                         minimum_snap, optimise_durations, time_cost)
from components.planning.obstacles import Box, plan
from components.planning.spec import PlanSpec, flyable, parse_plan_text, read_plan, solve
from components.planning.trajectory import Trajectory

__all__ = ["Box", "DEFAULT_TIME_WEIGHT", "EndState", "Feasibility", "PlanSpec", "PlanningError",
           "REST", "Trajectory", "Vehicle", "Violation", "check", "flyable", "minimum_snap",
           "optimise_durations", "parse_plan_text", "plan", "read_plan", "retime", "solve",
           "time_cost"]
