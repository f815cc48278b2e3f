"""The component contract: declared variables and the FMI 2.0 co-simulation life cycle.

A component is a class whose variables are declared up front as class attributes::

    class Battery(Component):
        capacity = Parameter(1368.0, "C", "charge at full state of charge")
        current = Input(0.0, "A", "total current drawn")
        voltage = Output(4.2, "V", "terminal voltage", depends_on=("current",))

Life cycle (FMI 2.0 co-simulation): ``Battery(name, params, seed)`` instantiates,
``setup(t0)`` prepares the experiment, ``initialize()`` makes the outputs valid at t0,
``do_step(t, h)`` advances from t to t + h with the inputs held (zero-order hold) and leaves the
outputs describing t + h, ``terminate()`` ends the run.

Values live in two flat float arrays, ``inputs`` and ``outputs``, with named indices
(``input_index`` / ``output_index``). The master replaces both by views into its own arrays
and moves data with precomputed index arrays; a component therefore writes its arrays in place
and never rebinds them. Reading ``self.voltage`` inside a component returns the current value
(a view for a vector port); assigning to it writes in place. The one value no float holds, an
imported FMU's String input, lives in the dict ``string_inputs`` by name, which the master
writes and the component reads when it steps.

Direct feedthrough: as in FMI and Drake, an output depends on every input within the same
instant unless it declares fewer in ``depends_on`` (``depends_on=()``: none, for an output
that describes the component's state at the end of the step). The master orders components by
it and detects algebraic loops, so a forgotten declaration gives an ordering constraint or a
loop error, never one-step-stale data. A component whose feedthrough depends on its
parameters, or whose law derives it (a CasADi law's Jacobian sparsity), overrides
``feedthrough()``.

Parameters are checked before a run in two ways. Their declarations (type, size, the valid
range or choices of ``valid``, a file that exists for ``is_path``) are checked by whoever sets
them, the component itself when it is instantiated with them; what the declarations cannot say
(a plan file that cannot be flown, an inertia tensor that is not positive definite) a component
checks in ``check_parameters``, a classmethod of the values alone that raises a ScenarioError
at the place each parameter was written. The runner calls it for every instance when it checks a
scenario; a component calls it in ``setup`` too, with ``parameter_places()``, so it refuses the
same values when it runs without the runner. Two parameters that say one thing two ways (a
plan as a file or inline) declare it with ``alternative_to``: the one given last counts.
"""
from __future__ import annotations

import copy
import math
import zlib
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, ClassVar, Iterator, Mapping

import numpy as np

from components.card.quantity import CardValue, plain, unit_of, valid_of
from components.documents.errors import Location
from components.layout import slices
from components.ranges import Valid

if TYPE_CHECKING:
    from components.law import Law

PARAMETER, INPUT, OUTPUT = "parameter", "input", "output"

Value = float | int | bool | str | tuple


@dataclass(frozen=True)
class Variable:
    """One declared variable: causality, start value, SI unit, description.

    ``size`` is 0 for a scalar and n for a fixed-size vector port, which flattens to the scalar
    FMI variables ``name[1]``..``name[n]``. Inputs and outputs are numbers in the float arrays:
    a native component's are Real, an imported FMU's may be Integer, Boolean or Enumeration
    too, and its String inputs, which are text, are held apart (``in_arrays``, and
    ``Component.string_inputs``). Parameters may also be integers, booleans or strings;
    ``is_path`` marks a string parameter naming a file, which a scenario resolves relative to
    itself; ``physical`` marks a parameter of the physical robot
    (mass, inertia, geometry, lift and vibration laws), which a scenario sets once, under
    ``robot:``, for every component that models it. ``alternative_to`` names parameters that
    give the same thing another way: of those a scenario and the command line give, the one
    given last counts and the others keep their start values. ``valid`` says which values make
    sense (``components.ranges``: FMI's min and max, or the choices of an enumeration), for each
    element of a vector; a value outside is refused wherever it is set.
    """

    causality: str
    start: Value
    unit: str = ""
    description: str = ""
    depends_on: tuple[str, ...] | None = None  # None: every input (FMI's default)
    tunable: bool = False
    is_path: bool = False
    physical: bool = False
    alternative_to: tuple[str, ...] = ()
    valid: Valid | None = None
    name: str = ""

    @property
    def size(self) -> int:
        """0 for a scalar, the length for a vector."""
        return len(self.start) if isinstance(self.start, tuple) else 0

    @property
    def width(self) -> int:
        """Number of scalar slots the variable takes."""
        return self.size or 1

    @property
    def kind(self) -> type:
        """Python type of one element of the value."""
        element = self.start[0] if self.size else self.start
        return type(element)

    @property
    def in_arrays(self) -> bool:
        """True for an input or output whose value lives in the float arrays: every one but a
        String (an imported FMU's text, which no float holds)."""
        return self.causality != PARAMETER and self.kind is not str

    @property
    def valid_text(self) -> str:
        """What the variable accepts, in short: its range or choices, 'file' for a path,
        'true|false' for a boolean; '' when it declares nothing."""
        if self.valid is not None:
            return str(self.valid)
        if self.is_path:
            return "file"
        return "true|false" if self.kind is bool else ""

    def __set_name__(self, owner: type, name: str) -> None:
        object.__setattr__(self, "name", name)

    def __get__(self, component: "Component | None", owner: type) -> Any:
        if component is None:
            return self
        if self.causality == PARAMETER:
            return component._parameters[self.name]
        array, index = component._slot(self)
        return array[index]

    def __set__(self, component: "Component", value: Any) -> None:
        if self.causality == PARAMETER:
            raise AttributeError(f"parameter '{self.name}' is set with set_parameter()")
        array, index = component._slot(self)
        array[index] = value


