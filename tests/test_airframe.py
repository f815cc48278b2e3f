"""The airframe and its rigid-body model: conservation laws, contact, drag, allocation."""
from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

from components.models import rigid_body as model
from components.models import frames
from components.card import robot
from components.plant.airframe import HANDOVER, Airframe
from components.base import INPUT, OUTPUT
from components.layout import port_layout

H = 0.005  # s, communication step (5 RK4 substeps)
WEIGHT = robot.MASS * robot.STANDARD_GRAVITY
IN_THE_AIR = {"start_on_ground": False, "initial_position": (0.0, 0.0, 10.0)}
# Pinned figures of the model, beside the bounds and the facts' tolerances: the CasADi model
# steps deterministically (its C kernel and CasADi's own evaluation agree to the bit), so
# rel 1e-6 allows rounding-level changes only.
PIN = 1e-6


def make(**params) -> Airframe:
    """An airframe set up and initialised at t = 0."""
    airframe = Airframe("airframe", params)
    airframe.setup(0.0)
    airframe.initialize()
    return airframe


def run(airframe: Airframe, seconds: float, h: float = H) -> None:
    for k in range(round(seconds / h)):
        airframe.do_step(k * h, h)


def set_rates(airframe: Airframe, rates) -> None:
    state = airframe.get_state()
    state["state"][10:13] = rates
    airframe.set_state(state)


def vector(value) -> np.ndarray:
    """A flat float array of a CasADi value."""
    return np.asarray(value, dtype=float).ravel()


def rotation(q) -> np.ndarray:
    return np.array(frames.rotation(q))


def card_parameters(**overrides) -> np.ndarray:
    return model.pack(model.PARAMETERS, {**Airframe("a").model_parameters(), **overrides})


def test_ports_follow_the_model_layout():
    """The model's inputs come first (the compiled step reads that part), then the hand-over's."""
    inputs = port_layout(Airframe, INPUT)
    assert inputs[:len(model.INPUTS)] == model.INPUTS
    assert [name for name, _ in inputs[len(model.INPUTS):]] == list(HANDOVER)
    assert port_layout(Airframe, OUTPUT) == model.OUTPUTS


# ----- free body ----------------------------------------------------------------------------
def test_torque_free_body_conserves_energy_and_angular_momentum():
    inertia = (8e-5, 1e-5, -5e-6, 1e-5, 9e-5, 2e-6, -5e-6, 2e-6, 1.6e-4)
    airframe = make(**IN_THE_AIR, gravity=0.0, drag_coefficient=0.0, yaw_damping=0.0,
                    inertia=inertia)
    set_rates(airframe, [3.0, -2.0, 5.0])
    matrix = np.reshape(inertia, (3, 3))

    def invariants():
        state = airframe.get_state()["state"]
        rates = state[10:13]
        return 0.5 * rates @ matrix @ rates, rotation(state[6:10]) @ matrix @ rates

    energy0, momentum0 = invariants()
    run(airframe, 2.0, h=0.01)
    energy, momentum = invariants()
    assert energy == pytest.approx(energy0, rel=1e-8)
    assert np.allclose(momentum, momentum0, rtol=0, atol=1e-8 * np.linalg.norm(momentum0))
    assert np.allclose(airframe.velocity, 0.0) and airframe.position[2] == 10.0


def test_constant_yaw_torque_settles_at_the_damped_drift_rate():
    airframe = make(**IN_THE_AIR, gravity=0.0)
    airframe.yaw_torque = robot.YAW_TORQUE
    run(airframe, 3.0)  # 8 time constants Izz / c_yaw
    assert airframe.body_rates[2] == pytest.approx(robot.YAW_TORQUE / robot.YAW_DAMPING, rel=1e-3)


