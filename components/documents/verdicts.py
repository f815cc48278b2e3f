"""Documents found valid, remembered on disk, so that a document checked once against a schema
is not checked again by the next process (nor jsonschema, a tenth of a second, imported for it).

A verdict is an empty file ``valid-<key>`` in the cache folder (``components.cache``). The key
hashes everything validity depends on: the schema and the document's data (their reprs, which
tell 1, 1.0, "1" and true apart and write every float exactly), the source of the validator
(``components.documents.validation``) and the versions of jsonschema and referencing. Only
valid documents are remembered: an invalid one is checked every time, for its message.
"""
from __future__ import annotations

import functools
import hashlib
from pathlib import Path
from typing import Any, Mapping

from components.cache import cache_path, library_version, write_atomically

VALIDATOR_SOURCE = Path(__file__).with_name("validation.py")
LIBRARIES = ("jsonschema", "referencing")


def known_valid(schema: Mapping, data: Any) -> bool:
    """True when a process has found ``data`` valid against ``schema`` before."""
    return _path(schema, data).exists()


def remember_valid(schema: Mapping, data: Any) -> None:
    """Note that ``data`` is valid against ``schema``."""
    path = _path(schema, data)
    write_atomically(path, lambda temporary: None)


def _path(schema: Mapping, data: Any) -> Path:
    return cache_path("valid", [repr(schema), repr(data), _validator()])


@functools.cache
def _validator() -> str:
    source = hashlib.sha256(VALIDATOR_SOURCE.read_bytes()).hexdigest()
    return " ".join([source, *(f"{name} {library_version(name)}" for name in LIBRARIES)])
