"""Card: the flight profile of a mission (take-off climb, landing descent; docs/robot.md 7.5)."""
from __future__ import annotations

from components import ranges
from components.card.control_design import MAX_CLIMB_RATE
from components.card.quantity import Quantity, card_names

TAKEOFF_CLIMB_RATE = Quantity(0.5 * MAX_CLIMB_RATE, "m/s", "climb rate of the take-off ramp",
                              "half the climb limit: the SE(3) law's vertical loop (w_n 2.5 "
                              "rad/s) follows the ramp within a few cm, with authority to spare",
                              valid=ranges.above(0.0, "a ramp takes its distance over this rate"))
LANDING_DESCENT_RATE = Quantity(0.25, "m/s", "descent rate of the landing",
                                "below vtol.yaml's measured 0.28 m/s touch-down, which the "
                                "feet's contact (1 mm static sink) absorbs without a bounce",
                                valid=ranges.above(0.0, "a ramp takes its distance over this rate"))
LANDING_FLOOR = Quantity(-0.05, "m", "lowest point of the descent reference",
                         "below the ground plane, so the law presses the feet down until the "
                         "supervisor sees the touch-down and cuts the drive",
                         valid=ranges.any_real("a height in W"))

__all__ = card_names(globals())
