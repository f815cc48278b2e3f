"""The mode supervisor: how fast it moves the module commands, how long it waits before it
believes a contact change or a tip-over, and how much flight or crawl a mode must have charge
for (components/control/supervisor.py; docs/robot.md sections 4-6).

The charge rule's currents and reserve are the energy model's (``battery``); the times and the
angle here are design choices, each derived from the robot's own time scales and limits.
"""
from __future__ import annotations

import math

from components import ranges
from components.card.motor import SPIN_UP_TIME_CONSTANT
from components.card.quantity import Quantity, card_names
from components.card.vehicle import HOVER_FREQUENCY

# Slew: the hover frequency over three spin-up time constants, 17.3 Hz / 0.12 s = 144 Hz/s. A
# first-order module settles to 95 % of a step in three time constants, so a switch ramped
# over that time reaches the new command about as soon as a step would, without the kick.
# It leaves flight alone. Measured on scenarios/hover.yaml with the mixer's frequency commands
# routed through a ModeSupervisor (request 2 at the climb) and a FrequencyDrive to the
# throttles: in the 60 s hover the flight stack's commands change by at most 1.04 Hz per 10 ms
# sample (104 Hz/s), the limit never binds, and the hover metrics stay within 0.5 % of a run
# without it; only the spin-up from rest at takeoff is ramped (0.95 m is reached 0.08 s later).
SUPERVISOR_SLEW_RATE = Quantity(HOVER_FREQUENCY / (3.0 * SPIN_UP_TIME_CONSTANT), "Hz/s",
                                "largest rate of change of a module command (144)",
                                "the spin-up time constant: 0 to hover in three of them",
                                valid=ranges.above(0.0, "a command moves at some rate"))
# Contact confirmations. Near lift-off the lift swings at 2 f as large as its mean
# (docs/robot.md section 10: vibration), so the feet may unload for part of each swing
# period, 1 / (2 x 17.3 Hz) = 29 ms: lift-off counts after longer than that. At touch-down the
# body may rebound on its contacts, whose bounce on three feet has the period
# 2 pi / sqrt(3 k / m) = 63 ms: touch-down counts after longer than that.
LIFTOFF_CONFIRM_TIME = Quantity(0.05, "s", "off the ground this long before takeoff -> fly",
                                "longer than the 2f lift swing's period at hover, 29 ms",
                                valid=ranges.DURATION)
TOUCHDOWN_CONFIRM_TIME = Quantity(0.1, "s", "on the ground this long before land -> crawl, idle",
                                  "longer than the contact's bounce period, 63 ms",
                                  valid=ranges.DURATION)
# Tip-over: beyond 60 deg the robot is lying over, not leaning: full lift no longer holds
# altitude past 46.5 deg (docs/robot.md section 3), and the resting robot falls over its feet
# past about 48 deg (its centre of mass above the edge between two feet, atan(L / 2 / 36.6 mm)).
# Held for 0.2 s, twice the touch-down confirmation: a landing that tilts it for a moment while
# its contacts settle does not start the righting.
TIPOVER_ANGLE = Quantity(math.radians(60.0), "rad",
                         "|roll| or |pitch| beyond which the robot on the ground has tipped over",
                         "beyond the 46.5 deg that hold altitude (docs/robot.md section 3)",
                         valid=ranges.between(0.0, math.pi, "a tilt from upright"))
TIPOVER_CONFIRM_TIME = Quantity(2.0 * TOUCHDOWN_CONFIRM_TIME, "s",
                                "tilted on the ground this long before -> righting",
                                "twice the touch-down confirmation", valid=ranges.DURATION)
# Charge rule: a mode is entered only with charge for this long in it above the reserve. 30 s of
# flight: the VTOL experiment (docs/robot.md section 7.3, scenarios/vtol.yaml: climb to 1 m,
# settle 3 s, hold 10 s, descend at 0.3 m/s) is airborne for 18 s, which leaves 12 s to spare
# for a slower descent or a second approach. 60 s of crawl: 3.2 m at the top crawl speed,
# across a room to a spot to take off from.
MINIMUM_FLIGHT_TIME = Quantity(30.0, "s", "flight a takeoff must have charge for",
                               "an 18 s VTOL flight and a margin, docs/robot.md section 7.3",
                               valid=ranges.DURATION)
MINIMUM_CRAWL_TIME = Quantity(60.0, "s", "crawl a switch to crawl must have charge for",
                              "3.2 m at the top crawl speed (docs/robot.md section 5)",
                              valid=ranges.DURATION)

__all__ = card_names(globals())
