"""A whole sweep: its file checked, its points run on Dask, its table and summary written."""
from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from pathlib import Path

from tqdm import tqdm

from runner.interrupts import Interrupted
from runner.scenario import Overrides, load_scenario
from runner.sweep.execute import Row, dask_client, run_points
from runner.sweep.points import Point, check_against, point_scenario, sweep_points
from runner.sweep.sweepfile import SweepFile, load_sweep
from runner.sweep.table import PointsTable, columns, write_parquet, write_summary


@dataclass
class SweepReport:
    """What a sweep did: points in the sweep, skipped as done, run now by status, wall time."""

    total: int
    skipped: int
    statuses: dict[str, int]
    wall_time_s: float
    points_csv: Path
    summary_json: Path | None = None
    parquet: Path | None = None
    interrupted: str | None = None  # the signal that ended it, if one did


def prepare(sweep_file: str | Path) -> tuple[SweepFile, list[Point], list[str]]:
    """The checked sweep file, its points and the header of its table; bad input (the file,
    or a parameter or metric the base scenario does not have) is a ScenarioError."""
    sweep = load_sweep(sweep_file)
    base = load_scenario(sweep.scenario, Overrides(stop=sweep.stop))
    check_against(sweep, base)
    points = sweep_points(sweep, base.seed)
    point_scenario(sweep, points[0])  # the parameters' names are checked once, here
    parameters = list(points[0].columns())
    metrics = list(sweep.metrics)
    return sweep, points, columns(parameters, metrics)


def run_sweep(sweep_file: str | Path, folder: Path, scheduler: str | None = None,
              workers: int = 1, progress: bool = True) -> SweepReport:
    """Run the sweep's points not yet in ``folder``'s points.csv and write its outputs; a
    signal ends it with the rows of the points that finished kept (runner.interrupts)."""
    started = time.perf_counter()
    sweep, points, header = prepare(sweep_file)
    table = PointsTable(folder, header)
    todo = [point for point in points if point.key not in table.done]
    report = SweepReport(len(points), len(points) - len(todo), {}, 0.0, table.path)
    bar = tqdm(total=len(todo), unit="point", desc="sweep", leave=False,
               disable=not (progress and sys.stderr.isatty()))

    def record(point: Point, row: Row) -> None:
        table.append({"point": point.index, "key": point.key, **point.columns(),
                      "seed": point.seed, **row})
        report.statuses[row["status"]] = report.statuses.get(row["status"], 0) + 1
        bar.update()
        bar.set_postfix(failed=sum(n for s, n in report.statuses.items() if s != "ok"))

    try:
        if todo:
            with dask_client(scheduler, workers) as client:
                run_points(client, todo, lambda p: point_scenario(sweep, p), sweep.metrics,
                           sweep.timeout, record)
    except Interrupted as signal_:
        report.interrupted = signal_.name
    finally:
        bar.close()
        table.close()
        report.wall_time_s = time.perf_counter() - started
    report.summary_json = write_summary(folder, table.rows, sweep.metrics)
    report.parquet = write_parquet(folder)
    return report