def test_free_fall_matches_half_g_t_squared():
    airframe = make(**IN_THE_AIR, drag_coefficient=0.0)
    run(airframe, 1.0)
    g = robot.STANDARD_GRAVITY
    assert airframe.position[2] == pytest.approx(10.0 - g / 2, abs=1e-12)
    assert airframe.velocity[2] == pytest.approx(-g, abs=1e-12)
    assert airframe.acceleration == pytest.approx([0.0, 0.0, -g], abs=1e-12)
    assert airframe.specific_force == pytest.approx([0.0, 0.0, 0.0], abs=1e-12)
    assert airframe.on_ground == 0.0


def test_fall_with_drag_matches_the_linear_drag_solution():
    airframe = make(**IN_THE_AIR)
    run(airframe, 1.0)
    rate = robot.DRAG_COEFFICIENT / robot.MASS
    terminal = robot.STANDARD_GRAVITY / rate
    assert airframe.velocity[2] == pytest.approx(-terminal * (1 - math.exp(-rate)), abs=1e-10)


# ----- ground -------------------------------------------------------------------------------
def test_resting_on_the_feet_is_still_for_10_s():
    airframe = make()
    start, heights = airframe.position.copy(), []
    for k in range(round(10.0 / H)):
        airframe.do_step(k * H, H)
        heights.append(airframe.position[2])
        assert np.abs(airframe.velocity).max() < 1e-9 and airframe.on_ground == 1.0
    assert np.abs(airframe.position - start).max() < 1e-7  # far below the 0.1 mm allowed
    assert np.std(heights) < 1e-10
    assert airframe.foot_normal_force.sum() == pytest.approx(WEIGHT, rel=1e-9)
    assert airframe.pitch == pytest.approx(
        math.atan(robot.REAR_LEG_RAISE / (1.5 * robot.FOOT_RADIUS)), abs=1e-3)
    assert airframe.pitch == pytest.approx(0.02501076509301704, rel=PIN)  # the model's, rad
    assert airframe.position[2] == pytest.approx(0.034570422569596894, rel=PIN)  # m


def test_resting_state_sinks_each_foot_by_about_a_millimetre():
    airframe = make()
    feet = np.reshape(robot.FOOT_POINTS, (3, 3))
    state = airframe.get_state()["state"]
    heights = state[2] + (rotation(state[6:10]) @ feet.T)[2]
    assert heights == pytest.approx(-robot.CONTACT_SINK * np.ones(3), abs=1e-4)
    assert heights == pytest.approx(  # the model's, m
        [-0.0009889945888455903, -0.0009889945888455903, -0.001022010822308822], rel=PIN)


@pytest.mark.parametrize("share, airborne", [(0.98, False), (1.02, True)])
def test_lift_off_only_when_lift_exceeds_weight(share, airborne):
    """Lift rising over 0.2 s (a motor's spin-up), then held at share x weight.

    A step of nearly the full weight would throw the body off its 1-mm springs (their stored
    energy), so the rise is gradual, as it is on the robot.
    """
    airframe = make()
    grounded = []
    for k in range(round(2.0 / H)):
        airframe.lift[:] = min(1.0, k * H / 0.2) * share * WEIGHT / 3
        airframe.do_step(k * H, H)
        grounded.append(airframe.on_ground)
    assert (airframe.on_ground == 0.0) == airborne
    assert min(grounded) == (0.0 if airborne else 1.0)


def test_lift_off_happens_as_a_slow_ramp_passes_the_weight():
    airframe = make()
    for k in range(round(4.0 / H)):
        total = WEIGHT * (0.9 + 0.05 * k * H)  # 5 % of the weight per second
        airframe.lift[:] = total / 3
        airframe.do_step(k * H, H)
        if airframe.on_ground == 0.0:
            break
    assert WEIGHT < total < 1.005 * WEIGHT
    # the model's figure: off at 1.001 W, the 404th step of 0.025 % W
    assert total / WEIGHT == pytest.approx(1.001, rel=PIN)


