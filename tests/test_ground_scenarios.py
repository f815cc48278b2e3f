"""Ground mode on the coupled model: crawl facts, the figure-8, lift-off and the two crawl modes.

Bounds come from ROBOT.md section 5 (top speed 5.4 cm/s, forward only, right bias turns
counter-clockwise) and from the geometry of the task, not from this model's last figures.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from runner.run import simulate
from runner.scenario import Overrides, load_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
TOP_CRAWL_SPEED_CMPS = 5.4  # ROBOT.md section 5
STRAIGHT = """\
    name: straight
    extends: {ground}
    stop: {stop}
    components:
      crawl: {{params: {{mode: {mode}}}}}
      airframe: {{params: {{start_on_ground: {grounded}, initial_position: [0.0, 0.0, {height}]}}}}
    phases:
      - {{name: crawl, set: {{drive.frequency_command: [0.0, 8.64, 8.64]}}, duration: {stop}}}
    record: {{signals: ["airframe.position", "airframe.on_ground", "crawl.forward_speed",
                       "crawl.contact"], every: 0.005}}
    metrics:
      travelled_m: {{final: "norm(airframe.position[1], airframe.position[2])"}}
"""


CUT_SHORT = "stop time reached before every phase met its end"


def run(path: Path, cut_short: bool = False, **overrides):
    """A scenario's result; ``cut_short``: an earlier stop than its phases need is expected."""
    result = simulate(load_scenario(path, Overrides(**overrides)), progress=False)
    assert result.ok or (cut_short and result.error == CUT_SHORT), result.error
    return result


def straight(scenario_file, mode: str = "online", stop: float = 5.0, height: float = 0.0):
    text = STRAIGHT.format(ground=SCENARIOS / "ground.yaml", stop=stop, mode=mode,
                           grounded="false" if height else "true", height=height)
    return run(scenario_file(text, f"straight_{mode}.yaml"))


def column(result, name: str) -> np.ndarray:
    """A recorded signal (the record's first column is the time)."""
    return result.record[:, result.record_names.index(name) + 1]


def test_crawl_speed_sweep_reproduces_the_crawl_facts():
    metrics = run(SCENARIOS / "crawl_speed.yaml").metrics
    assert metrics["top_speed_cmps"] == pytest.approx(TOP_CRAWL_SPEED_CMPS, rel=0.08)
    assert metrics["min_speed_cmps"] > -0.05  # no backward crawling anywhere in the range
    assert metrics["turn_rate_dps"] > 1.0  # the stronger right module turns it counter-clockwise
    assert metrics["biased_speed_cmps"] > 0.5  # ... while it still crawls forward


def test_figure8_is_tracked_within_a_fraction_of_the_body():
    metrics = run(SCENARIOS / "figure8.yaml").metrics  # ends after two laps
    assert metrics["laps"] == 2
    assert metrics["crosstrack_rmse_m"] < 0.05  # well inside the 0.38 m tightest radius
    assert metrics["crosstrack_max_m"] < 0.1


def test_waypoints_are_reached_in_turn_and_the_robot_stops_at_each():
    result = run(SCENARIOS / "ground_waypoints.yaml")
    assert [p.reason for p in result.phases] == ["condition"] * 3
    for name in ("ahead", "left", "back"):  # stopped inside the arrival radius plus a creep
        assert result.metrics[f"{name}_miss_m"] < 0.06


def test_figure8_same_seed_same_result():
    first, second = (run(SCENARIOS / "figure8.yaml", cut_short=True, stop=20.0, seed=3)
                     for _ in range(2))
    assert np.array_equal(first.record, second.record)


def test_crawl_is_off_until_touchdown_and_on_after(scenario_file):
    result = straight(scenario_file, stop=3.0, height=0.1)
    airborne = column(result, "airframe.on_ground") < 0.5
    assert airborne[:10].all() and not airborne[-100:].any()  # dropped, then on its feet
    assert np.all(column(result, "crawl.forward_speed")[airborne] == 0.0)
    assert np.all(column(result, "crawl.contact")[airborne] == 0.0)
    assert column(result, "crawl.forward_speed")[-1] > 0.02


def test_table_mode_matches_online_mode_on_the_same_scenario(scenario_file):
    online, table = (straight(scenario_file, mode).metrics["travelled_m"]
                     for mode in ("online", "table"))
    assert online > 0.1  # it crawled: 5 s at ~5 cm/s
    assert table == pytest.approx(online, rel=0.10)


def test_table_mode_matches_online_mode_on_the_figure8():
    """The first minute of the figure-8, into its first lobe: same progress, both on the path."""
    online, table = (run(SCENARIOS / "figure8.yaml", cut_short=True, stop=60.0,
                         assignments=(("crawl.mode", mode),)).metrics
                     for mode in ("online", "table"))
    assert table["mean_speed_cmps"] == pytest.approx(online["mean_speed_cmps"], rel=0.10)
    assert max(table["crosstrack_max_m"], online["crosstrack_max_m"]) < 0.05


def test_the_figure8_closes_on_the_robots_own_flow_and_imu():
    """The first minute on the on-board estimator (the near-field flow what-if): on the path
    within a body size while the heading drifts only with the gyro's bias walk."""
    metrics = run(SCENARIOS / "figure8_flow.yaml", cut_short=True, stop=60.0).metrics
    assert metrics["crosstrack_max_m"] < 0.1
    assert metrics["estimate_error_m"] < 0.05
    assert abs(metrics["heading_error_deg"]) < 5.0  # 0.01-0.04 deg/s of residual gyro bias