def _declare(causality: str, start: Any, unit: str, description: str, **options: Any) -> Variable:
    start = plain(start)
    if isinstance(start, (list, tuple, np.ndarray)):
        start = tuple(float(v) for v in start) if causality != PARAMETER else tuple(start)
    elif causality != PARAMETER:
        start = float(start)
    variable = Variable(causality, start, unit, description, **options)
    if variable.valid is not None:
        variable.valid.check(start, unit)  # a declaration that refuses its own start is a slip
    return variable


def Parameter(start: Value | CardValue, unit: str = "", description: str = "", *,
              tunable: bool = False, is_path: bool = False, physical: bool = False,
              alternative_to: tuple[str, ...] = (), valid: Valid | None = None) -> Variable:
    """Declare a parameter, set before initialisation (after it too when ``tunable``).

    A robot-card value (``components.card.quantity``) brings its unit, description and valid
    values: ``mass = Parameter(robot.MASS)``. A vector of card values brings their common unit
    (and range). An explicit description or ``valid`` replaces the card's (to say what the
    value does here); an explicit unit must be the card's. ``physical=True``: a parameter of
    the physical robot, shared by every plant component that declares it (a controller's model
    of it is a parameter of its own, named ``model_...``). ``valid``: the range or choices a
    value must keep (``components.ranges``).
    """
    card_unit = unit_of(start)
    if card_unit is not None and unit and unit != card_unit:
        raise ValueError(f"unit '{unit}' contradicts the card value's '{card_unit}'")
    if isinstance(start, CardValue) and not description:
        description = start.description
    return _declare(PARAMETER, start, unit or card_unit or "", description, tunable=tunable,
                    is_path=is_path, physical=physical, alternative_to=tuple(alternative_to),
                    valid=valid if valid is not None else valid_of(start))


def model_of(physical: str, detail: str = "") -> str:
    """The description of a component's own model of a physical parameter of the robot: its
    value is kept apart from the plant's, which a scenario sets as ``robot.<physical>``."""
    what = f"{physical} ({detail})" if detail else physical
    return f"this component's model of the robot's {what}; the plant's is robot.{physical}"


def Input(start: float | tuple, unit: str = "", description: str = "", *,
          valid: Valid | None = None) -> Variable:
    """Declare a Real input (a vector when ``start`` is a sequence); ``valid``: the range a
    start value or a phase's setting must keep (connected values are the component's to clip)."""
    return _declare(INPUT, start, unit, description, valid=valid)


def Output(start: float | tuple, unit: str = "", description: str = "",
           depends_on: tuple[str, ...] | None = None) -> Variable:
    """Declare a Real output; ``depends_on`` names the inputs it feeds through directly
    (default: every input; ``()`` for an output of the state alone)."""
    return _declare(OUTPUT, start, unit, description,
                    depends_on=None if depends_on is None else tuple(depends_on))


