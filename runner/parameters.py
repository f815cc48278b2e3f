"""The parameters of one instance, settled before a run: which of two alternatives counts, and
the component's own check of the values (``Component.check_parameters``).

A parameter is given in layers: the parameters a replaced instance hands on, the scenario files
(a base before the file that extends it), then the command line. Where two parameters are
alternatives (``Parameter(alternative_to=...)``, like Reference's plan file and inline plan text),
the one given last counts and the other keeps its start value: ``--set reference.plan=FILE``
flies FILE instead of the plan_text the scenario gives. Both given in one file, or both on the
command line, is an error: neither is the later.
"""
from __future__ import annotations

from typing import Any, Mapping

from components.base import PARAMETER, Variable
from components.documents.errors import Location
from components.registry import component_type

Given = dict[str, tuple[Any, Location]]  # parameter name -> (value, where it was written)


def in_given_order(*layers: Given) -> Given:
    """The layers merged, a later one overriding, each name placed where it was last given."""
    merged: Given = {}
    for layer in layers:
        for name, item in layer.items():
            merged.pop(name, None)
            merged[name] = item
    return merged


def settle_alternatives(given: Given, variables: Mapping[str, Variable]) -> Given:
    """``given`` (in the order given) less each alternative that one given later replaces;
    ScenarioError for two alternatives given in one place."""
    settled = dict(given)
    order = list(given)
    for position, name in enumerate(order):
        for other in alternatives(name, variables) & set(order[:position]):
            earlier, later = given[other][1], given[name][1]
            if earlier.file == later.file:
                raise later.error(f"give either {other} or {name}, not both ({other} is given "
                                  f"at {_place(earlier)}); one given later, in a file that "
                                  "extends this one or on the command line, replaces the other")
            settled.pop(other, None)
    return settled


def alternatives(name: str, variables: Mapping[str, Variable]) -> set[str]:
    """The parameters that give what ``name`` gives another way (declared on either side)."""
    own = variables[name].alternative_to if name in variables else ()
    return set(own) | {v.name for v in variables.values() if name in v.alternative_to}


def check_values(type_name: str, variables: tuple[Variable, ...], values: Mapping[str, Any],
                 given: Given, entry: Location) -> None:
    """Hand an instance's parameter values (the given ones resolved) to its component's
    ``check_parameters``; an FMU has no such check."""
    component = component_type(type_name)
    if component is None:
        return
    starts = {v.name: v.start for v in variables if v.causality == PARAMETER}
    where = {name: given[name][1] if name in given else entry.child("params").child(name)
             for name in starts}
    try:
        component.check_parameters({**starts, **values}, where)
    except (ValueError, TypeError) as error:  # a check that forgot to say where
        raise entry.error(f"{type_name} refused its parameters: {error}") from None


def _place(location: Location) -> str:
    return f"{location.file}:{location.line}" if location.line else location.key
