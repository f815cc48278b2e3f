"""Real-time factor of CrawlContact: online (pymunk at 1e-4 s) and table mode.

Drive: both side modules at the ground-mode drive limit, the back module off, the actuator
emulated (crank angles advancing at f, amplitudes from the card's laws). The component is
stepped at the 100 Hz control rate. Targets: online >= 20x real time, table >= 500x. Table
mode's compiled law reads the table every step, so a constant drive (a converged actuator) and
one that changes every step (a steering controller) should cost the same; both are timed. The
first table run builds and caches the table (not timed).
Run: ``python benchmarks/crawl_speed.py``.
"""
from __future__ import annotations

import math
import time

import numpy as np

from components.card import robot
from components.plant.crawl import CrawlContact

STEP = 0.01  # s, communication step (100 Hz)
CASES = (("online", False, 20.0, 5.0), ("table", False, 500.0, 200.0),
         ("table", True, 500.0, 50.0))  # mode, varying drive, target x, simulated s
VARIATION = 0.3  # Hz, sinusoidal steering of the right module in the varying case


def drive(component: CrawlContact, frequencies: np.ndarray, t: float) -> None:
    """Set the component's inputs as the actuator would at time t."""
    component.frequency = frequencies
    component.crank_angle = np.mod(2.0 * math.pi * frequencies * t, 2.0 * math.pi)
    component.lift = robot.LIFT_PER_HZ * frequencies
    component.vibration_amplitude = robot.INERTIAL_VIBRATION_PER_HZ2 * frequencies ** 2
    component.fluctuation_amplitude = robot.AERO_VIBRATION_PER_HZ2 * frequencies ** 2
    component.on_ground = 1.0


def realtime_factor(mode: str, varying: bool, simulated: float) -> tuple[float, float]:
    """Simulated over wall time of do_step (setup and inputs excluded), and the final forward
    speed."""
    component = CrawlContact("crawl", {"mode": mode})
    component.setup(0.0)
    component.initialize()
    top = robot.GROUND_MAX_FREQUENCY
    steps = round(simulated / STEP)
    wall = 0.0
    for k in range(steps):
        steer = VARIATION * (1.0 - math.cos(k * STEP)) / 2.0 if varying else 0.0
        drive(component, np.array([0.0, top, top - steer]), k * STEP)
        start = time.perf_counter()
        component.do_step(k * STEP, STEP)
        wall += time.perf_counter() - start
    return simulated / wall, float(component.forward_speed)


def main() -> None:
    """Print the real-time factor of both modes against their targets."""
    for mode, varying, target, simulated in CASES:
        factor, speed = realtime_factor(mode, varying, simulated)
        verdict = "meets" if factor >= target else "BELOW"
        drive_text = "steered drive " if varying else "constant drive"
        print(f"CrawlContact {mode:6s} {drive_text}: {factor:8.1f}x real time ({verdict} the "
              f"{target:g}x target), crawl speed {speed * 100:.2f} cm/s")


if __name__ == "__main__":
    main()
