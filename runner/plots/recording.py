"""A results folder read back: ``results.csv`` as columns by signal name, ``summary.json`` as
the run's phases, metrics, checks and units.

Vector signals are read whole by their name (``airframe.position`` is the columns
``airframe.position[1]``..``[3]``). A folder without a readable ``results.csv`` or
``summary.json`` is bad input (ScenarioError, one line).
"""
from __future__ import annotations

import fnmatch
import json
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from components.documents.errors import ScenarioError
from runner.outputs import RESULTS, SUMMARY

_ELEMENT = re.compile(r"^(?P<name>.+)\[(?P<index>\d+)\]$")


@dataclass
class Recording:
    """The recorded rows of one run and its summary."""

    folder: Path
    time: np.ndarray
    columns: dict[str, np.ndarray]
    summary: dict[str, Any]
    hidden: frozenset[str] = field(default_factory=frozenset)  # columns left out by --signals

    @property
    def names(self) -> list[str]:
        """The recorded column names (``time`` apart), in results.csv's order."""
        return [name for name in self.columns if name not in self.hidden]

    def has(self, signal: str) -> bool:
        """True when the signal (a scalar, a vector by its name, or an element) was recorded."""
        return bool(self._columns_of(signal))

    def signal(self, signal: str) -> np.ndarray:
        """The signal's samples: (n,) for a scalar or an element, (n, k) for a vector."""
        names = self._columns_of(signal)
        if not names:
            raise KeyError(signal)
        if names == [signal]:
            return self.columns[signal]
        return np.column_stack([self.columns[name] for name in names])

    def first(self, *candidates: str) -> str | None:
        """The first of the candidates (names or glob patterns of vector names) recorded."""
        for candidate in candidates:
            matches = [name for name in self.signal_names if fnmatch.fnmatchcase(name, candidate)]
            if matches:
                return matches[0]
        return None

    @property
    def signal_names(self) -> list[str]:
        """The recorded signals with vectors by their name (``airframe.position``), in order."""
        seen: dict[str, None] = {}
        for name in self.names:
            element = _ELEMENT.match(name)
            seen[element["name"] if element else name] = None
        return list(seen)

    def unit(self, signal: str) -> str:
        """The SI unit of a signal (of its first element for a vector), '' when not known."""
        names = self._columns_of(signal)
        return self.summary.get("units", {}).get(names[0] if names else signal, "")

    @property
    def phases(self) -> list[dict[str, Any]]:
        """The phases as summary.json gives them (name, start, end, ok, reason)."""
        return list(self.summary.get("phases", []))

    @property
    def title(self) -> str:
        """The scenario's name, else the folder's."""
        return str(self.summary.get("scenario") or self.folder.name)

    def _columns_of(self, signal: str) -> list[str]:
        if signal in self.columns and signal not in self.hidden:
            return [signal]
        return [name for name in self.names if name.startswith(signal + "[")
                and _ELEMENT.match(name)["name"] == signal]


def read_recording(folder: Path, patterns: tuple[str, ...] = ()) -> Recording:
    """The run in ``folder``; with ``patterns`` (globs on column or vector names) only the
    matching signals are seen. ScenarioError for a folder without a run's files."""
    summary = _read_summary(folder)
    header, rows = _read_rows(folder)
    columns = {name: rows[:, k] for k, name in enumerate(header) if name != "time"}
    hidden = frozenset(name for name in columns if patterns and not _selected(name, patterns))
    return Recording(folder, rows[:, header.index("time")], columns, summary, hidden)


def _selected(column: str, patterns: tuple[str, ...]) -> bool:
    element = _ELEMENT.match(column)
    names = (column, element["name"]) if element else (column,)
    return any(fnmatch.fnmatchcase(name, pattern) for name in names for pattern in patterns)


def _read_summary(folder: Path) -> dict[str, Any]:
    path = folder / SUMMARY
    try:
        summary = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ScenarioError(f"{folder}: no {SUMMARY}: not the results folder of a run "
                            "('triflap run' writes one)") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise ScenarioError(f"{path}: cannot read the run's summary: {error}") from None
    if not isinstance(summary, dict):
        raise ScenarioError(f"{path}: expected a run's summary (a JSON object)")
    return summary


def _read_rows(folder: Path) -> tuple[list[str], np.ndarray]:
    path = folder / RESULTS
    try:
        with open(path, encoding="utf-8") as file:
            header = file.readline().strip().split(",")
            rows = np.loadtxt(file, delimiter=",", ndmin=2)
    except FileNotFoundError:
        raise ScenarioError(f"{folder}: no {RESULTS}: not the results folder of a run "
                            "('triflap run' writes one)") from None
    except (OSError, UnicodeDecodeError, ValueError) as error:
        raise ScenarioError(f"{path}: cannot read the recorded rows: {error}") from None
    if rows.size == 0:
        raise ScenarioError(f"{path}: no rows were recorded")
    if "time" not in header or rows.shape[1] != len(header):
        raise ScenarioError(f"{path}: expected a 'time' column and one value per column")
    return header, rows
