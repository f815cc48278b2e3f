"""Metric windows: trailing means (``average: T``) and the ``phase_time`` clock in ``when:``."""
from __future__ import annotations

import json

import numpy as np
import pytest

from runner.metrics import trailing_mean

# 2 J/K heated by 4 W: the temperature ramps 2 K/s from 293.15 K, sampled every 0.1 s
SLOPE, START, STEP = 2.0, 293.15, 0.1
RAMP = """
    name: ramp
    step: 0.1
    components:
      pot: {type: Heater, params: {capacity: 2.0}}
    phases:
      - {name: warm, set: {pot.power: 4.0}, duration: 2}
      - {name: hold, set: {pot.power: 0.0}, duration: 2}
    metrics:
"""


def metrics(scenario_file, cli, tmp_path, lines: str) -> dict:
    """Run RAMP with these metric lines; the summary's metrics."""
    code, _, err = cli("run", scenario_file(RAMP + lines), "--out", tmp_path)
    assert code == 0, err
    return json.loads((tmp_path / "summary.json").read_text())["metrics"]


# ----- trailing_mean ------------------------------------------------------------------------
def test_trailing_mean_of_even_samples():
    means, complete = trailing_mean(np.array([1.0, 2.0, 3.0, 4.0, 5.0]),
                                    np.array([0.0, 0.5, 1.0, 1.5, 2.0]), 1.0)
    # (t - 1, t]: {0}, {0, 0.5}, {0.5, 1}, {1, 1.5}, {1.5, 2}
    assert means == pytest.approx([1.0, 1.5, 2.5, 3.5, 4.5])
    assert complete.tolist() == [False, False, True, True, True]


def test_trailing_mean_of_uneven_samples():
    times = np.array([0.0, 0.1, 0.3, 0.35, 1.2, 1.3])
    means, complete = trailing_mean(np.array([2.0, 4.0, 6.0, 8.0, 10.0, 12.0]), times, 0.5)
    # (t - 0.5, t]: {0}, {0, .1}, {0, .1, .3}, {0 .. .35}, {1.2}, {1.2, 1.3}
    assert means == pytest.approx([2.0, 3.0, 4.0, 5.0, 10.0, 11.0])
    assert complete.tolist() == [False, False, False, False, True, True]


def test_trailing_window_leaves_out_the_sample_on_its_open_end():
    times = np.arange(11) * 0.1  # 0.1 is not exact in binary: the window ends need a margin
    means, complete = trailing_mean(times, times, 0.3)
    # (t - 0.3, t] holds t - 0.2, t - 0.1 and t once there are samples that far back
    assert means[3:] == pytest.approx(times[3:] - 0.1)
    assert means[:3] == pytest.approx([0.0, 0.05, 0.1])
    assert complete.tolist() == [False] * 3 + [True] * 8


# ----- average: T ---------------------------------------------------------------------------
def test_max_of_a_one_second_mean_of_a_ramp(scenario_file, cli, tmp_path):
    values = metrics(scenario_file, cli, tmp_path, """
      peak: {max: pot.temperature, average: 1, phase: warm}
      end_of_warm: {final: pot.temperature, phase: warm}
      first_mean: {min: pot.temperature, average: 1}
      raw_min: {min: pot.temperature}
    """)
    # the 10 samples in (t - 1, t] lag t by 0.45 s on average: the ramp's mean is T(t) - 0.9 K
    lag = SLOPE * STEP * (10 - 1) / 2
    assert values["end_of_warm"] == pytest.approx(START + SLOPE * 2.0)
    assert values["peak"] == pytest.approx(values["end_of_warm"] - lag)
    # the first whole window ends at t = 1 s: the cold start (t < 1 s) does not count
    assert values["first_mean"] == pytest.approx(START + SLOPE * 1.0 - lag)
    assert values["raw_min"] == pytest.approx(START)


def test_average_longer_than_the_run_leaves_no_sample(scenario_file, cli, tmp_path):
    values = metrics(scenario_file, cli, tmp_path, """
      too_long: {mean: pot.temperature, average: 10}
    """)
    assert values["too_long"] is None


# ----- phase_time ---------------------------------------------------------------------------
def test_when_phase_time_keeps_the_samples_a_second_into_each_phase(scenario_file, cli,
                                                                      tmp_path):
    values = metrics(scenario_file, cli, tmp_path, """
      settled_min: {min: pot.temperature, when: "phase_time >= 1"}
      settled_power: {mean: pot.power, when: "phase_time >= 1"}
      longest: {max: phase_time}
      hold_settles: {time_until: "phase_time >= 1", phase: hold}
    """)
    # warm from 1 s (T = 295.15 K, rising), hold from 3 s (flat at T(2 s) = 297.15 K)
    assert values["settled_min"] == pytest.approx(START + SLOPE * 1.0)
    # warm 1.0 .. 1.9 s at 4 W (the 2 s sample begins the hold), hold 3.0 .. 4.0 s at 0 W
    assert values["settled_power"] == pytest.approx(4.0 * 10 / (10 + 11))
    assert values["longest"] == pytest.approx(2.0)
    assert values["hold_settles"] == pytest.approx(1.0)


def test_sin_and_cos_in_expressions(scenario_file, cli, tmp_path):
    values = metrics(scenario_file, cli, tmp_path, """
      unit_circle: {max_abs: "sin(time) * sin(time) + cos(time) * cos(time) - 1"}
      quarter_turn: {final: "cos(3.14159265358979 * phase_time / 4)", phase: hold}
      below_zero: {time_until: "sin(time - 3.14159265358979) > 0"}
    """)
    assert values["unit_circle"] == pytest.approx(0.0, abs=1e-12)
    assert values["quarter_turn"] == pytest.approx(0.0, abs=1e-12)  # cos(pi / 2) at 2 s in
    assert values["below_zero"] == pytest.approx(3.2)  # first sample past pi


# ----- bad input ----------------------------------------------------------------------------
@pytest.mark.parametrize("metric, message", [
    ("{max: pot.temperature, average: 0}", "average"),
    ("{max: pot.temperature, average: -1}", "average"),
    ('{time_until: "pot.temperature > 300", average: 1}', "time_until takes no average"),
])
def test_bad_average_is_refused_with_its_place(metric, message, scenario_file, cli):
    path = scenario_file(RAMP + f"      bad: {metric}\n")
    line = path.read_text().splitlines().index(f"  bad: {metric}") + 1
    for command in ("check", "run"):
        code, out, err = cli(command, path)
        assert code == 2, (out, err)
        assert err.startswith(f"triflap: error: {path}:{line}: metrics.bad.average"), err
        assert message in err, err
