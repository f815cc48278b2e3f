"""Run outputs: ``results.csv`` (a ``time`` column, then one column per recorded signal,
readable by ``fmpy.util.read_csv``) and ``summary.json``. Both are written to a temporary
file and renamed, so a file that exists is complete."""
from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from runner.run import RunResult


def write_results(result: RunResult, directory: str | Path) -> tuple[Path, Path]:
    """Write results.csv and summary.json into ``directory`` (created when missing)."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    csv_path, summary_path = directory / "results.csv", directory / "summary.json"
    _write_atomically(csv_path, lambda f: _write_csv(f, result))
    _write_atomically(summary_path, lambda f: json.dump(summary(result), f, indent=2))
    return csv_path, summary_path


def summary(result: RunResult) -> dict[str, Any]:
    """The summary.json document of a run."""
    return {
        "scenario": result.scenario,
        "ok": result.ok,
        "error": result.error,
        "stop_time": result.stop_time,
        "wall_time_s": result.wall_time_s,
        "setup_time_s": result.setup_time_s,
        "realtime_factor": result.realtime_factor,
        "seed": result.seed,
        "algorithm": result.algorithm,
        "phases": [{"name": p.name, "start": p.start, "end": p.end, "ok": p.ok,
                    "reason": p.reason} for p in result.phases],
        "metrics": result.metrics,
        "checks_ok": result.checks_ok,
        "metric_checks": {check.name: check.summary() for check in result.checks},
        "units": result.units,
    }


def _write_csv(file: Any, result: RunResult) -> None:
    file.write(",".join(["time", *result.record_names]) + "\n")
    if result.record.size:
        np.savetxt(file, result.record, delimiter=",", fmt="%.17g")


def _write_atomically(path: Path, write: Any) -> None:
    partial = path.with_name(f".{path.name}.partial")
    with open(partial, "w", encoding="utf-8") as file:
        write(file)
    os.replace(partial, path)
