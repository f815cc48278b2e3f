"""What a document may hold, checked while it is read, so that no input can exhaust the reader.

A scenario or plan file, an inline plan text and a ``--set`` value are read within these bounds:

- ``MAX_DOCUMENT_BYTES``: at most 1 MB of text (the shipped scenarios are under 5 kB);
- ``MAX_DEPTH``: at most 32 lists and mappings on the way from the top to any value, counted
  through aliases (the top mapping is one; the shipped scenarios nest 6 deep);
- ``MAX_VALUES``: at most 100 000 values (keys, scalars, lists and mappings), each alias
  counted as the values it stands for, so that an alias bomb ("billion laughs") is refused
  while it is read; an alias inside its own anchor (``&a [*a]``) is refused as well;
- keys are names: a key the YAML reads as a number, true/false or null (``1:``, ``true:``,
  ``null:``) or a list or mapping is refused (quote it to make it a name); ``<<`` merges stay;
- integers fit a float: at most 308 digits, and within +-1.8e308.

A breach raises ``DocumentRefused``, which carries the key path and line it happened at.
"""
from __future__ import annotations

import sys
from typing import Any

import yaml

MAX_DOCUMENT_BYTES = 1_000_000
MAX_DEPTH = 32
MAX_VALUES = 100_000
MAX_INTEGER_DIGITS = 308
_STRING = "tag:yaml.org,2002:str"
_MERGE = "tag:yaml.org,2002:merge"
_INTEGER = "tag:yaml.org,2002:int"
_READ_AS = {"tag:yaml.org,2002:int": "an integer", "tag:yaml.org,2002:float": "a number",
            "tag:yaml.org,2002:bool": "true or false", "tag:yaml.org,2002:null": "null",
            "tag:yaml.org,2002:timestamp": "a date"}


class DocumentRefused(yaml.YAMLError):
    """A document beyond a bound of this module: where (key path, 1-based line) and why."""

    def __init__(self, path: tuple[str | int, ...], line: int, message: str) -> None:
        super().__init__(message)
        self.path, self.line, self.message = path, line, message


def check_size(size: int) -> None:
    """Refuse a document of more than ``MAX_DOCUMENT_BYTES`` bytes."""
    if size > MAX_DOCUMENT_BYTES:
        raise DocumentRefused((), 0, f"larger than a document may be (at most "
                                     f"{MAX_DOCUMENT_BYTES} bytes)")


class BoundedComposer(yaml.composer.Composer):
    """A YAML composer that refuses, as it goes, what this module's bounds forbid; mixed into
    a loader (before its composer), whose constructor reads the integers it checks."""

    def compose_document(self) -> yaml.Node:
        """The document's root node, composed within the bounds."""
        self._path: list[str | int | None] = []
        self._measures: dict[int, tuple[int, int]] = {}  # id(node): (values, depth)
        try:
            return super().compose_document()
        finally:
            self._measures.clear()

    def compose_node(self, parent: yaml.Node | None, index: Any) -> yaml.Node:
        """One node, with its expanded count of values and depth measured and bounded."""
        self._path.append(_step(parent, index))
        try:
            if self.check_event(yaml.AliasEvent):
                return self._alias()
            collection = self.check_event(yaml.SequenceStartEvent, yaml.MappingStartEvent)
            if collection and len(self._path) > MAX_DEPTH:  # the path holds the root's step
                self._refuse(f"nested more than {MAX_DEPTH} deep", self.peek_event().start_mark)
            node = super().compose_node(parent, index)
            self._measure(node)
            return node
        finally:
            self._path.pop()

    def _alias(self) -> yaml.Node:
        event = self.peek_event()
        node = self.anchors.get(event.anchor)
        if node is not None and id(node) not in self._measures:
            self._refuse(f"the alias *{event.anchor} stands inside its own anchor: a document "
                         "cannot contain itself", event.start_mark)
        return super().compose_node(None, None)

    def _measure(self, node: yaml.Node) -> None:
        if isinstance(node, yaml.ScalarNode):
            if node.tag == _INTEGER:
                self._check_integer(node)
            self._measures[id(node)] = (1, 0)
            return
        if isinstance(node, yaml.MappingNode):
            for key, _ in node.value:
                self._check_key(key)
            children = [child for pair in node.value for child in pair]
        else:
            children = node.value
        measures = [self._measures[id(child)] for child in children]
        values = 1 + sum(count for count, _ in measures)
        depth = 1 + max((deep for _, deep in measures), default=0)
        if values > MAX_VALUES:
            self._refuse(f"more than {MAX_VALUES} values (aliases counted as what they stand "
                         "for)", node.start_mark)
        if depth + len(self._path) - 1 > MAX_DEPTH:  # depth: this node's levels
            self._refuse(f"nested more than {MAX_DEPTH} deep (through aliases)", node.start_mark)
        self._measures[id(node)] = (values, depth)

    def _check_key(self, key: yaml.Node) -> None:
        if key.tag in (_STRING, _MERGE):
            return
        if isinstance(key, yaml.ScalarNode):
            read_as = _READ_AS.get(key.tag, "a value that is not a name")
            self._refuse(f"the key '{key.value}' is read as {read_as}, not as a name; quote it "
                         f"(\"{key.value}\") to use it as a name", key.start_mark)
        self._refuse("expected a name as key, got a list or mapping", key.start_mark)

    def _check_integer(self, node: yaml.ScalarNode) -> None:
        digits = node.value.lstrip("+-").replace("_", "")
        too_long = len(digits) > MAX_INTEGER_DIGITS  # checked first: cheap, and before int()
        if too_long or abs(self.construct_yaml_int(node)) > sys.float_info.max:
            self._refuse(f"an integer of {len(digits)} digits is out of range: numbers are at "
                         f"most {MAX_INTEGER_DIGITS} digits (they must fit a float)",
                         node.start_mark)

    def _refuse(self, message: str, mark: yaml.Mark) -> None:
        path = tuple(step for step in self._path if step is not None)
        raise DocumentRefused(path, mark.line + 1, message)


def _step(parent: yaml.Node | None, index: Any) -> str | int | None:
    """The key path step of a node composed under ``parent`` at ``index`` (None: no step)."""
    if isinstance(parent, yaml.SequenceNode):
        return index
    if isinstance(parent, yaml.MappingNode) and isinstance(index, yaml.ScalarNode):
        return index.value
    return None
