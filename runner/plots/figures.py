"""The figures of a run, chosen from what it recorded, as PNG files.

Each figure is a function of the recording and the scene that returns a matplotlib Figure or
raises ``Skipped`` saying which signals it lacks; ``draw`` makes every one it can and notes the
others. Figures of a sweep (the metric over the swept parameters) are not among them: sweeps do
not exist yet, and their figure comes with them.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from matplotlib.figure import Figure

from runner.outputs import write_atomically
from runner.plots.flight_figures import attitude_figure, errors_figure, path_figure
from runner.plots.recording import Recording
from runner.plots.run_figures import (battery_figure, ground_figure, modules_figure,
                                      signals_figure, timeline_figure)
from runner.plots.scene import Scene
from runner.plots.style import Skipped

FigureMaker = Callable[[Recording, Scene], Figure]
FIGURES: tuple[tuple[str, FigureMaker], ...] = (
    ("path", path_figure),
    ("attitude", attitude_figure),
    ("errors", errors_figure),
    ("modules", modules_figure),
    ("battery", battery_figure),
    ("timeline", timeline_figure),
    ("ground", ground_figure),
)
SELECTED = ("signals", signals_figure)  # with --signals
DPI = 100


@dataclass
class Drawn:
    """One figure of the run: drawn (``figure``), or skipped with the reason (``note``)."""

    name: str
    figure: Figure | None = None
    note: str = ""

    @property
    def title(self) -> str:
        """What the figure shows, as its title says."""
        return self.figure.get_suptitle() if self.figure is not None else self.name


def draw(recording: Recording, scene: Scene, selected: bool = False) -> list[Drawn]:
    """Every figure the recording allows, in FIGURES' order (and the selected signals' figure
    when ``selected``); the others as notes."""
    makers = FIGURES + ((SELECTED,) if selected else ())
    drawn = []
    for name, maker in makers:
        try:
            drawn.append(Drawn(name, maker(recording, scene)))
        except Skipped as skipped:
            drawn.append(Drawn(name, note=str(skipped)))
    return drawn


def png_bytes(figure: Figure) -> bytes:
    """The figure as PNG."""
    from io import BytesIO
    buffer = BytesIO()
    figure.savefig(buffer, format="png", dpi=DPI)
    return buffer.getvalue()


def save(drawn: list[Drawn], folder: Path) -> dict[str, bytes]:
    """Write each drawn figure as ``folder/NAME.png``; the PNGs by name."""
    images = {}
    for each in drawn:
        if each.figure is not None:
            images[each.name] = png_bytes(each.figure)
            write_atomically(folder / f"{each.name}.png", images[each.name])
    return images
