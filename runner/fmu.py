"""FMU import: any FMI 2.0 or 3.0 co-simulation FMU as a component, through fmpy.

Variables, units, start values, ranges (``min``/``max``) and output dependencies come from the
FMU's modelDescription.
Scalars named with FMI structured naming (``x[1]``..``x[n]``) are grouped back into the vector
port ``x``, so an FMU exported from a native component swaps in with the same connections.
An output without declared dependencies depends on every input (the FMI rule); a scenario can
state the real dependencies with ``feedthrough:`` when the exporter did not write them.
Parameters are set between instantiation and the end of initialisation.
"""
from __future__ import annotations

import math
import re
import shutil
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any, Mapping

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

from components.base import INPUT, OUTPUT, PARAMETER, Component, Variable, layout
from components.documents.errors import RunError
from components.ranges import Range

_ELEMENT = re.compile(r"(.+)\[([1-9]\d*)\]")
_CAUSALITIES = {"parameter": PARAMETER, "input": INPUT, "output": OUTPUT}
_KINDS = {"Real": float, "Float64": float, "Float32": float, "Integer": int, "Int8": int,
          "Int16": int, "Int32": int, "Int64": int, "UInt8": int, "UInt16": int,
          "UInt32": int, "UInt64": int, "Boolean": bool, "String": str, "Enumeration": int}


class FmuError(ValueError):
    """The file is not a usable co-simulation FMU; the message says why."""


@dataclass(frozen=True)
class FmuPort:
    """One port of an FMU: its declaration and the value references of its scalars."""

    variable: Variable
    references: tuple[int, ...]
    type_name: str


@lru_cache(maxsize=64)
def _describe(path: str, mtime: float) -> tuple[Any, tuple[FmuPort, ...]]:
    try:
        description = read_model_description(path)
    except Exception as error:  # fmpy raises many kinds for a bad archive or XML
        raise FmuError(f"cannot read the FMU ({error})") from None
    if description.coSimulation is None:
        raise FmuError("the FMU has no co-simulation interface")
    return description, tuple(_ports(description))


def describe(path: str | Path) -> tuple[Any, tuple[FmuPort, ...]]:
    """The modelDescription and the grouped ports of an FMU file."""
    path = Path(path)
    return _describe(str(path), path.stat().st_mtime)


def fmu_variables(path: str | Path) -> tuple[Variable, ...]:
    """The component variables of an FMU file, in modelDescription order."""
    return tuple(port.variable for port in describe(path)[1])


def _ports(description: Any) -> list[FmuPort]:
    groups: dict[str, list[Any]] = {}
    for var in description.modelVariables:
        if var.causality not in _CAUSALITIES:
            continue
        if var.type not in _KINDS:
            raise FmuError(f"variable '{var.name}' has the unsupported type {var.type}")
        if getattr(var, "dimensions", None):
            raise FmuError(f"variable '{var.name}' is an FMI 3 array, which is not supported")
        match = _ELEMENT.fullmatch(var.name)
        groups.setdefault(match.group(1) if match else var.name, []).append(var)
    dependencies = _dependencies(description)
    return [_port(name, members, dependencies) for name, members in groups.items()]


def _port(name: str, members: list[Any], dependencies: dict[str, tuple[str, ...] | None]
          ) -> FmuPort:
    first = members[0]
    kind = _KINDS[first.type]
    causality = _CAUSALITIES[first.causality]
    is_vector = _ELEMENT.fullmatch(first.name) is not None
    if is_vector and [m.name for m in members] != [f"{name}[{i}]"
                                                    for i in range(1, len(members) + 1)]:
        raise FmuError(f"the elements of '{name}' are not numbered 1..n in order")
    starts = tuple(_start(m, kind, causality) for m in members)
    unit = first.unit or (first.declaredType.unit if first.declaredType else None) or ""
    depends = dependencies.get(first.name, ()) if causality == OUTPUT else ()
    variable = Variable(causality, starts if is_vector else starts[0], unit,
                        first.description or "", depends_on=depends,  # None: every input
                        tunable=first.variability == "tunable",
                        valid=_range(members) if kind in (int, float) else None, name=name)
    return FmuPort(variable, tuple(m.valueReference for m in members), first.type)


def _range(members: list[Any]) -> Range | None:
    """The FMU's inclusive min and max (the variable's or its declared type's); for a vector,
    the widest over its elements, so nothing the FMU accepts is refused."""
    lows, highs = zip(*((_bound(m, "min"), _bound(m, "max")) for m in members))
    low = min(lows) if None not in lows else None
    high = max(highs) if None not in highs else None
    if low is None and high is None:
        return None
    return Range(-math.inf if low is None else low, math.inf if high is None else high,
                 reason="the FMU's min and max")


def _bound(var: Any, name: str) -> float | None:
    text = getattr(var, name) or (getattr(var.declaredType, name) if var.declaredType else None)
    return None if text is None else float(text)


def _start(var: Any, kind: type, causality: str) -> Any:
    if var.start is None:
        return "" if kind is str else kind(0)
    if kind is bool:
        return str(var.start).lower() in ("true", "1")
    if kind is str:
        return str(var.start)
    value = kind(float(var.start)) if kind is int else float(var.start)
    return float(value) if causality != PARAMETER else value


