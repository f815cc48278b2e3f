"""Noise and filter primitives shared by the sensor models (all exact for a fixed step h).

White noise convention: a datasheet's noise density N (one-sided amplitude spectral density,
unit/sqrt(Hz)) sampled every h with the output band-limited to the Nyquist frequency 1/(2h)
(the sensor's digital low-pass matched to its sample rate) has the per-sample standard
deviation sigma = N sqrt(1/(2h)). A random walk with density q (unit/sqrt(s)) moves by
q sqrt(h) per step.

``NormalStream`` hands out a Generator's standard normal draws one at a time in the order they
are asked for, drawn in blocks: the same numbers as one ``standard_normal()`` call each (the
Generator draws them one after the other either way), for a fraction of the cost of a call.
"""
from __future__ import annotations

import math
from typing import Any

import casadi as ca
import numpy as np


def white_sigma(density: float, h: float) -> float:
    """Per-sample std of white noise of one-sided density ``density`` sampled every h."""
    return density * math.sqrt(0.5 / h)


def walk_sigma(density: float, h: float) -> float:
    """Per-step std of a random walk of density ``density`` (unit/sqrt(s))."""
    return density * math.sqrt(h)


def lag_gain(time_constant: float, h: float) -> float:
    """Exact zero-order-hold gain of a first-order lag y' = (u - y) / tau over one step h."""
    return 1.0 - math.exp(-h / time_constant) if time_constant > 0.0 else 1.0


def range_noise_std(distance: Any, std_a: Any, point_a: Any, std_b: Any, point_b: Any) -> Any:
    """Std of a VL53L1X range: std_a (1 + exp(k (d - point_a))), k = ln(std_b/std_a)/(b - a).

    Bitcraze's model of the VL53L1X (crazyflie-firmware, zranger2.c): a few mm up to ~2.5 m,
    growing exponentially to ~0.2 m at 4 m. On floats (a float) and on CasADi symbols alike (the
    estimator's compiled step weighs its height rows with it).
    """
    k = ca.log(std_b / std_a) / (point_b - point_a)
    return std_a * (1.0 + ca.exp(k * (distance - point_a)))


class NormalStream:
    """Standard normal draws of ``rng``, taken one at a time from blocks of ``block`` (same
    sequence as drawing them one by one). Once a stream is in use, draw from the Generator only
    through it."""

    def __init__(self, rng: np.random.Generator, block: int = 1024) -> None:
        self._rng, self._block = rng, block
        self._values: list[float] = []
        self._next = 0

    def one(self) -> float:
        """The next draw."""
        if self._next == len(self._values):
            self._values, self._next = self._rng.standard_normal(self._block).tolist(), 0
        self._next += 1
        return self._values[self._next - 1]
