"""Feedthrough order of components and detection of algebraic loops.

Variable-level graph: a connection makes an edge from an output to an input; a declared direct
feedthrough makes an edge from an input to an output of the same component. A cycle in it is
an algebraic loop. Component-level graph: A before B when an output of A reaches, through a
connection, an input of B that some output of B feeds through. Its strongly connected
components are stepped in topological order (graphlib); inside one, in declaration order. An
acyclic graph's components are its nodes, each alone; a graph with a cycle has scipy's
strongly connected components, kept in the cache folder (``components.cache.remembered``):
scipy's import would double a check's time, so only the first check of a graph pays it. A
strongly connected group without a variable-level cycle is legal (each output still
has a well-defined value), but one of its feedthrough paths sees the value of the previous
step; a group with a cycle is an algebraic loop: an error, or iterated to a fixed point when
the scenario says ``loops: iterate``.
"""
from __future__ import annotations

import graphlib
from dataclasses import dataclass

import numpy as np

from components.cache import remembered

Edge = tuple[str, str]


@dataclass(frozen=True)
class Group:
    """Components stepped together: one, or a strongly connected set (in order)."""

    members: tuple[int, ...]
    loop: tuple[str, ...] = ()  # the variables of an algebraic loop, when there is one


def find_loop(edges: list[Edge]) -> tuple[str, ...]:
    """One cycle of a directed graph given by its edges, as the nodes around it; () if none."""
    sorter = graphlib.TopologicalSorter()
    for src, dst in edges:
        sorter.add(dst, src)
    try:
        sorter.prepare()
    except graphlib.CycleError as error:
        return tuple(error.args[1])
    return ()


def order(count: int, before: list[tuple[int, int]], variable_edges: list[Edge],
          owner: dict[str, int]) -> list[Group]:
    """Groups of component indices in feedthrough order.

    ``before`` holds (a, b) pairs: component a must step before b. ``variable_edges`` is the
    variable-level graph; ``owner`` maps each of its nodes to its component.
    """
    labels = _strong_components(count, before)
    sorter = graphlib.TopologicalSorter({int(label): set() for label in labels})
    for a, b in before:
        if labels[a] != labels[b]:
            sorter.add(int(labels[b]), int(labels[a]))
    groups = []
    for label in _stable_order(sorter, labels):
        members = tuple(i for i in range(count) if labels[i] == label)
        inside = [(s, d) for s, d in variable_edges
                  if owner[s] in members and owner[d] in members]
        groups.append(Group(members, find_loop(inside) if len(members) > 1 or inside else ()))
    return groups


def _strong_components(count: int, before: list[tuple[int, int]]) -> np.ndarray:
    """The strongly connected component of each node, as labels: each node alone when the graph
    has no cycle, else scipy's (kept on disk, module docstring)."""
    if not find_loop([(str(a), str(b)) for a, b in before]):
        return np.arange(count)
    adjacency = np.zeros((count, count))
    for a, b in before:
        adjacency[a, b] = 1.0
    return remembered("ordering-strong-components", "scipy", _scipy_strong_components, adjacency)


def _scipy_strong_components(adjacency: np.ndarray) -> np.ndarray:
    """scipy.sparse.csgraph's strongly connected components of a dense adjacency matrix."""
    from scipy.sparse.csgraph import connected_components  # only when not kept yet
    return connected_components(adjacency, directed=True, connection="strong")[1]


def _stable_order(sorter: graphlib.TopologicalSorter, labels: np.ndarray) -> list[int]:
    """Topological order that, among ready groups, keeps the declaration order."""
    first = {}
    for index, label in enumerate(labels):
        first.setdefault(int(label), index)
    sorter.prepare()
    result = []
    while sorter.is_active():
        ready = sorted(sorter.get_ready(), key=first.__getitem__)
        result.extend(ready)
        sorter.done(*ready)
    return result
