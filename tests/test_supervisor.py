"""ModeSupervisor: routing, slew limit, switches on command and on state, charge rule, refusals."""
from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

from components.card import robot as card
from components.control.attitude import AttitudeController
from components.control.mixer import FrequencyDrive, Mixer
from components.control.supervisor import Cause, Mode, ModeSupervisor, allowed
from runner.master import System

H = 0.01  # s: the 100 Hz control loop
SLEW_STEP = card.SUPERVISOR_SLEW_RATE * H  # Hz: the most a command may move in one step
CRAWL = (0.0, card.GROUND_MAX_FREQUENCY, card.GROUND_MAX_FREQUENCY)  # the ground drive limit
HOVER = (card.HOVER_FREQUENCY,) * 3
OFF = (0.0, 0.0, 0.0)
FLIGHT_CHARGE = card.FLIGHT_CURRENT * card.MINIMUM_FLIGHT_TIME  # C
CRAWL_CHARGE = card.CRAWL_CURRENT * card.MINIMUM_CRAWL_TIME  # C
TILTED = math.radians(70.0)  # beyond the tip-over angle
COMMAND = ModeSupervisor().index("frequency_command")  # its columns in the outputs


def supervisor(**params) -> ModeSupervisor:
    """A ModeSupervisor set up and initialised at t0 = 0, on the ground, full charge, the
    flight stack asking for hover and the ground controller for the drive limit."""
    component = ModeSupervisor(params=params)
    component.setup(0.0)
    component.on_ground = 1.0
    component.flight_frequency = HOVER
    component.ground_frequency = CRAWL
    component.initialize()
    return component


def run(component: ModeSupervisor, seconds: float, **inputs) -> np.ndarray:
    """Set inputs, step for ``seconds``: every output after each step, a row a step."""
    for name, value in inputs.items():
        setattr(component, name, value)
    trace = []
    for _ in range(round(seconds / H)):
        component.do_step(0.0, H)
        trace.append(component.outputs.copy())
    return np.array(trace)


def commands(component: ModeSupervisor, seconds: float, **inputs) -> np.ndarray:
    """``run``'s frequency commands, led by the command before the first step."""
    start = component.frequency_command.copy()
    return np.vstack([start, run(component, seconds, **inputs)[:, COMMAND]])


def settle(component: ModeSupervisor, **inputs) -> ModeSupervisor:
    """Step long enough for any switch to be confirmed and the command to arrive."""
    run(component, 0.5, **inputs)
    return component


def brought_to(mode: Mode, **params) -> ModeSupervisor:
    """A supervisor taken to ``mode`` the way a mission would, its inputs then holding it."""
    component = supervisor(**params)
    if mode in (Mode.FLY, Mode.LAND):
        settle(component, request=Mode.TAKEOFF)
        settle(component, on_ground=0.0)  # lift-off: takeoff -> fly
    if mode is not Mode.FLY:
        settle(component, request=mode)  # idle: already there
    assert component.mode == mode
    return component


# ----- routing and arming -------------------------------------------------------------------
@pytest.mark.parametrize("mode, routed", [(Mode.IDLE, OFF), (Mode.CRAWL, CRAWL),
                                          (Mode.TAKEOFF, HOVER), (Mode.FLY, HOVER),
                                          (Mode.LAND, HOVER), (Mode.RIGHTING, OFF)],
                         ids=lambda v: v.name if isinstance(v, Mode) else None)
def test_each_mode_routes_its_stack(mode, routed):
    component = brought_to(mode)
    assert component.frequency_command == pytest.approx(routed)


@pytest.mark.parametrize("mode", list(Mode), ids=lambda m: m.name)
def test_arming_flags_follow_the_mode(mode):
    component = brought_to(mode)
    assert component.flight_armed == float(mode in (Mode.TAKEOFF, Mode.FLY, Mode.LAND))
    assert component.ground_armed == float(mode is Mode.CRAWL)


def test_initialisation_starts_in_the_initial_mode_at_its_routed_command():
    component = supervisor(initial_mode=int(Mode.FLY))
    assert component.mode == Mode.FLY and component.flight_armed == 1.0
    assert component.frequency_command == pytest.approx(HOVER)  # no slew before t0
    assert component.events == 0.0
    settle(component, request=Mode.FLY, on_ground=0.0)
    assert component.mode == Mode.FLY and component.events == 0.0  # its own request: nothing


def test_a_first_request_other_than_the_initial_mode_is_a_switch_command():
    component = supervisor(initial_mode=int(Mode.CRAWL))
    settle(component)  # request left at 0: idle
    assert component.mode == Mode.IDLE and component.last_cause == Cause.REQUEST


