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
    modes = column(low, "supervisor.mode")
    assert TAKEOFF not in modes and modes[-1] == CRAWL


def test_same_seed_same_result(mission):
    again = simulate(load_scenario(MISSION), progress=False)
    assert again.metrics == mission.metrics
    assert np.array_equal(again.record, mission.record)
