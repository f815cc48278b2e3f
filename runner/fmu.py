"""FMU import: any FMI 2.0 or 3.0 co-simulation FMU as a component, through fmpy.

Variables, units, start values, ranges (``min``/``max``) and output dependencies come from the
FMU's modelDescription.
Scalars named with FMI structured naming (``x[1]``..``x[n]``) are grouped back into the vector
port ``x``, so an FMU exported from a native component swaps in with the same connections.
An output without declared dependencies depends on every input (the FMI rule); a scenario can
state the real dependencies with ``feedthrough:`` when the exporter did not write them.
Parameters are set between instantiation and the end of initialisation.

Types (``runner.fmu_types``): every input and output but a String one is a number in the float
store, whatever its FMI type; Integer and Enumeration inputs take a float rounded to the
nearest integer, ties to even, a Boolean input takes nonzero as true, and a value the input
cannot take fails the run naming the instance and the variable. String parameters and inputs
are set from the scenario; a String input is never connected. Units: a variable without a
declared ``unit`` (its own or its declared type's) has the unit '', which connects to any unit
(``runner.units.same_unit``).

Seed: an Integer parameter named ``seed`` that the scenario does not set takes the instance's
seed, the scenario's ``seed``, so an FMU exported from a component that draws random numbers
draws the same ones when it is swapped back in, and a scenario run with another seed reseeds
it. A scenario seed the parameter cannot hold (past its type or its ``max``) is refused at the
scenario's ``seed``.
"""
from __future__ import annotations

import math
import re
import shutil
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any, Iterable, Mapping

from components.base import (INPUT, OUTPUT, PARAMETER, Component, Variable, coerce_parameter,
                             layout)
from components.documents.errors import Location, RunError
from components.ranges import Choices, Range, Valid, any_text
from runner.fmu_types import (FmiType, ScalarGroup, enumeration_valid, fmi_type,
                              integer_valid, scalar_groups)

_ELEMENT = re.compile(r"(.+)\[([1-9]\d*)\]")
_CAUSALITIES = {"parameter": PARAMETER, "input": INPUT, "output": OUTPUT}
SEED = "seed"


class FmuError(ValueError):
    """The file is not a usable co-simulation FMU; the message says why."""


@dataclass(frozen=True)
class FmuPort:
    """One port of an FMU: its declaration and the value references of its scalars."""

    variable: Variable
    references: tuple[int, ...]
    kind: FmiType

    @property
    def type_name(self) -> str:
        """The FMI type's name, as the modelDescription writes it ('Real', 'Int32')."""
        return self.kind.name

    @property
    def items(self) -> frozenset[int] | None:
        """The item values of an Enumeration port; None for another type."""
        return frozenset(self.variable.valid.values) if self.type_name == "Enumeration" else None


@lru_cache(maxsize=64)
def _describe(path: str, mtime: float) -> tuple[Any, tuple[FmuPort, ...]]:
    from fmpy import read_model_description  # fmpy for a scenario that has an FMU, not for all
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
    fmi3 = description.fmiVersion.startswith("3")
    groups: dict[str, list[Any]] = {}
    for var in description.modelVariables:
        if var.causality not in _CAUSALITIES:
            continue
        if fmi_type(var.type, fmi3) is None:
            raise FmuError(f"variable '{var.name}' has the unsupported type {var.type}")
        if getattr(var, "dimensions", None):
            raise FmuError(f"variable '{var.name}' is an FMI 3 array, which is not supported")
        match = _ELEMENT.fullmatch(var.name)
        groups.setdefault(match.group(1) if match else var.name, []).append(var)
    dependencies = _dependencies(description)
    return [_port(name, members, dependencies, fmi3) for name, members in groups.items()]


def _port(name: str, members: list[Any], dependencies: dict[str, tuple[str, ...] | None],
          fmi3: bool) -> FmuPort:
    first = members[0]
    kind = fmi_type(first.type, fmi3)
    if any(m.type != first.type for m in members):
        raise FmuError(f"the elements of '{name}' are not all of the type {first.type}")
    causality = _CAUSALITIES[first.causality]
    is_vector = _ELEMENT.fullmatch(first.name) is not None
    if is_vector and [m.name for m in members] != [f"{name}[{i}]"
                                                    for i in range(1, len(members) + 1)]:
        raise FmuError(f"the elements of '{name}' are not numbered 1..n in order")
    valid = _valid(members, kind)
    starts = tuple(_start(m, kind.kind, valid) for m in members)
    unit = first.unit or (first.declaredType.unit if first.declaredType else None) or ""
    depends = dependencies.get(first.name, ()) if causality == OUTPUT else ()
    variable = Variable(causality, starts if is_vector else starts[0], unit,
                        first.description or "", depends_on=depends,  # None: every input
                        tunable=first.variability == "tunable", valid=valid, name=name)
    return FmuPort(variable, tuple(m.valueReference for m in members), kind)


def _valid(members: list[Any], kind: FmiType) -> Valid | None:
    """What the port accepts: a number's min and max (an integer's within what its type holds),
    an Enumeration's items, any text for a String; a Boolean needs nothing more."""
    if kind.name == "Enumeration":
        return enumeration_valid(members[0].declaredType)
    if kind.kind is int:
        return integer_valid(kind, _range(members))
    if kind.kind is str:
        return any_text("an FMU's String")
    return _range(members) if kind.kind is float else None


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