# ----- slew limit ---------------------------------------------------------------------------
def test_crawl_to_takeoff_ramps_the_command_at_the_slew_rate():
    component = brought_to(Mode.CRAWL)
    trace = commands(component, 0.5, request=Mode.TAKEOFF)
    assert np.max(np.abs(np.diff(trace, axis=0))) <= SLEW_STEP * (1.0 + 1e-12)
    arrived = np.flatnonzero(np.isclose(trace[:, 1], card.HOVER_FREQUENCY))[0] * H
    assert arrived >= (card.HOVER_FREQUENCY - card.GROUND_MAX_FREQUENCY) / card.SUPERVISOR_SLEW_RATE
    assert arrived == pytest.approx(0.07)  # 8.65 Hz at 1.44 Hz a step: 7 steps
    assert trace[-1] == pytest.approx(HOVER)  # the back module ramps from 0: it got there too


def test_no_switch_of_a_whole_mission_steps_the_command():
    component = supervisor()
    trace = np.vstack([commands(component, 0.5, **inputs) for inputs in (
        {"request": Mode.CRAWL}, {"request": Mode.TAKEOFF}, {"on_ground": 0.0},
        {"request": Mode.LAND}, {"on_ground": 1.0}, {"request": Mode.TAKEOFF},
        {"request": Mode.IDLE})])
    assert component.events == 7.0  # crawl, takeoff, fly, land, crawl, takeoff, idle
    assert np.max(np.abs(np.diff(trace, axis=0))) <= SLEW_STEP * (1.0 + 1e-12)


# ----- switches on state --------------------------------------------------------------------
def test_takeoff_becomes_fly_once_lift_off_is_confirmed():
    component = brought_to(Mode.TAKEOFF)
    events = component.events
    run(component, 0.03, on_ground=0.0)  # a hop on the lift swing: not yet off
    run(component, 0.01, on_ground=1.0)
    run(component, card.LIFTOFF_CONFIRM_TIME - H, on_ground=0.0)
    assert component.mode == Mode.TAKEOFF
    run(component, H)
    assert component.mode == Mode.FLY and component.last_cause == Cause.LIFT_OFF
    assert component.events == events + 1 and component.flight_armed == 1.0


def test_land_becomes_crawl_once_touch_down_is_confirmed():
    component = brought_to(Mode.LAND)
    run(component, card.TOUCHDOWN_CONFIRM_TIME - H, on_ground=1.0)
    assert component.mode == Mode.LAND
    run(component, H)
    assert component.mode == Mode.CRAWL and component.last_cause == Cause.TOUCH_DOWN
    assert component.ground_armed == 1.0 and component.flight_armed == 0.0
    assert settle(component).frequency_command == pytest.approx(CRAWL)


def test_land_into_idle_when_asked_or_when_the_charge_cannot_crawl():
    asked = settle(brought_to(Mode.LAND, land_into=int(Mode.IDLE)), on_ground=1.0)
    assert asked.mode == Mode.IDLE and asked.last_cause == Cause.TOUCH_DOWN
    drained = brought_to(Mode.LAND)
    settle(drained, soc=card.RESERVE_SOC + 0.5 * CRAWL_CHARGE / card.BATTERY_CAPACITY,
           on_ground=1.0)
    assert drained.mode == Mode.IDLE and drained.last_cause == Cause.BATTERY
    assert drained.refusals == 0.0  # no request was refused


def test_tip_over_on_the_ground_cuts_the_drive_at_once_then_goes_to_righting():
    component = brought_to(Mode.CRAWL)
    events = component.events
    trace = commands(component, card.TIPOVER_CONFIRM_TIME - H, roll=TILTED)
    assert component.mode == Mode.CRAWL and component.drive_cut == 1.0
    assert trace[0] == pytest.approx(CRAWL) and np.all(trace[1:] == 0.0)  # the first sample
    run(component, 0.5)
    assert component.mode == Mode.RIGHTING and component.last_cause == Cause.TIPPED_OVER
    assert (component.events, component.refusals) == (events + 1, 0.0)
    assert component.refusal_reason == 0.0  # a switch on state, not a refusal
    assert component.drive_cut == 0.0  # righting drives on its side
    assert component.ground_armed == 0.0 and component.flight_armed == 0.0


def test_the_cut_holds_past_the_static_tipping_angle_only_on_the_ground():
    """Beyond the static tipping angle (47.8 deg tilt, below the tip-over's 60) the drive is
    off with no switch; back under it the command comes back slew-limited; in the air no cut."""
    falling = math.radians(50.0)
    half = math.acos(math.cos(falling) ** 0.5)  # roll = pitch: a 50 deg tilt
    component = settle(brought_to(Mode.CRAWL), roll=half, pitch=half)
    assert component.mode == Mode.CRAWL and component.frequency_command == pytest.approx(OFF)
    trace = commands(component, 0.2, roll=0.0, pitch=0.0)
    assert component.drive_cut == 0.0
    assert np.max(np.abs(np.diff(trace, axis=0))) <= SLEW_STEP * (1.0 + 1e-12)
    flying = settle(brought_to(Mode.FLY), roll=half, pitch=half, on_ground=0.0)
    assert flying.drive_cut == 0.0 and flying.frequency_command == pytest.approx(HOVER)


