"""FMU export: a component type as an FMI 2.0 co-simulation FMU, built with pythonfmu.

pythonfmu's ``FmuBuilder`` packs the slave (``fmus/component_slave.py``, which runs the
component inside the FMU), the resource file naming the type, pythonfmu's runtime and its
binaries. Its modelDescription.xml lacks what the component declares beyond names and
causalities, so this module writes the whole file from the declarations and replaces
pythonfmu's in the archive: every scalar (``components.scalars``: vectors as ``x[1]``..``x[n]``,
value references in the slave's registration order) with its description, causality,
variability (``tunable`` where the parameter says so), unit, start value (the robot card's
defaults are the parameters' declared starts) and valid range as ``min``/``max`` (a strict bound
is written as the inclusive limit it borders on; an Integer's as the nearest integer inside),
and the declared feedthrough as each output's dependencies in ModelStructure.

Choices: numeric choices (a mode number) give the smallest and largest choice as ``min`` and
``max``; string choices stay String variables (FMI 2.0 has no enumeration of strings, and an
Enumeration would change the variable's type), which the component checks when it is built at
the end of initialisation (``triflap describe TYPE`` lists them). Outputs are
``initial="calculated"``: the component computes them at initialisation, so FMI gives them no
start value.
"""
from __future__ import annotations

import math
import shutil
import sys
import tempfile
import uuid
import zipfile
from collections import Counter
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator, Mapping
from xml.dom.minidom import parseString
from xml.etree.ElementTree import Element, SubElement, tostring

from components.base import INPUT, OUTPUT, PARAMETER, Component
from components.documents.errors import ScenarioError, did_you_mean
from components.ranges import Choices, Range
from components.registry import component_types
from components.scalars import Scalar, fmi_scalars, fmi_variables

SLAVE = Path(__file__).resolve().parents[1] / "fmus" / "component_slave.py"
TYPE_FILE = "component_type.txt"  # the slave reads it from the FMU's resources
MODEL_DESCRIPTION = "modelDescription.xml"
DEFAULT_FOLDER = Path("fmus")
LOG_CATEGORIES = {  # the categories pythonfmu's runtime logs in
    "logStatusWarning": "Log messages with fmi2Warning status.",
    "logStatusDiscard": "Log messages with fmi2Discard status.",
    "logStatusError": "Log messages with fmi2Error status.",
    "logStatusFatal": "Log messages with fmi2Fatal status.",
    "logAll": "Log all messages.",
}


def export_type(type_name: str, out_dir: Path) -> Path:
    """Build ``out_dir/TYPE_NAME.fmu`` for a registered component type; its path.

    ScenarioError for an unknown type or a name that cannot be an FMU's model identifier."""
    component = _component_type(type_name)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="triflap_export_") as build:
        type_file = Path(build) / TYPE_FILE
        type_file.write_text(type_name, encoding="utf-8")
        with _builder_imports():
            from pythonfmu.builder import FmuBuilder
            built = FmuBuilder.build_FMU(SLAVE, dest=Path(build) / "built",
                                         project_files=[type_file])
        packed = Path(build) / f"{type_name}.fmu"
        _replace_model_description(Path(built), packed, model_description(component))
        target = out_dir / packed.name
        shutil.move(packed, target)
    return target


def export_all(out_dir: Path) -> list[Path]:
    """Build the FMU of every registered component type into ``out_dir``; their paths."""
    return [export_type(name, out_dir) for name in component_types()]


def catalogue(types: Mapping[str, type[Component]]) -> str:
    """The Markdown table of the FMUs of ``types`` (fmus/README.md holds the shipped types'):
    file, what it is, how many variables of each causality."""
    lines = ["| FMU | what it is | variables |", "|---|---|---|"]
    for name, component in types.items():
        counts = Counter(v.causality for v in fmi_variables(component))
        scalars = len(fmi_scalars(component))
        variables = ", ".join(_count(counts[causality], causality)
                              for causality in (PARAMETER, INPUT, OUTPUT))
        lines.append(f"| `{name}.fmu` | {summary(component)} | {variables} ({scalars} scalars) |")
    return "\n".join(lines) + "\n"


