"""The co-simulation master: builds components from a scenario and steps them.

Data: every component's outputs and inputs are views into one flat array ``store``
(outputs first, then inputs). A connection is a pair of scalar indices into it; each component
has two precomputed index arrays (where its inputs are, where their values come from), so one
numpy gather moves all of a component's inputs.

Algorithms, for the communication step h and component rates ``every: N``:
- Gauss-Seidel (default): components in feedthrough order; each gathers its inputs right
  before it steps, so it sees the outputs of those already stepped to t + h.
- Jacobi: all inputs are gathered once at the start of the macro step from the outputs at t,
  then every due component steps.
A component with ``every: N`` steps at t_k with k % N == 0 over N h, its inputs held from t_k.
Algebraic loops are an error naming the loop, or with ``loops: iterate`` a Gauss-Seidel
fixed-point iteration inside the loop (states saved and restored with get/set_state).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from components.base import INPUT, OUTPUT, Component, variable_names
from components.registry import component_types
from components.documents.errors import RunError
from runner.fmu import FmuComponent
from runner.ordering import Group, order
from runner.signals import parse_signal
from runner.specs import ComponentSpec, Scenario


def instantiate(spec: ComponentSpec, seed: int) -> Component:
    """A component from its resolved spec (native type or FMU)."""
    if spec.fmu is not None:
        return FmuComponent(spec.name, dict(spec.params), seed, fmu=spec.fmu)
    return component_types()[spec.type_name](spec.name, dict(spec.params), seed)


def _make(make: Callable, spec: ComponentSpec, seed: int) -> Component:
    """Instantiate; a component refusing its parameters is bad input at its entry."""
    try:
        return make(spec, seed)
    except (ValueError, TypeError) as error:
        raise spec.location.error(f"{spec.type_name} refused its parameters: {error}") from None


@dataclass
class Slot:
    """A scheduled component: what to call, where its inputs come from, its step factor."""

    component: Component
    targets: np.ndarray
    sources: np.ndarray
    every: int
    outputs: np.ndarray

    def gather(self, store: np.ndarray) -> None:
        """Copy the connected inputs from the outputs that feed them."""
        if self.targets.size:
            store[self.targets] = store[self.sources]


class System:
    """Instantiated components bound to one store, with signal indices and the step order."""

    def __init__(self, scenario: Scenario, make: Callable = instantiate) -> None:
        self.scenario = scenario
        self.components = [_make(make, spec, scenario.seed)
                           for spec in scenario.components.values()]
        self.names = [c.name for c in self.components]
        self.index: dict[str, int] = {}
        self.units: dict[str, str] = {}
        self.output_ranges: list[np.ndarray] = []
        self.store = self._bind()
        self.slots = self._slots()
        self.groups = self._groups()

    # ----- layout ----------------------------------------------------------------------------
    def _bind(self) -> np.ndarray:
        sizes = [(c.outputs.size, c.inputs.size) for c in self.components]
        n_out = sum(o for o, _ in sizes)
        store = np.zeros(n_out + sum(i for _, i in sizes))
        out_at, in_at = 0, n_out
        for component, (n_o, n_i) in zip(self.components, sizes):
            store[out_at:out_at + n_o] = component.outputs
            store[in_at:in_at + n_i] = component.inputs
            component.outputs = store[out_at:out_at + n_o]
            component.inputs = store[in_at:in_at + n_i]
            self.output_ranges.append(np.arange(out_at, out_at + n_o))
            self._name_scalars(component, OUTPUT, out_at)
            self._name_scalars(component, INPUT, in_at)
            out_at, in_at = out_at + n_o, in_at + n_i
        return store

    def _name_scalars(self, component: Component, causality: str, offset: int) -> None:
        for var in component.declared(causality):
            first = component.index(var.name)
            first = first.start if isinstance(first, slice) else first
            for k, scalar in enumerate(variable_names(var)):
                self.index[f"{component.name}.{scalar}"] = offset + first + k
                self.units[f"{component.name}.{scalar}"] = var.unit

    def parameter_reader(self, name: str) -> Callable[[], float]:
        """A reader of a numeric parameter (or one element) by ``inst.param[k]`` name."""
        ref = parse_signal(name)
        component = self.components[self.names.index(ref.instance)]
        if ref.element is None:
            return lambda: component.parameters_view[ref.variable]
        return lambda: component.parameters_view[ref.variable][ref.element - 1]

    def scalar_indices(self, ref_text: str, width: int) -> list[int]:
        """Store indices of ``inst.var`` (all elements) or ``inst.var[k]``."""
        if ref_text in self.index:
            return [self.index[ref_text]]
        return [self.index[f"{ref_text}[{k}]"] for k in range(1, width + 1)]

    def _slots(self) -> list[Slot]:
        wiring: dict[str, tuple[list[int], list[int]]] = {n: ([], []) for n in self.names}
        for connection in self.scenario.connections:
            width = self._width(str(connection.target))
            targets, sources = wiring[connection.target.instance]
            targets += self.scalar_indices(str(connection.target), width)
            sources += self.scalar_indices(str(connection.source), width)
        return [Slot(c, np.array(wiring[c.name][0], dtype=np.intp),
                     np.array(wiring[c.name][1], dtype=np.intp), spec.every, outputs)
                for c, spec, outputs in zip(self.components, self.scenario.components.values(),
                                            self.output_ranges)]

    def _width(self, ref_text: str) -> int:
        return 1 if ref_text in self.index else sum(
            1 for name in self.index if name.startswith(ref_text + "["))

    # ----- feedthrough order -----------------------------------------------------------------
    def feedthrough(self, number: int) -> dict[str, tuple[str, ...]]:
        """Declared feedthrough of one component, with the scenario's override applied."""
        spec = list(self.scenario.components.values())[number]
        declared = self.components[number].feedthrough()
        return {**declared, **spec.feedthrough} if spec.feedthrough else declared

    def _groups(self) -> list[Group]:
        number = {name: i for i, name in enumerate(self.names)}
        depends = [self.feedthrough(i) for i in range(len(self.components))]
        edges, owner, before = [], {}, set()
        for i, component in enumerate(self.components):
            for output, inputs in depends[i].items():
                for name in inputs:
                    edges.append((f"{component.name}.{name}", f"{component.name}.{output}"))
        for connection in self.scenario.connections:
            src, dst = connection.source, connection.target
            edges.append((f"{src.instance}.{src.variable}", f"{dst.instance}.{dst.variable}"))
            if any(dst.variable in inputs for inputs in depends[number[dst.instance]].values()):
                before.add((number[src.instance], number[dst.instance]))
        for src, dst in edges:
            for node in (src, dst):
                owner[node] = number[node.split(".")[0]]
        return order(len(self.components), sorted(before), edges, owner)

    def loops(self) -> list[tuple[str, ...]]:
        """The algebraic loops, each as the variables around it."""
        return [g.loop for g in self.groups if g.loop]


