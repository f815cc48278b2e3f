"""Where a run writes: the scenario name's rule, the output folder checked before the run, the
rows streamed while it goes, and a full disk."""
from __future__ import annotations

import errno
import json
import math
from pathlib import Path

import pytest
from fmpy.util import read_csv

import runner.outputs
from runner.master import Simulation

# a 2 s run that records every step (test_interrupted runs it too)
SCENARIO = """\
name: {name}
step: 0.01
stop: 2
components:
  a: {{type: LinearSystem, params: {{x0: 1.0}}}}
record: {{signals: ["a.*"], every: 0.01}}
"""


def one_line(err: str) -> str:
    """The single line of a bad-input message."""
    assert err.count("\n") == 1 and err.startswith("triflap: error: "), err
    return err


@pytest.mark.parametrize("name, expected", [
    ("..", "'..' is not of the form expected here (a plain name"),
    (".", "'.' is not of the form"),
    ("/abs/path", "'/abs/path' is not of the form"),
    ("runs/first", "'runs/first' is not of the form"),
    ('"a\\0b"', "'a\\x00b' is not of the form"),
    ('"flight\\n"', "'flight\\n' is not of the form"),
    ("-rf", "'-rf' is not of the form"),
    ("x" * 5000, "expected at most 100 characters, got 5000"),
])
def test_a_name_that_is_not_one_plain_folder_name_is_refused(scenario_file, cli, tmp_path,
                                                              name, expected):
    code, _, err = cli("run", scenario_file(SCENARIO.format(name=name)))
    assert code == 2
    assert f"scenario.yaml:1: name: {expected}" in one_line(err)
    assert list(tmp_path.iterdir()) == [tmp_path / "scenario.yaml"]  # nothing written


def test_a_plain_name_picks_the_default_folder(scenario_file, cli, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = cli("run", scenario_file(SCENARIO.format(name="lap_2.v1-final")))
    assert code == 0, err
    assert (tmp_path / "out" / "lap_2.v1-final" / "summary.json").is_file()


@pytest.fixture
def no_stepping(monkeypatch):
    """Make a run that gets as far as its setup fail the test."""
    def refuse(*args, **kwargs):
        raise AssertionError("the run started although its output folder is unusable")
    monkeypatch.setattr(Simulation, "setup", refuse)


def unusable_folders(tmp_path: Path) -> dict[str, tuple[Path | str, str]]:
    """--out values that cannot be an output folder, with what the message says."""
    regular = tmp_path / "notes.txt"
    regular.write_text("mine\n")
    return {"a regular file": (regular, "it exists and is not a folder"),
            "under a file": (regular / "out", "Not a directory"),
            "under /proc": ("/proc/triflap-out", "No such file or directory"),
            "/dev/null": ("/dev/null", "it exists and is not a folder"),
            "a too long name": (tmp_path / ("x" * 300), "File name too long"),
            "a NUL byte": (f"{tmp_path}/a\0b", "embedded null byte")}


@pytest.mark.parametrize("case", ["a regular file", "under a file", "under /proc", "/dev/null",
                                  "a too long name", "a NUL byte"])
def test_an_unusable_out_folder_is_refused_before_the_run(scenario_file, cli, tmp_path,
                                                           no_stepping, case):
    out, reason = unusable_folders(tmp_path)[case]
    code, stdout, err = cli("run", scenario_file(SCENARIO.format(name="s")), "--out", out)
    assert code == 2 and stdout == ""
    line = one_line(err)
    assert line.startswith("triflap: error: command line: --out: ") and reason in line
    assert len(line) < 400  # a long path is shortened
    assert (tmp_path / "notes.txt").read_text() == "mine\n"


def test_the_default_folder_is_blamed_on_the_name(scenario_file, cli, tmp_path, monkeypatch,
                                                  no_stepping):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "out").write_text("")
    code, _, err = cli("run", scenario_file(SCENARIO.format(name="s")))
    assert code == 2
    assert "scenario.yaml: name: cannot write in the output folder out/s: Not a directory" \
        in one_line(err)


def test_rows_are_streamed_while_the_run_goes(scenario_file, cli, tmp_path, monkeypatch):
    seen = []
    step = Simulation.step

    def step_and_look(self, k, t):
        if k == 100:  # 1 s in: the rows so far are in the partial file, the final name absent
            seen.append(((tmp_path / "results.partial.csv").read_text().count("\n"),
                         (tmp_path / "results.csv").exists()))
        step(self, k, t)
    monkeypatch.setattr(Simulation, "step", step_and_look)
    monkeypatch.setattr(runner.outputs, "FLUSH_INTERVAL_S", 0.0)  # a block a row
    code, _, err = cli("run", scenario_file(SCENARIO.format(name="s")), "--out", tmp_path)
    assert code == 0, err
    assert seen == [(1 + 101, False)]  # the header and the rows at t = 0, 0.01, ..., 1 s
    assert not (tmp_path / "results.partial.csv").exists()
    table = read_csv(tmp_path / "results.csv")
    assert table["time"] == pytest.approx([0.01 * k for k in range(201)])
    assert table["a.x"] == pytest.approx([math.exp(-0.01 * k) for k in range(201)])


class FillingDisk:
    """open() for runner.outputs whose files take ``room`` writes, then raise ENOSPC."""

    def __init__(self, room: int) -> None:
        self.room = room

    def __call__(self, *args, **kwargs):
        file = open(*args, **kwargs)
        disk = self

        class Full:
            def write(self, text):
                disk.room -= 1
                if disk.room < 0:
                    raise OSError(errno.ENOSPC, "No space left on device")
                return file.write(text)

            def __getattr__(self, name):
                return getattr(file, name)
        return Full()


def test_a_full_disk_stops_the_run_in_one_line(scenario_file, cli, tmp_path, monkeypatch):
    (tmp_path / "results.csv").write_text("time\n0\n")  # a previous run's files
    (tmp_path / "summary.json").write_text("{}")
    monkeypatch.setattr(runner.outputs, "FLUSH_INTERVAL_S", 0.0)
    monkeypatch.setattr(runner.outputs, "open", FillingDisk(room=51), raising=False)
    code, stdout, err = cli("run", scenario_file(SCENARIO.format(name="s")), "--out", tmp_path)
    assert code == 1 and stdout == ""
    partial = tmp_path / "results.partial.csv"
    assert one_line(err) == (f"triflap: error: cannot write {partial}: No space left on device; "
                             "the rows written so far stay in it\n")
    assert not (tmp_path / "results.csv").exists() and not (tmp_path / "summary.json").exists()
    assert read_csv(partial)["time"] == pytest.approx([0.01 * k for k in range(50)])


def test_a_real_full_device_gives_one_line(scenario_file, cli, tmp_path):
    (tmp_path / "results.partial.csv").symlink_to("/dev/full")
    code, _, err = cli("run", scenario_file(SCENARIO.format(name="s")), "--out", tmp_path)
    assert code == 1 and "No space left on device" in one_line(err)
    assert not (tmp_path / "summary.json").exists()


def test_the_summary_is_written_last_and_whole(scenario_file, cli, tmp_path):
    cli("run", scenario_file(SCENARIO.format(name="s")), "--out", tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results.csv", "scenario.yaml",
                                                          "summary.json"]
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert (summary["ok"], summary["interrupted"]) == (True, None)
