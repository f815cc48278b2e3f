"""Ground mode on the coupled model: crawl facts, the figure-8, lift-off and the two crawl modes.

Bounds come from docs/robot.md section 5 (top speed 5.4 cm/s, forward only, right bias turns
counter-clockwise) and from the geometry of the task, not from this model's last figures.
Beside them each test pins the figures this model gives (seed 0, the README's table), so a
change that moves one is seen. Every figure here goes through the pymunk side models (online,
or their steady speeds in the cached table), whose calibrated gait is near-resonant and
chaotic: a tiny numerical change (an order of operations, a contact solved in another order)
moves a crawl speed by about +-2 %, and the closed loops turn that into larger shifts of their
small errors. So the pins' tolerances are a few percent for speeds and times and wider for the
cross-track errors and misses, each said where it is set: wide enough for that scatter,
tight enough to show a changed model.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from runner.run import simulate
from runner.scenario import Overrides, load_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
TOP_CRAWL_SPEED_CMPS = 5.4  # docs/robot.md section 5
# pinned tolerances (relative unless said): see the module's docstring
SPEED = 0.05  # crawl speeds, lap and mission times: the gait's +-2 % scatter, and margin
ERROR = 0.1  # cross-track errors, misses, estimator errors of the table-mode closed loops
ONLINE_ERROR = 0.2  # the same with pymunk in the loop: 1e-13 of friction moves them by 7 %
# the model's figures, pinned
CRAWL_SPEED = {"top_speed_cmps": 5.352413179451374, "limit_speed_cmps": 5.3200754892722655,
               "turn_rate_dps": 10.878951020311531, "biased_speed_cmps": 2.6581475592378823}
MIN_CRAWL_SPEED_CMPS = -0.002716901801467362  # ~0: pinned with abs 0.005 cm/s, 0.1 % of top
FIGURE8 = {"crosstrack_rmse_m": 0.007248835108390685, "crosstrack_max_m": 0.01237378653231979,
           "lap_time_s": 165.9275, "mean_speed_cmps": 4.6654088461737855}
WAYPOINT_MISSES_M = {"ahead": 0.042381719174909335, "left": 0.04554591628082532,
                     "back": 0.04759851992638198}
MISSION_TIME_S = 59.49
TOUCHDOWN_SPEED = 0.04849449261822087  # m/s, crawl.forward_speed 3 s in, 2 s after touchdown
TRAVELLED_M = {"online": 0.24352800807759206, "table": 0.2570073718997986}  # straight, 5 s
FIGURE8_MINUTE = {  # the figure-8's first minute, by crawl mode
    "online": {"crosstrack_rmse_m": 0.00817287807048331,
               "crosstrack_max_m": 0.014472080753947814, "mean_speed_cmps": 4.454591070720617},
    "table": {"crosstrack_rmse_m": 0.008102477720457742,
              "crosstrack_max_m": 0.01237378653231979, "mean_speed_cmps": 4.499640225762504}}
FIGURE8_FLOW_MINUTE = {"crosstrack_rmse_m": 0.00770342284973629,
                       "crosstrack_max_m": 0.012976324527725064,
                       "estimate_error_m": 0.00649332704207681,
                       "heading_error_deg": -0.34543820352557464}
FIGURE8_FLOW_MINUTE_SPEED_CMPS = 4.3988136000421925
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


CUT_SHORT = "(from command line --stop) reached in phase"  # the cut names the stop's source


def run(path: Path, cut_short: bool = False, **overrides):
    """A scenario's result; ``cut_short``: an earlier stop than its phases need is expected."""
    result = simulate(load_scenario(path, Overrides(**overrides)), progress=False)
    assert result.ok or (cut_short and CUT_SHORT in result.error), result.error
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
    for name, value in CRAWL_SPEED.items():  # the model's figures (online pymunk): SPEED
        assert metrics[name] == pytest.approx(value, rel=SPEED), name
    assert metrics["min_speed_cmps"] == pytest.approx(MIN_CRAWL_SPEED_CMPS, abs=0.005)
    assert metrics["min_speed_cmps"] > -0.05  # no backward crawling anywhere in the range
    assert metrics["turn_rate_dps"] > 1.0  # the stronger right module turns it counter-clockwise
    assert metrics["biased_speed_cmps"] > 0.5  # ... while it still crawls forward


