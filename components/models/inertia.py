"""The inertia tensor of a rigid body: what makes nine numbers one.

A body's inertia tensor about its centre of mass is symmetric and positive definite, and its
principal moments obey the triangle inequality, I_1 + I_2 >= I_3 for every ordering (each moment
is a sum of squared distances from two axes: I_1 + I_2 - I_3 = 2 sum m z^2 in the principal
frame). The declarations check each element's range; this checks the tensor whole.
"""
from __future__ import annotations

from typing import Any, Mapping, Sequence

import numpy as np

from components.documents.errors import Location

RELATIVE_TOLERANCE = 1e-9  # of the largest element: rounding in a tensor summed from parts


def inertia_problem(values: Sequence[float]) -> str | None:
    """What keeps a row-major 3 x 3 tensor from being a body's inertia, or None."""
    tensor = np.asarray(values, dtype=float).reshape(3, 3)
    tolerance = RELATIVE_TOLERANCE * float(np.max(np.abs(tensor)))
    if not np.allclose(tensor, tensor.T, rtol=0.0, atol=tolerance):
        return "expected a symmetric tensor (row-major: element [2] equals [4], [3] equals " \
               "[7], [6] equals [8])"
    moments = np.linalg.eigvalsh(tensor)
    if not moments[0] > tolerance:
        return f"expected a positive definite tensor, got principal moments {_listed(moments)}"
    if moments[0] + moments[1] < moments[2] - tolerance:
        return ("expected principal moments no one of which exceeds the sum of the other two, "
                f"got {_listed(moments)}")
    return None


def check_inertia(parameters: Mapping[str, Any], where: Mapping[str, Location]) -> None:
    """Refuse the ``inertia`` parameter (row-major 3 x 3) when it is not a body's, at its place."""
    problem = inertia_problem(parameters["inertia"])
    if problem:
        raise where["inertia"].error(problem)


def _listed(moments: np.ndarray) -> str:
    return "[" + ", ".join(f"{m:.4g}" for m in moments) + "] kg.m2"
