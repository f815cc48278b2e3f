"""FlightProfile: at rest on the ground, the climb to the plan's first point, the path, the
descent onto the landing floor, and a new climb from wherever the robot rests next."""
from __future__ import annotations

import numpy as np
import pytest

from components.card import robot as card
from components.guidance.flight_profile import CRAWL, FLY, LAND, TAKEOFF, FlightProfile

H = 0.01  # s: the 100 Hz control loop
PLAN = np.array([[0.0, 0.0, 1.0], [0.1, 0.2, 0.3], [0.01, 0.02, 0.03], [1e-3, 2e-3, 3e-3]])
SPOT = (1.0, 2.0, 0.03)  # m: where the take-off begins


def profile() -> FlightProfile:
    """A FlightProfile at rest on the spot, the plan at its first point, initialised at t0 = 0."""
    component = FlightProfile("profile")
    component.setup(0.0)
    component.position = SPOT
    component.planned_position, component.planned_velocity = PLAN[0], PLAN[1]
    component.planned_acceleration, component.planned_jerk = PLAN[2], PLAN[3]
    component.initialize()
    return component


def steps(component: FlightProfile, first: int, count: int, mode: int) -> None:
    component.mode = float(mode)
    for k in range(first, first + count):
        component.do_step(k * H, H)


def reference(component: FlightProfile) -> np.ndarray:
    return np.concatenate([component.position_reference, component.velocity_reference,
                           component.acceleration_reference, component.jerk_reference])


def test_on_the_ground_the_reference_is_the_measured_position_at_rest():
    component = profile()
    steps(component, 0, 3, CRAWL)
    assert reference(component) == pytest.approx([*SPOT, *[0.0] * 9], abs=0.0)
    assert (component.go, component.stage) == (0.0, 0.0)


def test_the_climb_ramps_to_the_plans_first_point_then_hands_over_to_the_path():
    component = profile()
    duration = (PLAN[0][2] - SPOT[2]) / card.TAKEOFF_CLIMB_RATE
    half = round(duration / 2 / H)
    steps(component, 0, half, TAKEOFF)
    rise = PLAN[0] - np.array(SPOT)
    fraction = (half - 1) * H / duration  # from the first sample in take-off, at t + h
    assert component.position_reference == pytest.approx(SPOT + fraction * rise, rel=1e-12)
    assert component.velocity_reference == pytest.approx(rise / duration, rel=1e-12)
    assert (component.go, component.stage) == (0.0, 1.0)
    k = half
    while component.go == 0.0:  # the mode moves on to fly: the climb goes on
        steps(component, k, 1, FLY)
        k += 1
    assert (k - 1) * H == pytest.approx(duration, abs=H)  # elapsed since the first sample
    assert component.position_reference == pytest.approx(PLAN[0], abs=0.0)
    assert component.stage == 1.0  # the climb's end: the path starts
    component.planned_position = PLAN[0] + 0.5
    steps(component, 1000, 1, FLY)
    assert reference(component) == pytest.approx([*(PLAN[0] + 0.5), *PLAN[1:].ravel()], abs=0.0)
    assert (component.go, component.stage) == (1.0, 2.0)


def test_landing_descends_at_its_rate_onto_the_floor_above_the_paths_end():
    component = profile()
    steps(component, 0, 1000, FLY)
    steps(component, 1000, 10, LAND)
    expected_z = PLAN[0][2] - 10 * card.LANDING_DESCENT_RATE * H
    assert component.position_reference == pytest.approx([*PLAN[0][:2], expected_z], rel=1e-12)
    assert component.velocity_reference == pytest.approx([0.0, 0.0, -card.LANDING_DESCENT_RATE])
    assert component.stage == 3.0
    steps(component, 1010, 1000, LAND)
    assert component.position_reference[2] == card.LANDING_FLOOR
    assert component.velocity_reference == pytest.approx([0.0, 0.0, 0.0], abs=0.0)


def test_a_new_take_off_climbs_from_where_the_robot_rests_then():
    component = profile()
    steps(component, 0, 1000, FLY)
    steps(component, 1000, 300, LAND)
    component.position = (3.0, -1.0, 0.03)
    steps(component, 1300, 5, CRAWL)
    assert (component.go, component.stage) == (0.0, 0.0)
    steps(component, 1305, 2, TAKEOFF)
    duration = (PLAN[0][2] - 0.03) / card.TAKEOFF_CLIMB_RATE
    rise = PLAN[0] - np.array([3.0, -1.0, 0.03])
    assert component.position_reference == pytest.approx(
        np.array([3.0, -1.0, 0.03]) + H / duration * rise, rel=1e-12)
