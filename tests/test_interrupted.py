"""Interrupted runs keep their data: SIGINT and SIGTERM write the rows so far and a summary
marked interrupted (exit 130, 143); SIGKILL leaves the rows streamed so far."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from fmpy.util import read_csv

from runner.interrupts import Interrupted, deferred, polled, raise_pending, signals_as_interrupts
from runner.master import Simulation
from test_outputs import SCENARIO as SMALL_RUN

ROOT = Path(__file__).resolve().parents[1]
LONG_RUN = ("scenarios/base.yaml", "--stop", "3000")  # the plant for 3000 s: minutes of wall time
SCENARIO = SMALL_RUN.format(name="s")


def started_run(out: Path) -> subprocess.Popen:
    """The long run in a subprocess, returned once its first block of rows is on disk."""
    def default_signals() -> None:  # whatever the test runner ignores, the run starts clean
        for number in (signal.SIGINT, signal.SIGTERM):
            signal.signal(number, signal.SIG_DFL)
    process = subprocess.Popen([sys.executable, "-m", "runner.cli", "run", *LONG_RUN,
                                "--out", str(out)], cwd=ROOT, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True, preexec_fn=default_signals)
    partial, deadline = out / "results.partial.csv", time.monotonic() + 120
    while not (partial.is_file() and partial.read_text().count("\n") > 2):
        assert process.poll() is None, process.communicate()
        assert time.monotonic() < deadline, "the run wrote no rows"
        time.sleep(0.05)
    return process


@pytest.mark.parametrize("signal_number, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)],
                         ids=["SIGINT", "SIGTERM"])
def test_a_signal_keeps_the_rows_and_marks_the_summary(tmp_path, signal_number, code):
    process = started_run(tmp_path)
    process.send_signal(signal_number)
    stdout, stderr = process.communicate(timeout=60)
    name = signal.Signals(signal_number).name
    assert process.returncode == code, stderr
    summary = json.loads((tmp_path / "summary.json").read_text())
    reached = summary["stop_time"]
    assert (summary["ok"], summary["interrupted"]) == (False, name)
    assert summary["error"] == f"interrupted by {name} at t = {reached:.6g} s"
    assert 0 < reached < 3000
    assert stderr.count("\n") == 1 and stderr.startswith(f"triflap: interrupted by {name} at t")
    assert f"FAILED: interrupted by {name}" in stdout
    table = read_csv(tmp_path / "results.csv")  # every row up to the time reached
    assert table["time"][0] == 0 and reached - 0.01 < table["time"][-1] <= reached
    assert len(table) == round(table["time"][-1] / 0.01) + 1
    assert not (tmp_path / "results.partial.csv").exists()


def test_a_killed_run_leaves_the_rows_streamed_so_far(tmp_path):
    process = started_run(tmp_path)
    process.kill()
    process.communicate(timeout=60)
    text = (tmp_path / "results.partial.csv").read_text()
    whole = tmp_path / "whole_lines.csv"  # a kill in the middle of a write may cut the last
    whole.write_text(text[:text.rindex("\n") + 1])
    table = read_csv(whole)
    assert len(table) > 100 and table["time"][0] == 0
    assert table["time"] == pytest.approx([0.01 * k for k in range(len(table))])
    assert not (tmp_path / "results.csv").exists() and not (tmp_path / "summary.json").exists()


def send_self(signal_number: int):
    """A stand-in for a step of the run that receives a signal from outside."""
    def receive(*args, **kwargs):
        os.kill(os.getpid(), signal_number)
    return receive


def test_a_signal_during_setup_writes_an_empty_interrupted_run(scenario_file, cli, tmp_path,
                                                               monkeypatch):
    monkeypatch.setattr(Simulation, "setup", send_self(signal.SIGINT))
    code, _, err = cli("run", scenario_file(SCENARIO), "--out", tmp_path)
    assert code == 130
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["error"] == "interrupted by SIGINT during setup, before the first step"
    assert (summary["interrupted"], summary["stop_time"], summary["realtime_factor"]) == \
        ("SIGINT", 0.0, None)
    assert summary["phases"] == []
    assert (tmp_path / "results.csv").read_text() == "time,a.u,a.y,a.x\n"
    assert err.count("\n") == 1


@pytest.mark.parametrize("command", [("run", "--out", "out"), ("check",)],
                         ids=["run", "check"])
def test_a_signal_before_the_run_is_one_line_and_leaves_nothing(scenario_file, cli, tmp_path,
                                                                monkeypatch, command):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr("runner.scenario.load_scenario", send_self(signal.SIGTERM))
    code, out, err = cli(command[0], scenario_file(SCENARIO), *command[1:])
    assert (code, out, err) == (143, "", "triflap: interrupted by SIGTERM\n")
    assert not (tmp_path / "out").exists()


def test_the_handlers_are_restored_after_a_run(scenario_file, cli, tmp_path):
    before = {number: signal.getsignal(number) for number in (signal.SIGINT, signal.SIGTERM)}
    cli("run", scenario_file(SCENARIO), "--out", tmp_path)
    assert before == {number: signal.getsignal(number) for number in before}


def test_a_signal_waits_for_the_block_being_written():
    done = []
    with pytest.raises(Interrupted) as raised, signals_as_interrupts():
        with deferred():
            os.kill(os.getpid(), signal.SIGTERM)
            done.append("the whole block")
        done.append("not reached")
    assert done == ["the whole block"] and raised.value.exit_code == 143


def test_a_signal_in_the_loop_waits_for_the_check_after_the_step():
    done = []
    with pytest.raises(Interrupted) as raised, signals_as_interrupts(), polled():
        os.kill(os.getpid(), signal.SIGINT)
        done.append("the step under way")
        with deferred():  # a block of rows written in the step: the loop's check raises
            done.append("its rows")
        done.append("its books")
        raise_pending()
        done.append("not reached")
    assert done == ["the step under way", "its rows", "its books"]
    assert raised.value.name == "SIGINT"


def test_a_second_signal_ends_a_step_that_does_not_end():
    done = []
    with pytest.raises(Interrupted), signals_as_interrupts(), polled():
        os.kill(os.getpid(), signal.SIGINT)
        done.append("waiting")
        os.kill(os.getpid(), signal.SIGINT)
        done.append("not reached")
    assert done == ["waiting"]
