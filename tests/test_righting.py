"""Self-righting (docs/robot.md 7.7 and 9): the roll plane, the hand-over, the stalled wing, the
controller, and the righting scenarios' figures.

The figures are the model's (seed 0, README's table), pinned with a tolerance of 2 ms on the
righting time: the run is bitwise deterministic, and 2 ms is two communication steps, room for
a contact solved in another order. Beside the pins, bounds from the physics: upright within
10 deg at the end, never over the far side.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from components.card import robot
from components.models.frames import exponential, matrix_rows
from components.models.righting_geometry import edge_normals, hand_in
from components.models.righting_model import PlaneNumerics, RollPlane
from components.plant.actuator import FlappingActuator
from components.plant.righting import RightingContact, far_tipping_angle, plane_body
from benchmarks.righting_sweep import run_point
from runner.run import simulate
from runner.scenario import Overrides, load_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
RIGHTING_TIME_S = {"self_righting": 0.326, "self_righting_right": 0.326,
                   "self_righting_front": 0.326}
TIME_TOLERANCE = 0.002  # s: two communication steps
UPRIGHT_COS = math.cos(robot.UPRIGHT_TOLERANCE)
LYING = math.radians(-82.87)  # the plane angle at rest on the module tips and feet


def run(name: str, *assignments: tuple[str, str], seed: int | None = None):
    """A righting scenario run with ``--set`` assignments."""
    return simulate(load_scenario(SCENARIOS / f"{name}.yaml",
                                  Overrides(tuple(assignments), seed=seed)), progress=False)


def lying(edge: int, angle: float) -> tuple[float, float, float, float]:
    """The attitude of a body turned about an edge's tipping axis by ``angle`` (yaw 0 axis)."""
    normal = edge_normals(robot.ARM_ANGLE)[edge]
    return exponential(tuple(angle * np.cross(normal, (0.0, 0.0, 1.0))))


@pytest.mark.parametrize("name", sorted(RIGHTING_TIME_S))
def test_rights_from_each_side(name: str) -> None:
    """Each edge: upright within 10 deg in one attempt, at the model's pinned time."""
    result = run(name)
    assert result.ok, result.error
    assert result.metrics["attempts"] == 1
    assert result.metrics["righting_time_s"] == pytest.approx(RIGHTING_TIME_S[name],
                                                              abs=TIME_TOLERANCE)
    assert result.metrics["upright_at_end"] > UPRIGHT_COS


@pytest.mark.parametrize("assignment", [("robot.friction_coefficient", "0.2"),
                                        ("robot.friction_coefficient", "0.8"),
                                        ("robot.winding_resistance", "0.3"),
                                        ("righting.drive_frequency", "25.1")])
def test_never_ends_over_the_far_side(assignment: tuple[str, str]) -> None:
    """At the ends of the tested range (low and high friction, a strong motor, full power) the
    robot ends upright: the cut leaves too little energy for the far barrier."""
    result = run("self_righting", assignment)
    assert result.ok, result.error
    assert result.metrics["upright_at_end"] > UPRIGHT_COS


@pytest.mark.parametrize("friction, resistance, offsets, pinned", [
    (0.2, 0.3, (-0.1, 0.0), 0.310), (0.2, 0.6, (0.1, 0.0), 0.405),
    (0.8, 0.3, (0.0, -0.1), 0.351), (0.8, 0.6, (0.0, 0.1), 0.410)])
def test_rights_at_the_corners_of_the_range(friction: float, resistance: float,
                                            offsets: tuple[float, float], pinned: float) -> None:
    """benchmarks/righting_sweep.py's range at its corners (friction, stall torque through the
    winding resistance, the start off its rest): one attempt, at the model's pinned time."""
    point = run_point(friction, resistance, offsets)
    assert point["ok"] and point["attempts"] == 1
    assert point["time"] == pytest.approx(pinned, abs=TIME_TOLERANCE)


def test_a_landing_on_the_side_rights_then_crawls() -> None:
    """The landing variant: down on its side, righted in one attempt, then crawling."""
    result = run("self_righting_landing")
    assert result.ok, result.error
    assert result.metrics["attempts"] == 1
    assert result.metrics["righting_time_s"] == pytest.approx(0.373, abs=TIME_TOLERANCE)
    assert result.metrics["lowest_upright_cos"] > -0.3  # rocked past lying, not onto its back
    assert result.metrics["crawl_distance_cm"] == pytest.approx(14.4, abs=1.0)
    assert result.metrics["upright_at_end"] > UPRIGHT_COS


def test_a_stalled_wing_makes_no_lift() -> None:
    """A crank loaded beyond its stall torque stops and its module lifts nothing (lift = k_F f)."""
    actuator = FlappingActuator("a")
    actuator.setup(0.0)
    actuator.initialize()
    actuator.throttle = (0.553, 0.553, 0.553)
    actuator.load_torque = (0.0, 0.05, 0.0)  # 50 mN m on the left crank: far over its stall
    for _ in range(200):
        actuator.do_step(0.0, 0.005)
    assert actuator.frequency[1] == 0.0 and actuator.lift[1] == 0.0
    assert actuator.lift[0] > 0.1  # the unloaded modules spin up and lift


def plane(edge: int = 0) -> RollPlane:
    """The card's roll plane of an edge."""
    parameters = RightingContact("r").parameters_view
    return RollPlane(plane_body(parameters, edge), PlaneNumerics(robot.RIGHTING_STEP,
                                                                 robot.RIGHTING_SOLVER_ITERATIONS,
                                                                 robot.RIGHTING_COLLISION_SLOP))