def StateOutput(start: float | tuple, unit: str = "", description: str = "") -> Variable:
    """Declare a Real output of the component's state at the end of the step: no direct
    feedthrough (the inputs act on it only through the step)."""
    return Output(start, unit, description, depends_on=())


class Component:
    """Base class of every stepping component (see the module docstring for the contract)."""

    variables: ClassVar[tuple[Variable, ...]] = ()
    type_name: ClassVar[str] = ""
    _registry: ClassVar[dict[str, type["Component"]]] = {}

    def __init_subclass__(cls, register: bool = True, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        declared: dict[str, Variable] = {}
        for base in reversed(cls.__mro__):
            declared.update({k: v for k, v in vars(base).items() if isinstance(v, Variable)})
        cls.variables = tuple(declared.values())
        cls._layout = layout(cls.variables)
        if register:
            cls.type_name = cls.__name__
            Component._registry[cls.__name__] = cls

    # ----- instantiate -------------------------------------------------------------------
    def __init__(self, name: str = "", params: Mapping[str, Any] | None = None,
                 seed: int = 0) -> None:
        self.name = name or type(self).type_name
        self._parameters = {v.name: v.start for v in self.declared(PARAMETER)}
        for key, value in (params or {}).items():
            try:
                self._parameters[key] = coerce_parameter(self.variable(key), value)
            except ValueError as error:
                raise ValueError(f"parameter '{key}' of {self.name} ({self.type_name}): "
                                 f"{error}") from None
        self.inputs = start_array(self.variables, INPUT)
        self.outputs = start_array(self.variables, OUTPUT)
        self.string_inputs = {v.name: v.start for v in self.declared(INPUT) if not v.in_arrays}
        self.rng = np.random.default_rng(np.random.SeedSequence(
            seed, spawn_key=(zlib.crc32(self.name.encode()),)))
        self.law_watch = [False]  # set by law_changed(); the master binds and clears it

    # ----- parameter checks (override the hook) ---------------------------------------------
    @classmethod
    def check_parameters(cls, parameters: Mapping[str, Value],
                         where: Mapping[str, Location]) -> None:
        """Refuse values the declarations cannot judge: raise ``where[name].error(...)`` for the
        parameter at fault. ``parameters`` holds every parameter (start values included);
        nothing more is checked by default."""

    def parameter_places(self) -> dict[str, Location]:
        """Where each parameter is, for check_parameters outside a scenario: the instance name
        and the parameter name."""
        return {name: Location(self.name, 0, name) for name in self._parameters}

    # ----- life cycle (override the hooks) -------------------------------------------------
    def setup(self, t0: float) -> None:
        """Prepare the experiment starting at t0 (parameters are final here)."""

    def initialize(self) -> None:
        """Make the outputs valid at t0 from the state and the inputs."""

    def do_step(self, t: float, h: float) -> None:
        """Advance from t to t + h with the inputs held; outputs then describe t + h."""

    def terminate(self) -> None:
        """End the run; release what the component holds."""

    def parameter_changed(self, name: str) -> None:
        """Called after a tunable parameter changed during the run."""

    def step_law(self, h: float) -> "Law | None":
        """The compiled law that is ``do_step(t, h)`` from now on (``components.law``), for the
        master to fuse; None (the default) when the step is Python code of its own."""
        return None

    def law_changed(self) -> None:
        """Tell the master that ``step_law(h)`` may answer otherwise now: it asks again before its
        next step (a parameter set, a state restored, a branch of the step turned on or off)."""
        self.law_watch[0] = True

    # ----- variables -----------------------------------------------------------------------
    def variable(self, name: str) -> Variable:
        """The declared variable ``name``; KeyError names the component."""
        return find_variable(self.variables, name, self.type_name)

    def declared(self, causality: str) -> Iterator[Variable]:
        """The declared variables of one causality, in declaration order."""
        return (v for v in self.variables if v.causality == causality)

    def index(self, name: str) -> int | slice:
        """Index of an input or output in its flat array (a slice for a vector)."""
        return self._layout[name]

    def _slot(self, var: Variable) -> tuple[np.ndarray, int | slice]:
        array = self.inputs if var.causality == INPUT else self.outputs
        return array, self._layout[var.name]

    def set_parameter(self, name: str, value: Any) -> None:
        """Change a tunable parameter during the run."""
        var = self.variable(name)
        if not var.tunable:
            raise ValueError(f"parameter '{name}' of {self.type_name} is not tunable")
        self._parameters[name] = coerce_parameter(var, value)
        self.parameter_changed(name)
        self.law_changed()

    @property
    def parameters(self) -> dict[str, Value]:
        """A copy of the current parameter values."""
        return dict(self._parameters)

    @property
    def parameters_view(self) -> Mapping[str, Value]:
        """The current parameter values, read-only and live (no copy)."""
        return MappingProxyType(self._parameters)

    def feedthrough(self) -> dict[str, tuple[str, ...]]:
        """For each output, the inputs it depends on within the same instant (every input
        unless the output declares fewer)."""
        inputs = tuple(v.name for v in self.declared(INPUT))
        return {v.name: inputs if v.depends_on is None else v.depends_on
                for v in self.declared(OUTPUT)}

    # ----- state (fmi2GetFMUstate / fmi2SetFMUstate) ---------------------------------------
    def get_state(self) -> dict[str, Any]:
        """A snapshot of everything the component holds, inputs and outputs included."""
        return copy.deepcopy(self.__dict__)

    def set_state(self, state: Mapping[str, Any]) -> None:
        """Restore a snapshot of get_state; the master's array views and its watch of the law
        stay bound, and the master asks for the law again (its arrays are new)."""
        inputs, outputs, watch = self.inputs, self.outputs, self.law_watch
        self.__dict__.update(copy.deepcopy(dict(state)))
        inputs[:], outputs[:] = self.__dict__["inputs"], self.__dict__["outputs"]
        self.inputs, self.outputs, self.law_watch = inputs, outputs, watch
        self.law_changed()


def find_variable(variables: tuple[Variable, ...], name: str, owner: str) -> Variable:
    """The variable ``name`` among ``variables``; KeyError names ``owner``."""
    for var in variables:
        if var.name == name:
            return var
    raise KeyError(f"{owner} has no variable '{name}'")


def layout(variables: tuple[Variable, ...]) -> dict[str, int | slice]:
    """Index of every input and output in its flat array (a slice for a vector); a String one
    is in none."""
    index: dict[str, int | slice] = {}
    for causality in (INPUT, OUTPUT):
        ports = [v for v in variables if v.causality == causality and v.in_arrays]
        for var, part in zip(ports, slices((v.name, v.width) for v in ports).values()):
            index[var.name] = part if var.size else part.start
    return index


def start_array(variables: tuple[Variable, ...], causality: str) -> np.ndarray:
    """The start values of the inputs or the outputs among ``variables``, as one flat array."""
    values: list[float] = []
    for var in variables:
        if var.causality == causality and var.in_arrays:
            values.extend(var.start if var.size else (var.start,))
    return np.array(values, dtype=float)


def coerce_parameter(var: Variable, value: Any) -> Value:
    """Check a value against its declaration (type, size, valid range or choices) and convert
    it; ValueError says why."""
    if var.size:
        if not isinstance(value, (list, tuple, np.ndarray)) or len(value) != var.size:
            raise ValueError(f"expected a list of {var.size} numbers")
        coerced = tuple(_coerce_scalar(var.kind, v) for v in value)
    else:
        coerced = _coerce_scalar(var.kind, value)
    if var.valid is not None:
        var.valid.check(coerced, var.unit)
    return coerced


def _coerce_scalar(kind: type, value: Any) -> Value:
    if kind is str:
        if not isinstance(value, str):
            raise ValueError("expected a string")
        return value
    if kind is bool:
        if not isinstance(value, bool):
            raise ValueError("expected true or false")
        return value
    if isinstance(value, bool) or not isinstance(value, (int, float, np.number)):
        raise ValueError(f"expected a number, got {value!r}")
    if kind is int:
        if float(value) != int(value):
            raise ValueError(f"expected an integer, got {value!r}")
        return int(value)
    if not math.isfinite(float(value)):
        raise ValueError(f"expected a finite number, got {value!r}")
    return float(value)


def variable_names(var: Variable) -> list[str]:
    """The scalar names of a variable: ``x`` or ``x[1]``..``x[n]`` (FMI structured naming)."""
    if not var.size:
        return [var.name]
    return [f"{var.name}[{i}]" for i in range(1, var.size + 1)]


