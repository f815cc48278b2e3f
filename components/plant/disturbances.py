"""Disturbances: the yaw torque of assembly imbalance and Dryden turbulence (robot card values).

Both are seeded stochastic sources without inputs, exact for any fixed step: an
Ornstein-Uhlenbeck process for the slow variation of the yaw torque, Dryden shaping filters
(MIL-F-8785C) for the wind, each sampled from its stationary distribution at t0.
"""
from __future__ import annotations

import functools
import math
from abc import ABC, abstractmethod

import casadi as ca
import numpy as np

from components import ranges
from components.card import robot
from components.base import Component, Output, Parameter
from components.codegen import ComponentStep
from components.law import Law, NoiseRows
from components.models.linalg import expm, solve_continuous_lyapunov


def _square_root(covariance: np.ndarray) -> np.ndarray:
    """S with S S^T = covariance for a symmetric positive semi-definite matrix (zero allowed)."""
    values, vectors = np.linalg.eigh(0.5 * (covariance + covariance.T))
    return vectors * np.sqrt(np.clip(values, 0.0, None))


@functools.lru_cache(maxsize=None)
def gauss_markov_step(states: int, outputs: int) -> ca.Function:
    """(x, no inputs, n, Ad, S, C, offset) -> (x+, y): x+ = Ad x + S n, y = offset + C x+."""
    x, noise, offset = ca.SX.sym("x", states), ca.SX.sym("n", states), ca.SX.sym("y0", outputs)
    Ad, S, C = (ca.SX.sym(name, rows, states) for name, rows in
                (("Ad", states), ("S", states), ("C", outputs)))
    x_next = Ad @ x + S @ noise
    return ca.Function("gauss_markov_step", [x, ca.SX.sym("u", 0), noise, Ad, S, C, offset],
                       [x_next, offset + C @ x_next])


class _GaussMarkovSource(Component, ABC, register=False):
    """A stationary linear Gauss-Markov source x' = A x + G w (w unit white), stepped exactly.

    x+ = e^(A h) x + sqrt(X - Ad X Ad^T) n with X the stationary covariance (A X + X A^T +
    G G^T = 0), so every sample has the stationary statistics for any step h; the state starts
    drawn from them. The outputs are y = offset + C x. The step runs as one compiled C call
    (``gauss_markov_step``, ``components.codegen``). Subclasses give ``system()`` and
    ``output_map()``; disabled, the output is 0.
    """

    enabled = Parameter(True, "", "false: output 0")

    @abstractmethod
    def system(self) -> tuple[np.ndarray, np.ndarray]:
        """(A, G) of the source."""

    @abstractmethod
    def output_map(self) -> tuple[np.ndarray, np.ndarray]:
        """(C, offset) of the outputs y = offset + C x."""

    def setup(self, t0: float) -> None:
        """Stationary covariance and a stationary initial state."""
        self._A, G = self.system()
        self._enabled, n = self.enabled, len(self._A)
        self._covariance = solve_continuous_lyapunov(self._A, -G @ G.T)
        self._state = _square_root(self._covariance) @ self.rng.standard_normal(
            n) if self.enabled else np.zeros(n)
        self._noise = NoiseRows(self.rng, n)
        C, offset = self.output_map()
        self._output_map = (C, offset)
        # the step's constant buffers: noise, then Ad and S (column-major, set for each new h),
        # C, offset
        self._transition, self._kick = np.zeros(n * n), np.zeros(n * n)
        self._step = ComponentStep(gauss_markov_step(n, len(offset)), self._state,
                                   self._noise.current, self._transition, self._kick,
                                   np.ravel(C, order="F"), np.array(offset, dtype=float))
        self._h = 0.0

    def initialize(self) -> None:
        """Outputs at t0."""
        C, offset = self._output_map
        self.outputs[:] = offset + C @ self._state if self._enabled else 0.0

    def do_step(self, t: float, h: float) -> None:
        """One exact step over h."""
        if not self._enabled:
            return
        self._set_step(h)
        self._noise.take()
        self._step(self.inputs, self.outputs)

    def step_law(self, h: float) -> Law | None:
        """The compiled step over h with its noise rows; none while disabled (no step)."""
        if not self._enabled:
            return None
        self._set_step(h)
        return Law(self._step, noise=self._noise)

    def _set_step(self, h: float) -> None:
        """The transition and the noise gain of a step h (kept while h stays)."""
        if h != self._h:
            self._h, Ad = h, expm(self._A * h)
            self._transition[:] = Ad.ravel(order="F")
            self._kick[:] = _square_root(
                self._covariance - Ad @ self._covariance @ Ad.T).ravel(order="F")


