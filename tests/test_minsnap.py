"""Minimum snap: closed form, waypoints, continuity, ends, time allocation, obstacles, pickling."""
from __future__ import annotations

import pickle

import casadi as ca
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from components.planning.minsnap import (DEFAULT_TIME_WEIGHT, EndState, PlanningError,
                                         minimum_snap, nominal_durations, optimise_durations,
                                         time_cost)
from components.planning.obstacles import Box, plan, signed_box_distance
from components.planning.trajectory import Trajectory

WAYPOINTS = np.array([[0.0, 0.0, 1.0], [1.0, 0.5, 1.2], [2.0, -0.3, 1.6], [2.5, 1.0, 1.0],
                      [3.5, 1.5, 0.8]])
DURATIONS = np.array([1.2, 0.9, 1.5, 1.1])
# Pinned figures of the planner, beside the bounds. A QP with fixed durations is solved
# exactly (rounding only: PIN); the time allocation is an L-BFGS-B search stopped at its
# tolerance, whose durations (and the paths and clearances they give) a rounding-level change
# can move by ~2e-5 (1e-13 on the waypoints does): OPTIMISED, while its cost stays to PIN.
PIN, OPTIMISED = 1e-6, 1e-3


def closed_form(s: np.ndarray) -> np.ndarray:
    """The rest-to-rest minimum-snap step: 35 s^4 - 84 s^5 + 70 s^6 - 20 s^7."""
    return 35 * s ** 4 - 84 * s ** 5 + 70 * s ** 6 - 20 * s ** 7


def jumps(trajectory: Trajectory, order: int) -> float:
    """Largest jump of the order-th derivative across the joins, relative to its size (>= 1)."""
    joins = trajectory.breaks[1:-1]
    before = trajectory.derivative(joins - 1e-12, order)
    after = trajectory.derivative(joins + 1e-12, order)
    scale = np.max(np.abs(trajectory.derivative(np.linspace(0, trajectory.duration, 501),
                                                order)))
    return float(np.max(np.abs(after - before)) / max(scale, 1.0))


def test_one_segment_rest_to_rest_is_the_closed_form():
    start, end, duration = np.array([0.2, -1.0, 0.5]), np.array([1.2, 0.5, 2.0]), 2.5
    trajectory = minimum_snap(np.array([start, end]), np.array([duration]))
    s = np.linspace(0.0, 1.0, 41)
    expected = start + np.outer(closed_form(s), end - start)
    assert np.allclose(trajectory.position(s * duration), expected, atol=1e-9)
    # snap cost: 100800 |x1 - x0|^2 / T^7 (the integral of the closed form's 4th derivative^2)
    assert trajectory.snap_cost == pytest.approx(100800 * np.sum((end - start) ** 2)
                                                 / duration ** 7, rel=1e-9)


def test_waypoints_are_met_exactly():
    trajectory = minimum_snap(WAYPOINTS, DURATIONS)
    assert np.allclose(trajectory.position(trajectory.breaks), WAYPOINTS, atol=1e-10, rtol=0)
    assert np.allclose(trajectory.waypoints, WAYPOINTS, atol=1e-10, rtol=0)
    assert trajectory.duration == pytest.approx(DURATIONS.sum())
    assert trajectory.snap_cost == pytest.approx(3351.0798870894223, rel=PIN)  # the planner's


def test_continuous_through_snap_and_by_optimality_to_the_6th_derivative():
    trajectory = minimum_snap(WAYPOINTS, DURATIONS)
    for order in range(5):  # imposed: position through snap
        assert jumps(trajectory, order) < 1e-8, order
    for order in (5, 6):  # from the optimality conditions
        assert jumps(trajectory, order) < 1e-5, order
    assert jumps(trajectory, 7) > 1e-3  # free: the pieces are different polynomials


def test_rest_at_both_ends_by_default_and_given_end_states():
    at_rest = minimum_snap(WAYPOINTS, DURATIONS)
    for t in (0.0, at_rest.duration):
        for order in (1, 2, 3):
            assert np.allclose(at_rest.derivative(t, order), 0.0, atol=1e-9)
    start = EndState(velocity=(0.5, 0.0, 0.2), acceleration=(0.0, 1.0, 0.0))
    end = EndState(velocity=(0.0, -0.3, 0.0), jerk=(0.0, 0.0, 2.0))
    moving = minimum_snap(WAYPOINTS, DURATIONS, start, end)
    assert np.allclose(moving.velocity(0.0), start.velocity, atol=1e-9)
    assert np.allclose(moving.acceleration(0.0), start.acceleration, atol=1e-9)
    assert np.allclose(moving.velocity(moving.duration), end.velocity, atol=1e-9)
    assert np.allclose(moving.jerk(moving.duration), end.jerk, atol=1e-8)


