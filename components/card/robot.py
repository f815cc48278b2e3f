"""The robot card: every default parameter of the simulated robot, with its unit and source.

Source: docs/robot.md (Zheng et al., RA-L 2025, the prototype's measured facts). A value that
docs/robot.md does not give is derived from those facts, a datasheet or a mass budget, next to
the value. Components take these as parameter defaults (``Parameter(robot.MASS)`` brings unit
and description along); scenarios override them or name them (``{card: MASS}``). Like
RotorPy's ``vehicles/crazyflie_params.py``: one card, no magic numbers elsewhere.

This module is the card's entry point: it holds every card value by name. Each value is a
``quantity.Quantity`` (a float; ``Count``: an int; ``Quantities``: a tuple) that carries its
unit, description and source, and lives in the module of its concern:

    vehicle         the measured facts (mass, modules, lift, throttle map, rates, top speeds),
                    the layout (wing, arm, legs), the lift line and the hover point
    mass_budget     the parts' masses, the inertia tensor, the centre of mass, feet and tips
    airframe        drag calibrated to the top speed, the ground contact
    motor           the motor fit to the throttle map and its constants, the spin-up, the
                    modules' vibration
    battery         the cell, the avionics' draw, the mean currents of hover and crawl
    build           the hand-built robot's departures from its drawing and their tolerances
    sensors         IMU, barometer, optical flow, motion capture, the estimator's tuning
    disturbances    the assembly imbalance's yaw torque, Dryden gusts
    crawl           the ground drive limit, the legs fitted to the crawl speed, crawl numerics
    control_design  the loops' design model, gains and limits (flight, SE(3), ground, RC)
    mission         the flight profile of a mission: take-off climb, landing descent
    righting        the striking wings, the roll-plane numerics, the hand-over and the
                    righting controller's thresholds and drive
    supervisor      the mode supervisor's command slew, confirmation times, tip-over angle and
                    the minimum flight and crawl its charge rule asks for

``values()`` lists them all, for look-ups by name (a scenario's card references).

Frames: world W with Z up; body B with Z_B up through the lift, X_B towards the back module
(docs/robot.md section 2).
"""
from __future__ import annotations

from components.card.airframe import *  # noqa: F401,F403
from components.card.battery import *  # noqa: F401,F403
from components.card.build import *  # noqa: F401,F403
from components.card.control_design import *  # noqa: F401,F403
from components.card.crawl import *  # noqa: F401,F403
from components.card.disturbances import *  # noqa: F401,F403
from components.card.mass_budget import *  # noqa: F401,F403
from components.card.mission import *  # noqa: F401,F403
from components.card.motor import *  # noqa: F401,F403
from components.card.quantity import CardValue
from components.card.righting import *  # noqa: F401,F403
from components.card.sensors import *  # noqa: F401,F403
from components.card.supervisor import *  # noqa: F401,F403
from components.card.vehicle import *  # noqa: F401,F403


def values() -> dict[str, CardValue]:
    """Every card value by name, in alphabetical order."""
    return {name: value for name, value in sorted(globals().items())
            if name.isupper() and isinstance(value, CardValue)}