class YawDisturbance(_GaussMarkovSource):
    """M_Z = constant imbalance torque + Ornstein-Uhlenbeck variation (docs/robot.md section 1).

    The robot has no yaw control: this torque makes it drift. The constant is one module's lift
    tilted 0.5 deg about its arm at hover (robot card); with the modules' yaw damping c_D L^2 it
    settles near 11 deg/s. The variation x' = -x / tau + sigma sqrt(2 / tau) w has the
    stationary std ``variation`` and the autocorrelation exp(-|lag| / tau).
    """

    torque = Parameter(robot.YAW_TORQUE)
    variation = Parameter(robot.YAW_TORQUE_VARIATION)
    correlation_time = Parameter(robot.YAW_TORQUE_CORRELATION_TIME)
    yaw_torque = Output(0.0, "N.m", "M_Z disturbance about Z_B")

    def system(self) -> tuple[np.ndarray, np.ndarray]:
        """Ornstein-Uhlenbeck: A = -1/tau, G = sigma sqrt(2/tau)."""
        tau = self.correlation_time
        return np.array([[-1.0 / tau]]), np.array([[self.variation * math.sqrt(2.0 / tau)]])

    def output_map(self) -> tuple[np.ndarray, np.ndarray]:
        """Constant plus variation."""
        return np.array([[1.0]]), np.array([self.torque])


def dryden_filters(intensity: tuple, length_scale: tuple, speed: float
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Continuous state space (A, G, C) of the three Dryden channels u, v, w (MIL-F-8785C).

    u: H(s) ~ 1 / (1 + T s); v, w: H(s) ~ (1 + sqrt(3) T s) / (1 + T s)^2, T = L / V, each
    driven by its own unit white noise (the columns of G). Each C row is scaled so that the
    channel's stationary variance is sigma^2 exactly (no spectral-convention factors).
    States: u (1), v (2), w (2).
    """
    blocks_a, blocks_c = [], []
    for axis, (sigma, length) in enumerate(zip(intensity, length_scale)):
        T = length / speed
        if axis == 0:
            a, c = np.array([[-1.0 / T]]), np.array([1.0 / T])
        else:  # (1 + sqrt3 T s)/(1 + T s)^2 in controllable canonical form
            a = np.array([[0.0, 1.0], [-1.0 / T ** 2, -2.0 / T]])
            c = np.array([1.0 / T ** 2, math.sqrt(3.0) / T])
        b = np.zeros(len(a))
        b[-1] = 1.0
        covariance = solve_continuous_lyapunov(a, -np.outer(b, b))
        blocks_a.append(a)
        blocks_c.append(c * sigma / math.sqrt(c @ covariance @ c))
    A = _block_diagonal(blocks_a)
    G, C = np.zeros((len(A), 3)), np.zeros((3, len(A)))
    start = 0
    for axis, c in enumerate(blocks_c):
        start += len(c)
        G[start - 1, axis] = 1.0  # the noise drives the last state of its channel
        C[axis, start - len(c):start] = c
    return A, G, C


def _block_diagonal(blocks: list[np.ndarray]) -> np.ndarray:
    size = sum(len(b) for b in blocks)
    out, start = np.zeros((size, size)), 0
    for b in blocks:
        out[start:start + len(b), start:start + len(b)] = b
        start += len(b)
    return out


class Gust(_GaussMarkovSource):
    """Dryden turbulence plus a mean wind, in W (MIL-F-8785C low-altitude form).

    Axes: u along the horizontal mean wind (X_W in calm air), v lateral, w vertical. The shaping
    filters advance at V = max(|mean_wind|, min_advection_speed) (frozen turbulence carried past
    the robot) and are stepped exactly (``_GaussMarkovSource``), so every sample has the
    configured variance and the autocorrelations exp(-V tau / L) (u) and
    (1 - V tau / 2L) exp(-V tau / L) (v, w). Disabled, the output is 0 (no mean wind either).
    """

    mean_wind = Parameter((0.0, 0.0, 0.0), "m/s", "mean wind in W",
                          valid=ranges.any_real("a wind velocity in W, from anywhere"))
    intensity = Parameter(robot.GUST_INTENSITY)
    length_scale = Parameter(robot.GUST_LENGTH_SCALE)
    min_advection_speed = Parameter(robot.GUST_MIN_ADVECTION_SPEED)
    wind = Output((0.0, 0.0, 0.0), "m/s", "wind velocity in W")

    def system(self) -> tuple[np.ndarray, np.ndarray]:
        """The Dryden filters at V; the map from their states to the wind in W."""
        self._mean = np.array(self.mean_wind)
        self.speed = max(float(np.linalg.norm(self._mean)), self.min_advection_speed)
        A, G, C = dryden_filters(self.intensity, self.length_scale, self.speed)
        heading = math.atan2(self._mean[1], self._mean[0]) if np.any(self._mean[:2]) else 0.0
        c, s = math.cos(heading), math.sin(heading)
        self._to_world = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ C
        return A, G

    def output_map(self) -> tuple[np.ndarray, np.ndarray]:
        """Mean wind plus the turbulence turned into W."""
        return self._to_world, self._mean
