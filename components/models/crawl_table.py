"""Steady crawl speeds of the side model, and the speed table that stands in for it.

``steady_state`` runs side models (``crawl_model.CrawlSpace``) under constant flapping
frequencies until the gait settles and averages over whole beat periods. ``load_table``
tabulates the side speed and foot loads over a (f_side, f_back) grid with it and caches the
table on disk under ``$TRIFLAP_CACHE`` (default ``~/.cache/triflap``) keyed by a hash of
everything that shapes it (layout, amplitude laws, grid, numerics, pymunk version,
MODEL_VERSION), written atomically; ``interpolated`` reads it bilinearly on its uniform grid,
on CasADi symbols (the crawl component's compiled law).

A build takes about half a minute, so it reports itself on this module's ``logging`` logger at
INFO: a line when it starts (what, how many points, where it is cached), progress records
carrying ``progress = (done, total)`` in their ``extra`` as the side models advance, and a line
when it ends. Where they go is the application's choice (the command line shows them on
stderr); with no handler configured nothing is printed.

Amplitude laws of the table (the actuator's): lift k_F f, first harmonic A1 = c1 f^2, second
harmonic A2 = c2 f^2. Crank angles start at 0 together, so with f_side = f_back the modules
beat in phase.
"""
from __future__ import annotations

import hashlib
import json
import logging
import math
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Callable, Sequence

import casadi as ca
import numpy as np
import pymunk

from components.cache import cache_dir, save_array, write_atomically
from components.models.crawl_model import TWO_PI, CrawlSpace, Numerics, SideLayout

MODEL_VERSION = 2  # bump when the side model changes (2: a longer ground): old tables are rebuilt
CHUNK = 0.01  # s, steady runs advance in chunks of this with the crank angles updated
log = logging.getLogger(__name__)
Progress = Callable[[int, int], None]  # (chunks done, chunks in all)


@dataclass(frozen=True)
class AmplitudeLaws:
    """Module forces as functions of the flapping frequency (the actuator's laws)."""

    lift_per_hz: float  # N/Hz, k_F
    inertial_vibration: float  # N/Hz^2, A1 / f^2
    aero_vibration: float  # N/Hz^2, A2 / f^2

    def drive(self, frequencies: Sequence[float], t: float) -> np.ndarray:
        """Drive rows (crawl_model.DRIVE_ROWS) of modules turning since t = 0 at constant f."""
        f = np.asarray(frequencies, dtype=float)
        return np.array([f, np.mod(TWO_PI * f * t, TWO_PI), self.lift_per_hz * f,
                         self.inertial_vibration * f * f, self.aero_vibration * f * f])


def beat_windows(frequencies: np.ndarray, average: float) -> np.ndarray:
    """Whole beat periods of the fastest module covering at least ``average`` (s) per side."""
    fastest = np.max(np.atleast_2d(frequencies), axis=1)
    periods = np.ceil(average * fastest - 1e-9) / np.maximum(fastest, 1e-12)
    return np.where(fastest * average > 1.0, periods, average)


def steady_state(layouts: Sequence[SideLayout], frequencies: np.ndarray, laws: AmplitudeLaws,
                 settle: float, average: float, numerics: Numerics = Numerics(),
                 progress: Progress | None = None) -> np.ndarray:
    """Per side: steady speed (m/s), front and rear foot load (N).

    ``frequencies`` holds one row (f_side, f_back) per layout. The sides run together for
    ``settle`` and then at least ``average`` more, ending on whole beat periods of each side.
    ``progress(done, total)`` is called after each chunk of CHUNK seconds.
    """
    frequencies = np.atleast_2d(np.asarray(frequencies, dtype=float))
    windows = beat_windows(frequencies, average)
    space = CrawlSpace(layouts, numerics, history_time=float(windows.max()) + CHUNK)
    chunks = math.ceil((settle + windows.max()) / CHUNK - 1e-9)
    for chunk in range(chunks):
        space.advance(np.array([laws.drive(row, space.time) for row in frequencies]), CHUNK)
        if progress is not None:
            progress(chunk + 1, chunks)
    return space.history.means(windows)


