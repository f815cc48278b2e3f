"""Self-righting controller: drive the two modules nearest the ground, cut before the far side.

docs/robot.md sections 4 and 9.2. On the 100 Hz loop, from the measured attitude (the
estimator's, from the IMU) and the gyro's rates:

- tipped over: on the ground with |roll| or |pitch| (Z-X-Y) beyond ``tipover_angle``;
- an attempt: the edge whose outward normal points most nearly down is locked
  (``righting_geometry.nearest_edge``) and its two modules are driven at ``drive_frequency``;
- in the roll plane of that edge, with beta the plane angle (0 upright, -90 deg lying) and
  beta' = (R w) . e' the roll rate toward upright, the power is cut when

      E_roll = 1/2 I_e beta'^2  >=  (1 + M) m g (|P| - h(beta)),   h(beta) = -(P_u sin beta
                                                                          + P_w cos beta)
      (roll energy against the barrier left before the tipping point over the pivot foot P)

  or at the tipping point itself (h = |P|: beta = atan2(-P_u, -P_w)), or after
  ``attempt_time`` of power (a stalled wing that cannot lift the body);
- after a cut: upright within ``upright_tolerance`` on the ground is done; at rest again
  (|beta'| < ``rest_rate`` for ``rest_time``) and not upright, it falls back: a new attempt.

Its model of the robot (mass, inertia about the tipping axis, pivot foot) is its own
(``model_...``), apart from the plant's. While ``armed`` is below 0.5 the commands are off and
nothing is attempted (``tipped`` is still reported).
"""
from __future__ import annotations

import math
from enum import IntEnum

import numpy as np

from components import ranges
from components.base import Component, Input, Parameter, StateOutput, model_of
from components.card import robot
from components.models.frames import euler_zxy, matrix_rows
from components.models.righting_geometry import EDGE_MODULES, edge_normals, nearest_edge, roll_plane

_OFF = (0.0,) * robot.MODULE_COUNT


class Phase(IntEnum):
    """What the controller is doing, numbered as on its ``phase`` output."""

    WAITING = 0  # not armed, or upright
    POWERED = 1  # an attempt: the edge's modules driven
    COASTING = 2  # power cut, watching where the body ends
    DONE = 3  # upright within the tolerance on its feet