@settings(max_examples=15, deadline=None, derandomize=True)
@given(st.lists(st.tuples(*[st.floats(-3, 3)] * 3), min_size=2, max_size=5),
       st.floats(0.3, 3.0))
def test_any_waypoints_are_met_with_continuous_snap(points, duration):
    waypoints = np.array(points)
    trajectory = minimum_snap(waypoints, np.full(len(points) - 1, duration))
    assert np.allclose(trajectory.position(trajectory.breaks), waypoints, atol=1e-8)
    if trajectory.segment_count > 1:
        assert all(jumps(trajectory, order) < 1e-6 for order in range(5))


def test_time_optimisation_lowers_the_cost_it_minimises():
    guess = nominal_durations(WAYPOINTS)
    before = time_cost(minimum_snap(WAYPOINTS, guess), DEFAULT_TIME_WEIGHT)
    optimised = optimise_durations(WAYPOINTS)
    after = time_cost(optimised, DEFAULT_TIME_WEIGHT)
    assert after < before
    # the planner's figures: the costs, and the durations (s) it settles on
    assert (before, after) == pytest.approx((29781.212925468702, 27340.500386892967), rel=PIN)
    assert optimised.durations == pytest.approx(
        [1.2883332461488355, 1.0134847237089484, 0.9728684728750542, 1.207905775181466],
        rel=OPTIMISED)
    for k in range(optimised.segment_count):  # a local minimum: no single duration helps
        for factor in (0.98, 1.02):
            durations = optimised.durations.copy()
            durations[k] *= factor
            assert time_cost(minimum_snap(WAYPOINTS, durations), DEFAULT_TIME_WEIGHT) > after


def test_optimised_single_hop_has_the_closed_form_duration():
    # J = 100800 d^2 / T^7 + k T is least at T = (7 x 100800 d^2 / k)^(1/8)
    distance, weight = 2.0, 1.0e4
    hop = optimise_durations(np.array([[0.0, 0.0, 0.0], [distance, 0.0, 0.0]]), weight)
    assert hop.duration == pytest.approx((7 * 100800 * distance ** 2 / weight) ** 0.125,
                                         rel=1e-4)


def test_signed_distance_to_a_box_is_the_gap_outside_and_minus_the_depth_inside():
    box = Box((1.2, -0.5, 0.0), (1.8, 0.5, 0.7))
    points = [[1.5, 0.0, 1.0],  # 0.3 above the top
              [0.9, -0.9, 0.35],  # off an edge: 0.3 along x, 0.4 along y
              [2.1, 0.9, 1.1],  # off a corner: (0.3, 0.4, 0.4)
              [1.2, 0.0, 0.35],  # on a face
              [1.5, 0.0, 0.35],  # the centre: 0.3 from the x faces, the nearest
              [1.5, 0.2, 0.6]]  # inside, 0.1 below the top
    assert box.signed_distance(points) == pytest.approx(
        [0.3, 0.5, np.sqrt(0.41), 0.0, -0.3, -0.1], abs=1e-12)
    assert box.signed_distance([1.5, 0.0, 1.0]) == pytest.approx(0.3)  # one point
    # the compiled reference's version of the same distance, on CasADi numbers
    assert [float(signed_box_distance(ca.DM(point), ca.DM(box.low), ca.DM(box.high)))
            for point in points] == pytest.approx(box.signed_distance(points), abs=1e-15)


