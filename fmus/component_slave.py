"""The FMU model of one triflap component type: a pythonfmu ``Fmi2Slave`` around a component.

``triflap export`` bundles this file into every FMU it builds, with the resource file
``component_type.txt`` naming the type. The FMU's variables are the type's scalars in
value-reference order (``components.scalars``): parameters and inputs are held here until the
end of initialisation mode, when the component is built from the parameters set, with the
instance name as its name and the ``seed`` parameter as its seed; then ``setup(t0)``, the
inputs copied in, ``initialize()``. ``fmi2DoStep`` is the component's ``do_step(t, h)``; a
tunable parameter set afterwards reaches it through ``set_parameter``. fmi2GetFMUstate and
fmi2SetFMUstate are the component's ``get_state`` / ``set_state``; a serialised state is that
snapshot pickled (trusted data, as the FMU that made it).

The component comes from the host's triflap package (``components.registry``), imported in
whatever process loads the FMU (fmus/README.md says what the host needs).
"""
from __future__ import annotations

import copy
import pickle
from pathlib import Path
from typing import Any, Callable

from pythonfmu.enums import Fmi2Causality, Fmi2Variability
from pythonfmu.fmi2slave import Fmi2Slave
from pythonfmu.variables import Boolean, Integer, Real, String

from components.base import INPUT, OUTPUT, PARAMETER, Component, Variable, layout, start_array
from components.registry import component_types
from components.scalars import SEED, Scalar, adds_seed, fmi_scalars, fmi_variables

TYPE_FILE = "component_type.txt"  # in the FMU's resources: the component type's name
_PYTHONFMU_TYPES = {"Real": Real, "Integer": Integer, "Boolean": Boolean, "String": String}


class ComponentSlave(Fmi2Slave):
    """One instance of an exported component type."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.type_name = (Path(self.resources) / TYPE_FILE).read_text(encoding="utf-8").strip()
        self.modelName = self.type_name
        self.component_class: type[Component] = component_types()[self.type_name]
        self.component: Component | None = None
        self.start_time = 0.0
        variables = fmi_variables(self.component_class)
        self.parameter_variables = {v.name: v for v in variables if v.causality == PARAMETER}
        self.parameter_values = {v.name: list(v.start) if v.size else [v.start]
                                 for v in self.parameter_variables.values()}
        self.inputs = start_array(variables, INPUT)
        self.outputs = start_array(variables, OUTPUT)
        self.port_index = layout(self.component_class.variables)
        for scalar in fmi_scalars(self.component_class):
            self.register_variable(self._fmi_variable(scalar), nested=False)

    # ----- variables -----------------------------------------------------------------------
    def _fmi_variable(self, scalar: Scalar) -> Any:
        var = scalar.variable
        variability = (Fmi2Variability.continuous if var.causality != PARAMETER else
                       Fmi2Variability.tunable if var.tunable else Fmi2Variability.fixed)
        getter, setter = self._accessors(scalar)
        return _PYTHONFMU_TYPES[scalar.fmi_type](
            scalar.name, causality=Fmi2Causality[var.causality], variability=variability,
            description=var.description, getter=getter, setter=setter)

    def _accessors(self, scalar: Scalar) -> tuple[Callable[[], Any], Callable | None]:
        var = scalar.variable
        if var.causality == PARAMETER:
            values, element = self.parameter_values[var.name], scalar.element or 0
            return (lambda: values[element]), (lambda v: self._set_parameter(var, element, v))
        index = self.port_index[var.name]
        flat = index if scalar.element is None else index.start + scalar.element
        if var.causality == INPUT:
            return (lambda: self.inputs[flat]), (lambda v: self.inputs.__setitem__(flat, v))
        return (lambda: self.outputs[flat]), None

    def _set_parameter(self, var: Variable, element: int, value: Any) -> None:
        if self.component is not None and not var.tunable:
            raise ValueError(f"parameter '{var.name}' of {self.type_name} is not tunable")
        self.parameter_values[var.name][element] = value
        if self.component is not None:
            self.component.set_parameter(var.name, self._parameter(var))

    def _parameter(self, var: Variable) -> Any:
        values = self.parameter_values[var.name]
        return tuple(values) if var.size else values[0]

    # ----- life cycle ----------------------------------------------------------------------
    def setup_experiment(self, start_time: float, stop_time: float | None,
                         tolerance: float | None) -> None:
        """Keep the start time for the component's setup."""
        self.start_time = start_time

    def exit_initialization_mode(self) -> None:
        """Build the component from the parameters set, set it up, hand it the inputs, and
        make its outputs valid at the start time."""
        component = self._instantiate()
        component.setup(self.start_time)
        self._bind(component)
        component.initialize()

    def do_step(self, current_time: float, step_size: float) -> bool:
        """The component's step from current_time to current_time + step_size."""
        self.component.do_step(current_time, step_size)
        return True

    def terminate(self) -> None:
        """End the component's run."""
        if self.component is not None:
            self.component.terminate()

    def _instantiate(self) -> Component:
        params = {name: self._parameter(var) for name, var in self.parameter_variables.items()
                  if var is not SEED}
        seed = self.parameter_values[SEED.name][0] if adds_seed(self.component_class) else 0
        return self.component_class(self.instance_name, params, seed)

    def _bind(self, component: Component) -> None:
        """The component's arrays become the ones the FMU's variables read and write."""
        component.inputs[:] = self.inputs
        self.inputs, self.outputs = component.inputs, component.outputs
        self.component = component

    # ----- state (fmi2GetFMUstate, fmi2SetFMUstate, fmi2SerializeFMUstate) ----------------
    def _get_fmu_state(self) -> dict[str, Any]:
        return {"parameters": copy.deepcopy(self.parameter_values),
                "inputs": self.inputs.copy(), "outputs": self.outputs.copy(),
                "component": None if self.component is None else self.component.get_state()}

    def _set_fmu_state(self, state: dict[str, Any]) -> None:
        for name, values in state["parameters"].items():
            self.parameter_values[name][:] = values  # the accessors hold these lists
        if state["component"] is None:
            self.component = None
        elif self.component is None:
            self._bind(self._instantiate())
        if self.component is not None:
            self.component.set_state(state["component"])
        self.inputs[:], self.outputs[:] = state["inputs"], state["outputs"]

    @staticmethod
    def _fmu_state_to_bytes(state: dict[str, Any]) -> bytes:
        return pickle.dumps(state)

    @staticmethod
    def _fmu_state_from_bytes(state: bytes) -> dict[str, Any]:
        return pickle.loads(state)

