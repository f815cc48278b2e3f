"""scipy.linalg's ``expm`` and ``solve_continuous_lyapunov``, each result kept on disk.

The disturbances' set-up needs both for a few small matrices, the same ones run after run, and
importing scipy.linalg takes longer than the rest of a warm run's set-up. So each result is
kept in the cache folder (``components.cache``) as ``linalg-<key>.npy``, the key hashing the
function's name, the arguments' shapes and exact bytes and scipy's version: a warm run reads
the result back to the bit and does not import scipy. Files are written atomically, so parallel
processes share them; one that cannot be read is computed again.
"""
from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np

from components.cache import cache_dir, library_version, write_atomically


def expm(a: np.ndarray) -> np.ndarray:
    """The matrix exponential e^a (scipy.linalg.expm)."""
    return _remembered("expm", a)


def solve_continuous_lyapunov(a: np.ndarray, q: np.ndarray) -> np.ndarray:
    """X with a X + X a^T = q (scipy.linalg.solve_continuous_lyapunov)."""
    return _remembered("solve_continuous_lyapunov", a, q)


def _remembered(name: str, *arguments: np.ndarray) -> np.ndarray:
    arrays = [np.ascontiguousarray(argument, dtype=float) for argument in arguments]
    path = _path(name, arrays)
    try:
        return np.load(path, allow_pickle=False)
    except (OSError, ValueError):
        pass
    import scipy.linalg  # only when the result is not kept yet (module docstring)
    result = np.asarray(getattr(scipy.linalg, name)(*arrays), dtype=float)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomically(path, lambda temporary: _save(temporary, result))
    return result


def _save(path: Path, result: np.ndarray) -> None:
    with open(path, "wb") as file:
        np.save(file, result, allow_pickle=False)


def _path(name: str, arrays: list[np.ndarray]) -> Path:
    key = hashlib.sha256(f"{name} scipy {library_version('scipy')}".encode())
    for array in arrays:
        key.update(repr(array.shape).encode() + array.tobytes())
    return cache_dir() / f"linalg-{key.hexdigest()[:24]}.npy"

