"""What every figure shares: a titled figure of shared time axes, axis labels with units (in
the report units of docs/design.md: degrees for angles), the phases shaded behind time plots,
and the samples sorted into modes (or phases) for colouring a path."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from matplotlib import colormaps
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from components.control.supervisor import Mode
from runner.plots.recording import Recording

MODE_SIGNAL = "supervisor.mode"
DEGREES = {"rad": "deg", "rad/s": "deg/s", "rad/s2": "deg/s2"}
FIGURE_WIDTH = 10.0  # in
ROW_HEIGHT = 2.3  # in, one time axes
PHASE_SHADE = ("0.93", "white")


class Skipped(Exception):
    """A figure that cannot be drawn from what the run recorded; the message says why."""


def time_figure(title: str, rows: int) -> tuple[Figure, list[Axes]]:
    """A titled figure of ``rows`` axes stacked on one shared time axis."""
    figure = Figure(figsize=(FIGURE_WIDTH, 1.2 + ROW_HEIGHT * rows), layout="constrained")
    axes = list(np.atleast_1d(figure.subplots(rows, 1, sharex=True, squeeze=False)[:, 0]))
    figure.suptitle(title)
    axes[-1].set_xlabel("time (s)")
    return figure, axes


def shown(recording: Recording, signal: str) -> tuple[np.ndarray, str]:
    """A signal's samples and unit as a figure shows them: angles in degrees."""
    values, unit = recording.signal(signal), recording.unit(signal)
    if unit in DEGREES:
        return np.degrees(values), DEGREES[unit]
    return values, unit


def label(quantity: str, unit: str) -> str:
    """An axis label: 'roll (deg)'; the quantity alone without a unit."""
    return f"{quantity} ({unit})" if unit and unit != "1" else quantity


def require(recording: Recording, *signals: str) -> None:
    """Skipped unless every signal was recorded, naming the missing ones."""
    missing = [signal for signal in signals if not recording.has(signal)]
    if missing:
        raise Skipped(f"not recorded: {', '.join(missing)}")


def shade_phases(axes: list[Axes], recording: Recording) -> None:
    """Shade the phases alternately behind time axes and name them on the first."""
    for k, phase in enumerate(p for p in recording.phases if p.get("start") is not None):
        end = phase["end"] if phase.get("end") is not None else recording.time[-1]
        for each in axes:
            each.axvspan(phase["start"], end, color=PHASE_SHADE[k % 2], zorder=0, lw=0)
        axes[0].annotate(phase["name"], ((phase["start"] + end) / 2.0, 1.0),
                         xycoords=("data", "axes fraction"), ha="center", va="bottom",
                         fontsize=7, annotation_clip=True)


@dataclass
class Categories:
    """Each sample's category (a mode, else a phase) and the categories' names."""

    of_sample: np.ndarray  # int, one per sample
    names: dict[int, str]
    kind: str  # "mode" or "phase"


def categories(recording: Recording) -> Categories:
    """The samples sorted by the supervisor's mode when it was recorded, else by phase."""
    if recording.has(MODE_SIGNAL):
        modes = np.rint(recording.signal(MODE_SIGNAL)).astype(int)
        return Categories(modes, {int(m): _mode_name(int(m)) for m in np.unique(modes)}, "mode")
    of_sample = np.full(recording.time.size, -1)
    names = {-1: "no phase"}
    for k, phase in enumerate(recording.phases):
        if phase.get("start") is None:
            continue
        end = phase["end"] if phase.get("end") is not None else math.inf
        of_sample[(recording.time >= phase["start"]) & (recording.time <= end)] = k
        names[k] = phase["name"]
    return Categories(of_sample, {k: names[k] for k in np.unique(of_sample)}, "phase")


def _mode_name(number: int) -> str:
    try:
        return Mode(number).name.lower()
    except ValueError:
        return f"mode {number}"


def category_colours(cats: Categories) -> dict[int, tuple]:
    """A colour per category: a mode (or phase) keeps its colour from run to run."""
    palette = colormaps["tab10"]
    return {key: palette(key % 10) if key >= 0 else (0.5, 0.5, 0.5, 1.0) for key in cats.names}
