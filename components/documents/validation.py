"""JSON Schema violations worded for people: the first one, at its file, line and key path.

Scenario files and plan files are both checked this way; each names the messages of its own
schema's special forms (``oneOf``, ``not``, key patterns) through ``messages`` and
``pattern_hint``.

``Validator`` is JSON Schema 2020-12 with two changes for documents written by people: an
``integer`` is an integer as written (``2.0`` is not one), and the keyword ``finite: true``
refuses .nan, .inf and -.inf (which ``minimum`` and ``exclusiveMinimum`` let through). It
imports jsonschema when it first checks a document, so that the modules declaring a schema
(and the commands that never read one) import without it; a document found valid before is not
checked again (``components.documents.verdicts``).
"""
from __future__ import annotations

import functools
import math
from typing import TYPE_CHECKING, Any, Callable, Iterator, Mapping

from components.documents import verdicts
from components.documents.yamlfile import LocatedDocument

if TYPE_CHECKING:
    import jsonschema

Explain = Callable[["jsonschema.ValidationError"], str]
NAME_HINT = "a name of letters, digits and _, not starting with a digit"


def _finite(validator: jsonschema.Validator, finite: bool, instance: Any,
            schema: Mapping) -> Iterator[jsonschema.ValidationError]:
    from jsonschema import ValidationError  # imported by the validator calling this keyword
    if finite and isinstance(instance, float) and not math.isfinite(instance):
        yield ValidationError(f"expected a finite number, got {instance!r}")


def _written_integer(checker: Any, instance: Any) -> bool:
    return isinstance(instance, int) and not isinstance(instance, bool)


@functools.cache
def _validator_class() -> type[jsonschema.Validator]:
    import jsonschema  # 0.1 s of import, paid by the first document checked
    return jsonschema.validators.extend(
        jsonschema.Draft202012Validator, {"finite": _finite},
        type_checker=jsonschema.Draft202012Validator.TYPE_CHECKER.redefine("integer",
                                                                           _written_integer))


class Validator:
    """The validator of one schema, built when it first checks a document."""

    def __init__(self, schema: Mapping) -> None:
        self.schema = schema

    @functools.cached_property
    def _built(self) -> jsonschema.Validator:
        return _validator_class()(self.schema)

    def iter_errors(self, instance: Any) -> Iterator[jsonschema.ValidationError]:
        """Every violation of the schema by ``instance``."""
        return self._built.iter_errors(instance)


def first_violation(validator: Validator, document: LocatedDocument,
                    messages: Mapping[str, Explain] | None = None,
                    pattern_hint: Callable[[str], str] = lambda pattern: NAME_HINT) -> None:
    """Raise a ScenarioError for the first violation of ``validator``'s schema, if any."""
    if verdicts.known_valid(validator.schema, document.data):
        return
    errors = sorted(validator.iter_errors(document.data), key=lambda e: list(map(str, e.path)))
    if errors:
        path, message = _describe(errors[0], messages or {}, pattern_hint)
        raise document.at(*path).error(message)
    verdicts.remember_valid(validator.schema, document.data)


def _describe(error: jsonschema.ValidationError, messages: Mapping[str, Explain],
              pattern_hint: Callable[[str], str]) -> tuple[tuple, str]:
    path = tuple(error.absolute_path)
    kind = error.validator
    if kind == "additionalProperties":
        allowed = sorted(error.schema.get("properties", {}))
        extra = sorted(set(error.instance) - set(allowed))
        expected = f"expected one of: {', '.join(allowed)}" if allowed else "no keys expected"
        return path + (extra[0],), f"unknown key '{extra[0]}' ({expected})"
    if kind == "required":
        missing = [k for k in error.validator_value if k not in error.instance]
        return path, f"missing required key: {', '.join(missing)}"
    if kind == "pattern" and _is_key(error):
        return path + (error.instance,), (f"'{error.instance}' is not a valid key here "
                                          f"({pattern_hint(error.validator_value)})")
    if kind == "pattern":
        return path, (f"{error.instance!r} is not of the form expected here "
                      f"({pattern_hint(error.validator_value)})")
    if kind in messages:
        return path, messages[kind](error)
    return path, _EXPECTED.get(kind, lambda e: e.message)(error)


_EXPECTED: dict[str, Explain] = {
    "type": lambda e: f"expected {_types(e.validator_value)}, got {e.instance!r}",
    "exclusiveMinimum": lambda e: f"expected a number > {e.validator_value}, got {e.instance!r}",
    "minimum": lambda e: f"expected a value >= {e.validator_value}, got {e.instance!r}",
    "maximum": lambda e: f"expected a value <= {e.validator_value}, got {e.instance!r}",
    "enum": lambda e: f"expected one of {', '.join(map(str, e.validator_value))}, "
                      f"got {e.instance!r}",
    "minItems": lambda e: f"expected at least {e.validator_value} items",
    "maxItems": lambda e: f"expected at most {e.validator_value} items",
    "minLength": lambda e: "expected a non-empty string",
    "minProperties": lambda e: "expected at least one key",
}


def _is_key(error: jsonschema.ValidationError) -> bool:
    """True when a pattern error is about a key name (propertyNames), not a value."""
    return bool(error.schema_path) and "propertyNames" in error.schema_path


def _types(value: Any) -> str:
    names = {"object": "a mapping", "array": "a list", "string": "a string",
             "number": "a number", "integer": "an integer", "null": "nothing",
             "boolean": "true or false"}
    if isinstance(value, list):
        return " or ".join(names.get(v, v) for v in value)
    return names.get(value, value)
