"""Time one Airframe.do_step of 5 ms (5 RK4 substeps at 1 kHz) through the compiled library.

Target: at most 20 us per step. Also times the CasADi fallback (no compiler) for comparison.
Run: ``python benchmarks/airframe_step.py``.
"""
from __future__ import annotations

import os
import timeit

from components import codegen
from components.plant.airframe import Airframe

STEP = 0.005  # s, communication step: 5 internal RK4 substeps of 1 ms
TARGET_US = 20.0  # us per step
REPEATS = 7


def time_step(calls: int) -> tuple[float, bool]:
    """Best time per do_step in us over REPEATS runs of ``calls`` steps, and the path used."""
    airframe = Airframe("airframe", {"start_on_ground": False, "initial_position": (0, 0, 1.0)})
    airframe.setup(0.0)
    airframe.initialize()
    airframe.lift[:] = (0.12, 0.12, 0.12)
    airframe.do_step(0.0, STEP)  # compile or load the library outside the timing
    timer = timeit.Timer(lambda: airframe.do_step(0.0, STEP))
    best = min(timer.repeat(repeat=REPEATS, number=calls)) / calls
    return best * 1e6, airframe.compiled


def main() -> None:
    """Print the time per step of the compiled path, then of the CasADi fallback."""
    compiled_us, compiled = time_step(20000)
    path = "compiled C" if compiled else "CasADi fallback (no compiler found)"
    verdict = "within" if compiled_us <= TARGET_US else "OVER"
    print(f"Airframe.do_step({STEP * 1e3:g} ms, 5 RK4 substeps), {path}: "
          f"{compiled_us:.2f} us per step ({verdict} the {TARGET_US:g} us target)")
    os.environ[codegen.COMPILER_ENV] = "no-such-compiler"
    fallback_us, _ = time_step(500)
    print(f"  same step through the CasADi Function call: {fallback_us:.1f} us per step")


if __name__ == "__main__":
    main()
