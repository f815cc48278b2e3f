"""Metric references: bounds checked, prototype figures and notes printed, the exit code."""
from __future__ import annotations

import json

import pytest

from runner.checks import NO_BOUND, NOT_MEASURED, OUTSIDE, WITHIN, MetricCheck, bound_text
from runner.specs import MetricReference
from test_phases_and_cli import HEATING  # warms 5.1 s, holds 3 s: it ends at 30.2 degC


def run(scenario_file, cli, tmp_path, lines: str) -> tuple[int, str, dict]:
    """Run HEATING with these metric lines: exit code, stdout and the summary."""
    code, out, err = cli("run", scenario_file(HEATING + lines), "--out", tmp_path)
    assert "Traceback" not in err, err
    return code, out, json.loads((tmp_path / "summary.json").read_text())


def test_a_broken_bound_is_marked_and_fails_the_run(scenario_file, cli, tmp_path):
    code, out, summary = run(scenario_file, cli, tmp_path, """
      hot_c: {final: "pot.temperature - 273.15", at_most: 25, note: "kept cool"}
    """)
    assert code == 1
    assert "phases ok, CHECKS FAILED: hot_c" in out.splitlines()[0]
    assert "  hot_c = 30.2  OUTSIDE bound: at most 25; note: kept cool\n" in out
    assert summary["ok"] is True and summary["checks_ok"] is False  # the run itself went well
    assert summary["metrics"]["hot_c"] == pytest.approx(30.2)  # name -> value, as before
    assert summary["metric_checks"] == {"hot_c": {
        "value": summary["metrics"]["hot_c"], "unit": "", "at_least": None, "at_most": 25.0,
        "prototype": None, "note": "kept cool", "status": "outside"}}


def test_a_kept_bound_is_not_marked(scenario_file, cli, tmp_path):
    code, out, summary = run(scenario_file, cli, tmp_path, """
      warm_min: {time_until: "pot.temperature > 303.15", unit: min, at_least: 0.05,
                 at_most: 0.1, prototype: 0.09}
    """)
    assert code == 0 and out.splitlines()[0].endswith(": ok")
    assert ("  warm_min = 0.085 min  within bound: between 0.05 and 0.1 min; "
            "prototype: 0.09 min\n") in out
    assert "OUTSIDE" not in out and "final_c = 30.2\n" in out  # no reference, nothing beside
    assert summary["checks_ok"] is True
    assert summary["metric_checks"]["warm_min"]["status"] == "within"
    assert list(summary["metric_checks"]) == ["warm_min"]


def test_a_bounded_metric_without_a_value_is_not_measured_and_fails(scenario_file, cli,
                                                                   tmp_path):
    code, out, summary = run(scenario_file, cli, tmp_path, """
      frozen_max: {max: pot.temperature, when: "pot.temperature < 0", at_most: 300}
      frozen_seen: {max: pot.temperature, when: "pot.temperature < 0", prototype: 250}
    """)
    assert code == 1 and summary["ok"] is True and summary["checks_ok"] is False
    assert "CHECKS FAILED: frozen_max" in out.splitlines()[0]
    assert "  frozen_max = null  NOT MEASURED, bound: at most 300\n" in out
    assert "  frozen_seen = null  prototype: 250\n" in out  # no bound: nothing to fail
    assert summary["metric_checks"]["frozen_max"]["status"] == "not measured"
    assert summary["metric_checks"]["frozen_seen"]["status"] == "no bound"


def test_a_run_without_references_has_no_checks(scenario_file, cli, tmp_path):
    code, _, summary = run(scenario_file, cli, tmp_path, "")
    assert code == 0 and summary["checks_ok"] is True and summary["metric_checks"] == {}


def test_a_failed_run_says_its_error_and_still_marks_its_checks(scenario_file, cli, tmp_path):
    scenario = scenario_file(HEATING + """
      held_max: {max: pot.temperature, phase: hold, at_least: 300}
    """)
    code, out, _ = cli("run", scenario, "--out", tmp_path, "--stop", "1")
    assert code == 1 and "FAILED: stop time 1 s" in out.splitlines()[0]
    assert "  held_max = null  NOT MEASURED, bound: at least 300\n" in out


@pytest.mark.parametrize("value, status", [(None, NOT_MEASURED), (0.9, OUTSIDE), (1.0, WITHIN),
                                           (2.0, WITHIN), (2.1, OUTSIDE)])
def test_a_bound_holds_its_ends(value, status):
    check = MetricCheck("m", value, "", MetricReference(at_least=1.0, at_most=2.0))
    assert check.status == status and check.failed == (status != WITHIN)


def test_a_reference_without_a_bound_never_fails():
    check = MetricCheck("m", None, "deg", MetricReference(prototype=4.78, note="read me"))
    assert check.status == NO_BOUND and not check.failed
    assert check.annotation() == "prototype: 4.78 deg; note: read me"


def test_bounds_in_words():
    assert bound_text(MetricReference(at_most=0.05), "") == "at most 0.05"
    assert bound_text(MetricReference(at_least=1.0), "cm") == "at least 1 cm"
    assert bound_text(MetricReference(at_least=0.9, at_most=1.1), "%") == "between 0.9 and 1.1 %"
