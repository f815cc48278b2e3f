"""The robot's physical parameters: one knob each, read by every component that models them.

A parameter declared ``physical=True`` (the mass, inertia and geometry, the legs, friction and
drag, the motor, the lift and vibration laws, the cell) belongs to the robot, not to one
component. A scenario sets it once, under the top-level ``robot:`` (or ``--set
robot.NAME=value``), and every instance that declares it takes that value: the airframe and
the crawl contact share one mass, the actuator and the crawl contact one k_F. Setting it on one
instance is an error that names ``robot.NAME``, so a change never reaches one model of the
robot and misses another. An FMU instance takes the robot's value for each parameter of that
name it declares, unless the scenario sets it on the FMU's entry (an external model's names may
mean something else).

Controllers and the estimator keep their own models of these values as ``model_...``
parameters (``position.model_mass``), which ``robot:`` leaves alone: a controller may be wrong
about the robot on purpose.
"""
from __future__ import annotations

from typing import Any

from components.base import PARAMETER, Variable
from components.documents.errors import Location, did_you_mean
from runner.draft import ROBOT, ComponentEntry, Draft

Assigned = dict[str, tuple[Any, Location]]


def robot_values(draft: Draft, declared: dict[str, tuple[Variable, ...]]) -> dict[str, Assigned]:
    """Per instance, the robot's values (with where they were written) for the physical
    parameters it declares; a ScenarioError for a physical parameter set on one instance or a
    robot key that no instance declares."""
    for name, entry in draft.components.items():
        _check_not_set_on_instance(entry, declared[name], declared)
    shared: dict[str, Assigned] = {name: {} for name in draft.components}
    for key, (value, location) in draft.robot.items():
        takers = [name for name, entry in draft.components.items()
                  if _takes(entry, declared[name], key)]
        if not takers:
            raise location.error(_no_taker(key, draft, declared))
        for name in takers:
            shared[name][key] = (value, location)
    return shared


def _physical(variables: tuple[Variable, ...], key: str) -> bool:
    return any(v.name == key and v.causality == PARAMETER and v.physical for v in variables)


def _takes(entry: ComponentEntry, variables: tuple[Variable, ...], key: str) -> bool:
    if entry.fmu is None:
        return _physical(variables, key)
    return key not in entry.params and any(
        v.name == key and v.causality == PARAMETER for v in variables)


def _check_not_set_on_instance(entry: ComponentEntry, variables: tuple[Variable, ...],
                               declared: dict[str, tuple[Variable, ...]]) -> None:
    if entry.fmu is not None:
        return
    given = {**entry.inherited_params, **entry.params, **entry.command_line}
    for key, (_, location) in given.items():
        if _physical(variables, key):
            models = ", ".join(sorted(n for n, v in declared.items() if _physical(v, key)))
            raise location.error(
                f"'{key}' is a physical parameter of the robot ({models} model it): set it "
                f"once, as {ROBOT}.{key} (the top-level '{ROBOT}:' or --set {ROBOT}.{key}=...), "
                "so every model of the robot takes it")


def _no_taker(key: str, draft: Draft, declared: dict[str, tuple[Variable, ...]]) -> str:
    owners = [name for name, variables in declared.items()
              if any(v.name == key and v.causality == PARAMETER for v in variables)]
    if owners:
        return (f"'{key}' is not a physical parameter of the robot but a setting of "
                f"{', '.join(owners)}: set it as {owners[0]}.{key}")
    known = sorted({v.name for name, variables in declared.items() for v in variables
                    if _physical(variables, v.name) and draft.components[name].fmu is None})
    return (f"no component of this scenario models the robot's '{key}'"
            f"{did_you_mean(key, known)}; "
            "'triflap describe TYPE' marks the physical parameters")
