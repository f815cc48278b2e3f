"""Where a run's stop time comes from, and a stop that would cut the phases short."""
from __future__ import annotations

import json

from runner.scenario import load_scenario

BASE = """\
name: base
step: 0.01
stop: 2
components:
  a: {type: LinearSystem, params: {x0: 1.0}}
"""
CHILD = """\
name: child
extends: base.yaml
phases:
  - {name: first, duration: 1}
  - {name: second, duration: 3}
"""


def test_check_warns_when_an_inherited_stop_is_shorter_than_the_phases(scenario_file, cli):
    scenario_file(BASE, "base.yaml")
    code, out, err = cli("check", scenario_file(CHILD))
    assert code == 0 and "ok" in out
    assert err.count("\n") == 1 and "triflap: warning:" in err
    assert "stop 2 s (from" in err and "base.yaml:3)" in err and "the 4 s the phases" in err


def test_a_cut_run_names_the_phase_and_where_the_stop_came_from(scenario_file, cli, tmp_path):
    scenario_file(BASE, "base.yaml")
    code, _, _ = cli("run", scenario_file(CHILD), "--out", tmp_path / "out")
    assert code == 1
    error = json.loads((tmp_path / "out" / "summary.json").read_text())["error"]
    assert "phase 'second'" in error and "base.yaml:3" in error


def test_stop_null_restores_the_sum_of_the_phases(scenario_file, cli):
    scenario_file(BASE, "base.yaml")
    path = scenario_file(CHILD + "stop: null\n")
    scenario = load_scenario(path)
    assert scenario.stop == 4.0 and scenario.warnings == ()
    assert "sum of the phases" in scenario.stop_source
    code, _, err = cli("check", path)
    assert code == 0 and err == ""