def test_tilt_in_the_air_or_below_the_angle_is_no_tip_over():
    flying = settle(brought_to(Mode.FLY), pitch=TILTED)  # off the ground
    assert flying.mode == Mode.FLY
    leaning = settle(brought_to(Mode.CRAWL), roll=0.9 * card.TIPOVER_ANGLE,
                     pitch=-0.9 * card.TIPOVER_ANGLE)
    assert leaning.mode == Mode.CRAWL


# ----- switches on command and refusals -----------------------------------------------------
TRANSITIONS = {(Mode.IDLE, Mode.CRAWL), (Mode.IDLE, Mode.TAKEOFF), (Mode.CRAWL, Mode.IDLE),
               (Mode.CRAWL, Mode.TAKEOFF), (Mode.TAKEOFF, Mode.FLY), (Mode.TAKEOFF, Mode.LAND),
               (Mode.FLY, Mode.LAND), (Mode.LAND, Mode.CRAWL), (Mode.LAND, Mode.IDLE),
               (Mode.RIGHTING, Mode.IDLE), (Mode.RIGHTING, Mode.CRAWL)}


def test_the_allowed_transitions_are_the_contracts():
    for current in Mode:
        for target in set(Mode) - {current}:
            expected = (current, target) in TRANSITIONS or target in (Mode.IDLE, Mode.RIGHTING)
            assert allowed(current, target) == expected, (current, target)


def test_too_little_charge_refuses_takeoff_once_and_stays_in_crawl():
    component = brought_to(Mode.CRAWL)
    events = component.events
    short = card.RESERVE_SOC + FLIGHT_CHARGE / card.BATTERY_CAPACITY - 1e-6
    run(component, H, soc=short, request=Mode.TAKEOFF)
    assert component.mode == Mode.CRAWL and component.refusal_reason == Cause.BATTERY
    assert (component.refusals, component.events) == (1.0, events + 1)
    settle(component)  # the request stays: it is not counted again
    assert (component.refusals, component.events) == (1.0, events + 1)
    assert component.frequency_command == pytest.approx(CRAWL)


def test_just_enough_charge_takes_takeoff_and_crawl_has_its_own_rule():
    enough = settle(brought_to(Mode.CRAWL), request=Mode.TAKEOFF,
                    soc=card.RESERVE_SOC + FLIGHT_CHARGE / card.BATTERY_CAPACITY)
    assert enough.mode == Mode.TAKEOFF and enough.refusal_reason == 0.0
    short = card.RESERVE_SOC + CRAWL_CHARGE / card.BATTERY_CAPACITY - 1e-6
    idle = settle(supervisor(), request=Mode.CRAWL, soc=short)
    assert idle.mode == Mode.IDLE and idle.refusal_reason == Cause.BATTERY


def test_a_refused_request_asked_again_counts_again():
    component = settle(supervisor(), request=Mode.FLY)
    for request in (Mode.IDLE, Mode.FLY):  # away (nothing: already idle) and back
        settle(component, request=request)
    assert component.refusals == 2.0 and component.events == 2.0


def test_a_switch_not_allowed_is_refused_with_reason_3():
    component = brought_to(Mode.FLY)
    settle(component, request=Mode.CRAWL)
    assert component.mode == Mode.FLY and component.refusal_reason == Cause.NOT_ALLOWED
    assert component.last_cause == Cause.NOT_ALLOWED and component.refusals == 1.0
    settle(component, request=Mode.LAND)
    assert component.mode == Mode.LAND and component.refusal_reason == 0.0


def test_tipped_over_refuses_crawl_and_takeoff_until_righting_is_asked():
    component = settle(supervisor(), roll=TILTED)  # idle does not right itself
    assert component.mode == Mode.IDLE
    for request in (Mode.CRAWL, Mode.TAKEOFF):
        settle(component, request=request)
        assert component.mode == Mode.IDLE and component.refusal_reason == Cause.TIPPED_OVER
    settle(component, request=Mode.RIGHTING)
    assert component.mode == Mode.RIGHTING and component.refusal_reason == 0.0
    settle(component, request=Mode.CRAWL)
    assert component.mode == Mode.RIGHTING  # still lying over
    settle(component, roll=0.0, request=Mode.IDLE)
    settle(component, request=Mode.CRAWL)
    assert component.mode == Mode.CRAWL and component.refusals == 3.0


