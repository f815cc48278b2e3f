"""Run outputs: the recorded rows, streamed into ``results.csv`` by runner.outputs, and
``summary.json``, the run's verdict, written last."""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from runner.interrupts import deferred
from runner.outputs import SUMMARY, RowStream, write_atomically
from runner.run import RunResult


@dataclass(frozen=True)
class ScenarioSource:
    """Where a run's scenario came from, kept in summary.json so that a tool reading the
    results (runner.plots) can read the scenario again as it was run: the file (absolute), its
    description, and the ``--set`` assignments as ``inst.var=value``."""

    file: str = ""
    description: str = ""
    settings: tuple[str, ...] = ()


def write_results(result: RunResult, rows: RowStream,
                  source: ScenarioSource = ScenarioSource()) -> tuple[Path, Path]:
    """Give the streamed rows their final name, then write summary.json beside them (a signal
    meanwhile waits until both are written)."""
    summary_path = rows.folder / SUMMARY
    with deferred():
        csv_path = rows.finish()
        write_atomically(summary_path, json.dumps(summary(result, source), indent=2))
    return csv_path, summary_path


def summary(result: RunResult, source: ScenarioSource = ScenarioSource()) -> dict[str, Any]:
    """The summary.json document of a run; the scenario's source comes last."""
    return {
        "scenario": result.scenario,
        "ok": result.ok,
        "error": result.error,
        "interrupted": result.interrupted,
        "stop_time": result.stop_time,
        "wall_time_s": result.wall_time_s,
        "setup_time_s": result.setup_time_s,
        "writing_time_s": result.writing_time_s,
        "realtime_factor": result.realtime_factor if result.stepping_time_s > 0 else None,
        "seed": result.seed,
        "algorithm": result.algorithm,
        "phases": [{"name": p.name, "start": p.start, "end": p.end, "ok": p.ok,
                    "reason": p.reason} for p in result.phases],
        "metrics": result.metrics,
        "checks_ok": result.checks_ok,
        "metric_checks": {check.name: check.summary() for check in result.checks},
        "units": result.units,
        "scenario_file": source.file,
        "description": source.description,
        "settings": list(source.settings),
    }
