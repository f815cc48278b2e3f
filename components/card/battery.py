"""Energy: the 380 mAh 1S LiPo cell and what draws from it besides the modules.

The capacity and the hover endurance are the prototype's (docs/robot.md section 6); the cell's
curve and resistance are the typical figures of its class. The endurance is a calibration target
of the motor (its winding resistance, ``motor``); the crawl endurance is a prediction of the
same battery and motor model. The mean currents of hover and crawl, and the charge left when
hover ends, are measured on these models for the mode supervisor's charge rule.
"""
from __future__ import annotations

from components import ranges
from components.card.quantity import Quantities, Quantity, card_names

_SOC = ranges.between(0.0, 1.0, "a state of charge: empty to full")

BATTERY_CAPACITY_MAH = Quantity(380.0, "mAh", "cell capacity", "docs/robot.md section 6: 1S LiPo")
BATTERY_CAPACITY = Quantity(BATTERY_CAPACITY_MAH * 3.6, "C", "charge at full state of charge",
                            "380 mAh = 1368 C",
                            valid=ranges.above(0.0, "a cell holds charge; the state of charge "
                                                    "divides by it"))
HOVER_ENDURANCE = Quantity(6.5 * 60.0, "s", "full charge until hover can no longer be held",
                           "docs/robot.md section 6: 6.5 min")
# Avionics draw from the cell, datasheet typicals: STM32F4 at full clock 40 mA, MPU6500 4 mA,
# SPL06 1 mA, optical-flow sensor 20 mA, Bluetooth module 15 mA, SBUS receiver 30 mA,
# LEDs and regulator quiescent 10 mA: 120 mA.
AVIONICS_CURRENT = Quantity(0.120, "A", "avionics draw from the cell", "datasheet typicals",
                            valid=ranges.at_least(0.0, "the avionics draw from the cell"))
# Open-circuit (resting) voltage of a 1S LiPo against state of charge: the typical chart
# published by RC-hobby LiPo vendors (resting cell voltage per 5 % of charge).
_OCV_CHART = "typical 1S LiPo chart of RC-hobby vendors"
BATTERY_OCV_SOC = Quantities((0.0, 0.05, 0.10, 0.15, 0.20, 0.25, 0.30, 0.35, 0.40, 0.45, 0.50,
                              0.55, 0.60, 0.65, 0.70, 0.75, 0.80, 0.85, 0.90, 0.95, 1.0), "1",
                             "state-of-charge points of the OCV table", _OCV_CHART, valid=_SOC)
BATTERY_OCV_VOLTAGE = Quantities((3.27, 3.61, 3.69, 3.71, 3.73, 3.75, 3.77, 3.79, 3.80, 3.82,
                                  3.84, 3.85, 3.87, 3.91, 3.95, 3.98, 4.02, 4.08, 4.11, 4.15,
                                  4.20), "V", "open-circuit voltage at those points", _OCV_CHART,
                                 valid=ranges.at_least(0.0, "a cell's open-circuit voltage"))
BATTERY_INTERNAL_RESISTANCE = Quantity(
    0.10, "Ohm", "internal resistance of the cell",
    "vendor and hobby measurements of fresh 300-450 mAh 1S packs: 60-150 mOhm",
    valid=ranges.at_least(0.0, "a resistance dissipates; 0: an ideal cell"))
BATTERY_CUTOFF_VOLTAGE = Quantity(3.0, "V",
                                  "loaded terminal voltage at which the cell counts as depleted",
                                  "LiPo minimum discharge voltage (cell datasheets)",
                                  valid=ranges.at_least(0.0, "a terminal voltage"))
BATTERY_INITIAL_SOC = Quantity(1.0, "1", "state of charge at t0", "full charge", valid=_SOC)

# What the robot draws in each mode, measured on the card's motor and cell models from full
# charge to the end of the mode's endurance (a charge rule's figures:
# components/control/supervisor.py). Hover (tests/test_actuator.py, the hover endurance run: a
# frequency loop holding 17.3 Hz on three modules): 3.391 A on average over 392.6 s, after which
# full throttle no longer reaches hover, with 2.74 % of the charge left. Crawl (the crawl
# endurance run there: FrequencyDrive + FlappingActuator + Battery, the left and right modules
# at the ground drive limit, 8.64 Hz, the back module off, plus the avionics): 1.250 A on
# average over 1094.5 s, until the charge runs out.
_ENDURANCE_RUNS = "the endurance runs of tests/test_actuator.py"
FLIGHT_CURRENT = Quantity(3.391, "A", "mean cell current of hover", _ENDURANCE_RUNS,
                          valid=ranges.at_least(0.0, "a mean current drawn from the cell"))
CRAWL_CURRENT = Quantity(1.250, "A", "mean cell current of crawling at the ground drive limit",
                         _ENDURANCE_RUNS,
                         valid=ranges.at_least(0.0, "a mean current drawn from the cell"))
RESERVE_SOC = Quantity(0.0274, "1", "state of charge at which hover can no longer be held",
                       _ENDURANCE_RUNS, valid=_SOC)

__all__ = card_names(globals())
