"""Time one 5 ms step of the native AirframeNative FMU against the Python Airframe component.

Three figures per step (5 RK4 substeps at 1 kHz, in the air): ``Airframe.do_step`` (the compiled
library through ctypes, as a scenario runs it), the FMU's fmi2DoStep through fmpy's
``FMU2Slave.doStep`` (status checks included), and the raw fmi2DoStep called through ctypes
with its arguments prepared. Then the ratios of the component's cost to the FMU's. The three
are timed in turns, block after block, and each keeps its best block, so a load that comes and
goes on the machine weighs on them alike.
Run: ``python benchmarks/native_fmu.py``.
"""
from __future__ import annotations

import ctypes
import tempfile
import timeit
from pathlib import Path
from typing import Callable

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from components.plant.airframe import Airframe
from runner.native_fmu import AIRFRAME, write_fmu

STEP = 0.005  # s, communication step: 5 internal RK4 substeps of 1 ms
LIFT = 0.12  # N per module: a little below hover, so the body stays in the air for the run
HEIGHT = 1000.0  # m, start height: far from the ground over every timed step
BLOCKS = 40
CALLS = 1000  # per block


def best_us(steps: dict[str, Callable[[], object]]) -> dict[str, float]:
    """Best time per call in us of each step over BLOCKS blocks of CALLS calls, in turns."""
    best = dict.fromkeys(steps, float("inf"))
    for step in steps.values():
        step()  # load and warm outside the timing
    for _ in range(BLOCKS):
        for name, step in steps.items():
            best[name] = min(best[name], timeit.timeit(step, number=CALLS) / CALLS * 1e6)
    return best


def component_step() -> Callable[[], None]:
    """Airframe.do_step of a component in the air with the lifts set."""
    airframe = Airframe("airframe", {"start_on_ground": False,
                                     "initial_position": (0.0, 0.0, HEIGHT)})
    airframe.setup(0.0)
    airframe.initialize()
    airframe.lift[:] = (LIFT, LIFT, LIFT)
    return lambda: airframe.do_step(0.0, STEP)


def native_slave(folder: Path) -> FMU2Slave:
    """An initialised fmpy instance of AirframeNative, in the air with the lifts set."""
    path = write_fmu(AIRFRAME, folder)
    description = read_model_description(path)
    references = {v.name: v.valueReference for v in description.modelVariables}
    fmu = FMU2Slave(guid=description.guid, unzipDirectory=extract(path, folder / "unzipped"),
                    modelIdentifier="AirframeNative", instanceName="airframe")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setBoolean([references["start_on_ground"]], [False])
    fmu.setReal([references["initial_position[3]"]], [HEIGHT])
    fmu.setReal([references[f"lift[{i}]"] for i in (1, 2, 3)], [LIFT] * 3)
    fmu.exitInitializationMode()
    return fmu


def raw_step(fmu: FMU2Slave) -> Callable[[], int]:
    """fmi2DoStep of the loaded library through ctypes, its arguments prepared."""
    entry = fmu.dll.fmi2DoStep
    entry.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
    entry.restype = ctypes.c_int
    component, t, h = fmu.component, ctypes.c_double(0.0), ctypes.c_double(STEP)
    return lambda: entry(component, t, h, 1)


def main() -> None:
    """Print us per step of the component, the FMU through fmpy and the raw call, and ratios."""
    with tempfile.TemporaryDirectory() as folder:
        fmu = native_slave(Path(folder))
        best = best_us({"python": component_step(), "fmpy": lambda: fmu.doStep(0.0, STEP),
                        "raw": raw_step(fmu)})
        fmu.terminate()
        fmu.freeInstance()
    python_us, fmpy_us, raw_us = best["python"], best["fmpy"], best["raw"]
    print(f"Airframe step of {STEP * 1e3:g} ms (5 RK4 substeps), us per step:")
    print(f"  Python component Airframe.do_step:   {python_us:7.2f}")
    print(f"  AirframeNative fmi2DoStep via fmpy:  {fmpy_us:7.2f}"
          f"   (component / native: {python_us / fmpy_us:.2f}x)")
    print(f"  AirframeNative fmi2DoStep raw:       {raw_us:7.2f}"
          f"   (component / native: {python_us / raw_us:.2f}x)")


if __name__ == "__main__":
    main()
