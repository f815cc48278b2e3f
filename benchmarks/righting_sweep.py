"""Self-righting over its documented range (docs/robot.md section 9.5): success rate and time.

The range: ground friction 0.2 to 0.8 (a smooth floor to a rough one; the card's 0.4 among
them), the motor's winding resistance 0.3 to 0.6 Ohm (it sets the stall torque at the crank,
about 10 mN m at the card's 0.445 Ohm; at 0.7 Ohm, near 5 mN m, no attempt lifts the body:
section 9.5), and the start lying on the left side as placed by hand, roll or pitch off the
rest attitude by 0.1 rad. Each point runs scenarios/self_righting.yaml with ``--set`` values
through ``runner.run.simulate`` (seed 0); the body starts 1.56 mm above its lowest airframe
contact, the rest attitude's clearance, falls onto its edge and settles before the estimator
has aligned, so the righting starts from rest. A point succeeds when the righting phase sees
the body upright within 10 deg on the ground and the run ends so; the righting times of the
successes give the distribution.
Run from the repository: ``PYTHONPATH=. python3 benchmarks/righting_sweep.py`` (1 to 5 s a
point, 100 points).
"""
from __future__ import annotations

import itertools
import statistics
import time
from pathlib import Path

import numpy as np

from components.card import robot
from components.models.frames import from_euler_zxy, matrix_rows
from components.plant.airframe import Airframe
from runner.run import simulate
from runner.scenario import Overrides, load_scenario

SCENARIO = Path(__file__).resolve().parents[1] / "scenarios" / "self_righting.yaml"
_START = load_scenario(SCENARIO).components["airframe"].params  # the scenario's own start
REST = tuple(_START[f"initial_{angle}"] for angle in ("roll", "pitch", "yaw"))  # on its edge
REST_HEIGHT = _START["initial_position"][2]  # m
FRICTIONS = (0.2, 0.4, 0.6, 0.8)
WINDING_RESISTANCES = (0.3, 0.375, robot.MOTOR_WINDING_RESISTANCE, 0.525, 0.6)  # Ohm
START_OFFSETS = ((0.0, 0.0), (0.1, 0.0), (-0.1, 0.0), (0.0, 0.1), (0.0, -0.1))  # rad
UPRIGHT_COS = float(np.cos(robot.UPRIGHT_TOLERANCE))


def lowest_contact(roll: float, pitch: float, yaw: float) -> float:
    """Height of the lowest airframe contact (feet, module tips) below the centre of mass."""
    airframe = Airframe("a")
    points = np.reshape(airframe.foot_points() + airframe.tip_points(), (-1, 3))
    return float(min(points @ np.array(matrix_rows(from_euler_zxy(roll, pitch, yaw)))[2]))


CLEARANCE = REST_HEIGHT + lowest_contact(*REST)  # m: 1.56 mm


def start_assignments(roll_offset: float, pitch_offset: float) -> list[tuple[str, str]]:
    """The airframe's start: the rest attitude turned by the offsets, CLEARANCE above ground."""
    roll, pitch = REST[0] + roll_offset, REST[1] + pitch_offset
    height = CLEARANCE - lowest_contact(roll, pitch, REST[2])
    return [("airframe.initial_roll", repr(roll)), ("airframe.initial_pitch", repr(pitch)),
            ("airframe.initial_position", f"[0.0, 0.0, {height!r}]")]


def run_point(friction: float, resistance: float, offsets: tuple[float, float]) -> dict:
    """One point of the range: ok, the righting time and the attempts."""
    assignments = [("robot.friction_coefficient", repr(friction)),
                   ("robot.winding_resistance", repr(resistance)), *start_assignments(*offsets)]
    result = simulate(load_scenario(SCENARIO, Overrides(tuple(assignments))), progress=False)
    upright = result.metrics.get("upright_at_end")
    return {"friction": friction, "resistance": resistance, "offsets": offsets,
            "ok": bool(result.ok and upright is not None and upright > UPRIGHT_COS
                       and result.metrics.get("righting_time_s") is not None),
            "time": result.metrics.get("righting_time_s"),
            "attempts": result.metrics.get("attempts")}


def report(points: list[dict]) -> None:
    """Success rate, the times' min/median/max, and the failures."""
    times = [p["time"] for p in points if p["ok"]]
    print(f"success: {len(times)} of {len(points)} ({100.0 * len(times) / len(points):.0f} %)")
    if times:
        print(f"righting time: min {min(times):.3f} s, median {statistics.median(times):.3f} s, "
              f"max {max(times):.3f} s")
    for p in points:
        if not p["ok"]:
            print(f"fails: friction {p['friction']}, R {p['resistance']} Ohm, offsets "
                  f"{p['offsets']} rad, attempts {p['attempts']}")


def main() -> None:
    """Every point of the range, one line each, then the report."""
    points = []
    for friction, resistance, offsets in itertools.product(FRICTIONS, WINDING_RESISTANCES,
                                                           START_OFFSETS):
        began = time.perf_counter()
        points.append(run_point(friction, resistance, offsets))
        print(points[-1], f"{time.perf_counter() - began:.1f} s wall", flush=True)
    report(points)


if __name__ == "__main__":
    main()