def _count(number: int, noun: str) -> str:
    return f"{number} {noun}{'' if number == 1 else 's'}"


def _component_type(type_name: str) -> type[Component]:
    types = component_types()
    if type_name not in types:
        raise ScenarioError(f"unknown component type '{type_name}'"
                            f"{did_you_mean(type_name, types)}; 'triflap list' shows them")
    if not type_name.isidentifier():
        raise ScenarioError(f"component type '{type_name}' cannot name an FMU: its model "
                            "identifier must be a valid identifier")
    if not SLAVE.is_file():
        raise ScenarioError(f"{SLAVE}: the FMU slave is missing; export runs from a source "
                            "checkout of triflap (fmus/README.md)")
    return types[type_name]


@contextmanager
def _builder_imports() -> Iterator[None]:
    """pythonfmu's builder imports the slave from its folder and leaves that folder on
    sys.path: both are put back, so an FMU loaded later imports its own bundled copy."""
    path, module = list(sys.path), sys.modules.get(SLAVE.stem)
    try:
        yield
    finally:
        sys.path[:] = path
        sys.modules.pop(SLAVE.stem, None)
        if module is not None:
            sys.modules[SLAVE.stem] = module


def _replace_model_description(built: Path, target: Path, description: bytes) -> None:
    """Copy the archive ``built`` to ``target`` with ``description`` as its modelDescription."""
    with zipfile.ZipFile(built) as source, \
            zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as packed:
        for item in source.infolist():
            if item.filename != MODEL_DESCRIPTION:
                packed.writestr(item.filename, source.read(item))
        packed.writestr(MODEL_DESCRIPTION, description)


# ----- modelDescription.xml ------------------------------------------------------------------
def model_description(component: type[Component]) -> bytes:
    """The complete FMI 2.0 modelDescription.xml of a component type's FMU."""
    from pythonfmu import __version__ as pythonfmu_version
    scalars = fmi_scalars(component)
    feedthrough = _feedthrough(component)
    name = component.type_name
    root = Element("fmiModelDescription", {
        "fmiVersion": "2.0", "modelName": name, "guid": _guid(component, feedthrough),
        "description": summary(component),
        "generationTool": f"triflap export (pythonfmu {pythonfmu_version})",
        "variableNamingConvention": "structured", "numberOfEventIndicators": "0"})
    SubElement(root, "CoSimulation", {
        "modelIdentifier": name, "needsExecutionTool": "true",
        "canHandleVariableCommunicationStepSize": "true", "canGetAndSetFMUstate": "true",
        "canSerializeFMUstate": "true", "canNotUseMemoryManagementFunctions": "true"})
    units = sorted({s.variable.unit for s in scalars if s.fmi_type == "Real" and s.variable.unit})
    if units:
        definitions = SubElement(root, "UnitDefinitions")
        for unit in units:
            SubElement(definitions, "Unit", {"name": unit})
    categories = SubElement(root, "LogCategories")
    for category, text in LOG_CATEGORIES.items():
        SubElement(categories, "Category", {"name": category, "description": text})
    variables = SubElement(root, "ModelVariables")
    for reference, scalar in enumerate(scalars):
        variables.append(_scalar_variable(scalar, reference))
    _model_structure(SubElement(root, "ModelStructure"), scalars, feedthrough)
    return parseString(tostring(root, "UTF-8")).toprettyxml(indent="  ", encoding="UTF-8")


def _guid(component: type[Component], feedthrough: dict[str, tuple[str, ...]]) -> str:
    """A name-based UUID of the type and its declarations: the same declarations, the same
    guid."""
    declared = repr((component.type_name, fmi_variables(component), feedthrough))
    return "{" + str(uuid.uuid5(uuid.NAMESPACE_URL, "triflap:" + declared)) + "}"


