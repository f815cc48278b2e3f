"""``triflap compare DIR_A DIR_B [--tol X]``: how far two runs' recorded signals lie apart.

Reads each folder's ``results.csv`` and prints, for every column (``time`` included), the largest
absolute deviation between the two runs over their rows, then the columns only one run has and
the row counts when they differ. A value that is not a number in one run and a number in the
other deviates by infinity; two NaNs agree. Exit 0 when every deviation is within the
tolerance (default 1e-9) and the two runs have the same columns and rows, 1 otherwise, 2 for
bad input (a folder without a readable results.csv). A swapped-in FMU is checked so against
the native run: ``triflap run S --out A``, ``triflap run S --swap X=X.fmu --out B``,
``triflap compare A B``.
"""
from __future__ import annotations

import argparse
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from components.documents.errors import ScenarioError
from runner.outputs import RESULTS

TOLERANCE = 1e-9


@dataclass(frozen=True)
class Comparison:
    """Two runs side by side: each shared column's largest absolute deviation, the columns
    only one run has, and the row counts."""

    deviations: dict[str, float]
    only_in_a: tuple[str, ...]
    only_in_b: tuple[str, ...]
    rows: tuple[int, int]

    @property
    def largest(self) -> tuple[str, float]:
        """The column that deviates most and its deviation ('', 0.0 when nothing is shared)."""
        return max(self.deviations.items(), key=lambda item: item[1], default=("", 0.0))

    def within(self, tolerance: float) -> bool:
        """True when the runs have the same columns and rows, each within ``tolerance``."""
        return (not self.only_in_a and not self.only_in_b and self.rows[0] == self.rows[1]
                and self.largest[1] <= tolerance)


def read_results(folder: Path) -> tuple[list[str], np.ndarray]:
    """The column names and the rows of ``folder/results.csv``; ScenarioError when it is
    missing or not a results file."""
    path = Path(folder) / RESULTS
    try:
        with open(path, encoding="utf-8") as file:
            names = file.readline().strip().split(",")
            rows = np.loadtxt(file, delimiter=",", ndmin=2)
    except OSError as error:
        raise ScenarioError(f"{path}: cannot read the run's results ({error.strerror})") from None
    except ValueError as error:
        raise ScenarioError(f"{path}: not a results file ({error})") from None
    if rows.size and rows.shape[1] != len(names):
        raise ScenarioError(f"{path}: {rows.shape[1]} values a row under {len(names)} names")
    return names, rows.reshape(-1, len(names))


def compare_runs(a: Path, b: Path) -> Comparison:
    """The comparison of the runs in folders ``a`` and ``b``, over their common rows."""
    (names_a, rows_a), (names_b, rows_b) = read_results(a), read_results(b)
    count = min(len(rows_a), len(rows_b))
    column_b = {name: i for i, name in enumerate(names_b)}
    deviations = {name: _deviation(rows_a[:count, i], rows_b[:count, column_b[name]])
                  for i, name in enumerate(names_a) if name in column_b}
    return Comparison(deviations, tuple(n for n in names_a if n not in column_b),
                      tuple(n for n in names_b if n not in set(names_a)),
                      (len(rows_a), len(rows_b)))


def _deviation(a: np.ndarray, b: np.ndarray) -> float:
    """max |a - b|; NaN against NaN agrees, NaN against a number is infinitely far."""
    both_nan = np.isnan(a) & np.isnan(b)
    gaps = np.where(both_nan, 0.0, np.abs(a - b))
    return float(np.max(np.where(np.isnan(gaps), math.inf, gaps), initial=0.0))


def register(commands: argparse._SubParsersAction) -> None:
    """Add the ``compare`` subcommand."""
    compare = commands.add_parser("compare", help="the largest deviation of each recorded "
                                  "signal between two runs' results.csv")
    compare.add_argument("a", metavar="DIR_A")
    compare.add_argument("b", metavar="DIR_B")
    compare.add_argument("--tol", type=_tolerance, default=TOLERANCE,
                         help=f"largest absolute deviation allowed (default {TOLERANCE:g})")
    compare.set_defaults(handler=_compare)


def _compare(args: argparse.Namespace) -> int:
    comparison = compare_runs(Path(args.a), Path(args.b))
    width = max((len(name) for name in comparison.deviations), default=6)
    print(f"{'signal':{width}s}  max |A - B|")
    for name, deviation in comparison.deviations.items():
        print(f"{name:{width}s}  {deviation:.3g}")
    for label, names in (("A", comparison.only_in_a), ("B", comparison.only_in_b)):
        if names:
            print(f"only in {label}: {', '.join(names)}")
    if comparison.rows[0] != comparison.rows[1]:
        print(f"rows: {comparison.rows[0]} in A, {comparison.rows[1]} in B")
    name, largest = comparison.largest
    same = comparison.within(args.tol)
    verdict = "within" if same else ("BEYOND" if largest > args.tol else "NOT THE SAME RUNS")
    print(f"largest deviation {largest:.3g}{f' ({name})' if largest > 0 else ''}; "
          f"tolerance {args.tol:g}: {verdict}")
    return 0 if same else 1


def _tolerance(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got '{text}'") from None
    if not value >= 0 or math.isinf(value):
        raise argparse.ArgumentTypeError(f"expected a finite number >= 0, got {text}")
    return value
