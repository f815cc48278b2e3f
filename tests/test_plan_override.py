"""A plan of one's own from the command line (``--set reference.plan=FILE``), and plans refused
before the run: a missing file, a broken or infeasible plan, a plan given two ways in one file."""
from __future__ import annotations

from pathlib import Path

import pytest
from fmpy.util import read_csv

from components.planning.spec import read_plan, solve

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
TRACK = SCENARIOS / "track.yaml"  # gives its plan inline (plan_text)
LOOP = "waypoints: [[0, 0, 1], [0.3, 0.2, 1.1], [0, 0, 1]]\ndurations: [2, 2]\n"
TOO_FAST = "waypoints: [[0, 0, 1], [3, 0, 1]]\ndurations: [0.5]\n"


@pytest.fixture
def plan_file(tmp_path):
    """Write a plan file into tmp_path and return its path."""
    def write(text: str, name: str = "plan.yaml") -> Path:
        path = tmp_path / name
        path.write_text(text)
        return path
    return write


def test_set_plan_flies_the_file_instead_of_the_scenarios_inline_plan(plan_file, cli, tmp_path):
    path = plan_file(LOOP)
    code, out, err = cli("run", TRACK, "--set", f"reference.plan={path}", "--set",
                         "reference.start_time=0", "--stop", "0.5", "--out", tmp_path / "out")
    assert code == 0, err
    table = read_csv(tmp_path / "out" / "results.csv")
    flown = [table[f"reference.position_reference[{k}]"][-1] for k in (1, 2, 3)]
    trajectory, _ = solve(read_plan(path))
    assert flown == pytest.approx(trajectory.position(0.5).tolist(), abs=1e-9)


@pytest.mark.parametrize("command", ["run", "check"])
@pytest.mark.parametrize("text, where, message", [
    (None, "command line: --set reference.plan", "file not found: "),
    ("waypoints: [[0, 0, 1], [1, 0]]\n", "{plan}:1: waypoints[1]", "expected at least 3 items"),
    ("waypoints: [[0, 0, 1], [1, 0, 1]\n", "{plan}:2", "YAML syntax error"),
    ("waypoints: [[0, 0, 1], [1, 0, 1]]\nspeed: 2\n", "{plan}:2: speed", "unknown key 'speed'"),
    (TOO_FAST, "{plan}", "infeasible: "),
], ids=["missing", "schema", "syntax", "unknown-key", "infeasible"])
def test_a_bad_plan_file_is_refused_before_the_run_at_its_line(plan_file, cli, tmp_path, command,
                                                               text, where, message):
    plan = plan_file(text) if text is not None else tmp_path / "missing.yaml"
    out_dir = tmp_path / "out"
    extra = ("--out", out_dir) if command == "run" else ()
    code, out, err = cli(command, TRACK, "--set", f"reference.plan={plan}", *extra)
    assert code == 2 and not out
    assert err.startswith(f"triflap: error: {where.format(plan=plan)}: {message}"), err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert not out_dir.exists()  # refused before any stepping: nothing written


def test_an_infeasible_plan_says_what_would_fix_it_and_retime_flies_it(plan_file, cli, tmp_path):
    code, _, err = cli("check", TRACK, "--set", f"reference.plan={plan_file(TOO_FAST)}")
    assert code == 2
    assert "violation" in err and "module f" in err and "lengthen the durations" in err
    assert "'retime: true'" in err
    retimed = plan_file(TOO_FAST + "retime: true\n", "retimed.yaml")
    code, _, err = cli("run", TRACK, "--set", f"reference.plan={retimed}", "--stop", "0.05",
                       "--out", tmp_path / "out")
    assert code == 0, err


def test_an_inline_plan_is_checked_at_its_line_in_the_scenario(scenario_file, cli):
    path = scenario_file(f"""
        name: inline
        extends: {TRACK}
        components:
          reference:
            params:
              plan_text: |
                waypoints: [[0, 0, 1], [1, 0]]
    """)
    code, _, err = cli("check", path)
    assert code == 2
    assert err.startswith(f"triflap: error: {path}:7: components.reference.params.plan_text"
                          ".waypoints[1]: expected at least 3 items"), err


def test_a_file_that_extends_may_give_a_plan_file_instead_of_the_inline_plan(
        scenario_file, plan_file, cli):
    plan_file(LOOP, "loop.yaml")
    path = scenario_file(f"""
        name: own
        extends: {TRACK}
        components:
          reference: {{params: {{plan: loop.yaml}}}}
    """)
    code, out, err = cli("check", path)
    assert code == 0 and "ok" in out, err


def test_a_plan_given_both_ways_in_one_place_is_refused(scenario_file, plan_file, cli):
    plan_file(LOOP, "loop.yaml")
    path = scenario_file(f"""
        name: both
        extends: {TRACK}
        components:
          reference:
            params: {{plan: loop.yaml, plan_text: "waypoints: [[0, 0, 1], [1, 0, 1]]"}}
    """)
    code, _, err = cli("check", path)
    assert code == 2
    assert err.startswith(f"triflap: error: {path}:6: components.reference.params.plan_text: "
                          "give either plan or plan_text, not both"), err
    code, _, err = cli("check", TRACK, "--set", "reference.plan=loop.yaml",
                       "--set", "reference.plan_text=x")
    assert code == 2 and "not both" in err


def test_a_scenario_without_a_plan_is_refused_by_check(cli):
    code, _, err = cli("check", SCENARIOS / "robot.yaml")
    assert code == 2
    assert ": components.reference.params.plan: expected the plan either as a file" in err


def test_the_plan_given_last_in_a_chain_of_files_counts(scenario_file, plan_file, cli):
    plan_file(LOOP, "loop.yaml")
    scenario_file(f"""
        name: base
        extends: {TRACK}
        components:
          reference: {{params: {{plan: loop.yaml}}}}
    """, "base.yaml")
    child = scenario_file("""
        name: child
        extends: base.yaml
        components:
          reference: {params: {plan_text: "waypoints: [[0, 0, 1]]"}}
    """, "child.yaml")
    grandchild = scenario_file("""
        name: grandchild
        extends: child.yaml
        components:
          reference: {params: {plan: loop.yaml}}
    """, "grandchild.yaml")
    code, _, err = cli("check", child)
    assert code == 2 and "plan_text.waypoints: expected at least 2 items" in err, err
    code, _, err = cli("check", grandchild)
    assert code == 0, err
