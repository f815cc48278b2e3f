"""``triflap plan``: the report, the JSON keys, re-timing, the plot and the bad-file errors."""
from __future__ import annotations

import json
import sys

import numpy as np
import pytest

from components.card import robot
from components.planning.spec import read_plan, solve

CROSSING = """
    description: over a box
    waypoints: [[0, 0, 1], [3, 0, 1]]
    obstacles:
      - {min: [1, -0.5, 0], max: [2, 0.5, 1.5]}
    clearance: 0.2
"""
FAST = """
    waypoints: [[0, 0, 1], [1, 0, 1]]
    durations: [0.3]
"""
# Pinned figures of the plans, beside the checks: fixed-duration plans, their flatness check
# and the re-timing search are closed forms (rel PIN, rounding only); CROSSING's durations
# come from an L-BFGS-B search stopped at its tolerance, which rounding-level changes move by
# ~2e-5, so they and its cost are pinned to OPTIMISED.
PIN, OPTIMISED = 1e-6, 1e-3


def test_report_prints_durations_cost_and_feasibility(scenario_file, cli):
    code, out, err = cli("plan", scenario_file(CROSSING), "--sample", "0,1.5")
    assert code == 0, err
    assert "durations:" in out and "snap cost:" in out and "feasible: yes" in out
    assert "waypoints added to clear the obstacles" in out
    assert out.count("position [") == 2


def test_json_has_exactly_the_documented_keys(scenario_file, cli):
    path = scenario_file(CROSSING)
    code, out, err = cli("plan", path, "--json", "--sample", "0,0.5,1.5")
    assert code == 0, err
    report = json.loads(out)
    assert set(report) == {"durations", "snap_cost", "feasible", "violations", "samples"}
    trajectory, _ = solve(read_plan(path))
    assert report["durations"] == pytest.approx(trajectory.durations.tolist())
    assert report["snap_cost"] == pytest.approx(trajectory.snap_cost)
    # the planner's figures: two waypoints added over the box, durations s, snap cost
    assert report["durations"] == pytest.approx(
        [1.140643235765777, 0.6344345072314341, 1.140643235765524], rel=OPTIMISED)
    assert report["snap_cost"] == pytest.approx(2222.9353925496175, rel=OPTIMISED)
    assert report["feasible"] is True and report["violations"] == []
    assert [s["t"] for s in report["samples"]] == [0.0, 0.5, 1.5]
    sample = report["samples"][1]
    assert set(sample) == {"t", "position", "velocity", "acceleration"}
    assert sample["position"] == pytest.approx(trajectory.position(0.5).tolist())
    assert sample["acceleration"] == pytest.approx(trajectory.acceleration(0.5).tolist())


def test_json_lists_the_violations_of_a_too_fast_plan_and_exits_1(scenario_file, cli):
    code, out, err = cli("plan", scenario_file(FAST), "--json")
    assert code == 1  # infeasible: the report still prints, one line says what would fix it
    assert "infeasible: 20 violations" in err and "retime: true" in err
    assert "lengthen the durations" in err and err.count("\n") == 1
    report = json.loads(out)
    assert report["feasible"] is False and report["durations"] == [0.3]
    frequency = [v for v in report["violations"] if v["quantity"] == "frequency"]
    assert {"time", "quantity", "module", "value", "limit"} <= set(frequency[0])
    assert any(v["value"] > robot.MAX_FREQUENCY and v["limit"] == robot.MAX_FREQUENCY
               and v["module"] in (1, 2, 3) for v in frequency)
    tilt = [v for v in report["violations"] if v["quantity"] == "tilt"]
    assert tilt and tilt[0]["unit"] == "deg" and tilt[0]["limit"] == pytest.approx(46.5, abs=0.1)
    # the check's figures: 20 violations, the worst frequency (Hz), the tilt and its limit (deg)
    assert len(report["violations"]) == 20
    assert max(v["value"] for v in frequency) == pytest.approx(1956.7581262051826, rel=PIN)
    assert (tilt[0]["value"], tilt[0]["limit"]) == pytest.approx(
        (83.29198518761103, 46.4674846927252), rel=PIN)


def test_retime_key_stretches_the_plan_until_feasible(scenario_file, cli):
    code, out, _ = cli("plan", scenario_file(FAST + "    retime: true\n"), "--json")
    report = json.loads(out)
    assert code == 0 and report["feasible"] is True and report["durations"][0] > 0.3
    assert report["durations"] == pytest.approx([1.021875], rel=PIN)  # 0.3 s x 3.40625
    code, out, _ = cli("plan", scenario_file(FAST + "    retime: true\n"))
    assert "re-timed: every duration x" in out and "feasible: yes" in out


