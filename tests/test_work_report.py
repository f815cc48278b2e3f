"""Long work says what it does: the crawl table's build on stderr, live only on a terminal."""
from __future__ import annotations

import io
import logging

import pytest

from components.models import crawl_table
from runner.progress import WorkReport

TINY_TABLE = """
    name: table
    step: 0.01
    stop: 0.02
    components:
      crawl: {type: CrawlContact, params: {mode: table, table_points: [2, 2],
                                           table_settle_time: 0.1, table_average_time: 0.1}}
"""


@pytest.fixture
def fresh_cache(tmp_path, monkeypatch):
    """An empty table cache (the compiled kernels stay where they are)."""
    monkeypatch.setattr(crawl_table, "cache_dir", lambda: tmp_path / "cache")
    return tmp_path / "cache"


def test_a_table_build_says_what_it_builds_and_where_then_that_it_is_done(
        scenario_file, cli, fresh_cache, tmp_path):
    path = scenario_file(TINY_TABLE)
    code, _, err = cli("run", path, "--out", tmp_path / "out")
    assert code == 0
    start, end = err.splitlines()  # stderr is not a terminal: no progress lines
    assert start == ("triflap: building the crawl table for crawl (2 x 2 points, 0.2 s of side "
                     f"model each; none is cached for these parameters under {fresh_cache})")
    assert end.startswith("triflap: built the crawl table for crawl in ")
    code, _, err = cli("run", path, "--out", tmp_path / "out")
    assert code == 0 and err == ""  # cached: nothing to say


class Terminal(io.StringIO):
    """A stderr that says it is a terminal."""

    def isatty(self) -> bool:
        return True


def emit_work(report: WorkReport) -> None:
    """A start line, progress half-way, an end line."""
    for message, extra in (("start", {}), ("50 %", {"progress": (1, 2), "work": "building"}),
                           ("end", {})):
        record = logging.LogRecord("components", logging.INFO, __file__, 0, message, (), None)
        record.__dict__.update(extra)
        report.emit(record)


def test_progress_is_a_bar_with_the_time_left_on_a_terminal(monkeypatch):
    stream = Terminal()
    monkeypatch.setattr("sys.stderr", stream)
    emit_work(WorkReport())
    text = stream.getvalue()
    assert text.startswith("triflap: start\n") and text.endswith("triflap: end\n")
    bar = text[len("triflap: start\n"):-len("triflap: end\n")]
    assert "triflap: building:  50%" in bar and "<" in bar  # elapsed<left


def test_progress_is_dropped_in_a_log_or_a_pipe(monkeypatch):
    stream = io.StringIO()
    monkeypatch.setattr("sys.stderr", stream)
    emit_work(WorkReport())
    assert stream.getvalue() == "triflap: start\ntriflap: end\n"
