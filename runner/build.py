"""A scenario's System: its components instantiated (native types or FMUs), the master's options,
the one builder's System, an algebraic loop refused at its connection. ``triflap check`` builds
through it, a run (``runner.run``) and the tools that step components too."""
from __future__ import annotations

from typing import Callable

from components.base import Component
from components.registry import component_type
from runner.master import MasterOptions, System
from runner.specs import ComponentSpec, Scenario


def instantiate(spec: ComponentSpec, seed: int) -> Component:
    """A component from its resolved spec (native type or FMU)."""
    if spec.fmu is not None:
        from runner.fmu import FmuComponent  # fmpy: for an FMU only
        return FmuComponent(spec.name, dict(spec.params), seed, fmu=spec.fmu)
    return component_type(spec.type_name)(spec.name, dict(spec.params), seed)


def _make(make: Callable, spec: ComponentSpec, seed: int) -> Component:
    """Instantiate; a component refusing its parameters is bad input at its entry."""
    try:
        return make(spec, seed)
    except (ValueError, TypeError) as error:
        raise spec.location.error(f"{spec.type_name} refused its parameters: {error}") from None


def master_options(scenario: Scenario) -> MasterOptions:
    """The scenario's communication step, algorithm, loop and fusion settings."""
    return MasterOptions(scenario.step, scenario.algorithm, scenario.loops,
                         scenario.loop_tolerance, scenario.loop_iterations, scenario.fuse)


def build(scenario: Scenario, make: Callable = instantiate) -> System:
    """The System of a scenario (through the one builder); an algebraic loop is a
    ScenarioError at the connection that closes it."""
    specs = scenario.components.values()
    system = System([_make(make, spec, scenario.seed) for spec in specs],
                    [(c.source, c.target) for c in scenario.connections],
                    {spec.name: spec.every for spec in specs},
                    {spec.name: spec.feedthrough for spec in specs if spec.feedthrough})
    if scenario.loops == "error" and system.loops():
        loop = system.loops()[0]
        inside = [c for c in scenario.connections
                  if f"{c.source.instance}.{c.source.variable}" in loop
                  and f"{c.target.instance}.{c.target.variable}" in loop]
        raise inside[0].location.error(
            f"algebraic loop {' -> '.join(loop)}: break it with a component without direct "
            "feedthrough, or set 'loops: iterate'")
    return system
