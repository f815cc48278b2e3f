"""``triflap sweep SWEEP.yaml [--scheduler ADDRESS] [--workers N] [--out DIR]``: a sweep or
Monte Carlo study of a scenario on Dask (runner.sweep).

Without ``--scheduler`` the points run on a LocalCluster of ``--workers`` processes; with it, on
the running Dask cluster at ADDRESS (``dask scheduler``, ``dask worker ADDRESS``: the workers
need triflap installed). DIR (default ``out/sweeps/<sweep file name>``) gets ``points.csv``,
``points.parquet`` with pyarrow, and ``summary.json``. Exit 0 when every point is ok, 1 when a
point failed, was refused or timed out, 2 for bad input (one line), 130 or 143 when SIGINT or
SIGTERM ended it (the points that finished are kept, and a rerun skips them).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from components.documents.errors import Location
from runner.interrupts import exit_code
from runner.outputs import prepare_folder


def register(commands: argparse._SubParsersAction) -> None:
    """Add the ``sweep`` subcommand."""
    command = commands.add_parser("sweep", help="run a sweep or Monte Carlo study of a "
                                  "scenario on Dask, one row per point in points.csv")
    command.add_argument("sweep")
    command.add_argument("--scheduler", metavar="ADDRESS",
                         help="a running Dask scheduler (tcp://host:8786); default: a local "
                              "cluster of --workers processes")
    command.add_argument("--workers", type=_workers, default=1,
                         help="local worker processes (without --scheduler; default 1)")
    command.add_argument("--out", help="output directory (default out/sweeps/SWEEP_NAME)")
    command.set_defaults(handler=_sweep)


def _sweep(args: argparse.Namespace) -> int:
    from runner.sweep.study import run_sweep  # Dask is imported when a sweep runs
    given = Path(args.out) if args.out else Path("out") / "sweeps" / Path(args.sweep).stem
    folder = prepare_folder(given, Location("command line", 0, "--out"))
    report = run_sweep(args.sweep, folder, args.scheduler, args.workers)
    ran = sum(report.statuses.values())
    shown = ", ".join(f"{n} {status}" for status, n in sorted(report.statuses.items()))
    print(f"{args.sweep}: {report.total} points, {report.skipped} done before, {ran} run now"
          f"{' (' + shown + ')' if shown else ''} in {report.wall_time_s:.3g} s")
    written = [p for p in (report.points_csv, report.parquet, report.summary_json) if p]
    print(f"  wrote {', '.join(map(str, written))}")
    if report.interrupted:
        print(f"triflap: sweep interrupted by {report.interrupted}; the points that finished "
              f"are in {report.points_csv} (a rerun with the same --out skips them)",
              file=sys.stderr)
        return exit_code(report.interrupted)
    return 0 if ran == report.statuses.get("ok", 0) else 1


def _workers(text: str) -> int:
    if not text.isdigit() or int(text) < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number of workers >= 1, got '{text}'")
    return int(text)
