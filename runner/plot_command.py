"""``triflap plot RESULTS_DIR [-o DIR] [--signals PATTERN ...]``: the figures of a run as PNG
files and its report, ``report.html`` (runner.plots).

The figures are chosen from what the run recorded; one whose signals are missing is skipped
with a note on stdout. The scenario's planned paths and obstacles come from the scenario file
that summary.json names, read again with the run's ``--set``; when it is gone the figures show
the run alone, and a note says so. ``--signals`` keeps only the matching signals (globs on
column or vector names) and adds a figure of them. ``triflap run --plot`` writes the same
beside the results.

Exit codes: 0 written (also when figures were skipped); 1 the files could not be written;
2 bad input (a folder without a run's results.csv and summary.json, an output folder that
cannot be one).
"""
from __future__ import annotations

import argparse
from pathlib import Path

from components.documents.errors import Location
from runner.outputs import prepare_folder, write_atomically
from runner.specs import Scenario

REPORT = "report.html"


def register(commands: argparse._SubParsersAction) -> None:
    """Add the ``plot`` subcommand."""
    plot = commands.add_parser("plot", help="the figures of a run (PNG) and its report.html")
    plot.add_argument("results", metavar="RESULTS_DIR", help="a run's output folder")
    plot.add_argument("-o", "--out", metavar="DIR",
                      help="where the figures and the report go (default RESULTS_DIR)")
    plot.add_argument("--signals", nargs="+", default=[], metavar="PATTERN",
                      help="only the signals matching these globs (e.g. 'airframe.*'), and a "
                           "figure of them")
    plot.set_defaults(handler=_plot)


def _plot(args: argparse.Namespace) -> int:
    results = Path(args.results)
    out = Path(args.out) if args.out is not None else results
    write_figures_and_report(results, out, patterns=tuple(args.signals))
    return 0


def write_figures_and_report(results: Path, out: Path, scenario: Scenario | None = None,
                             patterns: tuple[str, ...] = ()) -> None:
    """Draw the run in ``results`` into ``out``: a PNG per figure, then report.html; print
    what was written and what was skipped. ``scenario``: the run's, when at hand (else read
    again from the file summary.json names)."""
    from runner.plots import figures, report
    from runner.plots.recording import read_recording
    from runner.plots.scene import read_scene, scene_of
    recording = read_recording(results, patterns)
    folder = prepare_folder(out, Location("command line", 0, "-o"))
    scene = scene_of(scenario) if scenario is not None else read_scene(recording.summary)
    notes = [scene.note] if scene.note else []
    drawn = figures.draw(recording, scene, selected=bool(patterns))
    images = figures.save(drawn, folder)
    write_atomically(folder / REPORT, report.report_html(recording, drawn, images, notes))
    for each in drawn:
        print(f"  wrote {folder / (each.name + '.png')}" if each.figure is not None
              else f"  skipped the {each.name} figure: {each.note}")
    for note in notes:
        print(f"  note: {note}")
    print(f"  wrote {folder / REPORT}")
