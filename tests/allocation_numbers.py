"""The allocation's CasADi laws evaluated on numbers, for the tests."""
from __future__ import annotations

import casadi as ca
import numpy as np

from components.models.allocation import saturated, throttle_of


def numeric(law, count: int, constants: int) -> ca.Function:
    """An allocation law (``saturated(f, low, high)`` or ``throttle_of(f, coefficients)``) on
    ``count`` frequencies, as a CasADi Function of numbers."""
    frequencies, c = ca.SX.sym("f", count), ca.SX.sym("c", constants)
    value = law(frequencies, c[0], c[1]) if law is saturated else law(frequencies, c)
    return ca.Function(law.__name__, [frequencies, c], [value])


def saturate(frequencies: np.ndarray, low: float, high: float) -> np.ndarray:
    """``saturated`` on an array of frequencies."""
    f = np.asarray(frequencies, dtype=float).ravel()
    return np.array(numeric(saturated, f.size, 2)(f, [low, high])).ravel()


def throttle_from_frequency(frequency: np.ndarray, coefficients: tuple) -> np.ndarray:
    """``throttle_of`` on an array of frequencies (any shape)."""
    f = np.asarray(frequency, dtype=float)
    throttle = numeric(throttle_of, f.size, 3)(f.ravel(), coefficients)
    return np.array(throttle).reshape(f.shape)