@pytest.mark.parametrize("value", [7.0, -1.0, math.nan])
def test_a_request_of_no_mode_is_refused_with_reason_4(value):
    component = settle(supervisor(), request=value)
    assert component.mode == Mode.IDLE and component.refusal_reason == Cause.NO_SUCH_MODE
    assert component.refusals == 1.0


def test_a_request_for_the_current_mode_is_nothing():
    component = brought_to(Mode.FLY)  # takeoff became fly on its own: request 2 stands
    events = component.events
    settle(component, request=Mode.FLY)
    settle(component, request=Mode.FLY + 0.2)  # rounds to the same mode
    assert (component.mode, component.events, component.refusals) == (Mode.FLY, events, 0.0)


# ----- contract -----------------------------------------------------------------------------
def test_feedthrough_only_from_the_three_frequency_commands():
    feedthrough = ModeSupervisor().feedthrough()
    assert set(feedthrough.pop("frequency_command")) == {"flight_frequency", "ground_frequency",
                                                          "righting_frequency"}
    assert all(inputs == () for inputs in feedthrough.values())


def test_no_algebraic_loop_through_the_flight_stack_it_arms():
    system = System([AttitudeController("attitude"), Mixer("mixer"), ModeSupervisor("supervisor"),
                     FrequencyDrive("drive")],
                    [("attitude.thrust", "mixer.thrust"), ("attitude.torque", "mixer.torque"),
                     ("mixer.frequency_command", "supervisor.flight_frequency"),
                     ("supervisor.frequency_command", "drive.frequency_command"),
                     ("supervisor.flight_armed", "attitude.armed")])
    assert system.loops() == []
    order = [system.names[i] for group in system.groups for i in group.members]
    assert order.index("mixer") < order.index("supervisor") < order.index("drive")


def mission(component: ModeSupervisor) -> np.ndarray:
    """A crawl, a refused flight, a tip-over and a righting request: every output after each
    step."""
    return np.vstack([run(component, 0.3, **inputs) for inputs in (
        {"request": Mode.CRAWL}, {"request": Mode.FLY}, {"roll": TILTED},
        {"request": Mode.RIGHTING})])


def test_same_inputs_same_outputs():
    assert np.array_equal(mission(supervisor()), mission(supervisor()))


def test_state_round_trip_and_pickling():
    component = settle(supervisor(), request=Mode.CRAWL)
    run(component, 0.1, roll=TILTED)  # halfway to a tip-over: a timer running
    saved, copied = component.get_state(), pickle.loads(pickle.dumps(component))
    after = mission(component)
    component.set_state(saved)
    assert np.array_equal(mission(component), after)
    assert np.array_equal(mission(copied), after)


def test_bad_parameters_are_named():
    for params, name in (({"initial_mode": 6}, "initial_mode"), ({"land_into": 3}, "land_into"),
                         ({"slew_rate": 0.0}, "slew_rate")):
        with pytest.raises(ValueError, match=name):
            supervisor(**params)


# ----- the card's choices -------------------------------------------------------------------
def test_the_cards_thresholds_outlast_the_time_scales_and_angles_they_are_set_against():
    assert card.SUPERVISOR_SLEW_RATE == pytest.approx(143.75578877676452, rel=1e-9)  # Hz/s
    assert card.LIFTOFF_CONFIRM_TIME > 1.0 / (2.0 * card.HOVER_FREQUENCY)  # 2f lift swing
    bounce = 2.0 * math.pi / math.sqrt(3.0 * card.CONTACT_STIFFNESS / card.MASS)
    assert card.TOUCHDOWN_CONFIRM_TIME > bounce == pytest.approx(0.063, abs=5e-4)
    altitude_tilt = math.acos(card.MASS * card.STANDARD_GRAVITY / card.FULL_LIFT)
    feet = np.reshape(card.FOOT_POINTS, (3, 3))
    static_tip = math.atan2(-feet[0, 0], -feet[0, 2])  # over the front feet's edge
    assert math.degrees(static_tip) == pytest.approx(48.0, abs=0.5)
    assert card.TIPOVER_ANGLE > max(altitude_tilt, static_tip)


def test_righting_routes_the_righting_commands_and_ends_when_righted():
    """In righting the righting controller's commands reach the drive and it is armed; once it
    reports the robot upright the supervisor goes on into ``righted_into`` (crawl here)."""
    supervisor = ModeSupervisor("s", {"initial_mode": 5, "righted_into": 1})
    supervisor.setup(0.0)
    supervisor.request = 5.0
    supervisor.on_ground = 1.0
    supervisor.righting_frequency = (17.0, 17.0, 0.0)
    supervisor.initialize()
    assert supervisor.righting_armed == 1.0 and supervisor.frequency_command[0] == 17.0
    supervisor.righting_done = 1.0
    supervisor.do_step(0.0, 0.01)
    assert supervisor.mode == 1.0 and supervisor.last_cause == 8.0
    assert supervisor.righting_armed == 0.0
