"""Sensitivity of the righting time (docs/robot.md section 9.5), one parameter at a time.

scenarios/self_righting.yaml (seed 0) with one physical value scaled by -15 % and +15 %
through ``--set robot.NAME``: the stall torque through the winding resistance (the stall
torque goes nearly as 1 / R), the inertia tensor, the arm length, the wing spar's stiffness;
the righting drive frequency through ``--set righting.drive_frequency``; and the communication
step halved (0.5 ms, the components' rates in steps doubled so each keeps its rate). The
controllers keep their own model of the robot. Printed: each case's righting time and its
relative change per relative change of the parameter, (dT / T) / (dp / p).
Run from the repository: ``PYTHONPATH=. python3 benchmarks/righting_sensitivity.py``.
"""
from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from components.card import robot
from runner.run import simulate
from runner.scenario import Overrides, load_scenario

SCENARIO = Path(__file__).resolve().parents[1] / "scenarios" / "self_righting.yaml"
CHANGE = 0.15  # the relative change of each parameter
PARAMETERS = {"robot.winding_resistance": robot.MOTOR_WINDING_RESISTANCE,
              "robot.inertia": np.asarray(robot.INERTIA),
              "robot.arm_length": robot.ARM_LENGTH,
              "robot.wing_tip_stiffness": robot.WING_TIP_STIFFNESS,
              "righting.drive_frequency": robot.RIGHTING_DRIVE_FREQUENCY}
HALF_STEP = f"""name: self_righting_half_step
extends: {SCENARIO}
step: 0.0005
components:
  battery: {{every: 40}}
  imu: {{every: 10}}
  estimator: {{every: 10}}
  righting: {{every: 20}}
"""


def righting_time(path: Path, *assignments: tuple[str, str]) -> float:
    """The scenario's righting time with these ``--set`` assignments (nan: not righted)."""
    result = simulate(load_scenario(path, Overrides(tuple(assignments))), progress=False)
    time = result.metrics.get("righting_time_s")
    return float("nan") if time is None else time


def text(value) -> str:
    """A value as --set takes it."""
    return repr(float(value)) if np.ndim(value) == 0 else repr([float(v) for v in value])


def main() -> None:
    """The nominal time, then each parameter's two cases and the half step."""
    nominal = righting_time(SCENARIO)
    print(f"nominal: {nominal:.3f} s")
    for name, value in PARAMETERS.items():
        for sign in (-1.0, 1.0):
            time = righting_time(SCENARIO, (name, text(value * (1.0 + sign * CHANGE))))
            print(f"{name} {sign * CHANGE:+.0%}: {time:.3f} s, sensitivity "
                  f"{(time / nominal - 1.0) / (sign * CHANGE):+.2f}")
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "half_step.yaml"
        path.write_text(HALF_STEP)
        print(f"step 0.5 ms: {righting_time(path):.3f} s (1 ms: {nominal:.3f} s)")


if __name__ == "__main__":
    main()
