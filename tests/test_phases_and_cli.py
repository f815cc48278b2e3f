"""Phases, metrics and the run command's files and exit codes."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest
from fmpy.util import read_csv

HEATING = """
    name: heating
    step: 0.1
    components:
      pot: {type: Heater, params: {capacity: 2.0}}
    phases:
      - {name: warm, set: {pot.power: 4.0}, until: "pot.temperature > 303.15", timeout: 20}
      - {name: hold, set: {pot.power: 0.0}, duration: 3}
    record: {signals: ["pot.*"], every: 0.5}
    metrics:
      final_c: {final: "pot.temperature - 273.15"}
      warm_time_min: {time_until: "pot.temperature > 303.15", unit: min}
      mean_power_warm: {mean: pot.power, phase: warm}
      hold_max: {max: pot.temperature, phase: hold}
"""


def test_phases_end_by_condition_and_duration(scenario_file, cli, tmp_path):
    code, out, err = cli("run", scenario_file(HEATING), "--out", tmp_path / "out")
    assert code == 0, err
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    warm, hold = summary["phases"]
    # 2 J/K heated by 4 W rises 2 K/s: 10 K take 5 s, then the hold lasts 3 s
    assert (warm["start"], warm["ok"]) == (0.0, True)
    assert warm["end"] == pytest.approx(5.1)  # first communication point strictly above
    assert hold["end"] - hold["start"] == pytest.approx(3.0)
    assert summary["stop_time"] == pytest.approx(8.1)
    metrics = summary["metrics"]
    assert metrics["final_c"] == pytest.approx(30.2)
    assert metrics["warm_time_min"] == pytest.approx(5.1 / 60)
    assert metrics["hold_max"] == pytest.approx(303.35)
    assert 3.9 < metrics["mean_power_warm"] <= 4.0
    # pinned: every sample of the warm window (its start's too) has the phase's 4 W
    assert metrics["mean_power_warm"] == pytest.approx(4.0, rel=1e-12)
    for key in ("scenario", "stop_time", "wall_time_s", "setup_time_s", "realtime_factor",
                "phases", "metrics"):
        assert key in summary


def test_results_csv_is_readable_by_fmpy(scenario_file, cli, tmp_path):
    cli("run", scenario_file(HEATING), "--out", tmp_path)
    table = read_csv(tmp_path / "results.csv")
    assert table.dtype.names == ("time", "pot.power", "pot.temperature")
    assert np.allclose(np.diff(table["time"]), 0.5)
    assert table["pot.temperature"][0] == pytest.approx(293.15)


def test_timeout_fails_the_run_with_exit_1(scenario_file, cli, tmp_path):
    slow = HEATING.replace("timeout: 20", "timeout: 2")
    code, out, _ = cli("run", scenario_file(slow), "--out", tmp_path)
    assert code == 1
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert not summary["ok"] and "timed out" in summary["error"]
    assert summary["phases"][0]["ok"] is False
    assert summary["phases"][1] == {"name": "hold", "start": None, "end": None, "ok": False,
                                    "reason": "not reached"}
    assert (tmp_path / "results.csv").read_text().count("\n") > 2  # kept what was recorded


def test_stop_before_the_phases_end_is_a_failure(scenario_file, cli, tmp_path):
    code, _, _ = cli("run", scenario_file(HEATING), "--out", tmp_path, "--stop", "1")
    assert code == 1
    assert json.loads((tmp_path / "summary.json").read_text())["stop_time"] == pytest.approx(1)


def test_set_overrides_a_parameter(scenario_file, cli, tmp_path):
    code, _, _ = cli("run", scenario_file(HEATING), "--out", tmp_path,
                     "--set", "pot.capacity=4")
    assert code == 0
    warm = json.loads((tmp_path / "summary.json").read_text())["phases"][0]
    assert 10.0 - 1e-9 <= warm["end"] <= 10.1 + 1e-9  # 10 K at 1 K/s


def test_non_finite_output_names_component_and_variable(scenario_file, cli, tmp_path):
    text = HEATING.replace("capacity: 2.0", "capacity: 1.0e-300").replace("4.0}", "1.0e10}")
    code, out, _ = cli("run", scenario_file(text), "--out", tmp_path)
    assert code == 1
    error = json.loads((tmp_path / "summary.json").read_text())["error"]
    assert error.startswith("component 'pot' variable 'temperature' is inf")


def test_failing_component_is_named(scenario_file, cli, tmp_path):
    text = HEATING.replace("capacity: 2.0", "capacity: 0.0")
    code, _, _ = cli("run", scenario_file(text), "--out", tmp_path)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert code == 1 and summary["error"].startswith("component 'pot'")


def test_seed_and_algorithm_reach_the_summary(scenario_file, cli, tmp_path):
    cli("run", scenario_file(HEATING), "--out", tmp_path, "--seed", "7",
        "--algorithm", "jacobi")
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert (summary["seed"], summary["algorithm"]) == (7, "jacobi")


def test_check_list_describe(scenario_file, cli):
    code, out, _ = cli("check", scenario_file(HEATING))
    assert code == 0 and "ok" in out
    code, out, _ = cli("list")
    assert code == 0 and "LinearSystem" in out and "Heater" in out
    code, out, _ = cli("describe", "LinearSystem")
    assert code == 0
    lines = {line.split()[0]: line.split() for line in out.splitlines()[1:]}
    assert lines["a"][:4] == ["a", "parameter", "1/s", "-1"]
    assert lines["y"][:2] == ["y", "output"]


def test_describe_unknown_type_exits_2(cli):
    code, _, err = cli("describe", "Nothing")
    assert code == 2 and "unknown component type" in err


def test_metric_of_unreached_phase_is_null(scenario_file, cli, tmp_path):
    cli("run", scenario_file(HEATING), "--out", tmp_path, "--stop", "1")
    metrics = json.loads((tmp_path / "summary.json").read_text())["metrics"]
    assert metrics["hold_max"] is None and not math.isnan(metrics["final_c"])


def test_metric_filter_and_parameters_in_expressions(scenario_file, cli, tmp_path):
    text = HEATING + """
      hot_min_power: {min: pot.power, when: "pot.temperature > 300"}
      warm_time_param: {time_until: "pot.temperature > 293.15 + 5 * pot.capacity"}
    """
    code, _, err = cli("run", scenario_file(text), "--out", tmp_path)
    assert code == 0, err
    metrics = json.loads((tmp_path / "summary.json").read_text())["metrics"]
    assert metrics["hot_min_power"] == 0.0  # the hold phase counts, the cold start does not
    assert metrics["warm_time_param"] == pytest.approx(5.1)


def test_record_names_vector_elements_literally(scenario_file):
    from runner.scenario import load_scenario
    scenario = load_scenario(scenario_file("""
        name: elements
        step: 0.1
        stop: 0.2
        components:
          body: {type: Airframe}
        record: {signals: ["body.position[3]", "body.quaternion", "body.ro*"]}
    """))
    assert scenario.record_signals == ("body.position[3]", "body.quaternion[1]",
                                       "body.quaternion[2]", "body.quaternion[3]",
                                       "body.quaternion[4]", "body.roll")
