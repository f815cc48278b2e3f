"""A pythonfmu3 (FMI 3.0) slave with the FMI 3 types pythonfmu3 0.3 declares: Int32, Int64 and
UInt64, Boolean, String and an Enumeration, as inputs, outputs and parameters, a UInt64 ``seed``
parameter, a Float64 without a unit and one in metres. (pythonfmu3 declares no Float32, Int8,
Int16, UInt8, UInt16 or UInt32.)

Each output echoes what the slave was given: ``count_out = count + offset`` (Int64),
``enabled_out = enabled``, ``label_length`` the length of ``prefix + label``, ``mode_out =
mode``, ``seed_out = seed`` (Int64), ``height = level`` in m.
"""
from enum import Enum

from pythonfmu3 import (Boolean, Enumeration, Fmi3Causality, Fmi3Slave, Fmi3Variability,
                        Float64, Int32, Int64, String, UInt64)
from pythonfmu3.unit import Unit
from pythonfmu3.variable_types import EnumerationType

_PARAMETER = dict(causality=Fmi3Causality.parameter, variability=Fmi3Variability.tunable)
_INPUT = dict(causality=Fmi3Causality.input)
_OUTPUT = dict(causality=Fmi3Causality.output)
# FMI 3: only a float may be continuous, the other types of an input or output are discrete
_DISCRETE_INPUT = dict(causality=Fmi3Causality.input, variability=Fmi3Variability.discrete)
_DISCRETE_OUTPUT = dict(causality=Fmi3Causality.output, variability=Fmi3Variability.discrete)


class Mode(Enum):
    """The items of the slave's enumeration."""

    slow = 1
    fast = 2
    off = 5


class ScalarEnumeration(Enumeration):
    """pythonfmu3 0.3.4's Enumeration lacks the scalar size its own Int64 get and set ask for."""

    dimensions: list = []

    def size(self, variables) -> int:
        """One value: a scalar."""
        return 1


class TypedFmi3(Fmi3Slave):
    """Echoes its integer, Boolean, String, Enumeration and unitless inputs."""

    author = "triflap tests"
    description = "typed echo, FMI 3"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.offset, self.prefix, self.seed = 0, "", 7
        self.count, self.enabled, self.label, self.mode, self.level = 0, False, "", 1, 0.0
        self.count_out, self.enabled_out, self.label_length, self.mode_out = 0, False, 0.0, 1
        self.seed_out, self.height, self.time = 0, 0.0, 0.0
        self.register_units([Unit("m", m=1)])
        self.register_variable(Float64("time", causality=Fmi3Causality.independent,
                                       variability=Fmi3Variability.continuous))
        for variable in (
                Int64("offset", **_PARAMETER), String("prefix", **_PARAMETER),
                UInt64("seed", **_PARAMETER),
                Int32("count", **_DISCRETE_INPUT), Boolean("enabled", **_DISCRETE_INPUT),
                String("label", **_DISCRETE_INPUT), Float64("level", **_INPUT),
                Int64("count_out", **_DISCRETE_OUTPUT),
                Boolean("enabled_out", **_DISCRETE_OUTPUT), Float64("label_length", **_OUTPUT),
                Int64("seed_out", **_DISCRETE_OUTPUT), Float64("height", unit="m", **_OUTPUT)):
            self.register_variable(variable)
        items = EnumerationType("Mode", values=Mode)
        self.register_variable(ScalarEnumeration("mode", **_DISCRETE_INPUT), var_type=items)
        self.register_variable(ScalarEnumeration("mode_out", **_DISCRETE_OUTPUT), var_type=items)

    def exit_initialization_mode(self):
        self._echo()

    def do_step(self, current_time, step_size):
        self._echo()
        return True

    def _echo(self):
        self.count_out = self.count + self.offset
        self.enabled_out = self.enabled
        self.label_length = float(len(self.prefix + self.label))
        self.mode_out = self.mode
        self.seed_out = self.seed
        self.height = self.level
