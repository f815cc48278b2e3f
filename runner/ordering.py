"""Feedthrough order of components and detection of algebraic loops.

Variable-level graph: a connection makes an edge from an output to an input; a declared direct
feedthrough makes an edge from an input to an output of the same component. A cycle in it is
an algebraic loop. Component-level graph: A before B when an output of A reaches, through a
connection, an input of B that some output of B feeds through. Its strongly connected
components (Tarjan's algorithm) are stepped in topological order (graphlib); inside one, in declaration
order. A strongly connected group without a variable-level cycle is legal (each output still
has a well-defined value), but one of its feedthrough paths sees the value of the previous
step; a group with a cycle is an algebraic loop: an error, or iterated to a fixed point when
the scenario says ``loops: iterate``.
"""
from __future__ import annotations

import graphlib
from dataclasses import dataclass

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
    labels = strong_components(count, before)
    sorter = graphlib.TopologicalSorter({label: set() for label in labels})
    for a, b in before:
        if labels[a] != labels[b]:
            sorter.add(labels[b], labels[a])
    groups = []
    for label in _stable_order(sorter, labels):
        members = tuple(i for i in range(count) if labels[i] == label)
        inside = [(s, d) for s, d in variable_edges
                  if owner[s] in members and owner[d] in members]
        groups.append(Group(members, find_loop(inside) if len(members) > 1 or inside else ()))
    return groups


def strong_components(count: int, edges: list[tuple[int, int]]) -> list[int]:
    """The strongly connected component of each of the nodes 0..count-1, labelled by one of its
    nodes (Tarjan's algorithm; it recurses as deep as the longest path, a few components)."""
    successors: list[list[int]] = [[] for _ in range(count)]
    for a, b in edges:
        successors[a].append(b)
    rank: dict[int, int] = {}  # the order in which the search reached each node
    low, labels, path = [0] * count, [-1] * count, []

    def visit(node: int) -> None:
        rank[node] = low[node] = len(rank)
        path.append(node)
        for successor in successors[node]:
            if successor not in rank:
                visit(successor)
                low[node] = min(low[node], low[successor])
            elif labels[successor] < 0:  # still on the path: the same component
                low[node] = min(low[node], rank[successor])
        if low[node] == rank[node]:  # node is the first of its component to be reached
            while labels[node] < 0:
                labels[path.pop()] = node

    for node in range(count):
        if node not in rank:
            visit(node)
    return labels


def _stable_order(sorter: graphlib.TopologicalSorter, labels: list[int]) -> list[int]:
    """Topological order that, among ready groups, keeps the declaration order."""
    first: dict[int, int] = {}
    for index, label in enumerate(labels):
        first.setdefault(label, index)
    sorter.prepare()
    result = []
    while sorter.is_active():
        ready = sorted(sorter.get_ready(), key=first.__getitem__)
        result.extend(ready)
        sorter.done(*ready)
    return result
