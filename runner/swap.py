"""Swap-in from the command line: ``--swap INSTANCE=PATH.fmu`` runs a scenario with one of its
instances replaced by an FMU with the same variables (an FMU ``triflap export`` built from the
instance's type, or another tool's).

The native instance is resolved first, and the FMU takes over everything it would have had:
every parameter value (the scenario's, the robot's physical values under ``robot:``, and the
declared starts, which are the robot card's defaults), the scenario's seed in the FMU's Integer
parameter ``seed`` (the import's rule, runner.fmu), its rate (``every``), its start inputs and its feedthrough (the native
instance's own, which may depend on its parameters), so the swapped run equals the native one.
"""
from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Sequence

from components.base import PARAMETER, Variable
from components.documents.errors import Location, did_you_mean
from runner.fmu import FmuError, fmu_variables
from runner.build import instantiate
from runner.draft import COMMAND_LINE
from runner.specs import ComponentSpec, Scenario
from runner.values import article

SWAP = Location(COMMAND_LINE, 0, "--swap")
SHOWN = 3  # the differences an error names


def swap_in(scenario: Scenario, swaps: Sequence[str]) -> Scenario:
    """The scenario with each ``INSTANCE=PATH.fmu`` of ``swaps`` replaced by its FMU;
    ScenarioError (one line) for a malformed item, an unknown instance, a missing or unusable
    file, or an FMU whose variables are not the instance's."""
    components = dict(scenario.components)
    for text in swaps:
        instance, path = _parse(text)
        if instance not in components:
            raise SWAP.error(f"unknown instance '{instance}'{did_you_mean(instance, components)}")
        components[instance] = swapped(components[instance], path, scenario.seed)
    return dataclasses.replace(scenario, components=components)


def _parse(text: str) -> tuple[str, Path]:
    instance, _, path = text.partition("=")
    if not instance.strip() or not path.strip():
        raise SWAP.error(f"expected INSTANCE=PATH.fmu, got '{text}'")
    path = Path(path.strip())
    if not path.is_file():
        raise SWAP.error(f"{path}: FMU file not found")
    return instance.strip(), path.resolve()


def swapped(native: ComponentSpec, path: Path, seed: int) -> ComponentSpec:
    """The spec of the FMU at ``path`` in the place of ``native``, with all it had."""
    try:
        variables = fmu_variables(path)
    except FmuError as error:
        raise SWAP.error(f"{path}: {error}") from None
    differences = _differences(native.variables, variables)
    if differences:
        more = len(differences) - SHOWN
        raise SWAP.error(f"{path}: the FMU's variables are not those of {native.name} "
                         f"({native.type_name}): {'; '.join(differences[:SHOWN])}"
                         + (f"; and {more} more" if more > 0 else ""))
    params = {v.name: v.start for v in native.variables if v.causality == PARAMETER}
    params.update(native.params)  # the seed: the FMU's seed parameter takes the instance's
    feedthrough = native.feedthrough or instantiate(native, seed).feedthrough()
    return dataclasses.replace(native, type_name=f"fmu:{path.name}", fmu=str(path),
                               params=params, variables=variables, feedthrough=feedthrough)


def _differences(native: tuple[Variable, ...], fmu: tuple[Variable, ...]) -> list[str]:
    """What keeps the FMU from standing in: a variable it lacks or declares otherwise, or an
    input or output it has beyond the native's (extra parameters keep their starts)."""
    theirs = {v.name: v for v in fmu}
    found = []
    for var in native:
        got = theirs.get(var.name)
        if got is None:
            found.append(f"it has no {var.causality} '{var.name}'")
        elif _shape(got) != _shape(var):
            found.append(f"its '{var.name}' is {_shape(got)}, not {_shape(var)}")
    ours = {v.name for v in native}
    found += [f"it has an extra {v.causality} '{v.name}'" for v in fmu
              if v.name not in ours and v.causality != PARAMETER]
    return found


def _shape(var: Variable) -> str:
    """'a parameter', 'an input of 3 elements in m/s', ..."""
    size = f" of {var.size} elements" if var.size else ""
    return f"{article(var.causality)}{size} in {var.unit or '1'}"