class RightingController(Component):
    """Tip-over detection, an attempt on the modules nearest the ground, the energy cut, retry."""

    tipover_angle = Parameter(robot.TIPOVER_ANGLE)
    upright_tolerance = Parameter(robot.UPRIGHT_TOLERANCE)
    drive_frequency = Parameter(robot.RIGHTING_DRIVE_FREQUENCY)
    energy_margin = Parameter(robot.RIGHTING_ENERGY_MARGIN)
    rest_rate = Parameter(robot.RIGHTING_REST_RATE)
    rest_time = Parameter(robot.RIGHTING_REST_TIME)
    attempt_time = Parameter(robot.RIGHTING_ATTEMPT_TIME)
    model_mass = Parameter(robot.MASS, description=model_of("mass"))
    model_gravity = Parameter(robot.STANDARD_GRAVITY, description=model_of("gravity"))
    model_inertia = Parameter(robot.INERTIA, description=model_of("inertia"))
    model_arm_length = Parameter(robot.ARM_LENGTH, description=model_of("arm_length"))
    model_arm_angle = Parameter(robot.ARM_ANGLE, description=model_of("arm_angle"))
    model_module_height = Parameter(robot.MODULE_HEIGHT, description=model_of("module_height"))
    model_leg_height = Parameter(robot.LEG_HEIGHT, description=model_of("leg_height"))

    armed = Input(0.0, "1", "1: right the robot when it has tipped over",
                  valid=ranges.between(0.0, 1.0, "a flag"))
    quaternion = Input((1.0, 0.0, 0.0, 0.0), "1", "measured attitude B to W")
    body_rates = Input((0.0, 0.0, 0.0), "rad/s", "measured angular velocity in B (gyro)")
    on_ground = Input(0.0, "1", "1 while the robot touches the ground")

    frequency_command = StateOutput(_OFF, "Hz", "module frequency commands")
    tipped = StateOutput(0.0, "1", "1 while tipped over on the ground")
    done = StateOutput(0.0, "1", "1 once upright within the tolerance with its feet down")
    attempts = StateOutput(0.0, "1", "attempts (power-ups) since the start")
    phase = StateOutput(0.0, "1", "0 waiting, 1 powered, 2 coasting, 3 done")
    edge = StateOutput(0.0, "1", "locked edge: 0 none, 1 back-left, 2 back-right, 3 left-right")
    plane_angle = StateOutput(0.0, "rad", "beta of the locked edge")
    roll_energy = StateOutput(0.0, "J", "1/2 I_e beta'^2 toward upright")
    barrier = StateOutput(0.0, "J", "gravitational energy left to the tipping point")

    def setup(self, t0: float) -> None:
        """Waiting, no attempt yet."""
        self.state, self.count, self.locked = Phase.WAITING, 0, -1
        self.powered_time = self.rest_held = 0.0
        self.normals = edge_normals(self.model_arm_angle)
        self.pivot = (self.model_arm_length * math.cos(math.pi / 3.0),
                      self.model_module_height - self.model_leg_height)  # the lower front foot
        self.tipping_angle = math.atan2(-self.pivot[0], -self.pivot[1])
        inertia = np.reshape(self.model_inertia, (3, 3))
        self.edge_inertia = [float(a @ inertia @ a) for a in np.cross(self.normals, (0, 0, 1))]
        self.command = np.zeros(robot.MODULE_COUNT)

    def initialize(self) -> None:
        """Outputs at t0 from the inputs."""
        self._publish(*self._measure())

    def do_step(self, t: float, h: float) -> None:
        """Measure, move the state machine on, command."""
        rotation, tipped, upright = self._measure()
        if self.armed < 0.5:
            self.state = Phase.WAITING
        elif self.state in (Phase.WAITING, Phase.DONE):
            if tipped:
                self._attempt(rotation)
        elif self.state is Phase.POWERED:
            self.powered_time += h
            if self._cut(rotation):
                self.state, self.rest_held = Phase.COASTING, 0.0
        elif upright:
            self.state = Phase.DONE
        elif self._at_rest(rotation, h):
            self._attempt(rotation)
        self._publish(rotation, tipped, upright)

    # ----- the attempt -----------------------------------------------------------------------
    def _measure(self) -> tuple[np.ndarray, bool, bool]:
        """R_BW, tipped over, upright."""
        quaternion = tuple(float(q) for q in self.quaternion)
        rotation = np.array(matrix_rows(quaternion))
        roll, pitch, _ = euler_zxy(rotation)
        grounded = self.on_ground >= 0.5
        tipped = grounded and max(abs(roll), abs(pitch)) > self.tipover_angle
        upright = grounded and rotation[2, 2] >= math.cos(self.upright_tolerance)
        return rotation, tipped, upright

    def _attempt(self, rotation: np.ndarray) -> None:
        self.locked, _ = nearest_edge(rotation, self.model_arm_angle)
        self.state, self.powered_time, self.count = Phase.POWERED, 0.0, self.count + 1

    def _plane(self, rotation: np.ndarray) -> tuple[float, float]:
        """beta and beta' of the locked edge."""
        angle, axis = roll_plane(rotation, self.normals[self.locked])
        return angle, float((rotation @ np.asarray(self.body_rates)) @ axis)

    def _energies(self, rotation: np.ndarray) -> tuple[float, float]:
        """Roll energy toward upright and the barrier left (J)."""
        if self.locked < 0:
            return 0.0, 0.0
        angle, rate = self._plane(rotation)
        u, w = self.pivot
        height = -(u * math.sin(angle) + w * math.cos(angle))
        left = 0.0 if angle >= self.tipping_angle else math.hypot(u, w) - height
        energy = 0.5 * self.edge_inertia[self.locked] * rate * rate if rate > 0.0 else 0.0
        return energy, self.model_mass * self.model_gravity * left

    def _cut(self, rotation: np.ndarray) -> bool:
        """True when the roll energy carries the body over, at the tipping point, or when the
        attempt has lasted too long."""
        energy, barrier = self._energies(rotation)
        return (energy >= (1.0 + self.energy_margin) * barrier
                or self.powered_time >= self.attempt_time)

    def _at_rest(self, rotation: np.ndarray, h: float) -> bool:
        _, rate = self._plane(rotation)
        self.rest_held = self.rest_held + h if abs(rate) < self.rest_rate else 0.0
        return self.rest_held >= self.rest_time

    # ----- outputs ---------------------------------------------------------------------------
    def _publish(self, rotation: np.ndarray, tipped: bool, upright: bool) -> None:
        self.command[:] = 0.0
        if self.state is Phase.POWERED:
            self.command[list(EDGE_MODULES[self.locked])] = self.drive_frequency
        self.frequency_command = self.command
        energy, barrier = self._energies(rotation)
        self.tipped = float(tipped)
        self.done = float(self.state is Phase.DONE)
        self.attempts = float(self.count)
        self.phase = float(self.state)
        self.edge = float(self.locked + 1)
        self.plane_angle = self._plane(rotation)[0] if self.locked >= 0 else 0.0
        self.roll_energy, self.barrier = energy, barrier
