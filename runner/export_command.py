"""``triflap export``: component types as FMI 2.0 co-simulation FMUs (``runner.export``).

    triflap export TYPE [-o DIR]     DIR/TYPE.fmu
    triflap export --all [-o DIR]    one FMU per registered type
    triflap export --native [-o DIR] the native FMUs (runner.native_fmu): C, no Python at run time
    triflap export --catalogue       the Markdown table of fmus/README.md; builds nothing

The default DIR is ``fmus/``, where the built files sit beside the slave they bundle (they are
outputs: git ignores them).
"""
from __future__ import annotations

import argparse
from pathlib import Path

from components.documents.errors import Location, ScenarioError
from components.registry import component_types
from runner.export import DEFAULT_FOLDER, catalogue, export_all, export_type
from runner.outputs import prepare_folder


def register(commands: argparse._SubParsersAction) -> None:
    """Add the ``export`` subcommand."""
    export = commands.add_parser("export", help="build FMI 2.0 co-simulation FMUs (pythonfmu) "
                                 "of one component type or of every one")
    export.add_argument("type", nargs="?", metavar="TYPE", help="the component type")
    export.add_argument("--all", action="store_true", help="every registered component type")
    export.add_argument("--native", action="store_true",
                        help="the native FMUs (AirframeNative, FlappingActuatorNative): C "
                             "generated from the CasADi models, needing no Python to run")
    export.add_argument("--catalogue", action="store_true",
                        help="print the Markdown table of the FMUs (as in fmus/README.md) and "
                             "build nothing")
    export.add_argument("-o", "--out", default=str(DEFAULT_FOLDER),
                        help=f"output folder (default {DEFAULT_FOLDER}/)")
    export.set_defaults(handler=_export)


def _export(args: argparse.Namespace) -> int:
    if args.catalogue:
        print(catalogue(component_types()), end="")
        return 0
    if [args.type is not None, args.all, args.native].count(True) != 1:
        raise ScenarioError("command line: give one component type, --all or --native "
                            "('triflap list' shows the types)")
    out = prepare_folder(Path(args.out), Location("command line", 0, "--out"))
    paths = _build(args, out)
    for path in paths:
        print(f"wrote {path}")
    return 0


def _build(args: argparse.Namespace, out: Path) -> list[Path]:
    if args.native:
        from runner.native_fmu import export_native  # the C compiler's work: only when asked
        return export_native(out)
    return export_all(out) if args.all else [export_type(args.type, out)]
