"""The figures of a run (runner.plots): each drawn from a short recorded run with its axes,
units and lines; skipped with a note when its signals were not recorded; the plot command's
files, notes and exit codes; the scenario's source kept in summary.json."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from mpl_toolkits.mplot3d import Axes3D

from runner.plots.figures import FIGURES, draw
from runner.plots.recording import read_recording
from runner.plots.scene import read_scene


def figures_of(folder: Path, patterns: tuple[str, ...] = ()) -> dict:
    recording = read_recording(folder, patterns)
    return {each.name: each for each in draw(recording, read_scene(recording.summary),
                                             selected=bool(patterns))}


def ylabels(figure) -> list[str]:
    return [axes.get_ylabel() for axes in figure.axes]


def line_counts(figure) -> list[int]:
    return [len(axes.get_lines()) for axes in figure.axes]


def test_summary_keeps_the_scenario_source_after_every_earlier_key(recorded_runs):
    summary = json.loads((recorded_runs["mission"] / "summary.json").read_text())
    assert list(summary) == [
        "scenario", "ok", "error", "interrupted", "stop_time", "wall_time_s", "setup_time_s",
        "writing_time_s", "realtime_factor", "seed", "algorithm", "phases", "metrics",
        "checks_ok", "metric_checks", "units", "scenario_file", "description", "settings"]
    assert Path(summary["scenario_file"]) == Path("scenarios/mission.yaml").resolve()
    assert summary["description"].startswith("docs/robot.md 7.5")
    assert summary["settings"] == []


def test_the_mission_draws_every_run_figure_with_units_and_shared_time(recorded_runs):
    drawn = figures_of(recorded_runs["mission"])
    assert all(drawn[name].figure is not None for name, _ in FIGURES), \
        {name: each.note for name, each in drawn.items()}
    for name in ("attitude", "errors", "modules", "battery", "timeline", "ground"):
        figure = drawn[name].figure
        first, *others = figure.axes
        assert all(first.get_shared_x_axes().joined(first, other) for other in others)
        assert figure.axes[-1].get_xlabel() == "time (s)"
        assert figure.get_suptitle().startswith("mission: ")
    assert ylabels(drawn["attitude"].figure) == ["roll (deg)", "pitch (deg)", "yaw (deg)"]
    assert line_counts(drawn["attitude"].figure) == [1, 1, 1]
    assert ylabels(drawn["errors"].figure) == ["position error (m)"]
    assert line_counts(drawn["errors"].figure) == [4]  # x, y, z and the norm
    assert ylabels(drawn["modules"].figure) == ["frequency (Hz)"]
    assert line_counts(drawn["modules"].figure) == [7]  # 3 modules, 3 commands, the limit
    assert ylabels(drawn["battery"].figure) == ["voltage (V)", "charge (%)"]
    assert ylabels(drawn["timeline"].figure) == ["phase", "mode"]
    assert ylabels(drawn["ground"].figure) == ["crawl speed (cm/s)", "cross-track error (cm)"]


def test_the_path_figure_draws_the_plan_the_reference_the_ground_path_and_the_box(
        recorded_runs):
    figure = figures_of(recorded_runs["mission"])["path"].figure
    space, plan = figure.axes
    assert isinstance(space, Axes3D)
    assert [line.get_label() for line in plan.get_lines()] == [
        "planned path", "reference (profile.position_reference)", "ground path"]
    assert len(plan.collections) == 1 and len(plan.patches) == 1  # the path; the box
    legend = [text.get_text() for text in figure.legends[0].get_texts()]
    assert "mode: idle" in legend and "mode: crawl" in legend and "obstacle" in legend
    assert (plan.get_xlabel(), plan.get_ylabel()) == ("x (m)", "y (m)")


def test_a_flight_without_reference_or_crawl_skips_those_figures_with_a_reason(recorded_runs):
    drawn = figures_of(recorded_runs["hover"])
    assert "position reference" in drawn["errors"].note
    assert drawn["ground"].note.startswith("not a ground run")
    assert line_counts(drawn["attitude"].figure) == [2, 2, 1]  # the estimates of roll, pitch
    colours = [text.get_text() for text in drawn["path"].figure.legends[0].get_texts()]
    assert colours == ["phase: align", "phase: climb"]  # no mode recorded: by phase


def test_plot_writes_each_figure_and_the_report_and_notes_what_it_skipped(recorded_runs, cli,
                                                                         tmp_path):
    code, out, err = cli("plot", recorded_runs["hover"], "-o", tmp_path)
    assert (code, err) == (0, "")
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        ["path.png", "attitude.png", "modules.png", "battery.png", "timeline.png",
         "report.html"])
    assert "skipped the errors figure: not recorded" in out
    assert "skipped the ground figure: not a ground run" in out


def test_signals_keeps_only_the_matching_signals_and_draws_them(recorded_runs, cli, tmp_path):
    code, out, err = cli("plot", recorded_runs["mission"], "-o", tmp_path,
                         "--signals", "battery.*", "airframe.roll")
    assert (code, err) == (0, "")
    assert "skipped the path figure: not recorded: airframe.position" in out
    drawn = figures_of(recorded_runs["mission"], ("battery.*", "airframe.roll"))
    assert ylabels(drawn["signals"].figure) == ["roll (deg)", "soc", "voltage (V)"]
    assert ylabels(drawn["attitude"].figure) == ["roll (deg)"]
    assert (tmp_path / "signals.png").is_file()


def test_a_gone_scenario_file_leaves_the_run_alone_with_a_note(recorded_runs, cli, tmp_path):
    folder = tmp_path / "copy"
    shutil.copytree(recorded_runs["mission"], folder)
    summary = json.loads((folder / "summary.json").read_text())
    summary["scenario_file"] = str(tmp_path / "gone.yaml")
    (folder / "summary.json").write_text(json.dumps(summary))
    code, out, err = cli("plot", folder)
    assert (code, err) == (0, "")
    assert f"note: the scenario file {tmp_path / 'gone.yaml'} is gone" in out
    plan = figures_of(folder)["path"].figure.axes[1]
    assert [line.get_label() for line in plan.get_lines()] == [
        "reference (profile.position_reference)"]


@pytest.mark.parametrize("make", ["empty", "no summary", "no results"])
def test_a_folder_without_a_run_is_one_line_and_exit_2(make, cli, tmp_path, recorded_runs):
    if make != "empty":
        shutil.copytree(recorded_runs["hover"], tmp_path, dirs_exist_ok=True)
        (tmp_path / ("summary.json" if make == "no summary" else "results.csv")).unlink()
    code, out, err = cli("plot", tmp_path)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("triflap: error: ")
    assert "not the results folder of a run" in err


def test_run_plot_writes_the_figures_and_report_beside_the_results(cli, tmp_path):
    code, out, _ = cli("run", "scenarios/hover.yaml", "--stop", "1", "--out", tmp_path,
                       "--plot")
    assert code == 1  # cut by --stop
    assert (tmp_path / "report.html").is_file() and (tmp_path / "attitude.png").is_file()
    assert f"wrote {tmp_path / 'report.html'}" in out