def _dependencies(description: Any) -> dict[str, tuple[str, ...] | None]:
    found: dict[str, tuple[str, ...] | None] = {}
    for unknown in description.outputs:
        deps = unknown.dependencies
        found[unknown.variable.name] = None if deps is None else tuple(
            dict.fromkeys(_ELEMENT.sub(r"\1", d.name) for d in deps))
    return found


class FmuComponent(Component, register=False):
    """A co-simulation FMU (FMI 2.0 or 3.0) stepped as a component.

    The fmpy instance lives from ``setup`` to ``terminate``; it is not pickled, so a pickled
    FmuComponent is rebuilt (set up again) where it lands.
    """

    def __init__(self, name: str = "", params: Mapping[str, Any] | None = None,
                 seed: int = 0, fmu: str | Path = "") -> None:
        self.fmu_path = str(fmu)
        self.description, ports = describe(self.fmu_path)
        self.ports = ports
        self.variables = tuple(p.variable for p in ports)
        self._layout = layout(self.variables)
        self.type_name = f"fmu:{Path(self.fmu_path).name}"
        self.is_fmi3 = self.description.fmiVersion.startswith("3")
        super().__init__(name, params, seed)
        self.seed = seed
        self._instance: Any = None
        self._unzipped: str | None = None
        self._input_refs = self._references(INPUT)
        self._output_refs = self._references(OUTPUT)

    def _references(self, causality: str) -> list[int]:
        return [r for p in self.ports if p.variable.causality == causality for r in p.references]

    def setup(self, t0: float) -> None:
        """Unzip, instantiate, enter initialisation mode and set the parameters."""
        self._unzipped = extract(self.fmu_path)
        slave = FMU3Slave if self.is_fmi3 else FMU2Slave
        self._instance = slave(guid=self.description.guid, unzipDirectory=self._unzipped,
                               modelIdentifier=self.description.coSimulation.modelIdentifier,
                               instanceName=self.name)
        self._instance.instantiate()
        if self.is_fmi3:
            self._instance.enterInitializationMode(startTime=t0)
        else:
            self._instance.setupExperiment(startTime=t0)
            self._instance.enterInitializationMode()
        for port in self.ports:
            if port.variable.causality == PARAMETER:
                self._set_port(port, self._parameters[port.variable.name])

    def initialize(self) -> None:
        """Hand the inputs over, leave initialisation mode, read the outputs at t0."""
        self._exchange_inputs()
        self._instance.exitInitializationMode()
        self._read_outputs()

    def do_step(self, t: float, h: float) -> None:
        """Set the inputs, doStep, get the outputs."""
        self._exchange_inputs()
        self._instance.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        self._read_outputs()

    def terminate(self) -> None:
        """Terminate and free the instance, remove the unzipped files."""
        if self._instance is not None:
            self._instance.terminate()
            self._instance.freeInstance()
            self._instance = None
        if self._unzipped:
            shutil.rmtree(self._unzipped, ignore_errors=True)
            self._unzipped = None

    def parameter_changed(self, name: str) -> None:
        """Pass a tunable parameter's new value to the FMU."""
        port = next(p for p in self.ports if p.variable.name == name)
        self._set_port(port, self._parameters[name])

    def _exchange_inputs(self) -> None:
        if self._input_refs:
            self._set_real(self._input_refs, self.inputs)

    def _read_outputs(self) -> None:
        if self._output_refs:
            self.outputs[:] = self._get_real(self._output_refs)

    def _set_real(self, refs: list[int], values: np.ndarray) -> None:
        if self.is_fmi3:
            self._instance.setFloat64(refs, list(values))
        else:
            self._instance.setReal(refs, list(values))

    def _get_real(self, refs: list[int]) -> list[float]:
        return (self._instance.getFloat64(refs) if self.is_fmi3
                else self._instance.getReal(refs))

    def _set_port(self, port: FmuPort, value: Any) -> None:
        values = list(value) if isinstance(value, tuple) else [value]
        setter = _setter_name(port.type_name, self.is_fmi3)
        getattr(self._instance, setter)(list(port.references), values)

    def get_state(self) -> Any:
        """fmi2GetFMUstate / fmi3GetFMUState, plus the exchanged arrays."""
        if not self.description.coSimulation.canGetAndSetFMUstate:
            raise RunError(f"{self.name}: the FMU cannot save its state")
        snapshot = (self._instance.getFMUState() if self.is_fmi3
                    else self._instance.getFMUstate())
        return snapshot, self.inputs.copy(), self.outputs.copy()

    def set_state(self, state: Any) -> None:
        """Restore a snapshot of get_state."""
        snapshot, inputs, outputs = state
        if self.is_fmi3:
            self._instance.setFMUState(snapshot)
        else:
            self._instance.setFMUstate(snapshot)
        self.inputs[:], self.outputs[:] = inputs, outputs

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        state.update(_instance=None, _unzipped=None, description=None, ports=None)
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self.description, self.ports = describe(self.fmu_path)


def _setter_name(type_name: str, fmi3: bool) -> str:
    if not fmi3:
        return {"Real": "setReal", "Boolean": "setBoolean", "String": "setString"}.get(
            type_name, "setInteger")
    return "setInt64" if type_name == "Enumeration" else f"set{type_name}"
