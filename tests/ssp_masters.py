"""An SSP archive run by the external masters (libcosim, fmpy's simulate_ssp) and by the native
master, each giving the same table: one row per communication step, the values at its end
(t = h, 2h, ..., stop), one column per signal ``inst.var`` or ``inst.var[k]``.

fmpy's ``simulate_ssp`` reads neither the parameter bindings nor the DefaultExperiment, so the
values of the bindings are handed to it as its ``parameter_set`` and the experiment is read
here. Two of its ways are undone on the way: a row is labelled with the start of its step,
and a Boolean value it is handed as text is always true (``value != 0.0``), so Booleans go as
0 or 1. A third is its own and stays: every connector starts at 0 and an output is handed on
only after a step, so the connected inputs are 0 over the first step; ``native_run`` can do the
same (``fmpy_start``) to tell that apart from any other difference.
"""
from __future__ import annotations

import json
import zipfile
from dataclasses import replace
from pathlib import Path
from xml.etree import ElementTree as ET

import numpy as np

from peers import run_peer
from runner.build import instantiate
from runner.run import simulate
from runner.signals import SignalRef
from runner.specs import Scenario
from runner.ssp import NAMESPACES, SSD_NAME

LIBCOSIM_SCRIPT = """
import json, sys
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
log_output_level(CosimLogLevel.WARNING)
archive, steps, signals = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
execution = CosimExecution.from_ssp_file(archive)
observer = CosimObserver.create_last_value()
execution.add_observer(observer)
slaves = {info.name.decode(): info.index for info in execution.slave_infos()}
references = {name: {v.name.decode(): v.reference for v in execution.slave_variables(index)}
              for name, index in slaves.items()}
wanted = []
for signal in signals:
    instance, variable = signal.split(".", 1)
    wanted.append((slaves[instance], references[instance][variable]))
rows = []
for _ in range(steps):
    assert execution.step(), "libcosim failed a step"
    rows.append([observer.last_real_values(index, [ref])[0] for index, ref in wanted])
print(json.dumps(rows))
"""


def experiment(archive: Path) -> tuple[float, float, float]:
    """(start, stop, step) of the archive's DefaultExperiment and OSP algorithm annotation."""
    with zipfile.ZipFile(archive) as files:
        root = ET.fromstring(files.read(SSD_NAME))
    default = root.find("ssd:DefaultExperiment", NAMESPACES)
    algorithm = default.find(".//osp:FixedStepAlgorithm", NAMESPACES)
    return (float(default.get("startTime")), float(default.get("stopTime")),
            float(algorithm.get("baseStepSize")))


def steps_of(archive: Path) -> int:
    """The number of communication steps of the archive's experiment."""
    start, stop, step = experiment(archive)
    return round((stop - start) / step)


def libcosim_run(archive: Path, signals: list[str]) -> np.ndarray:
    """The archive run by libcosim (libcosimpy's from_ssp_file, in the peer interpreter)."""
    rows = json.loads(run_peer(LIBCOSIM_SCRIPT, str(archive), str(steps_of(archive)), *signals))
    return np.array(rows)


def fmpy_run(archive: Path, signals: list[str]) -> np.ndarray:
    """The archive run by fmpy's simulate_ssp, with the bindings as its parameter set."""
    from fmpy.ssp.simulation import simulate_ssp
    start, stop, step = experiment(archive)
    result = simulate_ssp(str(archive), start_time=start, stop_time=stop, step_size=step,
                          parameter_set=_parameter_set(archive))
    return np.column_stack([result[name] for name in signals])[:steps_of(archive)]


def _parameter_set(archive: Path):
    from fmpy.ssp.ssd import Parameter, ParameterSet, read_ssd
    parameters = []
    for component in read_ssd(str(archive)).system.elements:
        for binding in component.parameterBindings:
            for values in binding.parameterValues:
                parameters.extend(
                    Parameter(name=f"{component.name}.{p.name}", type=p.type,
                              value=float(p.value == "true") if p.type == "Boolean" else p.value)
                    for p in values.parameters)
    return ParameterSet(parameters=parameters)


def native_run(scenario: Scenario, signals: list[str], fmpy_start: bool = False) -> np.ndarray:
    """The scenario run by the native master under Jacobi, recording ``signals`` every step.
    ``fmpy_start``: the connected inputs are 0 over the first step, as simulate_ssp has them
    (it starts every connector at 0 and hands the outputs on only after a step)."""
    jacobi = replace(scenario, algorithm="jacobi", record_signals=tuple(signals), record_every=1,
                     phases=(), metrics=())
    make = _first_step_unfed(scenario) if fmpy_start else instantiate
    result = simulate(jacobi, progress=False, make=make)
    assert result.ok, result.error
    return result.record[1:, 1:]


def _first_step_unfed(scenario: Scenario):
    """A maker of components whose connected inputs are 0 when they take their first step."""
    fed: dict[str, list[SignalRef]] = {}
    for connection in scenario.connections:
        fed.setdefault(connection.target.instance, []).append(connection.target)

    def make(spec, seed):
        component = instantiate(spec, seed)
        step, first = component.do_step, [True]
        indices = [_slot(component, ref) for ref in fed.get(spec.name, [])]

        def do_step(t: float, h: float) -> None:
            if first:
                for index in indices:
                    component.inputs[index] = 0.0
                first.clear()
            step(t, h)
        component.do_step = do_step
        component.step_law = lambda h: None  # stepped by this do_step, not fused
        return component
    return make


def _slot(component, ref: SignalRef) -> int | slice:
    index = component.index(ref.variable)
    if ref.element is None:
        return index
    return (index.start if isinstance(index, slice) else index) + ref.element - 1


def deviations(got: np.ndarray, expected: np.ndarray, signals: list[str]) -> dict[str, float]:
    """The largest absolute difference of each signal over the run."""
    assert got.shape == expected.shape, (got.shape, expected.shape)
    return {name: float(np.max(np.abs(got[:, i] - expected[:, i])))
            for i, name in enumerate(signals)}
