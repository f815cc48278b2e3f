"""The robot drawn from its card: arms, legs and the three modules' wing pairs, in the body
frame B and placed in the world by the body's position and Z-X-Y attitude.

Geometry (docs/robot.md sections 1, 2 and 5; ``components.card``): the arms reach
``ARM_LENGTH`` from the centre of mass in the directions of ``module_directions`` (back, left,
right), the module plane ``MODULE_HEIGHT`` above it; the legs hang from under the modules to
the feet of ``foot_positions`` (the rear one raised by ``REAR_LEG_RAISE``). Each module's wing
pair sweeps the disc of radius span/2 about the module centre: the two wings leave the module
on either side of its arm and beat, mirrored about the arm, through the stroke amplitude,
their chord hanging below the leading edge.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from components.card import robot
from components.models.contact_points import foot_positions, module_directions
from components.models.frames import from_euler_zxy, matrix_rows


@dataclass(frozen=True)
class RobotGeometry:
    """The lengths and angles the drawing needs, in SI units."""

    arm_length: float = robot.ARM_LENGTH
    arm_angle: float = robot.ARM_ANGLE
    module_height: float = robot.MODULE_HEIGHT
    leg_height: float = robot.LEG_HEIGHT
    rear_leg_raise: float = robot.REAR_LEG_RAISE
    wing_length: float = robot.WING_SPAN / 2.0
    wing_chord: float = robot.WING_CHORD
    stroke_amplitude: float = robot.STROKE_AMPLITUDE

    def module_centres(self) -> np.ndarray:
        """(3, 3): the back, left and right module centres in B."""
        return np.array([[self.arm_length * math.cos(d), self.arm_length * math.sin(d),
                          self.module_height] for d in module_directions(self.arm_angle)])

    def frame_segments(self) -> np.ndarray:
        """(6, 2, 3): the three arms (centre to module) and the three legs (module to foot)."""
        centres = self.module_centres()
        feet = np.reshape(foot_positions(self.arm_length, self.arm_angle, self.module_height,
                                         self.leg_height, self.rear_leg_raise), (3, 3))
        feet = feet[[2, 0, 1]]  # to the modules' order: rear foot under the back module
        arms = [(np.zeros(3), centre) for centre in centres]
        return np.array(arms + list(zip(centres, feet)))

    def wings(self, stroke_phases: np.ndarray) -> np.ndarray:
        """(6, 4, 3): two wings per module, each a quadrilateral (root, tip, tip and root a
        chord below), at the stroke phases (rad, one per module)."""
        quads = []
        for centre, direction, phase in zip(self.module_centres(),
                                            module_directions(self.arm_angle), stroke_phases):
            beat = 0.5 * self.stroke_amplitude * math.sin(phase)
            for side in (1.0, -1.0):  # mirrored about the arm
                angle = direction + side * (math.pi / 2.0 + beat)
                tip = centre + self.wing_length * np.array([math.cos(angle), math.sin(angle), 0])
                drop = np.array([0.0, 0.0, self.wing_chord])
                quads.append([centre, tip, tip - drop, centre - drop])
        return np.array(quads)


def placed(points: np.ndarray, position: np.ndarray, roll: float, pitch: float, yaw: float,
           scale: float = 1.0) -> np.ndarray:
    """Points of B (any shape ending in 3) in W: p_W = position + R_BW (scale p_B)."""
    rotation = np.array(matrix_rows(from_euler_zxy(roll, pitch, yaw)), dtype=float)
    return position + scale * points @ rotation.T
