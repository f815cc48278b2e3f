"""The multi-modal mission (docs/robot.md 7.5) as one run: every phase reached, the hand-overs
between the modes smooth, the figures the model gives, same seed same result."""
from __future__ import annotations

import numpy as np
import pytest

from components.card import robot
from runner.run import simulate
from runner.scenario import Overrides, load_scenario

MISSION = "scenarios/mission.yaml"
PHASES = ["align", "crawl_out", "takeoff", "fly", "land", "crawl_on"]
CRAWL, TAKEOFF, FLY, LAND = 1.0, 2.0, 3.0, 4.0
# the figures the mission gives (seed 0, table crawl); the crawl's gait scatters +-2 % under
# tiny numerical changes and the flight starts where the crawl ended, so 5 % (10 % on the
# small cross-track and landing errors); the clearance is the plan's, 0.15 m asked for
FIGURES = {"crawl_out_crosstrack_rmse_m": (0.0023828817115714744, 0.10),
           "crawl_on_crosstrack_rmse_m": (0.026715084300255404, 0.10),
           "takeoff_time_s": (1.9400000000000013, 0.05),
           "flight_position_rmse_m": (0.23657106364254396, 0.05),
           "flight_max_error_m": (0.34518622898983414, 0.05),
           "min_clearance_m": (0.19993209099653075, 0.05),
           "landing_error_m": (0.02365477192946239, 0.10),
           "crawl_out_charge_mah": (7.889780751842561, 0.05),
           "takeoff_charge_mah": (1.7704873378258097, 0.05),
           "fly_charge_mah": (2.128309790195999, 0.05),
           "land_charge_mah": (2.906502005077161, 0.05),
           "crawl_on_charge_mah": (5.023647498878493, 0.05),
           "total_time_s": (52.59, 0.05),
           "mode_changes": (5.0, 0.0), "refusals": (0.0, 0.0)}


@pytest.fixture(scope="module")
def mission():
    return simulate(load_scenario(MISSION), progress=False)


def column(result, name: str) -> np.ndarray:
    return result.record[:, 1 + result.record_names.index(name)]


def test_the_mission_reaches_every_phase_on_its_condition(mission):
    assert mission.ok, mission.error
    assert [p.name for p in mission.phases] == PHASES
    assert all(p.ok for p in mission.phases)
    assert [p.reason for p in mission.phases[1:]] == ["condition"] * 5


def test_the_mission_gives_its_figures(mission):
    for name, (value, tolerance) in FIGURES.items():
        assert mission.metrics[name] == pytest.approx(value, rel=tolerance), name
    assert mission.metrics["min_clearance_m"] >= 0.1  # the least clearance
    assert mission.metrics["landing_error_m"] < 0.1  # on the pad


def test_the_supervisor_passes_every_mode_in_order(mission):
    modes = column(mission, "supervisor.mode")
    changes = modes[np.r_[True, np.diff(modes) != 0]]
    assert list(changes) == [0.0, CRAWL, TAKEOFF, FLY, LAND, CRAWL]


def test_no_frequency_command_steps_beyond_the_slew_limit(mission):
    commands = np.stack([column(mission, f"supervisor.frequency_command[{k}]")
                         for k in (1, 2, 3)], axis=1)
    times = mission.record[:, 0]
    rates = np.abs(np.diff(commands, axis=0)) / np.diff(times)[:, None]
    assert np.max(rates) <= robot.SUPERVISOR_SLEW_RATE * (1 + 1e-9)


def test_vibration_share_hands_over_at_lift_off_and_touch_down_without_a_jump(mission):
    share = column(mission, "crawl.vibration_share")
    on_ground = column(mission, "airframe.on_ground")
    assert share[0] == 0.0 and share.max() == pytest.approx(1.0, abs=1e-6)
    interval = mission.record[1, 0] - mission.record[0, 0]
    most = 1.0 - np.exp(-interval / robot.CRAWL_SPEED_LAG)  # the lag's largest move a sample
    assert np.max(np.abs(np.diff(share))) <= most * (1 + 1e-9)
    assert on_ground[-1] == 1.0 and share[-1] < 1e-3


def test_a_battery_too_low_to_fly_is_refused_and_the_take_off_times_out():
    # enough charge to crawl (the supervisor's rule: 60 s at the crawl current above the
    # reserve) but not for 30 s of flight at the hover current
    low = simulate(load_scenario(MISSION, Overrides((("battery.initial_soc", "0.09"),))),
                   progress=False)
    assert not low.ok and "takeoff" in low.error
    assert low.metrics["refusals"] == 1.0 and low.metrics["refusal_reason"] == 1.0  # battery
    modes = column(low, "supervisor.mode")
    assert TAKEOFF not in modes and modes[-1] == CRAWL


def test_same_seed_same_result(mission):
    again = simulate(load_scenario(MISSION), progress=False)
    assert again.metrics == mission.metrics
    assert np.array_equal(again.record, mission.record)
