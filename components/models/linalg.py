"""scipy.linalg's ``expm`` and ``solve_continuous_lyapunov``, each result kept on disk.

The disturbances' set-up needs both for a few small matrices, the same ones run after run, and
importing scipy.linalg takes longer than the rest of a warm run's set-up. So each result is
kept in the cache folder (``components.cache.remembered``) as ``linalg-<function>-<key>.npy``:
a warm run reads the result back to the bit and does not import scipy.
"""
from __future__ import annotations

import numpy as np

from components.cache import remembered


def expm(a: np.ndarray) -> np.ndarray:
    """The matrix exponential e^a (scipy.linalg.expm)."""
    return _remembered("expm", a)


def solve_continuous_lyapunov(a: np.ndarray, q: np.ndarray) -> np.ndarray:
    """X with a X + X a^T = q (scipy.linalg.solve_continuous_lyapunov)."""
    return _remembered("solve_continuous_lyapunov", a, q)


def _remembered(name: str, *arguments: np.ndarray) -> np.ndarray:
    arrays = [np.ascontiguousarray(argument, dtype=float) for argument in arguments]
    return remembered(f"linalg-{name}", "scipy", lambda *given: _scipy(name, given), *arrays)


def _scipy(name: str, arrays: tuple[np.ndarray, ...]) -> np.ndarray:
    import scipy.linalg  # only when the result is not kept yet (module docstring)
    return np.asarray(getattr(scipy.linalg, name)(*arrays), dtype=float)