def test_landing_comes_to_rest_in_the_resting_pose():
    rest = make().get_state()["state"]
    airframe = make(start_on_ground=False, initial_position=(0.0, 0.0, 0.2))
    run(airframe, 3.0)
    assert airframe.on_ground == 1.0
    assert np.abs(airframe.velocity).max() < 1e-6
    assert np.abs(airframe.body_rates).max() < 1e-5
    assert airframe.position[2] == pytest.approx(rest[2], abs=1e-6)
    assert airframe.foot_normal_force.sum() == pytest.approx(WEIGHT, rel=1e-4)


def test_traction_drives_the_body_over_the_ground():
    airframe = make(initial_yaw=0.7)
    airframe.traction_velocity[:] = (0.05, 0.0)
    airframe.traction_yaw_rate = 0.3
    run(airframe, 1.0)
    heading = airframe.yaw
    along_x_c = airframe.velocity[0] * math.cos(heading) + airframe.velocity[1] * math.sin(heading)
    assert along_x_c == pytest.approx(0.05, rel=0.01)
    assert airframe.body_rates[2] == pytest.approx(0.3, rel=0.01)
    # the model's figures: the bristles' lag behind the targets, m/s and rad/s
    assert along_x_c == pytest.approx(0.049984827918644656, rel=PIN)
    assert airframe.body_rates[2] == pytest.approx(0.29993989569723994, rel=PIN)


# ----- flight -------------------------------------------------------------------------------
def test_a_push_below_friction_holds_the_feet_without_creep():
    """A 2 mN breeze (drag c_D w), a fiftieth of mu m g: the bristles take it elastically and
    the robot does not creep (a regularised Coulomb law slides at v_eps F / (mu N))."""
    airframe = make()
    airframe.wind[:] = (0.03, 0.0, 0.0)
    run(airframe, 1.0)
    settled = airframe.position.copy()
    run(airframe, 10.0)
    assert np.abs(airframe.position - settled).max() < 1e-7
    assert np.abs(settled[:2]).max() < 2e-5  # the bristles' elastic give, F / (3 sigma_0)
    assert settled[0] == pytest.approx(8.031387015218548e-06, rel=PIN)  # the model's give, m


def test_a_push_beyond_friction_slides_at_the_coulomb_level():
    """A 3 m/s wind pushes c_D (w - v) against the sliding friction mu m g: the robot slides at
    v = w - mu m g / c_D."""
    airframe = make()
    airframe.wind[:] = (3.0, 0.0, 0.0)
    run(airframe, 4.0)
    coulomb = robot.FRICTION_COEFFICIENT * WEIGHT
    expected = 3.0 - coulomb / robot.DRAG_COEFFICIENT
    assert airframe.velocity[0] == pytest.approx(expected, rel=0.02)
    assert airframe.velocity[0] == pytest.approx(0.9094108838826634, rel=PIN)  # the model's
    assert airframe.on_ground == 1.0


def test_drag_calibration_gives_the_max_level_speed():
    tilt = math.acos(WEIGHT / robot.FULL_LIFT)
    airframe = make(**IN_THE_AIR)
    state = airframe.get_state()
    state["state"][6:10] = vector(frames.from_euler_zxy(0.0, tilt, 0.0))
    airframe.set_state(state)
    airframe.lift[:] = robot.MAX_LIFT
    run(airframe, 8.0, h=0.01)  # 15 time constants m / c_D
    assert airframe.velocity[0] == pytest.approx(robot.MAX_LEVEL_SPEED, abs=1e-4)
    assert airframe.velocity[0] == pytest.approx(5.499998341390529, rel=PIN)  # the model's
    assert abs(airframe.velocity[2]) < 1e-9 and abs(airframe.position[2] - 10.0) < 1e-9


