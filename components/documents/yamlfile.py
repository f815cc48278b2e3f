"""YAML documents that remember the line of every key, so errors can point at it.

Every document is read within the bounds of ``components.documents.bounds`` (size, nesting,
values with aliases expanded, keys that are names, integers that fit a float); a document
beyond one is refused with the file, line and key path where it went beyond.
"""
from __future__ import annotations

import functools
import re
from pathlib import Path
from typing import Any

import yaml

from components.documents import bounds
from components.documents.errors import Location

KeyPath = tuple[str | int, ...]


_SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # libyaml's C parser, if built


class _Loader(bounds.BoundedComposer, _SAFE_LOADER):
    """SafeLoader within the document bounds that also reads 1e-4 and 5E3 as numbers (YAML
    1.2 floats), not strings. The events come from libyaml's C parser when PyYAML has it (five
    times faster than the Python one), the nodes from the bounded composer either way."""

    def __init__(self, stream: str) -> None:
        _SAFE_LOADER.__init__(self, stream)
        bounds.BoundedComposer.__init__(self)


_FLOAT = re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
    |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
    |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
    |[-+]?\.(?:inf|Inf|INF)
    |\.(?:nan|NaN|NAN))$""", re.X)
_Loader.yaml_implicit_resolvers = {
    first: [(tag, regexp) for tag, regexp in resolvers if tag != "tag:yaml.org,2002:float"]
    for first, resolvers in _SAFE_LOADER.yaml_implicit_resolvers.items()}
_Loader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT, list("-+0123456789."))


class LocatedDocument:
    """A parsed YAML document plus the line of each key path in it.

    A document written inside a value of another (a plan given inline as a parameter's text)
    is ``within`` that value's location: its key paths continue that location's key, at its line.
    """

    def __init__(self, file: str, data: Any, lines: dict[KeyPath, int],
                 within: Location | None = None) -> None:
        self.file = file
        self.data = data
        self.lines = lines
        self.within = within

    def at(self, *path: str | int) -> Location:
        """The location of a key path (the nearest enclosing key that has a line)."""
        if self.within is not None:
            return functools.reduce(Location.child, path, self.within)
        line = 0
        for depth in range(len(path), -1, -1):
            if path[:depth] in self.lines:
                line = self.lines[path[:depth]]
                break
        return Location(self.file, line, _dotted(path))


def _dotted(path: KeyPath) -> str:
    text = ""
    for key in path:
        text += f"[{key}]" if isinstance(key, int) else (f".{key}" if text else str(key))
    return text


def load(path: Path, shown_as: str | None = None) -> LocatedDocument:
    """Read a YAML file; a missing file, a syntax error, a duplicate key or a document beyond
    the bounds is a ScenarioError."""
    file = shown_as or str(path)
    text = _read_text(path, file)
    try:
        node, data = _compose(text)
    except bounds.DocumentRefused as error:
        raise Location(file, error.line, _dotted(error.path)).error(error.message) from None
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        line = mark.line + 1 if mark else 0
        raise Location(file, line, "").error(
            f"YAML syntax error: {error.problem or error.context}{_hint(text, line)}") from None
    except yaml.YAMLError as error:
        raise Location(file, 0, "").error(f"YAML error: {str(error).splitlines()[0]}") from None
    lines: dict[KeyPath, int] = {}
    if node is not None:
        _map_lines(node, (), lines, file)
    return LocatedDocument(file, data, lines)


def _read_text(path: Path, file: str) -> str:
    """The text of a file of at most ``bounds.MAX_DOCUMENT_BYTES`` (no more is read)."""
    where = Location(file, 0, "")
    try:
        with path.open("rb") as stream:
            raw = stream.read(bounds.MAX_DOCUMENT_BYTES + 1)
        bounds.check_size(len(raw))
        return raw.decode("utf-8")
    except FileNotFoundError:
        raise where.error("file not found") from None
    except bounds.DocumentRefused as error:
        raise where.error(error.message) from None
    except (OSError, UnicodeDecodeError) as error:
        raise where.error(f"cannot read the file ({error})") from None


def _hint(text: str, line: int) -> str:
    """A hint for the usual slip: an element signal like x[1] unquoted inside a [...] list."""
    lines = text.splitlines()
    nearby = lines[max(0, line - 2):line]
    if any(re.search(r"\[[^\]\"']*\w\[\d+\]", row) for row in nearby):
        return ' (inside [...] lists, quote element signals: "inst.var[1]")'
    return ""


def _compose(text: str) -> tuple[yaml.Node | None, Any]:
    loader = _Loader(text)
    try:
        node = loader.get_single_node()
        return node, (loader.construct_document(node) if node is not None else None)
    finally:
        loader.dispose()


def read_value(text: str, where: Location) -> Any:
    """A YAML value written as text at ``where`` (a ``--set`` value, a parameter's inline
    document), read like scenario files; a ScenarioError at ``where`` (and the key path inside
    the text) when it cannot be read or goes beyond the bounds."""
    try:
        bounds.check_size(len(text.encode("utf-8", "surrogatepass")))
        return yaml.load(text, Loader=_Loader)
    except bounds.DocumentRefused as error:
        inside = LocatedDocument(where.file, None, {}, within=where).at(*error.path)
        raise inside.error(error.message) from None
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        line = f" at line {mark.line + 1} of the text" if mark else ""
        raise where.error(f"YAML syntax error{line}: "
                          f"{getattr(error, 'problem', None) or error}") from None


def _map_lines(node: yaml.Node, path: KeyPath, lines: dict[KeyPath, int], file: str) -> None:
    lines[path] = node.start_mark.line + 1
    if isinstance(node, yaml.MappingNode):
        seen: set[str] = set()
        for key_node, value_node in node.value:
            key = key_node.value
            if key in seen:
                raise Location(file, key_node.start_mark.line + 1, _dotted(path + (key,))).error(
                    "duplicate key")
            seen.add(key)
            _map_lines(value_node, path + (key,), lines, file)
            lines[path + (key,)] = key_node.start_mark.line + 1
    elif isinstance(node, yaml.SequenceNode):
        for index, item in enumerate(node.value):
            _map_lines(item, path + (index,), lines, file)
