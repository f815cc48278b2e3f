"""Motion-capture system (Vicon / OptiTrack class): pose of the rigid body, noisy and late."""
from __future__ import annotations

import functools

import casadi as ca
import numpy as np

from components.card import robot
from components.base import Component, Input, Output, Parameter
from components.codegen import ComponentStep
from components.law import Law, NoiseRows
from components.models.frames import turned, yaw_of

POSE = 7  # a sample: position (x, y, z), quaternion (w, q_x, q_y, q_z)
JITTER = 6  # draws per sample: position, then the rotation vector


@functools.lru_cache(maxsize=None)
def mocap_step(delay: int) -> ca.Function:
    """(line, [p, q], jitter, [sigma_p, sigma_q]) -> (line+, [pose, yaw, valid]), ``delay``
    samples late.

    sample = (p + sigma_p n_p, q (x) exp(sigma_q n_q)); the line holds the last ``delay``
    samples, oldest first: the sample joins at its end and the oldest leaves it, published.
    """
    line, truth = ca.SX.sym("line", POSE * delay), ca.SX.sym("u", POSE)
    noise, sigma = ca.SX.sym("n", JITTER), ca.SX.sym("sigma", 2)
    position = truth[:3] + sigma[0] * noise[:3]
    attitude = turned(ca.vertsplit(truth[3:]), [sigma[1] * n for n in ca.vertsplit(noise[3:])])
    queue = ca.vertcat(line, position, *attitude)  # the sample joins at the end
    published = queue[:POSE]
    return ca.Function("mocap_step", [line, truth, noise, sigma], [
        queue[POSE:], ca.vertcat(published, yaw_of(ca.vertsplit(published[3:])), 1.0)])


class MotionCapture(Component):
    """Pose with white jitter, delivered ``latency`` late.

    Each step samples the true pose, adds Gaussian position noise per axis and a small body-frame
    rotation of Gaussian components (q_measured = q (x) exp(noise)), and pushes the sample into
    a delay line of n = round(latency / h) samples (h: this component's first step), so the
    output at t is the sample of t - n h. The line is pre-filled with the first sample, so the
    output is defined from t0. ``valid`` is 1 throughout (no occlusion is modelled): it tells the
    estimator that a motion-capture system is wired. The outputs are ``measured_position`` and
    ``measured_quaternion`` because a component's inputs and outputs share one namespace and the
    inputs carry the airframe's names. A step, the line its state, runs as one compiled C call
    (``mocap_step``).
    """

    position_noise = Parameter(robot.MOCAP_POSITION_NOISE)
    attitude_noise = Parameter(robot.MOCAP_ATTITUDE_NOISE)
    latency = Parameter(robot.MOCAP_LATENCY,
                        description="delay to the robot, rounded to whole steps")

    position = Input((0.0, 0.0, 0.0), "m", "true centre of mass in W")
    quaternion = Input((1.0, 0.0, 0.0, 0.0), "1", "true attitude B to W (w, x, y, z)")
    measured_position = Output((0.0, 0.0, 0.0), "m", "measured centre of mass in W")
    measured_quaternion = Output((1.0, 0.0, 0.0, 0.0), "1", "measured attitude B to W")
    yaw = Output(0.0, "rad", "Z-X-Y Euler yaw of the measured attitude")
    valid = Output(1.0, "1", "1 while the system tracks the body")

    def setup(self, t0: float) -> None:
        """The jitter's rows; the delay line is sized at the first step, when the step is known."""
        self._noise = NoiseRows(self.rng, JITTER)
        self._sigma = np.array([self.position_noise, self.attitude_noise])
        self._step: ComponentStep | None = None

    def initialize(self) -> None:
        """The first sample, published without delay."""
        self._noise.take()
        ComponentStep(mocap_step(0), np.zeros(0), self._noise.current, self._sigma)(
            self.inputs, self.outputs)

    def do_step(self, t: float, h: float) -> None:
        """Sample the pose held at t and publish the sample of latency earlier."""
        step = self._delayed(h)
        self._noise.take()
        step(self.inputs, self.outputs)

    def step_law(self, h: float) -> Law:
        """The compiled step with its jitter rows is the whole step."""
        return Law(self._delayed(h), noise=self._noise)

    def _delayed(self, h: float) -> ComponentStep:
        """The step through the delay line, sized by the first step h and pre-filled with the
        sample published then."""
        if self._step is None:
            delay = round(self.latency / h)
            line = np.tile(self.outputs[:POSE], delay)
            self._step = ComponentStep(mocap_step(delay), line, self._noise.current, self._sigma)
        return self._step
