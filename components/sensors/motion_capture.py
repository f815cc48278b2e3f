"""Motion-capture system (Vicon / OptiTrack class): pose of the rigid body, noisy and late."""
from __future__ import annotations

from components.card import robot
from components.base import Component, Input, Output, Parameter
from components.models.frames import turned, yaw_of
from components.models.noise import DelayLine, NormalStream


class MotionCapture(Component):
    """Pose with white jitter, delivered ``latency`` late.

    Each step samples the true pose, adds Gaussian position noise per axis and a small body-frame
    rotation of Gaussian components (q_measured = q (x) exp(noise)), and pushes the sample into
    a delay line of n = round(latency / h) samples (h: this component's step), so the output at
    t is the sample of t - n h. The line is pre-filled with the first sample, so the output is
    defined from t0. ``valid`` is 1 throughout (no occlusion is modelled): it tells the
    estimator that a motion-capture system is wired. The outputs are ``measured_position`` and
    ``measured_quaternion`` because a component's inputs and outputs share one namespace and the
    inputs carry the airframe's names.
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
        """The delay line is sized at the first step, when the step is known."""
        self._line: DelayLine | None = None
        self._position_noise, self._attitude_noise = self.position_noise, self.attitude_noise
        self._normal = NormalStream(self.rng)

    def initialize(self) -> None:
        """The first sample, published without delay."""
        self._publish(self._sample())

    def do_step(self, t: float, h: float) -> None:
        """Sample the pose held at t and publish the sample of latency earlier."""
        sample = self._sample()
        if self._line is None:
            self._line = DelayLine(round(self.latency / h), self.outputs[:7].tolist())
        self._publish(self._line.push(sample))

    def _sample(self) -> tuple[float, ...]:
        """Position + jitter and q (x) exp(jitter): (x, y, z, w, q_x, q_y, q_z)."""
        noise = self._normal.take(6)
        inputs = self.inputs.tolist()
        position = tuple(p + self._position_noise * n for p, n in zip(inputs[:3], noise[:3]))
        return position + turned(inputs[3:7], [self._attitude_noise * n for n in noise[3:]])

    def _publish(self, pose: tuple[float, ...]) -> None:
        # outputs: measured_position [0:3], measured_quaternion [3:7], yaw [7], valid [8]
        self.outputs[:] = (*pose, yaw_of(pose[3:]), 1.0)