def _start(var: Any, kind: type, valid: Valid | None) -> Any:
    """The start value as its kind; without one, an empty text, false, the first item of an
    Enumeration or the number in range nearest 0."""
    if var.start is not None:
        if kind is bool:
            return str(var.start).lower() in ("true", "1")
        try:
            return kind(var.start)
        except ValueError:
            raise FmuError(f"variable '{var.name}' has the start value {var.start!r}, which is "
                           f"not a {var.type}") from None
    if kind in (bool, str):
        return kind()
    if isinstance(valid, Range):
        return kind(min(max(0, valid.low), valid.high))
    return kind(valid.values[0]) if isinstance(valid, Choices) else kind(0)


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
    FmuComponent is rebuilt (set up again) where it lands. Its inputs and outputs move with one
    fmpy call per FMI type per step, grouped here once (``runner.fmu_types``).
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
        super().__init__(name, _seeded(ports, params, seed), seed)
        self.seed = seed
        self._instance: Any = None
        self._unzipped: str | None = None
        self._input_groups = self._groups(INPUT)
        self._output_groups = self._groups(OUTPUT)
        self._string_references = [r for p in ports if p.variable.name in self.string_inputs
                                    for r in p.references]
        self._unbind()

    def _groups(self, causality: str) -> list[ScalarGroup]:
        ports = [(p.variable, list(p.references), p.kind, p.items) for p in self.ports
                 if p.variable.causality == causality and p.variable.in_arrays]
        return scalar_groups(ports, self.index, self.name)

    def _bind(self) -> None:
        """fmpy's set and get calls of each group, looked up once per instance."""
        instance = self._instance
        self._setters = [(getattr(instance, "set" + g.kind.call), g) for g in self._input_groups]
        self._getters = [(getattr(instance, "get" + g.kind.call), g)
                         for g in self._output_groups]

    def _unbind(self) -> None:
        self._setters: list[tuple[Any, ScalarGroup]] = []
        self._getters: list[tuple[Any, ScalarGroup]] = []

    def setup(self, t0: float) -> None:
        """Unzip, instantiate, enter initialisation mode and set the parameters."""
        from fmpy import extract  # fmpy for a scenario that has an FMU, not for all
        from fmpy.fmi2 import FMU2Slave
        from fmpy.fmi3 import FMU3Slave
        self._unzipped = extract(self.fmu_path)
        slave = FMU3Slave if self.is_fmi3 else FMU2Slave
        self._instance = slave(guid=self.description.guid, unzipDirectory=self._unzipped,
                               modelIdentifier=self.description.coSimulation.modelIdentifier,
                               instanceName=self.name)
        self._instance.instantiate()
        self._bind()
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
            self._unbind()
        if self._unzipped:
            shutil.rmtree(self._unzipped, ignore_errors=True)
            self._unzipped = None

    def parameter_changed(self, name: str) -> None:
        """Pass a tunable parameter's new value to the FMU."""
        port = next(p for p in self.ports if p.variable.name == name)
        self._set_port(port, self._parameters[name])

    def _exchange_inputs(self) -> None:
        inputs = self.inputs
        for setter, group in self._setters:
            setter(group.references, group.values(inputs))
        if self._string_references:
            self._instance.setString(self._string_references, self._strings())

    def _strings(self) -> list[str]:
        values: list[str] = []
        for value in self.string_inputs.values():
            values.extend(value if isinstance(value, tuple) else (value,))
        return values

    def _read_outputs(self) -> None:
        outputs = self.outputs
        for getter, group in self._getters:
            outputs[group.positions] = getter(group.references)

    def _set_port(self, port: FmuPort, value: Any) -> None:
        values = list(value) if isinstance(value, tuple) else [value]
        getattr(self._instance, "set" + port.kind.call)(list(port.references), values)

    def get_state(self) -> Any:
        """fmi2GetFMUstate / fmi3GetFMUState, plus the exchanged values."""
        if not self.description.coSimulation.canGetAndSetFMUstate:
            raise RunError(f"{self.name}: the FMU cannot save its state")
        snapshot = (self._instance.getFMUState() if self.is_fmi3
                    else self._instance.getFMUstate())
        return snapshot, self.inputs.copy(), self.outputs.copy(), dict(self.string_inputs)

    def set_state(self, state: Any) -> None:
        """Restore a snapshot of get_state."""
        snapshot, inputs, outputs, strings = state
        if self.is_fmi3:
            self._instance.setFMUState(snapshot)
        else:
            self._instance.setFMUstate(snapshot)
        self.inputs[:], self.outputs[:] = inputs, outputs
        self.string_inputs.update(strings)

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        state.update(_instance=None, _unzipped=None, description=None, ports=None,
                     _setters=[], _getters=[])
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self.description, self.ports = describe(self.fmu_path)


def seed_parameter(variables: Iterable[Variable]) -> Variable | None:
    """An FMU's scalar integer parameter ``seed``, which takes the instance's seed unless it is
    set (the module docstring says why); None when the FMU has none."""
    var = next((v for v in variables if v.name == SEED), None)
    if (var is None or var.causality != PARAMETER or var.kind is not int or var.size
            or isinstance(var.valid, Choices)):  # an Enumeration is no seed
        return None
    return var


def check_seed(instance: str, variables: tuple[Variable, ...], params: Mapping[str, Any],
               seed: int, where: Location) -> None:
    """Refuse, at ``where``, a scenario seed that the FMU's seed parameter, left unset in
    ``params``, cannot hold: it is what the instance would be built with."""
    var = seed_parameter(variables)
    if var is None or var.name in params:
        return
    try:
        coerce_parameter(var, seed)
    except ValueError as error:
        raise where.error(f"the FMU parameter {instance}.seed takes the scenario's seed: "
                          f"{error}") from None


def _seeded(ports: tuple[FmuPort, ...], params: Mapping[str, Any] | None, seed: int
            ) -> dict[str, Any]:
    """The parameters given, with the seed parameter, when they leave it out, at ``seed``."""
    given = dict(params or {})
    if seed_parameter(p.variable for p in ports) is not None:
        given.setdefault(SEED, seed)
    return given
