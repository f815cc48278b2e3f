"""A newcomer's first hour: the README's worked example is the shipped file and flies, the hover
a user expects holds its position, and the summary says each column's unit."""
from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from runner.run import simulate
from runner.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
PIN = 1e-6  # deterministic runs: rounding only

# the figures of this model (summary.json metrics of `triflap run scenarios/NAME.yaml`), pinned
FIRST_FLIGHT = {"hover_altitude_rmse_m": 0.027874567839363932, "move_time_s": 4.465,
                "estimate_error_m": 0.18544615029425232,
                "landing_error_m": 0.17568084280856647}
HOVER_HOLD = {"position_rmse_m": 0.007274854546931482, "max_error_m": 0.009128138348464293,
              "roll_rmse_deg": 0.031564881053301165, "pitch_rmse_deg": 0.02993532745574855,
              "yaw_drift_deg_per_s": 10.553293942591457}


def readme_example() -> str:
    """The indented YAML block of the README's worked example, unindented."""
    readme = (ROOT / "README.md").read_text()
    section = readme[readme.index("**A worked example**"):]
    block = re.search(r"\n\n((?:    .*\n|\n)+?)\n    triflap run", section).group(1)
    return "".join(line[4:] if line.strip() else line for line in block.splitlines(True))


def test_the_readmes_worked_example_is_the_shipped_file():
    assert readme_example() == (ROOT / "scenarios" / "first_flight.yaml").read_text()


def test_the_worked_example_takes_off_hovers_moves_and_lands(cli, tmp_path):
    code, out, _ = cli("run", ROOT / "scenarios" / "first_flight.yaml", "--out", tmp_path)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert code == 0 and summary["ok"] and summary["checks_ok"], out
    assert [p["name"] for p in summary["phases"]] == ["take_off", "hover", "move", "hold",
                                                     "land", "disarm"]
    metrics = {name: summary["metrics"][name] for name in FIRST_FLIGHT}
    assert metrics == pytest.approx(FIRST_FLIGHT, rel=PIN)


def test_the_summary_gives_every_results_column_its_unit(cli, tmp_path):
    cli("run", ROOT / "scenarios" / "first_flight.yaml", "--out", tmp_path, "--stop", "0.05")
    units = json.loads((tmp_path / "summary.json").read_text())["units"]
    header = (tmp_path / "results.csv").read_text().splitlines()[0].split(",")
    assert list(units) == header
    assert units["time"] == "s" and units["airframe.position[3]"] == "m"
    assert units["airframe.roll"] == "rad" and units["battery.soc"] == "1"


def test_hover_hold_keeps_its_position_on_motion_capture_within_its_bound():
    scenario = load_scenario(ROOT / "scenarios" / "hover_hold.yaml")
    result = simulate(scenario, progress=False)
    assert result.ok and result.checks_ok, result.error
    bound = next(m for m in scenario.metrics if m.name == "position_rmse_m").reference.at_most
    assert bound == 0.05
    assert {name: result.metrics[name] for name in HOVER_HOLD} == pytest.approx(HOVER_HOLD,
                                                                                 rel=PIN)
