"""What a native FMU declares: its modelDescription.xml and the C tables of its variables.

Both come from one component class, so the native FMU carries the variables the Python
component declares: FMI structured names (``x[1]``..``x[n]``) for vectors, causality, units,
start values (the robot card's), descriptions, ``min``/``max`` from each variable's ``valid``
range, and the output dependencies. Real variables take the value references 0.. in the order
parameters, inputs, outputs (so the C model reads its inputs and writes its outputs as the flat
arrays of the component's ports); Booleans follow. The model's functions take numbers only: a
component with Integer or String variables is refused (a string cannot enter a generated
function; the models built natively have none).

Outputs are ``initial="calculated"`` without a start value: the FMU computes them when
initialisation ends (the Python component's output starts are placeholders until then).
"""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from typing import Iterator

from components.base import INPUT, OUTPUT, PARAMETER, Component, Variable, variable_names
from components.layout import Layout
from components.ranges import Range

_ORDER = {PARAMETER: 0, INPUT: 1, OUTPUT: 2}


@dataclass(frozen=True)
class Scalar:
    """One scalar FMI variable of a component variable: its name, value reference and value."""

    variable: Variable
    name: str
    reference: int
    start: float | bool

    @property
    def is_real(self) -> bool:
        """True for a Real, False for a Boolean."""
        return self.variable.kind is not bool


def scalars(component: type[Component]) -> list[Scalar]:
    """The scalar variables in declaration order, with their value references."""
    for var in component.variables:
        if var.kind not in (float, bool):
            raise ValueError(f"{component.type_name}.{var.name}: a native FMU takes Real and "
                             f"Boolean variables only, not {var.kind.__name__}")
    reals = sorted((v for v in component.variables if v.kind is float),
                   key=lambda v: _ORDER[v.causality])
    booleans = [v for v in component.variables if v.kind is bool]
    references, count = {}, 0
    for var in reals + booleans:
        references[var.name], count = count, count + var.width
    return [Scalar(var, name, references[var.name] + i, start)
            for var in component.variables
            for i, (name, start) in enumerate(zip(variable_names(var), _starts(var)))]


def real_parameters(component: type[Component]) -> Layout:
    """(name, width) of the Real parameters in value-reference order: the layout of the C
    model's parameter vector."""
    return tuple((v.name, v.width) for v in component.variables
                 if v.causality == PARAMETER and v.kind is float)


def _starts(var: Variable) -> tuple:
    return var.start if var.size else (var.start,)


# ----- modelDescription.xml ------------------------------------------------------------------
def model_description(component: type[Component], identifier: str, guid: str,
                      step: float) -> str:
    """The modelDescription.xml text of a native co-simulation FMU of ``component``."""
    root = ET.Element("fmiModelDescription", {
        "fmiVersion": "2.0", "modelName": identifier, "guid": guid,
        "description": _summary(component), "generationTool": "triflap",
        "variableNamingConvention": "structured", "numberOfEventIndicators": "0"})
    ET.SubElement(root, "CoSimulation", {
        "modelIdentifier": identifier, "canHandleVariableCommunicationStepSize": "true",
        "canGetAndSetFMUstate": "true", "canSerializeFMUstate": "true"})
    units = ET.SubElement(root, "UnitDefinitions")
    for unit in sorted({v.unit for v in component.variables if v.unit}):
        ET.SubElement(units, "Unit", {"name": unit})
    ET.SubElement(ET.SubElement(root, "LogCategories"), "Category", {"name": "logStatusError"})
    ET.SubElement(root, "DefaultExperiment", {"startTime": "0.0", "stepSize": repr(step)})
    variables = ET.SubElement(root, "ModelVariables")
    found = scalars(component)
    for scalar in found:
        variables.append(_scalar_variable(scalar))
    root.append(_structure(found))
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, "unicode") + "\n"


def _summary(component: type[Component]) -> str:
    return (component.__doc__ or component.type_name).strip().splitlines()[0]


def _scalar_variable(scalar: Scalar) -> ET.Element:
    var = scalar.variable
    element = ET.Element("ScalarVariable", {"name": scalar.name,
                                            "valueReference": str(scalar.reference),
                                            "description": var.description,
                                            "causality": var.causality})
    if var.causality == PARAMETER:
        element.attrib.update(variability="fixed", initial="exact")
    else:
        element.set("variability", "continuous")
    if var.causality == OUTPUT:
        element.set("initial", "calculated")
    if not scalar.is_real:
        ET.SubElement(element, "Boolean", {"start": "true" if scalar.start else "false"})
        return element
    real = ET.SubElement(element, "Real", {"unit": var.unit} if var.unit else {})
    low, high = bounds(var)
    if math.isfinite(low):
        real.set("min", repr(low))
    if math.isfinite(high):
        real.set("max", repr(high))
    if var.causality != OUTPUT:
        real.set("start", repr(float(scalar.start)))
    return element


