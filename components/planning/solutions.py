"""Flyable plans' solutions kept on disk, so that a plan is solved once and not again by every
check and run (each solves it twice: the parameter check, then the set-up).

A solution is ``plan-<key>.json`` in the cache folder (``components.cache``,
``$TRIFLAP_CACHE``): the trajectory's coefficients and durations and the re-timing stretch, in
JSON, whose floats read back exactly. The key hashes everything that shapes the solution: the
plan (its repr, every number exact), the robot as the feasibility check sees it (``Vehicle()``,
from the card), the source of the planning, models and card packages, and the versions of
numpy, casadi and scipy. Files are written atomically, so parallel processes share them; one
that cannot be read is solved again.
"""
from __future__ import annotations

import functools
import hashlib
import json
from pathlib import Path

import casadi as ca
import numpy as np

from components.cache import cache_path, library_version, write_atomically
from components.planning.feasibility import Vehicle
from components.planning.trajectory import Trajectory

CODE = ("planning", "models", "card")  # the packages of components whose code shapes a solution


def cached(spec: object) -> tuple[Trajectory, float] | None:
    """The kept solution of a plan, or None when there is none."""
    try:
        saved = json.loads(_path(spec).read_text())
        return Trajectory(saved["coefficients"], saved["durations"]), saved["stretch"]
    except (OSError, ValueError, KeyError):
        return None


def keep(spec: object, trajectory: Trajectory, stretch: float) -> None:
    """Keep the solution of a flyable plan for the next process that asks for it."""
    path = _path(spec)
    text = json.dumps({"coefficients": trajectory.coefficients.tolist(),
                       "durations": trajectory.durations.tolist(), "stretch": stretch})
    write_atomically(path, lambda temporary: temporary.write_text(text))


def _path(spec: object) -> Path:
    return cache_path("plan", [repr(spec), repr(Vehicle()), _code_and_libraries()], ".json")


@functools.cache
def _code_and_libraries() -> str:
    root = Path(__file__).resolve().parents[1]
    code = hashlib.sha256()
    for path in sorted(p for package in CODE for p in (root / package).rglob("*.py")):
        code.update(f"{path.relative_to(root)}\n".encode() + path.read_bytes())
    return f"{code.hexdigest()} numpy {np.__version__} casadi {ca.__version__} " \
           f"scipy {library_version('scipy')}"
