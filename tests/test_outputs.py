"""Where a run writes: the scenario name's rule, the output folder checked before the run, the
rows streamed while it goes, and a full disk."""
from __future__ import annotations

import pytest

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