class Stepper:
    """Advances a System one communication step with the scenario's algorithm."""

    def __init__(self, system: System) -> None:
        scenario = system.scenario
        self.system = system
        self.store = system.store
        self.h = scenario.step
        self.jacobi = scenario.algorithm == "jacobi"
        self.iterate = scenario.loops == "iterate"
        self.tolerance = scenario.loop_tolerance
        self.iterations = scenario.loop_iterations
        slots = system.slots
        self.all_targets = np.concatenate([s.targets for s in slots])
        self.all_sources = np.concatenate([s.sources for s in slots])
        self.period = math.lcm(*(s.every for s in slots))
        self.plan = [self._plan(k) for k in range(self.period)]

    def _plan(self, k: int) -> list[tuple]:
        entries = []
        for group in self.system.groups:
            due = [self.system.slots[i] for i in group.members
                   if k % self.system.slots[i].every == 0]
            if not due:
                continue
            if group.loop and len(due) != len(group.members):
                names = ", ".join(self.system.names[i] for i in group.members)
                raise RunError(f"the algebraic loop through {names} mixes rates (every); "
                               "give its components the same 'every'")
            if group.loop:
                entries.append(("loop", due, group.loop))
            else:
                entries.extend(("one", slot, slot.component.do_step, slot.every * self.h)
                               for slot in due)
        return entries

    def initialize(self) -> None:
        """initialize() in feedthrough order, iterating algebraic loops when asked."""
        for group in self.system.groups:
            slots = [self.system.slots[i] for i in group.members]
            if group.loop:
                self._solve_loop(slots, group.loop, 0.0, lambda slot: slot.component.initialize())
                continue
            for slot in slots:
                slot.gather(self.store)
                slot.component.initialize()

    def step(self, k: int, t: float) -> None:
        """The macro step from t = t_k to t + h."""
        store = self.store
        if self.jacobi and self.all_targets.size:
            store[self.all_targets] = store[self.all_sources]
        for entry in self.plan[k % self.period]:
            if entry[0] == "one":
                _, slot, do_step, size = entry
                if not self.jacobi and slot.targets.size:
                    store[slot.targets] = store[slot.sources]
                do_step(t, size)
            else:
                _, due, loop = entry
                self._solve_loop(due, loop, t,
                                 lambda s: s.component.do_step(t, s.every * self.h))

    def _solve_loop(self, slots: list[Slot], loop: tuple[str, ...], t: float,
                    advance: Callable[[Slot], None]) -> None:
        if not self.iterate:
            raise RunError("algebraic loop: " + " -> ".join(loop))
        outputs = np.concatenate([s.outputs for s in slots])
        saved = [s.component.get_state() for s in slots]
        previous = self.store[outputs].copy()
        for _ in range(self.iterations):
            for slot in slots:
                slot.gather(self.store)
                advance(slot)
            latest = self.store[outputs].copy()
            if np.max(np.abs(latest - previous), initial=0.0) <= self.tolerance * (
                    1.0 + np.max(np.abs(latest), initial=0.0)):
                return
            previous = latest
            for slot, state in zip(slots, saved):
                slot.component.set_state(state)
            self.store[outputs] = latest
        raise RunError(f"algebraic loop {' -> '.join(loop)} did not converge in "
                       f"{self.iterations} iterations at t = {t:.6g} s")