@dataclass(frozen=True)
class TableSpec:
    """Everything that shapes a speed table."""

    layout: SideLayout
    laws: AmplitudeLaws
    max_frequency: float  # Hz, the grid spans [0, max] on both axes
    points: tuple[int, int]  # grid points along f_side, f_back
    settle: float  # s
    average: float  # s
    numerics: Numerics

    def grid(self) -> tuple[np.ndarray, np.ndarray]:
        """The f_side and f_back grid lines (Hz)."""
        return (np.linspace(0.0, self.max_frequency, self.points[0]),
                np.linspace(0.0, self.max_frequency, self.points[1]))

    def key(self) -> str:
        """Hash of every number that shapes the table, with the model and pymunk versions."""
        text = json.dumps({"spec": asdict(self), "model": MODEL_VERSION,
                           "pymunk": pymunk.version}, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:24]


def build_table(spec: TableSpec, progress: Progress | None = None) -> np.ndarray:
    """Steady (speed, front load, rear load) at every grid point, shape (n_side, n_back, 3)."""
    f_side, f_back = spec.grid()
    pairs = np.array([(a, b) for a in f_side for b in f_back])
    values = steady_state([spec.layout] * len(pairs), pairs, spec.laws, spec.settle,
                          spec.average, spec.numerics, progress)
    return values.reshape(len(f_side), len(f_back), 3)


def table_path(spec: TableSpec) -> Path:
    """Where the table of ``spec`` is cached."""
    return cache_dir() / f"crawl-table-{spec.key()}.npy"


def load_table(spec: TableSpec, owner: str = "") -> np.ndarray:
    """The cached table of ``spec``, built (and logged, naming ``owner``) and cached first when
    it is missing."""
    path = table_path(spec)
    if path.exists():
        return np.load(path)
    what = "the crawl table" + (f" for {owner}" if owner else "")
    log.info("building %s (%d x %d points, %g s of side model each; none is cached for these "
             "parameters under %s)", what, *spec.points, spec.settle + spec.average, path.parent)
    started = time.perf_counter()
    values = build_table(spec, _logged_progress(what))
    log.info("built %s in %.0f s", what, time.perf_counter() - started)
    write_atomically(path, lambda temporary: save_array(temporary, values))
    return values


def _logged_progress(what: str) -> Progress:
    """A progress callback that logs each whole percent once (records with ``progress``)."""
    shown = -1

    def report(done: int, total: int) -> None:
        nonlocal shown
        percent = 100 * done // total
        if percent != shown:
            shown = percent
            log.info("building %s: %d %%", what, percent,
                     extra={"progress": (done, total), "work": f"building {what}",
                            "unit": "chunk"})
    return report


def interpolated(values: ca.MX, points: tuple[int, int], spacing: tuple[ca.MX, ca.MX],
                 max_frequency: ca.MX, f_side: ca.MX, f_back: ca.MX) -> list[ca.MX]:
    """(speed m/s, front load N, rear load N) at (f_side, f_back), bilinear in the table
    ``values`` (flat, [i_side][j_back][quantity]) of ``points`` grid points per axis, the
    frequencies clipped to the grid: a query's cell is its frequency over the axis' spacing,
    and the value four corners and two weights."""
    i, along = _cell(f_side, spacing[0], max_frequency, points[0] - 2)
    j, across = _cell(f_back, spacing[1], max_frequency, points[1] - 2)
    rest_along, rest_across = 1.0 - along, 1.0 - across

    def corner(di: int, dj: int) -> list[ca.MX]:
        at = ((i + di) * points[1] + j + dj) * 3
        return [values[at + quantity] for quantity in range(3)]

    return [(near_low * rest_along + near_high * along) * rest_across
            + (far_low * rest_along + far_high * along) * across
            for near_low, near_high, far_low, far_high in zip(corner(0, 0), corner(1, 0),
                                                              corner(0, 1), corner(1, 1))]


def _cell(frequency: ca.MX, spacing: ca.MX, max_frequency: ca.MX, last_cell: int
          ) -> tuple[ca.MX, ca.MX]:
    """Cell index of a frequency clipped to the grid, and its weight within the cell."""
    scaled = ca.fmin(ca.fmax(frequency, 0.0), max_frequency) / spacing
    cell = ca.fmin(ca.floor(scaled), last_cell)
    return cell, scaled - cell