def summary(component: type[Component]) -> str:
    """The first paragraph of the type's docstring, on one line: the FMU's description."""
    text = (component.__doc__ or component.type_name).strip().split("\n\n")[0]
    return " ".join(text.split())


def _scalar_variable(scalar: Scalar, reference: int) -> Element:
    var = scalar.variable
    attributes = {"name": scalar.name, "valueReference": str(reference)}
    if var.description:
        attributes["description"] = var.description
    attributes["causality"] = var.causality
    if var.causality == PARAMETER:
        attributes.update(variability="tunable" if var.tunable else "fixed", initial="exact")
    else:
        attributes["variability"] = "continuous"
        if var.causality == OUTPUT:
            attributes["initial"] = "calculated"
    element = Element("ScalarVariable", attributes)
    SubElement(element, scalar.fmi_type, _type_attributes(scalar))
    return element


def _type_attributes(scalar: Scalar) -> dict[str, str]:
    """unit, min, max and start of the Real, Integer, Boolean or String element."""
    var, attributes = scalar.variable, {}
    if scalar.fmi_type == "Real" and var.unit:
        attributes["unit"] = var.unit
    if scalar.fmi_type in ("Real", "Integer"):
        low, high = _bounds(scalar)
        if low is not None:
            attributes["min"] = _number(low, scalar.fmi_type)
        if high is not None:
            attributes["max"] = _number(high, scalar.fmi_type)
    if var.causality != OUTPUT:
        attributes["start"] = _start(scalar)
    return attributes


def _bounds(scalar: Scalar) -> tuple[float | None, float | None]:
    """FMI's inclusive min and max of a number's declared range or choices (None: no bound)."""
    valid = scalar.variable.valid
    if isinstance(valid, Choices):
        return min(valid.values), max(valid.values)
    if not isinstance(valid, Range):
        return None, None
    low, high = valid.minimum, valid.maximum
    if scalar.fmi_type == "Integer":  # the nearest integers the range holds
        if low is not None:
            low = math.floor(low) + 1 if valid.low_strict else math.ceil(low)
        if high is not None:
            high = math.ceil(high) - 1 if valid.high_strict else math.floor(high)
    return low, high


def _number(value: float, fmi_type: str) -> str:
    return str(int(value)) if fmi_type == "Integer" else repr(float(value))


def _start(scalar: Scalar) -> str:
    value = scalar.start
    if scalar.fmi_type == "Boolean":
        return "true" if value else "false"
    return value if scalar.fmi_type == "String" else _number(value, scalar.fmi_type)


def _feedthrough(component: type[Component]) -> dict[str, tuple[str, ...]]:
    """Each output's direct-feedthrough inputs, as an instance at the declared starts says."""
    try:
        return component(component.type_name, {}, 0).feedthrough()
    except (ValueError, TypeError) as error:
        raise ScenarioError(f"{component.type_name}: cannot be built at its declared starts to "
                            f"read its feedthrough: {error}") from None


def _model_structure(structure: Element, scalars: tuple[Scalar, ...],
                     feedthrough: dict[str, tuple[str, ...]]) -> None:
    """Outputs with their dependencies (the declared feedthrough; 1-based scalar indices) and
    InitialUnknowns (every output, depending on everything known at initialisation)."""
    indices: dict[str, list[str]] = {}
    for index, scalar in enumerate(scalars, start=1):
        indices.setdefault(scalar.variable.name, []).append(str(index))
    outputs = [(index, scalar) for index, scalar in enumerate(scalars, start=1)
               if scalar.variable.causality == OUTPUT]
    if not outputs:
        return
    listed = SubElement(structure, "Outputs")
    for index, scalar in outputs:
        inputs = feedthrough[scalar.variable.name]
        SubElement(listed, "Unknown", {"index": str(index), "dependencies": " ".join(
            i for name in inputs for i in indices[name])})
    initial = SubElement(structure, "InitialUnknowns")
    for index, _ in outputs:
        SubElement(initial, "Unknown", {"index": str(index)})