BAD_FILES = [
    ("waypoints: [[0, 0, 1], [1, 0, 1]]\nspeed: 2\n", ":2: speed: unknown key 'speed'"),
    ("waypoints: [[0, 0, 1]]\n", ":1: waypoints: expected at least 2 items"),
    ("waypoints:\n  - [0, 0, 1]\n  - [1, 0]\n", ":3: waypoints[1]: expected at least 3 items"),
    ("waypoints: [[0, 0, 1], [1, 0, 1, 2]]\n", ":1: waypoints[1]: expected at most 3 items"),
    ("waypoints: [[0, 0, 1], [1, 0, 1]]\ndurations: [1, 2]\n",
     ":2: durations: expected 1 durations, one per segment between the 2 waypoints, got 2"),
    ("waypoints: [[0, 0, 1], [1, 0, 1], [2, 0, 1]]\ndurations: [1, 0]\n",
     ":2: durations[1]: expected a number > 0, got 0"),
    ("waypoints: [[0, 0, 1], [1, 0, 1]]\ndurations: [-1]\n",
     ":2: durations[0]: expected a number > 0, got -1"),
    ("waypoints: [[0, 0, 1], [3, 0, 1]]\nobstacles:\n  - {min: [1, 0, 2], max: [2, 1, 1]}\n",
     ":3: obstacles[0]: expected min <= max on every axis, got min z 2 > max z 1"),
    ("waypoints: [[0, 0, 1], [1.5, 0, 1]]\nobstacles:\n  - {min: [1, -1, 0], max: [2, 1, 2]}\n",
     ":1: waypoints[1]: expected a point outside obstacles[0] inflated by the clearance"),
    ("waypoints: [[0, 0, 1], [2.1, 0, 1]]\nclearance: 0.2\nobstacles:\n"
     "  - {min: [1, -1, 0], max: [2, 1, 2]}\n", "waypoints[1]: expected a point outside"),
    ("waypoints: [[0, 0, 1], [1, 0, 1]]\nobstacles:\n  - {min: [1, 0, 2]}\n",
     ":3: obstacles[0]: missing required key: max"),
    ("waypoints: [[0, 0, 1], [1, 0, 1]]\nclearance: -0.1\n",
     ":2: clearance: expected a value >= 0, got -0.1"),
    ("waypoints: [[0, 0, 1], [1, 0, .inf]]\n", ":1: waypoints[1][2]: expected a finite number"),
    ("waypoints: [[0, 0, 1], [1, 0, 1]]\ndurations: [1]\ntime_weight: 5\n",
     ":3: time_weight: expected either durations or time_weight"),
    ("waypoints: [[0, 0, 1], [1, 0, 1]]\nend: {speed: [0, 0, 0]}\n", ":2: end.speed: unknown key"),
    ("- [0, 0, 1]\n", ":1: expected a mapping of plan keys"),
    ("waypoints: [[0, 0, 1], [1, 0, 1]\n", "YAML syntax error"),
    ("durations: [1]\n", ":1: missing required key: waypoints"),
    # the bounds that keep solving and checking within numbers and time
    ("waypoints: [[0, 0, 1], [3, 0, 1e300]]\n",
     ":1: waypoints[1][2]: expected a value <= 10000.0, got 1e+300"),
    ("waypoints: [[0, 0, 1], [3, 0, 1]]\ndurations: [1e-100]\n",
     ":2: durations[0]: expected a value >= 0.001, got 1e-100"),
    ("waypoints: [[0, 0, 1], [3, 0, 1]]\ntime_weight: 1e-300\n",
     ":2: time_weight: expected a value >= 1e-09, got 1e-300"),
    ("waypoints: [" + ", ".join(["[0, 0, 1]"] * 51) + "]\n", ":1: waypoints: expected at most 50"),
]


@pytest.mark.parametrize("text, message", BAD_FILES)
def test_bad_plan_files_exit_2_with_file_line_key_and_expectation(tmp_path, cli, text, message):
    path = tmp_path / "plan.yaml"
    path.write_text(text)
    code, out, err = cli("plan", path)
    assert code == 2 and out == ""
    assert err.startswith(f"triflap: error: {path}") and message in err, err
    assert "Traceback" not in err


def test_missing_file_and_bad_sample_option_exit_2(tmp_path, scenario_file, cli):
    code, _, err = cli("plan", tmp_path / "none.yaml")
    assert code == 2 and "file not found" in err
    code, _, err = cli("plan", scenario_file(FAST), "--sample", "0,x")
    assert code == 2 and "expected times in s" in err


def test_plot_writes_a_png(scenario_file, cli, tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "plan.png"
    code, stdout, err = cli("plan", scenario_file(CROSSING), "--plot", out)
    assert code == 0, err
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and f"wrote {out}" in stdout


def test_plot_without_matplotlib_exits_2(scenario_file, cli, tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib now fails
    code, _, err = cli("plan", scenario_file(CROSSING), "--plot", tmp_path / "plan.png")
    assert code == 2 and "--plot needs matplotlib" in err


def test_a_plan_that_cannot_be_made_exits_1(scenario_file, cli):
    # a wall between the waypoints, closed above by a roof and at both ends by side walls; the
    # floor is the lowest waypoint, so no detour is left
    walled = """
        waypoints: [[0, 0, 0], [4, 0, 0]]
        obstacles:
          - {min: [1.5, -50, -1], max: [2, 50, 1]}
          - {min: [-1, -60, 1], max: [5, 60, 1.5]}
          - {min: [1, 50, -1], max: [2.5, 60, 1]}
          - {min: [1, -60, -1], max: [2.5, -50, 1]}
    """
    code, _, err = cli("plan", scenario_file(walled))
    assert code == 1 and "no plan: no detour around obstacle 0" in err


def test_a_plan_too_long_to_check_is_no_plan(scenario_file, cli):
    code, _, err = cli("plan", scenario_file("waypoints: [[0, 0, 1], [3, 0, 1]]\n"
                                             "durations: [5000]\n"))
    assert code == 1 and "no plan: checking 5000 s at 200 Hz would take 1000000 samples" in err


def test_samples_hold_the_ends(scenario_file, cli):
    code, out, _ = cli("plan", scenario_file(FAST), "--json", "--sample=-1,5")
    before, after = json.loads(out)["samples"]
    assert np.allclose(before["position"], [0, 0, 1]) and np.allclose(after["position"], [1, 0, 1])
    assert np.allclose(after["velocity"], 0.0)