def test_hand_in_and_back_keep_the_attitude() -> None:
    """Hand-in of a body lying on the back-left edge finds that edge and its plane angle, and
    turning by 0 gives the attitude back (yaw untouched); an axis tilted beyond the limit is
    refused."""
    attitude = lying(0, LYING)
    frame = hand_in(attitude, robot.ARM_ANGLE, robot.HANDIN_MAX_AXIS_TILT)
    assert frame.edge == 0 and frame.angle == pytest.approx(LYING, abs=1e-12)
    assert np.allclose(frame.attitude(frame.angle), attitude, atol=1e-12)
    upright = np.array(matrix_rows(frame.attitude(0.0)))
    assert upright[2, 2] == pytest.approx(1.0, abs=1e-12)  # turned upright about the axis
    on_corner = exponential((0.0, 1.4, 0.0))  # pitched 80 deg onto the back module
    assert hand_in(on_corner, robot.ARM_ANGLE, robot.HANDIN_MAX_AXIS_TILT) is None


def test_hand_over_keeps_the_energy() -> None:
    """The hand-over carries the body's energy: the 3D state handed to the airframe has the
    plane body's rotational energy exactly (pure roll about the axis: 1/2 w.I w = 1/2 I_e
    beta'^2) and its translational energy up to the wing tips' share of the mass; over a free
    roll the plane loses energy to its contacts (inelastic, with friction) and gains none
    beyond its contact solver's error."""
    contact = RightingContact("c")
    contact.setup(0.0)
    contact.initialize()
    contact.quaternion, contact.position = lying(0, LYING), (0.0, 0.0, 0.0452)
    contact.body_rates = tuple(np.array(matrix_rows(lying(0, LYING))).T
                               @ (3.0 * np.cross(edge_normals(robot.ARM_ANGLE)[0], (0, 0, 1))))
    contact.on_ground, contact.crank_angle = 1.0, (4.712389,) * 3
    contact.do_step(0.0, 1e-3)
    start = contact.plane.energy()
    rates, inertia = np.asarray(contact.handover_body_rates), np.reshape(robot.INERTIA, (3, 3))
    state = contact.plane.state()
    assert 0.5 * rates @ inertia @ rates == pytest.approx(
        0.5 * contact.plane.layout.inertia * state.rate ** 2, rel=1e-9)
    speed = np.asarray(contact.handover_velocity)
    assert robot.MASS * (speed @ speed) == pytest.approx(
        contact.plane.layout.mass * (state.vx ** 2 + state.vz ** 2),
        rel=2.5 * robot.WING_TIP_MASS / robot.MASS)
    energies = [start]
    for _ in range(300):
        contact.do_step(0.0, 1e-3)
        energies.append(contact.plane.energy())
    # the contact solver's position correction lifts it by up to 4 uJ (measured), 0.1 % of
    # the 5.2 mJ barrier: 10 uJ is its bound
    assert max(energies) <= start + 1e-5 and energies[-1] < start


def test_far_tipping_angle_is_the_centre_of_mass_over_the_far_foot() -> None:
    """beta_far = atan(L / |w_foot|) = 65.65 deg for the card's layout."""
    angle = far_tipping_angle(RightingContact("r").parameters_view)
    assert math.degrees(angle) == pytest.approx(65.65, abs=0.01)


def test_card_derivations() -> None:
    """The righting card's derived values: the spar's 58 N/m, the roll inertia of the mass
    budget (docs/robot.md 9.2: ~8e-5 kg m2), the two barriers."""
    assert robot.WING_TIP_STIFFNESS == pytest.approx(57.96, abs=0.01)
    assert robot.ROLL_INERTIA == pytest.approx(8.3e-5, rel=0.01)
    assert robot.NEAR_BARRIER == pytest.approx(5.17e-3, rel=0.01)
    assert robot.FAR_BARRIER == pytest.approx(19.1e-3, rel=0.01)
    # the cut's margin keeps the landing under half the far barrier (its derivation)
    fall = robot.MASS * robot.STANDARD_GRAVITY * (math.hypot(*robot.RIGHTING_PIVOT)
                                                  + robot.RIGHTING_PIVOT[1])
    assert fall + robot.RIGHTING_ENERGY_MARGIN * robot.NEAR_BARRIER < robot.FAR_BARRIER / 2.0


def test_same_seed_same_result() -> None:
    """Two runs with one seed give the same rows to the bit."""
    first, second = run("self_righting", seed=3), run("self_righting", seed=3)
    assert np.array_equal(first.record, second.record)


def test_state_snapshot_continues_bitwise() -> None:
    """get_state/set_state of a RightingContact in the middle of a righting: a restored copy
    steps on exactly as the original (the pymunk space is copied whole)."""
    contact = RightingContact("c")
    contact.setup(0.0)
    contact.initialize()
    contact.quaternion = lying(0, LYING)
    contact.position = (0.0, 0.0, 0.0452)
    contact.on_ground = 1.0
    contact.crank_angle = (0.0, 4.0, 4.0)
    contact.frequency = (0.0, 10.0, 10.0)
    for _ in range(20):
        contact.do_step(0.0, 1e-3)
    snapshot = contact.get_state()
    after = [contact.do_step(0.0, 1e-3) or contact.outputs.copy() for _ in range(20)]
    contact.set_state(snapshot)
    again = [contact.do_step(0.0, 1e-3) or contact.outputs.copy() for _ in range(20)]
    assert contact.handover == 1.0
    assert np.array_equal(np.array(after), np.array(again))