def test_figure8_is_tracked_within_a_fraction_of_the_body():
    metrics = run(SCENARIOS / "figure8.yaml").metrics  # ends after two laps
    assert metrics["laps"] == 2
    assert metrics["crosstrack_rmse_m"] < 0.05  # well inside the 0.38 m tightest radius
    assert metrics["crosstrack_max_m"] < 0.1
    # the model's figures (table crawl): speed and lap time to SPEED, the errors to ERROR
    for name, tolerance in (("lap_time_s", SPEED), ("mean_speed_cmps", SPEED),
                            ("crosstrack_rmse_m", ERROR), ("crosstrack_max_m", ERROR)):
        assert metrics[name] == pytest.approx(FIGURE8[name], rel=tolerance), name


def test_waypoints_are_reached_in_turn_and_the_robot_stops_at_each():
    result = run(SCENARIOS / "ground_waypoints.yaml")
    assert [p.reason for p in result.phases] == ["condition"] * 3
    for name in ("ahead", "left", "back"):  # stopped inside the arrival radius plus a creep
        assert result.metrics[f"{name}_miss_m"] < 0.06
        # the model's figure (table crawl): where it stopped, to ERROR
        assert result.metrics[f"{name}_miss_m"] == pytest.approx(WAYPOINT_MISSES_M[name],
                                                                rel=ERROR), name
    assert result.metrics["mission_time_s"] == pytest.approx(MISSION_TIME_S, rel=SPEED)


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
    # the model's figure: one sample of the online gait's start-up (a 1 % shorter pymunk step
    # moves it by 13 %), so rel 0.25
    assert column(result, "crawl.forward_speed")[-1] == pytest.approx(TOUCHDOWN_SPEED, rel=0.25)


def test_table_mode_matches_online_mode_on_the_same_scenario(scenario_file):
    online, table = (straight(scenario_file, mode).metrics["travelled_m"]
                     for mode in ("online", "table"))
    assert online > 0.1  # it crawled: 5 s at ~5 cm/s
    assert table == pytest.approx(online, rel=0.10)
    # the model's figures: a distance crawled at the gait's speed, to SPEED
    assert online == pytest.approx(TRAVELLED_M["online"], rel=SPEED)
    assert table == pytest.approx(TRAVELLED_M["table"], rel=SPEED)


def test_table_mode_matches_online_mode_on_the_figure8():
    """The first minute of the figure-8, into its first lobe: same progress, both on the path."""
    online, table = (run(SCENARIOS / "figure8.yaml", cut_short=True, stop=60.0,
                         assignments=(("crawl.mode", mode),)).metrics
                     for mode in ("online", "table"))
    assert table["mean_speed_cmps"] == pytest.approx(online["mean_speed_cmps"], rel=0.10)
    assert max(table["crosstrack_max_m"], online["crosstrack_max_m"]) < 0.05
    for mode, metrics in (("online", online), ("table", table)):  # the model's figures
        error = ONLINE_ERROR if mode == "online" else ERROR
        for name, value in FIGURE8_MINUTE[mode].items():
            tolerance = SPEED if name == "mean_speed_cmps" else error
            assert metrics[name] == pytest.approx(value, rel=tolerance), (mode, name)


def test_the_figure8_closes_on_the_robots_own_flow_and_imu():
    """The first minute on the on-board estimator (the near-field flow what-if): on the path
    within a body size while the heading drifts only with the gyro's bias walk."""
    metrics = run(SCENARIOS / "figure8_flow.yaml", cut_short=True, stop=60.0).metrics
    assert metrics["crosstrack_max_m"] < 0.1
    assert metrics["estimate_error_m"] < 0.05
    assert abs(metrics["heading_error_deg"]) < 5.0  # 0.01-0.04 deg/s of residual gyro bias
    for name, value in FIGURE8_FLOW_MINUTE.items():  # the model's figures (table crawl)
        assert metrics[name] == pytest.approx(value, rel=ERROR), name
    assert metrics["mean_speed_cmps"] == pytest.approx(FIGURE8_FLOW_MINUTE_SPEED_CMPS, rel=SPEED)
