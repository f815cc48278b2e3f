"""The co-simulation master: one System builder and the FMI co-simulation life cycle.

``System(components, connections, every, feedthrough)`` binds instantiated components to one
flat array ``store`` (outputs first, then inputs) and orders them; it knows nothing of
scenarios, so the scenario runner, controller verification and any other tool build through
it. A connection is a pair of scalar indices into the store; each component has two
precomputed index arrays (where its inputs are, where their values come from), so one numpy
gather moves all of a component's inputs.

``Simulation`` is the life cycle in one place, in the order FMPy's ``simulateCS`` reads:
``setup(t0, start_values)`` (every component's setup, then the start values of its inputs),
``initialize()`` (outputs valid at t0, in feedthrough order), ``step(k, t)`` for each
communication step, ``terminate()`` (the components that were set up).

Algorithms (``MasterOptions``), for the communication step h and component rates ``every: N``:
- Gauss-Seidel (default): components in feedthrough order; each gathers its inputs right
  before it steps, so it sees the outputs of those already stepped to t + h.
- Jacobi: all inputs are gathered once at the start of the macro step from the outputs at t,
  then every due component steps.
A component with ``every: N`` steps at t_k with k % N == 0 over N h, its inputs held from t_k.
Algebraic loops are an error naming the loop, or with ``loops: iterate`` a Gauss-Seidel
fixed-point iteration inside the loop (states saved and restored with get/set_state).

A non-finite value is traced to where it began (``System.first_non_finite``): in step order a
component sees only the outputs of those stepped before it in the macro step (under Jacobi, none
of this step's), so the first non-finite output in step order is the one that no other caused.
The check costs the run nothing: it is made once a value is known to be bad (the runner sums the
store after each step) or when a component raises, perhaps over a NaN it was handed.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from components.base import INPUT, OUTPUT, Component, variable_names
from components.documents.errors import RunError
from runner.ordering import Group, order
from runner.signals import SignalRef, parse_signal

_PLENTY = 1 << 62  # steps: no fused noise to draw

Connection = tuple["SignalRef | str", "SignalRef | str"]  # (source output, target input)


@dataclass(frozen=True)
class MasterOptions:
    """How the master steps a System: communication step, algorithm, algebraic loops."""

    step: float
    algorithm: str = "gauss-seidel"  # or "jacobi"
    loops: str = "error"  # or "iterate"
    loop_tolerance: float = 1e-10
    loop_iterations: int = 50
    fuse: bool = True  # step the components with compiled laws in one C loop (runner.fusion)


@dataclass(frozen=True)
class NonFinite:
    """An output that is not finite: the component, the scalar variable and its value."""

    instance: str
    variable: str
    value: float

    def __str__(self) -> str:
        return f"component '{self.instance}' variable '{self.variable}' is {self.value}"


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


def _signal(ref: "SignalRef | str") -> SignalRef:
    return ref if isinstance(ref, SignalRef) else parse_signal(ref)


class System:
    """Instantiated components bound to one store, with signal indices and the step order.

    ``connections`` go from an output to an input (``"inst.var"`` or ``"inst.var[k]"``, or
    SignalRefs); ``every`` gives an instance's rate (default 1) and ``feedthrough`` overrides
    an instance's declared dependencies per output (an FMU's undeclared ones, say).
    """

    def __init__(self, components: Sequence[Component], connections: Sequence[Connection] = (),
                 every: Mapping[str, int] | None = None,
                 feedthrough: Mapping[str, Mapping[str, tuple[str, ...]]] | None = None
                 ) -> None:
        self.components = list(components)
        self.names = [c.name for c in self.components]
        self.connections = [(_signal(s), _signal(t)) for s, t in connections]
        self.every = [int((every or {}).get(name, 1)) for name in self.names]
        self.overrides = dict(feedthrough or {})
        self.index: dict[str, int] = {}
        self.units: dict[str, str] = {}
        self.output_ranges: list[np.ndarray] = []
        self.store = self._bind()
        self.slots = self._slots()
        self.groups = self._groups()

    def component(self, name: str) -> Component:
        """The component instance called ``name``."""
        return self.components[self.names.index(name)]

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
            if not var.in_arrays:
                continue
            first = component.index(var.name)
            first = first.start if isinstance(first, slice) else first
            for k, scalar in enumerate(variable_names(var)):
                self.index[f"{component.name}.{scalar}"] = offset + first + k
                self.units[f"{component.name}.{scalar}"] = var.unit

    def parameter_reader(self, name: str) -> Callable[[], float]:
        """A reader of a numeric parameter (or one element) by ``inst.param[k]`` name."""
        ref = parse_signal(name)
        component = self.component(ref.instance)
        if ref.element is None:
            return lambda: component.parameters_view[ref.variable]
        return lambda: component.parameters_view[ref.variable][ref.element - 1]

    def set_input(self, ref: "SignalRef | str", value: Any) -> None:
        """Set an input (``inst.var``, or one element ``inst.var[k]``) to a value: in the store,
        or for a String input in its component's ``string_inputs``."""
        ref = _signal(ref)
        component = self.component(ref.instance)
        var = component.variable(ref.variable)
        if var.in_arrays:
            self.store[self.scalar_indices(str(ref), var.width)] = value
        elif ref.element is None:
            component.string_inputs[ref.variable] = value
        else:
            strings = list(component.string_inputs[ref.variable])
            strings[ref.element - 1] = value
            component.string_inputs[ref.variable] = tuple(strings)

    def scalar_indices(self, ref_text: str, width: int) -> list[int]:
        """Store indices of ``inst.var`` (all elements) or ``inst.var[k]``."""
        if ref_text in self.index:
            return [self.index[ref_text]]
        return [self.index[f"{ref_text}[{k}]"] for k in range(1, width + 1)]

    def _slots(self) -> list[Slot]:
        wiring: dict[str, tuple[list[int], list[int]]] = {n: ([], []) for n in self.names}
        for source, target in self.connections:
            width = self._width(str(target))
            targets, sources = wiring[target.instance]
            targets += self.scalar_indices(str(target), width)
            sources += self.scalar_indices(str(source), width)
        return [Slot(c, np.array(wiring[c.name][0], dtype=np.intp),
                     np.array(wiring[c.name][1], dtype=np.intp), every, outputs)
                for c, every, outputs in zip(self.components, self.every, self.output_ranges)]

    def _width(self, ref_text: str) -> int:
        return 1 if ref_text in self.index else sum(
            1 for name in self.index if name.startswith(ref_text + "["))

    # ----- feedthrough order -----------------------------------------------------------------
    def feedthrough(self, number: int) -> dict[str, tuple[str, ...]]:
        """Declared feedthrough of one component, with the builder's override applied."""
        declared = self.components[number].feedthrough()
        return {**declared, **self.overrides.get(self.names[number], {})}

    def _groups(self) -> list[Group]:
        number = {name: i for i, name in enumerate(self.names)}
        depends = [self.feedthrough(i) for i in range(len(self.components))]
        edges, owner, before = [], {}, set()
        for i, component in enumerate(self.components):
            for output, inputs in depends[i].items():
                for name in inputs:
                    edges.append((f"{component.name}.{name}", f"{component.name}.{output}"))
        for src, dst in self.connections:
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

    def first_non_finite(self) -> NonFinite | None:
        """The first output in step order that is not finite (the module docstring says why it
        is where a non-finite value began); None when every output is finite."""
        for group in self.groups:
            for number in group.members:
                outputs = self.output_ranges[number]
                bad = np.flatnonzero(~np.isfinite(self.store[outputs]))
                if bad.size:
                    return self._non_finite(int(outputs[bad[0]]))
        return None

    def _non_finite(self, at: int) -> NonFinite:
        name = next(name for name, index in self.index.items() if index == at)
        instance, variable = name.split(".", 1)
        return NonFinite(instance, variable, float(self.store[at]))


