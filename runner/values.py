"""The values a scenario writes: robot-card references, input values, the variable a name
declares.

A value may name a robot-card value instead of retyping its number: ``{card: NAME}`` stands for
``components.card.robot.NAME`` (its exact number, or its tuple for a vector), as a whole value
or as one element of a list, wherever a parameter or an input is given (params, inputs, a
phase's ``set``, ``--set``).
"""
from __future__ import annotations

from typing import Any

from components.base import PARAMETER, Variable, coerce_parameter
from components.card import robot
from components.card.quantity import plain
from components.documents.errors import Location, did_you_mean


def declared_variable(by_name: dict[str, Variable], name: str, location: Location, instance: str,
              type_name: str) -> Variable:
    if name not in by_name:
        raise location.error(f"{instance} ({type_name}) has no variable '{name}'"
                             f"{did_you_mean(name, by_name)}; 'triflap describe {type_name}' "
                             "lists them")
    return by_name[name]


def input_value(var: Variable, value: Any, element: int | None = None) -> Any:
    """A value for an input (or one element of it): of the input's shape and type (a number, a
    whole number, true or false, a text), in its range."""
    start = var.start[element - 1] if element else var.start
    return coerce_parameter(Variable(PARAMETER, start, var.unit, valid=var.valid), value)


def card_references(value: Any, location: Location) -> Any:
    """``value`` with each ``{card: NAME}`` (whole, or an element of a list) replaced by the
    robot card's value NAME; ScenarioError at ``location`` for an unknown name."""
    if isinstance(value, list):
        return [card_references(v, location.child(i)) for i, v in enumerate(value)]
    if not isinstance(value, dict) or "card" not in value:
        return value
    name = value["card"]
    if len(value) != 1 or not isinstance(name, str):
        raise location.error("a card reference is {card: NAME}, NAME a robot card value")
    values = robot.values()
    if name not in values:
        raise location.error(f"unknown card value '{name}'{did_you_mean(name.upper(), values)}; "
                             "the robot card (components/card/) lists them")
    return plain(values[name])


def article(causality: str) -> str:
    return {"input": "an input", "output": "an output", "parameter": "a parameter"}[causality]
