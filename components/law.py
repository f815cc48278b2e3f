"""A component's step declared as one evaluation of its compiled law, for the master to fuse.

A component whose ``do_step(t, h)`` is, in a given configuration, exactly one call of a
``ComponentStep`` (``components.codegen``: state, inputs and constants in, state and outputs
out) says so by returning a ``Law`` from ``Component.step_law(h)``. The master may then step it in
one C loop with the other fused components of the macro step, in the same Gauss-Seidel order
(docs/design.md, "Fused macro steps"); the results are the same numbers, since the same compiled
function runs on the same arrays.

What ``do_step`` does around its law is declared, not run:
- ``guards``: the law is the step only while each guarded input lies in its closed interval
  (an armed gate at 1, a hand-over flag at 0). Outside it, or on NaN, the master calls
  ``do_step`` for that step, which does what the Python code does (reset, hand over).
- ``noise``: the standard normal draws the law reads each step, ``NoiseRows.width`` of them, in
  the order ``do_step`` would take them from the component's own generator.
A component whose answer to ``step_law(h)`` changes (an alignment that ends, a parameter that turns
a branch on) calls ``Component.law_changed()``, and the master asks again before its next step.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from components.codegen import ComponentStep


@dataclass(frozen=True)
class Guard:
    """The law is the step while ``inputs[index]`` lies in [low, high]."""

    index: int
    low: float = -math.inf
    high: float = math.inf


def below(index: int, threshold: float) -> Guard:
    """A guard holding while ``inputs[index] < threshold``."""
    return Guard(index, high=math.nextafter(threshold, -math.inf))


@dataclass(frozen=True)
class Law:
    """What one step of a component is: its compiled law, the guards under which the law is the
    whole step, the noise rows it reads (None: none), the input array it reads (None: the
    component's inputs; a view of their first part, say) and the array whose first value the
    master sets to the step's start time t before each step (None: the law reads no time)."""

    step: "ComponentStep"
    guards: tuple[Guard, ...] = ()
    noise: "NoiseRows | None" = None
    inputs: np.ndarray | None = None
    time: np.ndarray | None = None


class NoiseRows:
    """Standard normal draws of a Generator, ``width`` per step, drawn ``rows`` steps at a time.

    ``take()`` puts the next step's draws in ``current`` (the array a law reads as its noise
    argument) and returns it. The numbers are those of one ``standard_normal(width)`` call per
    step: the Generator fills a block row after row, so the order is the same. The master's fused
    loop takes rows from ``values`` at ``row[0]`` itself, having checked with ``left()`` that
    they are there, and ``refill()`` keeps the rows not yet taken at the front.
    """

    def __init__(self, rng: np.random.Generator, width: int, rows: int = 256) -> None:
        self.rng, self.width = rng, width
        self.values = np.zeros((rows, width))
        self.row = np.array([rows], dtype=np.int64)  # nothing drawn yet
        self.current = np.zeros(width)

    def left(self) -> int:
        """Rows drawn and not yet taken."""
        return len(self.values) - int(self.row[0])

    def refill(self) -> None:
        """Draw rows behind those not yet taken, so that the block is full again."""
        kept = self.values[self.row[0]:].copy()
        self.values[:len(kept)] = kept
        self.values[len(kept):] = self.rng.standard_normal((len(self.values) - len(kept),
                                                            self.width))
        self.row[0] = 0

    def take(self) -> np.ndarray:
        """The next step's draws, in ``current``."""
        if not self.left():
            self.refill()
        self.current[:] = self.values[self.row[0]]
        self.row[0] += 1
        return self.current