@pytest.mark.parametrize("durations", [None, [4.0]])
def test_path_clears_a_box_by_the_clearance(durations):
    waypoints = np.array([[0.0, 0.0, 1.0], [3.0, 0.2, 1.0]])
    box, clearance = Box((1.0, -0.5, 0.0), (2.0, 0.5, 1.5)), 0.2
    trajectory = plan(waypoints, durations, (box,), clearance)
    path = trajectory.position(np.linspace(0.0, trajectory.duration, 100001))
    assert box.signed_distance(path).min() >= clearance
    assert trajectory.segment_count > 1  # waypoints were added
    # the planner's figures: two waypoints added, the least distance to the box (m)
    assert trajectory.segment_count == 3
    pinned, tolerance = ((0.2817012990222421, PIN) if durations else
                         (0.25484570242784366, OPTIMISED))
    assert box.signed_distance(path).min() == pytest.approx(pinned, rel=tolerance)
    assert np.allclose(trajectory.waypoints[[0, -1]], waypoints, atol=1e-9)
    if durations:
        assert trajectory.duration == pytest.approx(4.0)


def test_path_clears_two_boxes_on_a_turning_path():
    waypoints = np.array([[0.0, 0.0, 0.5], [2.0, 2.0, 0.5], [4.0, 0.0, 1.0]])
    boxes = (Box((0.8, 0.6, 0.0), (1.5, 1.4, 2.0)), Box((2.8, 0.8, 0.0), (3.2, 1.2, 3.0)))
    trajectory = plan(waypoints, None, boxes, 0.1)
    path = trajectory.position(np.linspace(0.0, trajectory.duration, 100001))
    for box in boxes:
        assert box.signed_distance(path).min() >= 0.1
    # the planner's figures: the least distances (m), the pieces and the duration (s)
    assert [box.signed_distance(path).min() for box in boxes] == pytest.approx(
        [0.10185402132117383, 0.10197028757839581], rel=OPTIMISED)
    assert trajectory.segment_count == 10
    assert trajectory.duration == pytest.approx(6.9527047858408455, rel=OPTIMISED)
    kept = [np.any(np.all(np.isclose(trajectory.waypoints, w), axis=1)) for w in waypoints]
    assert all(kept)  # the given waypoints are still passed, in between the added ones


def test_a_waypoint_inside_an_obstacle_is_refused():
    with pytest.raises(PlanningError, match="waypoint 1 lies inside obstacle 0"):
        plan(WAYPOINTS, None, (Box((0.9, 0.4, 1.1), (1.1, 0.6, 1.3)),), 0.0)


def test_sampling_is_vectorised_and_holds_outside():
    trajectory = minimum_snap(WAYPOINTS, DURATIONS)
    times = np.array([-1.0, 0.3, 1.2, 2.05, 4.0, 9.0])
    for order in range(5):
        rows = trajectory.derivative(times, order)
        assert rows.shape == (times.size, 3)
        for t, row in zip(times, rows):
            assert np.allclose(trajectory.derivative(t, order), row)
            assert np.allclose(trajectory.sample(t, 5)[order], row)
    assert np.allclose(trajectory.position(-1.0), WAYPOINTS[0])
    assert np.allclose(trajectory.position(9.0), WAYPOINTS[-1])
    assert np.allclose(trajectory.derivative(times[[0, -1]], 1), 0.0)
    assert np.allclose(trajectory.snap(0.3), trajectory.derivative(0.3, 4))


def test_stretching_keeps_the_path_and_slows_it():
    trajectory = minimum_snap(WAYPOINTS, DURATIONS)
    slow = trajectory.scaled(2.0)
    t = np.linspace(0.0, trajectory.duration, 50)
    assert np.allclose(slow.position(2.0 * t), trajectory.position(t))
    assert np.allclose(slow.velocity(2.0 * t), trajectory.velocity(t) / 2.0)
    assert slow.snap_cost == pytest.approx(trajectory.snap_cost / 2.0 ** 7)


def test_trajectory_pickles():
    trajectory = optimise_durations(WAYPOINTS)
    clone = pickle.loads(pickle.dumps(trajectory))
    t = np.linspace(0.0, trajectory.duration, 30)
    assert np.array_equal(clone.position(t), trajectory.position(t))
    assert np.array_equal(clone.durations, trajectory.durations)
    assert clone.snap_cost == trajectory.snap_cost


def test_bad_arguments_are_refused():
    with pytest.raises(ValueError, match="durations"):
        minimum_snap(WAYPOINTS, DURATIONS[:2])
    with pytest.raises(ValueError, match="at least 2 waypoints"):
        minimum_snap(WAYPOINTS[:1], np.array([]))
    with pytest.raises(ValueError, match="time weight"):
        optimise_durations(WAYPOINTS, 0.0)
