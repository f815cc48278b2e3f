"""Endurance (docs/robot.md sections 6 and 7.8): hover and crawl from a full cell.

The bounds are docs/robot.md's (6.5 min of hover) and the battery's own bookkeeping (a crawl
that ends at the cut-off has used the whole charge at its mean current); beside them each test
pins the figures this model gives (the README's table). The hover run is deterministic, so its
pins allow rounding-level changes only (rel 1e-6). The crawl goes through the pymunk side
model's table, whose near-resonant gait moves by about +-2 % under tiny numerical changes
(tests/test_ground_scenarios.py), and the pace loop turns that into small changes of its drive
and current: its pins allow a few percent. Small or nearly empty cells (``robot.capacity``,
``battery.initial_soc``) and a weak drive end the runs in seconds, to check that each ends on
its criterion, and on which part of it, not on the timeout.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from components.card import robot
from components.guidance.ground_path import GroundPath
from runner.run import RunResult, simulate
from runner.scenario import Overrides, load_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
PROTOTYPE_HOVER_ENDURANCE_MIN = 6.5  # docs/robot.md section 6
PIN = 1e-6  # the hover run's pins: deterministic, rounding only
CRAWL_PIN = 0.03  # the crawl run's pins: the table gait's +-2 % scatter, and margin
LAG_PIN = 0.1  # its largest lag, on a lobe: it adds up the gait's shortfall there, so wider
# the model's figures (summary.json metrics of `triflap run scenarios/NAME.yaml`), pinned
HOVER = {"hover_endurance_min": 6.428250000000001, "mean_current_ma": 3384.469106618559,
         "charge_left_pct": 4.136796581539779, "horizontal_drift_m": 0.1653524729259568}
CRAWL = {"crawl_endurance_min": 18.7705, "mean_current_ma": 1214.9046388137454,
         "mean_speed_cmps": 4.997102066243034, "max_lag_m": 0.18253941983773814,
         "final_duty": 0.4164796637271613}
SAG = 0.1  # m below the setpoint: endurance_hover.yaml's criterion
MAX_LAG = 0.5  # m behind the carrot: endurance_crawl.yaml's criterion
H = 0.04  # s, the follower's sample in the crawl-endurance scenario
STRAIGHT = "[[0, 0], [10, 0]]"  # a 10 m straight path along +X_W
PACE = 0.05  # m/s


def run(name: str, *assignments: tuple[str, str]) -> RunResult:
    """A shipped scenario's result with ``--set`` assignments; it must end on its phases."""
    overrides = Overrides(assignments=assignments)
    result = simulate(load_scenario(SCENARIOS / f"{name}.yaml", overrides), progress=False)
    assert result.ok, result.error
    return result


def last_phase(result: RunResult) -> tuple[str, float]:
    """How the last phase ended ("condition", "duration") and how long it ran (s)."""
    phase = result.phases[-1]
    return phase.reason, phase.end - phase.start


def last_record(result: RunResult, name: str) -> float:
    """A recorded signal's last sample."""
    return float(result.record[-1, result.record_names.index(name) + 1])


def crawl_charge(metrics: dict) -> float:
    """Charge the crawl drew from the cell (C): its mean current times its endurance."""
    return metrics["mean_current_ma"] / 1000.0 * metrics["crawl_endurance_min"] * 60.0


# ----- hover ----------------------------------------------------------------------------------
def test_hover_endurance_is_within_a_tenth_of_the_prototypes_six_and_a_half_minutes():
    result = run("endurance_hover")
    metrics = result.metrics
    assert last_phase(result)[0] == "condition" and metrics["cell_cut_off"] == 0.0  # the sag
    assert metrics["hover_endurance_min"] == pytest.approx(PROTOTYPE_HOVER_ENDURANCE_MIN,
                                                           rel=0.1)
    assert metrics["charge_left_pct"] < 10.0  # it is the sag at the end of charge that ends it
    assert metrics["horizontal_drift_m"] < 0.3  # held its position on motion capture
    assert {name: metrics[name] for name in HOVER} == pytest.approx(HOVER, rel=PIN)


def test_a_nearly_empty_cell_ends_the_hover_on_the_sag_within_seconds():
    result = run("endurance_hover", ("battery.initial_soc", "0.08"))  # the full run ends at 4 %
    reason, hovered = last_phase(result)
    assert reason == "condition" and hovered < 30.0  # not the 600 s timeout
    assert result.metrics["cell_cut_off"] == 0.0
    sunk = 1.0 - last_record(result, "airframe.position[3]")
    assert sunk > SAG - 0.01  # sinking at ~6 cm/s: the last record is at most 0.1 s early


def test_a_small_cell_ends_the_hover_at_its_cut_off():
    """A twentieth of the charge: the cell's voltage falls through the cut-off faster than the
    robot can sink."""
    result = run("endurance_hover", ("robot.capacity", str(0.05 * robot.BATTERY_CAPACITY)))
    reason, hovered = last_phase(result)
    assert reason == "condition" and hovered < 30.0
    assert result.metrics["cell_cut_off"] == 1.0


