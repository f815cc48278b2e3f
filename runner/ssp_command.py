"""``triflap export-ssp SCENARIO -o FILE.ssp``: the scenario's system as an SSP 1.0 archive.

Components become FMUs (an imported FMU as it is, a native type through the FMU exporter), with
the scenario's connections, parameter values and inputs' start values (runner.ssp). What SSP
cannot say is named on stderr, one line per kind of element. Bad input (a scenario that does not
load, an ``-o`` that cannot be written) is one line and exit 2, before any FMU is built.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from components.documents.errors import Location
from runner.scenario import load_scenario
from runner.ssp import copy_or_export, export_ssp


def register(commands: argparse._SubParsersAction) -> None:
    """Add the ``export-ssp`` subcommand."""
    command = commands.add_parser("export-ssp", help="write the scenario's system (FMUs, "
                                  "connections, parameter values) as an SSP 1.0 archive")
    command.add_argument("scenario")
    command.add_argument("-o", "--out", required=True, metavar="FILE.ssp",
                         help="the archive to write")
    command.set_defaults(handler=_export_ssp)


def _export_ssp(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario)
    out = Path(args.out)
    warnings = export_ssp(scenario, out, copy_or_export(_export_type),
                          Location("command line", 0, "-o"))
    for line in (*scenario.warnings, *warnings):
        print(f"triflap: warning: {scenario.file}: {line}", file=sys.stderr)
    print(f"{args.scenario}: wrote {out} ({len(scenario.components)} components, "
          f"{len(scenario.connections)} connections, step {scenario.step:g} s, "
          f"stop {scenario.stop:g} s)")
    return 0


def _export_type(type_name: str, folder: Path) -> Path:
    from runner.export import export_type  # the FMU exporter, imported when a type needs it
    return export_type(type_name, folder)
