"""A discrete PID for a few independent axes at once (a helper of the controllers, not a component).

For each axis, with the error e = setpoint - measurement sampled every h::

    u = k_p e + I - k_d y'_f                              (PID, D on the measurement)
    I <- I + k_i e h   unless that drives a saturated u further out (clamping anti-windup)
    y'_f <- (T_f y'_f + y_k - y_(k-1)) / (T_f + h)         (backward Euler of s / (T_f s + 1))
    u <- clip(u, lower, upper)

The derivative acts on the measurement, so a setpoint step gives no derivative kick, and is
low-pass filtered with time constant T_f (T_f = 0 gives the raw difference quotient). The
integral I is kept in output units (k_i folded in), so a gain change does not bump the output,
and it never leaves [lower, upper]. The first update after a reset has no derivative (there is
no previous sample). An update with h = 0 (at initialisation) evaluates the output and records
the sample without advancing the integral or the derivative.

One sample is written once, in CasADi, on all axes at once (``sample``): the controllers compile
it into their laws (``components.codegen``) and ``Pid.update`` evaluates it on numbers. A Pid
keeps its gains in a flat array and its state in a slice of a flat array, which a controller
shares between its PIDs and steps in its compiled law.
"""
from __future__ import annotations

import functools
from typing import Sequence

import casadi as ca
import numpy as np

from components.layout import Layout, pack, size, split

ArrayLike = float | Sequence[float] | np.ndarray


def gains_layout(axes: int) -> Layout:
    """Layout of a PID's gains and limits."""
    return (("kp", axes), ("ki", axes), ("kd", axes), ("lower", axes), ("upper", axes),
            ("filter_time", 1))


def state_layout(axes: int) -> Layout:
    """Layout of a PID's state: integral, filtered derivative, last measurement, 1 once it has
    one."""
    return (("integral", axes), ("rate", axes), ("previous", axes), ("has_previous", 1))


def sample(gains: ca.SX, state: ca.SX, setpoint: ca.SX, measurement: ca.SX, h: ca.SX
           ) -> tuple[ca.SX, ca.SX]:
    """The saturated command of one sample held over h, and the state after it."""
    axes = measurement.numel()
    k, s = split(gains, gains_layout(axes)), split(state, state_layout(axes))
    lower, upper, filter_time = k["lower"], k["upper"], k["filter_time"]
    error = setpoint - measurement
    advancing = h > 0
    rate = ca.if_else(ca.logic_and(advancing, s["has_previous"] > 0.5),  # y'_f
                      (filter_time * s["rate"] + (measurement - s["previous"])) / (filter_time + h),
                      s["rate"])
    unclamped = k["kp"] * error - k["kd"] * rate
    push = k["ki"] * error  # the integral advances unless it winds a saturated output up
    trial = s["integral"] + push * h
    winding = ca.logic_or(ca.logic_and(unclamped + trial > upper, push > 0),
                          ca.logic_and(unclamped + trial < lower, push < 0))
    integral = ca.if_else(ca.logic_and(advancing, ca.logic_not(winding)),
                          ca.fmin(ca.fmax(trial, lower), upper), s["integral"])
    command = ca.fmin(ca.fmax(unclamped + integral, lower), upper)
    return command, ca.vertcat(integral, rate, measurement, 1)


@functools.lru_cache(maxsize=None)
def _sample_function(axes: int) -> ca.Function:
    gains, state = ca.SX.sym("gains", size(gains_layout(axes))), ca.SX.sym(
        "state", size(state_layout(axes)))
    setpoint, measurement, h = ca.SX.sym("setpoint", axes), ca.SX.sym("y", axes), ca.SX.sym("h")
    return ca.Function("pid_sample", [gains, state, setpoint, measurement, h],
                       list(sample(gains, state, setpoint, measurement, h)))


class Pid:
    """PID on arrays of independent axes: D on the filtered measurement, clamping anti-windup.

    ``gains`` holds kp, ki, kd, lower, upper and the filter time (``gains_layout``); the state
    (``state_layout``) lives at ``offset`` in ``memory`` (an array of its own by default). The
    named gains and state are views made on access, so in-place writes reach the arrays.
    """

    def __init__(self, kp: ArrayLike, ki: ArrayLike, kd: ArrayLike, filter_time: float,
                 lower: ArrayLike, upper: ArrayLike, memory: np.ndarray | None = None,
                 offset: int = 0) -> None:
        self.axes = np.atleast_1d(np.asarray(kp, dtype=float)).size
        per_axis = {name: np.broadcast_to(np.asarray(value, dtype=float), (self.axes,))
                    for name, value in (("kp", kp), ("ki", ki), ("kd", kd), ("lower", lower),
                                        ("upper", upper))}
        if filter_time < 0.0 or np.any(per_axis["lower"] > per_axis["upper"]):
            raise ValueError("a PID needs filter_time >= 0 and lower <= upper")
        self.gains = pack(gains_layout(self.axes), {**per_axis, "filter_time": filter_time})
        self.filter_time = float(filter_time)
        self.memory = np.zeros(self.size(self.axes)) if memory is None else memory
        self.offset = offset

    @staticmethod
    def size(axes: int) -> int:
        """Length of the state of a PID on ``axes`` axes."""
        return size(state_layout(axes))

    def _gain(self, k: int) -> np.ndarray:
        return self.gains[k * self.axes:(k + 1) * self.axes]

    def _state(self, k: int) -> np.ndarray:
        start = self.offset + k * self.axes
        return self.memory[start:start + self.axes]

    kp = property(lambda self: self._gain(0), doc="proportional gain per axis")
    ki = property(lambda self: self._gain(1), doc="integral gain per axis")
    kd = property(lambda self: self._gain(2), doc="derivative gain per axis")
    lower = property(lambda self: self._gain(3), doc="least command per axis")
    upper = property(lambda self: self._gain(4), doc="largest command per axis")
    integral = property(lambda self: self._state(0), doc="integral per axis (output units)")
    rate = property(lambda self: self._state(1), doc="filtered derivative of the measurement")
    state = property(lambda self: self.memory[self.offset:self.offset + self.size(self.axes)],
                     doc="the whole state (``state_layout``)")

    def update(self, setpoint: ArrayLike, measurement: ArrayLike, h: float) -> np.ndarray:
        """The saturated command for one sample held over h (a new array), on numbers."""
        command, state = _sample_function(self.axes)(self.gains, self.state, setpoint,
                                                     measurement, h)
        self.state[:] = np.asarray(state).ravel()
        return np.asarray(command).ravel()
