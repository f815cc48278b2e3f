"""The run report (runner.plots.report): one self-contained HTML file that parses, fetches
nothing, and holds the description, the phases, the metrics beside the prototype's figures and
every drawn figure."""
from __future__ import annotations

from html.parser import HTMLParser

import pytest


class Collected(HTMLParser):
    """The start tags, their references (src, href) and the text of a document."""

    def __init__(self) -> None:
        super().__init__()
        self.tags: list[str] = []
        self.references: list[str] = []
        self.text: list[str] = []

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        self.references += [value for name, value in attrs if name in ("src", "href")]

    def handle_data(self, data):
        self.text.append(data)


@pytest.fixture(scope="module")
def hover_report(recorded_runs, tmp_path_factory) -> Collected:
    from runner.cli import main
    out = tmp_path_factory.mktemp("report")
    assert main(["plot", str(recorded_runs["hover"]), "-o", str(out)]) == 0
    document = Collected()
    document.feed((out / "report.html").read_text(encoding="utf-8"))
    document.close()
    return document


def test_the_report_parses_and_references_no_file(hover_report):
    assert hover_report.tags[:3] == ["html", "head", "meta"]
    assert hover_report.references and all(
        reference.startswith("data:image/png;base64,") for reference in hover_report.references)
    assert not {"script", "link", "iframe"} & set(hover_report.tags)


def test_the_report_embeds_each_drawn_figure_and_names_the_skipped(hover_report):
    assert hover_report.tags.count("img") == 5  # path, attitude, modules, battery, timeline
    text = " ".join(hover_report.text)
    assert "errors: not recorded: a position reference" in text


def test_the_report_holds_the_description_phases_and_metrics_with_the_prototype(hover_report):
    text = " ".join(hover_report.text)
    assert "docs/robot.md experiment 7.2" in text
    for phase in ("align", "climb", "settle", "hover"):
        assert phase in hover_report.text
    assert "roll_rmse_deg" in hover_report.text and "4.78" in hover_report.text
    assert "not reached" in hover_report.text  # a phase the short run did not get to
