"""A sweep's outputs: ``points.csv`` (one row per point, appended as the points finish),
``points.parquet`` beside it when pyarrow is installed, and ``summary.json``.

Columns: ``point`` (its index in the sweep), ``key`` (runner.sweep.points.Point.key), the
parameters (vector elements as ``name[k]``), ``seed``, every metric, ``status``, ``error``,
``wall_time_s`` and ``worker``. Status: ``ok`` (every phase met its end, every bound held),
``failed`` (the run failed, a phase timed out or a bound broke: ``error`` says which),
``invalid`` (the scenario refused the point's values, before it ran), ``timeout`` (the point
took more than the sweep's timeout; ``wall_time_s`` is that timeout). A rerun into the same
folder keeps the rows and skips their points, except those that timed out, which run again.
"""
from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any, Iterable

import numpy as np

from components.documents.errors import Location
from runner.interrupts import deferred
from runner.outputs import write_atomically

POINTS, PARQUET, SUMMARY = "points.csv", "points.parquet", "summary.json"
STATUSES = ("ok", "failed", "invalid", "timeout")
RUN_AGAIN = ("timeout",)  # a rerun tries these points again: their outcome is the machine's
QUANTILES = (0.05, 0.25, 0.5, 0.75, 0.95)
TAIL = ("status", "error", "wall_time_s", "worker")


def columns(parameters: list[str], metrics: Iterable[str]) -> list[str]:
    """The header of points.csv."""
    return ["point", "key", *parameters, "seed", *metrics, *TAIL]


class PointsTable:
    """points.csv in a sweep's folder: the rows kept from earlier runs, and rows appended."""

    def __init__(self, folder: Path, header: list[str]) -> None:
        self.path = folder / POINTS
        self.header = header
        self.rows = self._kept()
        fresh = not self.path.exists()
        with deferred():
            self.file = open(self.path, "a", encoding="utf-8", newline="")
            self.writer = csv.DictWriter(self.file, header)
            if fresh:
                self.writer.writeheader()
        self.rewrite_if_pruned()

    def _kept(self) -> list[dict[str, str]]:
        if not self.path.exists():
            return []
        with open(self.path, encoding="utf-8", newline="") as stream:
            reader = csv.DictReader(stream)
            if reader.fieldnames != self.header:
                raise Location(str(self.path), 1, "").error(
                    "holds the points of another sweep (its columns differ); give another --out")
            return list(reader)

    def rewrite_if_pruned(self) -> None:
        """Drop the rows whose points run again (RUN_AGAIN) from the file."""
        kept = [row for row in self.rows if row["status"] not in RUN_AGAIN]
        if len(kept) == len(self.rows):
            return
        self.rows = kept
        self.file.close()
        with deferred():
            with open(self.path, "w", encoding="utf-8", newline="") as stream:
                writer = csv.DictWriter(stream, self.header)
                writer.writeheader()
                writer.writerows(kept)
            self.file = open(self.path, "a", encoding="utf-8", newline="")
            self.writer = csv.DictWriter(self.file, self.header)

    @property
    def done(self) -> set[str]:
        """The keys of the points already recorded."""
        return {row["key"] for row in self.rows}

    def append(self, row: dict[str, Any]) -> None:
        """Write one point's row at once (a signal waits until it is whole)."""
        text = {name: _cell(row.get(name)) for name in self.header}
        with deferred():
            self.writer.writerow(text)
            self.file.flush()
        self.rows.append(text)

    def close(self) -> None:
        """Close points.csv."""
        self.file.close()


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else ""
    return str(value)


def write_parquet(folder: Path) -> Path | None:
    """points.parquet from points.csv when pyarrow is installed (None when it is not)."""
    try:
        from pyarrow import csv as arrow_csv, parquet
    except ImportError:
        return None
    target = folder / PARQUET
    parquet.write_table(arrow_csv.read_csv(folder / POINTS), target)
    return target


def summary(rows: list[dict[str, str]], metrics: Iterable[str]) -> dict[str, Any]:
    """Per metric, over the points that measured it: count, mean, std, min, max, quantiles;
    and the number of points of each status."""
    statuses = {status: sum(row["status"] == status for row in rows) for status in STATUSES}
    return {"points": len(rows), "statuses": statuses,
            "metrics": {name: _statistics([row[name] for row in rows]) for name in metrics}}


def _statistics(cells: list[str]) -> dict[str, Any]:
    values = np.array([float(cell) for cell in cells if cell != ""])
    if not values.size:
        return {"count": 0}
    return {"count": int(values.size), "mean": float(values.mean()),
            "std": float(values.std(ddof=1)) if values.size > 1 else 0.0,
            "min": float(values.min()), "max": float(values.max()),
            "quantiles": {f"{q:g}": float(np.quantile(values, q)) for q in QUANTILES}}


def write_summary(folder: Path, rows: list[dict[str, str]], metrics: Iterable[str]) -> Path:
    """summary.json of the rows, written whole."""
    path = folder / SUMMARY
    write_atomically(path, json.dumps(summary(rows, list(metrics)), indent=2))
    return path