class Stepper:
    """Advances a System one communication step with the chosen algorithm."""

    def __init__(self, system: System, options: MasterOptions) -> None:
        self.system = system
        self.store = system.store
        self.h = options.step
        self.jacobi = options.algorithm == "jacobi"
        self.iterate = options.loops == "iterate"
        self.tolerance = options.loop_tolerance
        self.iterations = options.loop_iterations
        slots = system.slots
        self.all_targets = np.concatenate([s.targets for s in slots])
        self.all_sources = np.concatenate([s.sources for s in slots])
        self.period = math.lcm(*(s.every for s in slots))
        self.plan = [self._plan(k) for k in range(self.period)]
        self.stepped = self.plan  # the plan as stepped: fused segments in it (_fuse)
        self.fuse = options.fuse
        self.watch = [False]  # any component's law_changed(): fuse anew before the next step
        for slot in slots:
            slot.component.law_watch = self.watch
        self.segments: list = []
        self.noise: list = []  # the fused components' NoiseRows, each once
        self.wholly_fused = False  # every macro step one fused segment (Jacobi's gather aside)
        self.whole: Any = None  # runner.fusion.WholeSteps of the plan as stepped, when built
        self.noise_steps = _PLENTY  # steps before the fused noise rows are drawn anew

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
        self._fuse()

    def _fuse(self) -> None:
        """The plan as stepped: each run of components with compiled laws fused into one C call
        (runner.fusion), when fusing is on and a compiler is installed."""
        self.watch[0] = False
        self.whole = None
        from runner import fusion  # the C loop is built for a run, not to list or check
        if not (self.fuse and fusion.available()):
            return
        self.stepped = [fusion.fused_plan(self.store, entries, gather=not self.jacobi)
                        for entries in self.plan]
        self.segments = [e[1] for entries in self.stepped for e in entries if e[0] == "fused"]
        self.noise = list({id(rows): rows for s in self.segments for rows in s.noise}.values())
        self.noise_steps = self._noise_left()
        self.wholly_fused = (not self.jacobi and bool(self.segments)
                             and fusion.wholly_fused(self.stepped))

    def _noise_left(self) -> int:
        """Steps the fused noise rows drawn so far last: one row a step for each."""
        return min((rows.left() for rows in self.noise), default=_PLENTY)

    def _draw_noise(self) -> None:
        for rows in self.noise:  # each instance's once, though several segments read it
            rows.refill()
        self.noise_steps = self._noise_left()

    def whole_steps(self, first: int, last: int, samples: Any) -> tuple[int, bool]:
        """Steps first .. last - 1 in C with what the runner samples after each
        (``runner.fusion.StepSamples``), when every macro step is one fused segment; fewer when
        the noise drawn lasts fewer, none when the plan is not wholly fused. Returns (steps
        completed, whether the next step was completed too: by Python, a guard or a law having
        stopped it inside; it is then sampled by the runner, not by C)."""
        if self.watch[0]:
            self._fuse()
        if not self.wholly_fused:
            return 0, False
        if self.noise_steps < last - first:
            self._draw_noise()
        if self.whole is None or self.whole.samples is not samples:
            from runner.fusion import WholeSteps
            self.whole = WholeSteps(self.store, self.stepped, self.h, samples)
        done, stopped = self.whole.run(first, first + min(last - first, self.noise_steps))
        self.noise_steps -= done
        if stopped is None:
            return done, False
        k = first + done
        self.noise_steps -= 1
        self.whole.segments[k % self.period].step(k * self.h, stopped)
        return done, True

    def step(self, k: int, t: float) -> None:
        """The macro step from t = t_k to t + h."""
        store = self.store
        if self.watch[0]:
            self._fuse()
        if self.noise_steps <= 0:
            self._draw_noise()
        self.noise_steps -= 1
        if self.jacobi and self.all_targets.size:
            store[self.all_targets] = store[self.all_sources]
        for entry in self.stepped[k % self.period]:
            if entry[0] == "one":
                _, slot, do_step, size = entry
                if not self.jacobi and slot.targets.size:
                    store[slot.targets] = store[slot.sources]
                do_step(t, size)
            elif entry[0] == "fused":
                entry[1].step(t)
            else:
                _, due, loop = entry
                self._solve_loop(due, loop, t,
                                 lambda s: s.component.do_step(t, s.every * self.h))

    def _solve_loop(self, slots: list[Slot], loop: tuple[str, ...], t: float,
                    advance: Callable[[Slot], None]) -> None:
        if not self.iterate:
            raise RunError("algebraic loop: " + " -> ".join(loop))
        watched = self.watch[0]  # a loop's members are never fused: restoring their states
        try:  # between iterations changes no fused law, so it must not make the plan fuse anew
            self._iterate_loop(slots, loop, t, advance)
        finally:
            self.watch[0] = watched

    def _iterate_loop(self, slots: list[Slot], loop: tuple[str, ...], t: float,
                      advance: Callable[[Slot], None]) -> None:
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