def bounds(var: Variable) -> tuple[float, float]:
    """The inclusive bounds FMI's min and max give (infinite: none)."""
    valid = var.valid
    return (valid.low, valid.high) if isinstance(valid, Range) else (-math.inf, math.inf)


def _structure(found: list[Scalar]) -> ET.Element:
    """Outputs with their dependencies (none: state outputs), and the initial unknowns."""
    structure = ET.Element("ModelStructure")
    outputs = ET.SubElement(structure, "Outputs")
    initial = ET.SubElement(structure, "InitialUnknowns")
    for position, scalar in enumerate(found, start=1):
        if scalar.variable.causality != OUTPUT:
            continue
        depends = scalar.variable.depends_on
        attributes = {"index": str(position)}
        if depends is not None:  # None: every input (FMI's default, no attribute)
            attributes["dependencies"] = " ".join(
                str(place) for place, known in enumerate(found, start=1)
                if known.variable.name in depends)
        ET.SubElement(outputs, "Unknown", attributes)
        ET.SubElement(initial, "Unknown", {"index": str(position)})
    return structure


# ----- variables.h ---------------------------------------------------------------------------
def variables_header(component: type[Component], identifier: str, guid: str, build_key: int,
                     memory: Layout, work: dict[str, int]) -> str:
    """The C header (``variables.h``, fmus/native/native_model.h) of a native FMU: counts, starts,
    valid ranges and names of the variables, an index per variable and memory part, and the
    sizes of the generated functions' work arrays (``work``: WORK_ARGUMENTS and the others)."""
    found = scalars(component)
    reals = sorted((s for s in found if s.is_real), key=lambda s: s.reference)
    booleans = sorted((s for s in found if not s.is_real), key=lambda s: s.reference)
    lines = ["/* Generated from the declarations of the component; do not edit. */",
             "#ifndef VARIABLES_H", "#define VARIABLES_H", "#include <math.h>",
             f'#define MODEL_IDENTIFIER "{identifier}"', f'#define MODEL_GUID "{guid}"',
             f"#define BUILD_KEY {build_key}ULL",
             *_counts(reals, booleans, memory), *_indices(found, memory),
             *(f"#define {name} {count}" for name, count in work.items())]
    lines += _table("double", "REAL_START", [repr(float(s.start)) for s in reals])
    lows, highs = zip(*(bounds(s.variable) for s in reals))
    lines += _table("double", "REAL_LOW", [_c_number(v) for v in lows])
    lines += _table("double", "REAL_HIGH", [_c_number(v) for v in highs])
    lines += _table("int", "REAL_LOW_STRICT", [str(int(_strict(s.variable, "low"))) for s in reals])
    lines += _table("int", "REAL_HIGH_STRICT",
                    [str(int(_strict(s.variable, "high"))) for s in reals])
    lines += _table("char *const", "REAL_NAMES", [f'"{s.name}"' for s in reals])
    lines += _table("int", "BOOLEAN_START", [str(int(s.start)) for s in booleans] + ["0"])
    return "\n".join([*lines, "#endif", ""])


def _counts(reals: list[Scalar], booleans: list[Scalar], memory: Layout) -> Iterator[str]:
    by = {c: [s for s in reals if s.variable.causality == c] for c in _ORDER}
    yield f"#define REAL_COUNT {len(reals)}"
    yield f"#define BOOLEAN_COUNT {len(booleans)}"
    yield f"#define PARAMETER_REAL_COUNT {len(by[PARAMETER])}"
    yield f"#define INPUT_START {len(by[PARAMETER])}"
    yield f"#define INPUT_COUNT {len(by[INPUT])}"
    yield f"#define OUTPUT_START {len(by[PARAMETER]) + len(by[INPUT])}"
    yield f"#define OUTPUT_COUNT {len(by[OUTPUT])}"
    yield f"#define MEMORY_COUNT {sum(n for _, n in memory)}"


def _indices(found: list[Scalar], memory: Layout) -> Iterator[str]:
    real_count = sum(s.is_real for s in found)
    for scalar in found:
        if scalar.name in (scalar.variable.name, f"{scalar.variable.name}[1]"):
            kind, index = (("REAL", scalar.reference) if scalar.is_real
                           else ("BOOLEAN", scalar.reference - real_count))
            yield f"#define {kind}_{scalar.variable.name} {index}"
    start = 0
    for name, count in memory:
        yield f"#define MEMORY_{name} {start}"
        yield f"#define MEMORY_{name}_SIZE {count}"
        start += count


def _strict(var: Variable, side: str) -> bool:
    return isinstance(var.valid, Range) and getattr(var.valid, f"{side}_strict")


def _c_number(value: float) -> str:
    return repr(value) if math.isfinite(value) else ("INFINITY" if value > 0 else "-INFINITY")


def _table(kind: str, name: str, values: list[str]) -> list[str]:
    rows = [", ".join(values[i:i + 6]) for i in range(0, len(values), 6)]
    return [f"static const {kind} {name}[] = {{", *(f"    {row}," for row in rows), "};"]