# ----- crawl ----------------------------------------------------------------------------------
def test_crawl_endurance_uses_the_whole_charge_at_the_pace():
    result = run("endurance_crawl")
    metrics = result.metrics
    assert last_phase(result)[0] == "condition" and metrics["cell_cut_off"] == 1.0
    # the cut-off ended it: the charge ran out (the empty cell's loaded voltage stays above the
    # cut-off voltage), with the robot at the pace and the drive short of full duty
    assert crawl_charge(metrics) == pytest.approx(robot.BATTERY_CAPACITY, rel=0.005)
    assert metrics["mean_speed_cmps"] == pytest.approx(robot.ENDURANCE_CRAWL_SPEED * 100.0,
                                                       rel=0.01)
    assert metrics["max_lag_m"] < MAX_LAG and metrics["final_duty"] < 1.0
    for name, value in CRAWL.items():  # the model's figures: CRAWL_PIN, the lag LAG_PIN
        tolerance = LAG_PIN if name == "max_lag_m" else CRAWL_PIN
        assert metrics[name] == pytest.approx(value, rel=tolerance), name


def test_a_small_cell_ends_the_crawl_at_its_cut_off():
    capacity = 0.02 * robot.BATTERY_CAPACITY
    result = run("endurance_crawl", ("robot.capacity", str(capacity)))
    reason, crawled = last_phase(result)
    assert reason == "condition" and crawled < 60.0  # not the 1800 s timeout
    assert result.metrics["cell_cut_off"] == 1.0
    assert result.metrics["max_lag_m"] < MAX_LAG  # it kept the pace
    assert crawl_charge(result.metrics) == pytest.approx(capacity, rel=0.01)


def test_a_drive_too_weak_for_the_pace_ends_the_crawl_on_the_lag():
    """A drive limit just above the gait's onset (7.5 Hz) crawls at about half the pace."""
    result = run("endurance_crawl", ("ground.max_frequency", "7.5"))
    reason, crawled = last_phase(result)
    assert reason == "condition" and crawled < 60.0
    assert result.metrics["cell_cut_off"] == 0.0
    assert result.metrics["max_lag_m"] == pytest.approx(MAX_LAG, abs=0.01)  # just past it
    assert result.metrics["mean_speed_cmps"] < 4.0


# ----- pacing: the moving carrot of GroundPath ------------------------------------------------
def paced_follower(pace: float) -> GroundPath:
    """A GroundPath on the straight path, set up and initialised with the follower at its start."""
    path = GroundPath("path", {"shape": "polyline", "waypoints": STRAIGHT, "pace": pace})
    path.setup(0.0)
    path.position = (0.0, 0.0, 0.0)
    path.initialize()
    return path


def walk(path: GroundPath, speed: float, steps: int) -> list[np.ndarray]:
    """Move the follower along +X_W at ``speed``, one sample per step: the outputs after each."""
    outputs = []
    for k in range(steps):
        path.position = (speed * k * H, 0.0, 0.0)  # held over the step from k H
        path.do_step(k * H, H)
        outputs.append(path.outputs.copy())
    return outputs


def test_the_paced_target_advances_at_the_pace_from_the_start():
    path = paced_follower(PACE)
    look_ahead = path.look_ahead
    assert path.target == pytest.approx([look_ahead, 0.0]) and path.lag == look_ahead
    walk(path, 0.0, 250)  # the follower stays at the start for 10 s
    assert path.target == pytest.approx([look_ahead + PACE * 250 * H, 0.0], rel=1e-12)
    assert path.lag == pytest.approx(look_ahead + PACE * 250 * H, rel=1e-12)  # behind: 0.6 m


def test_lag_is_the_carrots_arc_position_minus_the_followers():
    path = paced_follower(PACE)
    for k, outputs in enumerate(walk(path, 0.03, 250), start=1):  # slower than the pace
        follower_arc = 0.03 * (k - 1) * H  # the position held over the step
        carrot_arc = path.look_ahead + PACE * k * H
        assert outputs[path.index("lag")] == pytest.approx(carrot_arc - follower_arc, abs=1e-12)
        assert outputs[path.index("progress")] == pytest.approx(follower_arc, abs=1e-12)
    keeping_pace = paced_follower(PACE)
    walk(keeping_pace, PACE, 250)
    assert keeping_pace.lag == pytest.approx(keeping_pace.look_ahead + PACE * H, abs=1e-12)


def test_without_a_pace_the_target_leads_the_follower_by_the_look_ahead():
    path = paced_follower(0.0)
    for k, outputs in enumerate(walk(path, 0.03, 100)):
        follower_arc = 0.03 * k * H
        target = outputs[path.index("target")]
        assert target == pytest.approx([follower_arc + path.look_ahead, 0.0], abs=1e-12)
        assert outputs[path.index("lag")] == pytest.approx(path.look_ahead, abs=1e-12)
        assert outputs[path.index("progress")] == pytest.approx(follower_arc, abs=1e-12)
        assert outputs[path.index("done")] == 0.0


def test_a_negative_pace_is_refused():
    with pytest.raises(ValueError, match="pace"):
        paced_follower(-0.01)
