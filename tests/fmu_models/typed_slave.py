"""A pythonfmu (FMI 2.0) slave with every FMI 2 type but Enumeration, which pythonfmu 0.7
cannot declare: Integer, Boolean and String inputs, outputs and parameters, an Integer ``seed``
parameter and Reals without a unit (pythonfmu writes none).

Each output echoes what the slave was given, so a test reads back exactly what went in:
``count_out = count + offset``, ``enabled_out = enabled != invert``, ``label_length`` the length
of ``prefix + label``, ``seed_out = seed``, ``level_out = scale * level``.
"""
from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real, String

_PARAMETER = dict(causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable)
_INPUT = dict(causality=Fmi2Causality.input)
_OUTPUT = dict(causality=Fmi2Causality.output)
# FMI 2: only a Real may be continuous, the other types of an input or output are discrete
_DISCRETE_INPUT = dict(causality=Fmi2Causality.input, variability=Fmi2Variability.discrete)
_DISCRETE_OUTPUT = dict(causality=Fmi2Causality.output, variability=Fmi2Variability.discrete)


class TypedSlave(Fmi2Slave):
    """Echoes its Integer, Boolean, String and unitless Real inputs through its outputs."""

    author = "triflap tests"
    description = "typed echo"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.offset, self.invert, self.prefix, self.seed, self.scale = 0, False, "", 7, 1.0
        self.count, self.enabled, self.label, self.level = 0, False, "", 0.0
        self.count_out, self.enabled_out, self.label_length, self.seed_out = 0, False, 0.0, 0
        self.level_out = 0.0
        for variable in (
                Integer("offset", **_PARAMETER), Boolean("invert", **_PARAMETER),
                String("prefix", **_PARAMETER), Integer("seed", **_PARAMETER),
                Real("scale", **_PARAMETER),
                Integer("count", **_DISCRETE_INPUT), Boolean("enabled", **_DISCRETE_INPUT),
                String("label", **_DISCRETE_INPUT), Real("level", **_INPUT),
                Integer("count_out", **_DISCRETE_OUTPUT),
                Boolean("enabled_out", **_DISCRETE_OUTPUT), Real("label_length", **_OUTPUT),
                Integer("seed_out", **_DISCRETE_OUTPUT), Real("level_out", **_OUTPUT)):
            self.register_variable(variable)

    def exit_initialization_mode(self):
        self._echo()

    def do_step(self, current_time, step_size):
        self._echo()
        return True

    def _echo(self):
        self.count_out = self.count + self.offset
        self.enabled_out = self.enabled != self.invert
        self.label_length = float(len(self.prefix + self.label))
        self.seed_out = self.seed
        self.level_out = self.scale * self.level