class Simulation:
    """A System through the co-simulation life cycle: setup, start values, initialise, step,
    terminate. Every tool that runs components (the scenario runner, verification, sweeps)
    goes through this one sequence."""

    def __init__(self, system: System, options: MasterOptions) -> None:
        self.system = system
        self.stepper = Stepper(system, options)
        self.set_up: list[Component] = []

    def setup(self, t0: float = 0.0, start_values: Mapping[str, Any] | None = None) -> None:
        """setup(t0) of every component, then the inputs' start values (``inst.var``)."""
        for component in self.system.components:
            component.setup(t0)
            self.set_up.append(component)
        for name, value in (start_values or {}).items():
            self.system.set_input(name, value)

    def initialize(self) -> None:
        """Outputs valid at t0, in feedthrough order."""
        self.stepper.initialize()

    def step(self, k: int, t: float) -> None:
        """The communication step k, from t to t + h."""
        self.stepper.step(k, t)

    def whole_steps(self, first: int, last: int, samples: Any) -> tuple[int, bool]:
        """Steps first .. last - 1 at once in C, with their samples (``Stepper.whole_steps``)."""
        return self.stepper.whole_steps(first, last, samples)

    @property
    def wholly_fused(self) -> bool:
        """True when whole steps may run in C (or may, once a component's law has changed)."""
        stepper = self.stepper
        return stepper.wholly_fused or stepper.watch[0]

    def terminate(self) -> None:
        """terminate() of every component that was set up."""
        for component in self.set_up:
            component.terminate()
        self.set_up.clear()
