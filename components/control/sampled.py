"""Flight controllers and their helpers (docs/robot.md section 4), one module per controller.

Every flight controller outputs ``thrust`` (u1, N) and ``torque`` (u2 about X_B, u3 about Y_B,
N.m) for the mixer; they run on the 100 Hz loop (the scenario's ``every:``) as sampled-data
controllers: do_step reads the inputs held at t and writes the command for the next interval.
Shared here: ``SampledController``, the base of the controllers, and ``law_symbols``.
Each controller writes its law once, in CasADi, and runs it as one compiled C call per sample
(``components.codegen``) on its own input and output arrays.
"""
from __future__ import annotations

import functools
from typing import Any, Callable, Mapping, NamedTuple

import casadi as ca
import numpy as np

from components.base import Component, Input
from components.codegen import ComponentStep, law_feedthrough
from components.law import Law
from components.models.pid import Pid
from components.layout import Layout, size, slices, split


GATES = ("armed", "estimate_ready")  # inputs that hold a controller disarmed below 0.5


class SampledController(Component, register=False):
    """Base of the controllers: a command per sample from the inputs held at its start.

    A subclass names its law (``law``), a CasADi Function (state, inputs, h, constants, *PID
    gains) -> (state, outputs) (``law_symbols``), its inputs and outputs being the component's
    flat arrays as declared (``layout.port_layout``), from whose sparsity the outputs' direct
    feedthrough is derived; it hands the law to ``use_law`` in setup with its initial
    state (its PIDs' states among it) and its constant arrays. It fills ``self.pids`` (loop name
    -> Pid); its gain parameters are named ``<loop>_<gain>`` (``rate_kp``), so a tuned gain
    reaches its PID's gains, which the law reads where they lie. While a gate (``GATES``) is
    below 0.5 every command is zero and the integrators are reset, so nothing winds up while
    the robot sits disarmed: ``armed`` (a pilot's arming switch, a mission supervisor) and
    ``estimate_ready`` (the estimator's ``aligned``: the robot rests while it aligns). The gates
    are part of the compiled step (``gated``), which is therefore the whole step, armed or not.
    """

    pids: dict[str, Pid]
    law: Callable[[], ca.Function]  # the subclass's law, as a staticmethod building it once
    state_layout: Layout  # the parts of the law's state (each PID's, the integrals)
    armed = Input(1.0, "1", "1 to fly; below 0.5 every command is 0 and the integrators reset")
    estimate_ready = Input(1.0, "1", "the estimator's aligned; below 0.5 held disarmed as by "
                           "armed (unwired: ready)")

    def feedthrough(self) -> dict[str, tuple[str, ...]]:
        """The law's own dependencies (its Jacobian sparsity from inputs to outputs), plus the
        gates, which zero every output at once."""
        return {name: (*inputs, *GATES)
                for name, inputs in law_feedthrough(self.law(), type(self)).items()}

    def parameter_changed(self, name: str) -> None:
        """A new gain applies from the next sample; the integrators carry over."""
        loop, gain = name.split("_")
        getattr(self.pids[loop], gain)[:] = getattr(self, name)

    def initialize(self) -> None:
        """Commands at t0 (no integration, no derivative yet)."""
        self.do_step(0.0, 0.0)

    def do_step(self, t: float, h: float) -> None:
        """One sample from the inputs held at t (all zero while a gate holds it disarmed)."""
        self._h[0] = h
        self._law(self.inputs, self.outputs)

    def step_law(self, h: float) -> Law:
        """The compiled, gated law over h is the whole step."""
        self._h[0] = h
        return Law(self._law)

    def get_state(self) -> dict[str, Any]:
        """The law's state (its PIDs' memory among it), its constants (the gains), the
        parameters and the ports: all a sample depends on, copied (cheap: a few arrays)."""
        return {"state": {name: self._law.state[part].copy()
                          for name, part in slices(self.state_layout).items()},
                "constants": [c.copy() for c in self._law.constants],
                "parameters": dict(self._parameters),
                "inputs": self.inputs.copy(), "outputs": self.outputs.copy()}

    def set_state(self, state: Mapping[str, Any]) -> None:
        """Restore a snapshot of get_state in place (the compiled law stays bound)."""
        for name, part in slices(self.state_layout).items():
            self._law.state[part] = state["state"][name]
        for constant, saved in zip(self._law.constants, state["constants"]):
            constant[:] = saved
        self._parameters.update(state["parameters"])
        self.inputs[:], self.outputs[:] = state["inputs"], state["outputs"]

    def use_law(self, law: ca.Function, state: np.ndarray, *constants: np.ndarray) -> None:
        """Step ``law`` compiled and gated, from this state (updated in place) and these
        constants; a gate below 0.5 puts the state back to this one."""
        self._h = np.zeros(1)
        gates = tuple(self.index(gate) for gate in GATES)
        self._law = ComponentStep(gated(law, gates), state, self._h, *constants, state.copy())


@functools.lru_cache(maxsize=None)
def gated(law: ca.Function, gates: tuple[int, ...]) -> ca.Function:
    """``law`` held disarmed while an input at ``gates`` is below 0.5: its arguments and the
    start state last; the state back to the start, every output 0. Either branch is the law's
    own numbers or those constants, so the commands are the law's to the bit when armed."""
    arguments = law.mx_in()
    start = ca.MX.sym("start", law.size1_in(0))
    state, outputs = law(*arguments)
    inputs = arguments[1]
    off = ca.fmin(*(inputs[index] for index in gates)) < 0.5
    return ca.Function(f"{law.name()}_gated", [*arguments, start],
                       [ca.if_else(off, start, state), ca.if_else(off, 0.0, outputs)])


class LawSymbols(NamedTuple):
    """The symbols of a controller law's arguments (``arguments``: state, inputs, h, constants,
    then each PID's gains) and their named parts."""

    arguments: list[ca.SX]
    state: dict[str, ca.SX]
    inputs: dict[str, ca.SX]
    h: ca.SX
    constants: dict[str, ca.SX]
    gains: list[ca.SX]


def law_symbols(state: Layout, inputs: Layout, constants: Layout, *gains: Layout) -> LawSymbols:
    """Symbols for a law with these layouts of state, inputs, constants and PID gains."""
    symbols = [ca.SX.sym("state", size(state)), ca.SX.sym("u", size(inputs)), ca.SX.sym("h"),
               ca.SX.sym("c", size(constants)),
               *(ca.SX.sym(f"gains{k}", size(layout)) for k, layout in enumerate(gains))]
    return LawSymbols(symbols, split(symbols[0], state), split(symbols[1], inputs), symbols[2],
                      split(symbols[3], constants), symbols[4:])
