"""Flat-array layouts: named parts of one flat vector, laid out one after the other.

A ``Layout`` is an ordered tuple of (name, size) pairs. A component's input and output arrays
are laid out so (``port_layout``, from its declared variables), and so are the states, inputs,
parameters and constants of the CasADi laws and models. Plain functions, on numbers and on
CasADi symbols alike (``split``); the contract (``components.base``), the components and the
maths libraries all read layouts through these.
"""
from __future__ import annotations

from typing import Any, Iterable, Mapping, Sequence

import numpy as np

Layout = tuple[tuple[str, int], ...]


def size(layout: Layout) -> int:
    """Total number of scalars in a layout."""
    return sum(n for _, n in layout)


def slices(layout: Iterable[tuple[str, int]]) -> dict[str, slice]:
    """Where each named part of a flat vector laid out as (name, size) pairs sits."""
    parts, start = {}, 0
    for name, n in layout:
        parts[name] = slice(start, start + n)
        start += n
    return parts


def split(vector: Any, layout: Layout) -> dict[str, Any]:
    """Named parts of a vector (a CasADi symbol or an array), as views or sub-expressions."""
    return {name: vector[part] for name, part in slices(layout).items()}


def pack(layout: Layout, values: Mapping[str, float | Sequence[float]]) -> np.ndarray:
    """A flat vector from named values (every name of the layout, sizes checked)."""
    chunks = [np.atleast_1d(np.asarray(values[name], dtype=float)).ravel() for name, _ in layout]
    for (name, n), chunk in zip(layout, chunks):
        if chunk.size != n:
            raise ValueError(f"'{name}' needs {n} values, got {chunk.size}")
    return np.concatenate(chunks)


def port_layout(component: type, causality: str) -> Layout:
    """(name, width) of a component class's inputs or outputs in declaration order: the layout of
    its flat array, which a ``ComponentStep`` function reads or writes as a whole."""
    return tuple((v.name, v.width) for v in component.variables if v.causality == causality)
