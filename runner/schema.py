"""The scenario file schema (JSON Schema, checked with ``jsonschema``) and its error messages.

Each file of an ``extends`` chain is checked on its own, so every message points at the file and
line where the bad value stands. What the schema cannot know (component types, variable names,
units, wiring) is checked afterwards in ``runner.scenario``.

A number is finite where a finite one is expected (step, stop, a phase's duration and timeout,
record.every, a metric's average, loop_tolerance: .nan and .inf are refused), an integer is
written as one (``every: 2.0`` and ``seed: 2.0`` are refused at their key), and
``loop_iterations`` is at most ``MAX_LOOP_ITERATIONS``. The document itself was read within the
bounds of ``components.documents.bounds``.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any

from components.documents.validation import NAME_HINT, Validator, first_violation
from components.documents.yamlfile import LocatedDocument

if TYPE_CHECKING:
    import jsonschema

IDENTIFIER = r"^[A-Za-z_][A-Za-z0-9_]*$"
SIGNAL = r"^[A-Za-z_][A-Za-z0-9_]*\.[A-Za-z_][A-Za-z0-9_]*(\[[1-9][0-9]*\])?$"
# a scenario's name is the default output folder out/NAME: one plain folder name, so a scenario
# file writes nowhere else (no separator, no '.' or '..', no leading '-', no control character;
# \Z, as "$" would let a final newline through)
SCENARIO_NAME = r"^[A-Za-z0-9_][A-Za-z0-9_.-]*\Z"
SCENARIO_NAME_MAX = 100
MAX_LOOP_ITERATIONS = 10_000  # a loop that has not converged by then is not converging
METRIC_KINDS = ("rmse", "max_abs", "mean", "final", "change", "min", "max", "time_until")

_number = {"type": "number"}
# what a metric is read against, in its report unit (runner.specs.MetricReference)
METRIC_REFERENCE = {"at_least": _number, "at_most": _number, "prototype": _number,
                    "note": {"type": "string"}}
_positive = {"type": "number", "exclusiveMinimum": 0, "finite": True}
_expression = {"type": ["string", "number"]}
_signal = {"type": "string", "pattern": SIGNAL}
_assignments = {"type": "object", "propertyNames": {"pattern": SIGNAL}}

_component = {
    "type": ["object", "null"],
    "additionalProperties": False,
    "properties": {
        "type": {"type": "string", "pattern": IDENTIFIER},
        "fmu": {"type": "string", "minLength": 1},
        "params": {"type": "object", "propertyNames": {"pattern": IDENTIFIER}},
        "inputs": {"type": "object", "propertyNames": {"pattern": IDENTIFIER}},
        "every": {"type": "integer", "minimum": 1},
        "feedthrough": {"type": "object",
                        "additionalProperties": {"type": "array", "items": {"type": "string"}}},
    },
    "not": {"type": "object", "required": ["type", "fmu"]},
}

_phase = {
    "type": "object",
    "additionalProperties": False,
    "required": ["name"],
    "properties": {
        "name": {"type": "string", "pattern": IDENTIFIER},
        "set": _assignments,
        "duration": _positive,
        "until": _expression,
        "timeout": _positive,
    },
    "oneOf": [{"required": ["duration"], "not": {"anyOf": [{"required": ["until"]},
                                                           {"required": ["timeout"]}]}},
              {"required": ["until", "timeout"], "not": {"required": ["duration"]}}],
}

_metric = {
    "type": "object",
    "additionalProperties": False,
    "properties": {**{kind: _expression for kind in METRIC_KINDS},
                   "unit": {"type": "string"},
                   "phase": {"type": "string", "pattern": IDENTIFIER},
                   "when": _expression,
                   "average": _positive,
                   **METRIC_REFERENCE},
    "minProperties": 1,
    "oneOf": [{"required": [kind]} for kind in METRIC_KINDS],
}

SCENARIO_SCHEMA: dict[str, Any] = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "type": "object",
    "additionalProperties": False,
    "required": ["name"],
    "properties": {
        "name": {"type": "string", "minLength": 1, "maxLength": SCENARIO_NAME_MAX,
                 "pattern": SCENARIO_NAME},
        "description": {"type": "string"},
        "extends": {"type": "string", "minLength": 1},
        "step": _positive,
        "stop": {"type": ["number", "null"], "exclusiveMinimum": 0, "finite": True},
        "seed": {"type": "integer", "minimum": 0},
        "algorithm": {"enum": ["gauss-seidel", "jacobi"]},
        "loops": {"enum": ["error", "iterate"]},
        "fuse": {"type": "boolean"},
        "loop_tolerance": _positive,
        "loop_iterations": {"type": "integer", "minimum": 1, "maximum": MAX_LOOP_ITERATIONS},
        "robot": {"type": "object", "propertyNames": {"pattern": IDENTIFIER}},
        "components": {"type": "object", "propertyNames": {"pattern": IDENTIFIER},
                       "additionalProperties": _component},
        "connections": {"type": "array",
                        "items": {"type": "array", "items": _signal,
                                  "minItems": 2, "maxItems": 2}},
        "disconnect": {"type": "array", "items": _signal},
        "phases": {"type": "array", "items": _phase},
        "record": {"type": "object", "additionalProperties": False,
                   "properties": {"signals": {"type": "array",
                                              "items": {"type": "string", "minLength": 1}},
                                  "every": _positive}},
        "metrics": {"type": "object", "propertyNames": {"pattern": IDENTIFIER},
                    "additionalProperties": _metric},
    },
}

_VALIDATOR = Validator(SCENARIO_SCHEMA)


def check(document: LocatedDocument) -> None:
    """Raise a ScenarioError for the first schema violation of one scenario file."""
    if not isinstance(document.data, dict):
        raise document.at().error("expected a mapping of scenario keys (name, components, ...)")
    first_violation(_VALIDATOR, document, _MESSAGES, pattern_hint)


def _forbidden_combination(error: jsonschema.ValidationError) -> str:
    instance = error.instance
    if isinstance(instance, dict) and "type" in instance and "fmu" in instance:
        return "give either 'type' or 'fmu', not both"
    return "this combination of keys is not allowed"


def _one_of_message(error: jsonschema.ValidationError) -> str:
    instance = error.instance
    if isinstance(instance, dict) and "name" in instance:
        return ("a phase ends either after 'duration' or when 'until' holds, with a "
                "'timeout'; give exactly one of the two")
    if isinstance(instance, dict):
        return f"a metric names exactly one kind: {', '.join(METRIC_KINDS)}"
    return "value does not match any allowed form"


def pattern_hint(pattern: str) -> str:
    """What a key or value of the given pattern is expected to be, in words."""
    if pattern == SIGNAL:
        return "instance.variable or instance.variable[k]"
    if pattern == SCENARIO_NAME:
        return ("a plain name of letters, digits, _, . and -, starting with a letter, digit or _: "
                "it names the default output folder out/NAME")
    return NAME_HINT


def _too_long(error: jsonschema.ValidationError) -> str:
    return f"expected at most {error.validator_value} characters, got {len(error.instance)}"


_MESSAGES = {"not": _forbidden_combination, "oneOf": _one_of_message, "maxLength": _too_long}