def test_max_level_speed_is_an_equilibrium_of_the_model():
    tilt = math.acos(WEIGHT / robot.FULL_LIFT)
    x = model.rigid_state([0, 0, 10], [robot.MAX_LEVEL_SPEED, 0, 0],
                          vector(frames.from_euler_zxy(0.0, tilt, 0.0)), [0, 0, 0])
    u = model.pack(model.INPUTS, _zero_inputs() | {"lift": [robot.MAX_LIFT] * 3})
    xdot = vector(model.dynamics()(x, u, card_parameters()))
    assert np.abs(xdot[3:6]).max() < 1e-12


def _zero_inputs() -> dict[str, list[float]]:
    """Every model input at zero, by name."""
    return {name: [0.0] * width for name, width in model.INPUTS}


def _air_response(lift, yaw_torque=0.0, attitude=(1.0, 0.0, 0.0, 0.0)):
    """Net force (W) and body torque from the model at rest in the air."""
    p = card_parameters(gravity=0.0)
    x = model.rigid_state([0, 0, 10], [0, 0, 0], attitude, [0, 0, 0])
    u = model.pack(model.INPUTS, _zero_inputs() | {"lift": lift, "yaw_torque": yaw_torque})
    xdot = vector(model.dynamics()(x, u, p))
    inertia = np.reshape(robot.INERTIA, (3, 3))
    return robot.MASS * xdot[3:6], inertia @ xdot[10:13]


def test_equal_lifts_give_no_torque():
    attitude = vector(frames.from_euler_zxy(0.4, -0.3, 1.2))
    force, torque = _air_response([0.12] * 3, attitude=attitude)
    assert np.abs(torque).max() < 1e-15
    assert force == pytest.approx(0.36 * rotation(attitude)[:, 2], abs=1e-15)


def test_module_torques_match_the_allocation_matrix():
    L, a = robot.ARM_LENGTH, robot.ARM_ANGLE
    allocation = np.array([[1.0, 1.0, 1.0],  # docs/robot.md section 2 with kF = 1 (per newton)
                           [0.0, -math.sin(a) * L, math.sin(a) * L],
                           [-L, math.cos(a) * L, math.cos(a) * L]])
    for module in range(3):
        force, torque = _air_response(np.eye(3)[module])
        assert [force[2], torque[0], torque[1]] == pytest.approx(allocation[:, module], abs=1e-15)
        assert torque[2] == pytest.approx(0.0, abs=1e-15)
    _, torque = _air_response([0, 0, 0], yaw_torque=1e-5)
    assert torque == pytest.approx([0.0, 0.0, 1e-5], abs=1e-18)


def test_linearization_matches_finite_differences():
    rest = make().get_state()["state"]
    u, p = np.full(model.size(model.INPUTS), 0.01), card_parameters()
    A, B = model.linearize(rest, u, p)
    f = model.dynamics()
    step = 1e-7
    for column in (2, 7, 11):
        dx = np.zeros(rest.size)
        dx[column] = step
        numeric = (vector(f(rest + dx, u, p)) - vector(f(rest - dx, u, p))) / (2 * step)
        assert A[:, column] == pytest.approx(numeric, rel=1e-5, abs=1e-5)
    assert B[5, 0:3] == pytest.approx(np.full(3, rotation(rest[6:10])[2, 2] / robot.MASS))


# ----- state and pickling -------------------------------------------------------------------
def test_get_and_set_state_replay_a_trajectory():
    airframe = make(start_on_ground=False, initial_position=(0.0, 0.0, 0.05))
    airframe.lift[:] = (0.13, 0.12, 0.11)
    run(airframe, 0.1)
    snapshot = airframe.get_state()
    run(airframe, 0.5)
    first = airframe.outputs.copy()
    airframe.set_state(snapshot)
    run(airframe, 0.5)
    assert np.array_equal(airframe.outputs, first)


def test_pickle_round_trip_continues_identically():
    airframe = make()
    airframe.lift[:] = (0.15, 0.13, 0.14)
    run(airframe, 0.2)
    copy = pickle.loads(pickle.dumps(airframe))
    run(airframe, 0.3)
    run(copy, 0.3)
    assert np.array_equal(airframe.outputs, copy.outputs)
