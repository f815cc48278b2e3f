"""A scenario as written, while its chain of files is merged: what loading builds
(``runner.scenario``) and resolving reads (``runner.resolve`` and its helpers), before it
becomes a ``runner.specs.Scenario``."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from components.documents.errors import Location
from components.documents.yamlfile import LocatedDocument
from runner.signals import SignalRef

COMMAND_LINE = "command line"  # the file name of what the command line gives
ROBOT = "robot"  # the key of the robot's physical parameters, and their --set prefix


@dataclass
class ComponentEntry:
    """One component as written, before it is resolved against its declarations."""

    name: str
    location: Location
    type_name: str | None = None
    fmu: Path | None = None
    params: dict[str, tuple[Any, Location]] = field(default_factory=dict)
    inherited_params: dict[str, tuple[Any, Location]] = field(default_factory=dict)
    inputs: dict[str, tuple[Any, Location]] = field(default_factory=dict)
    every: tuple[int, Location] | None = None
    feedthrough: tuple[dict[str, list[str]], Location] | None = None
    command_line: dict[str, tuple[Any, Location]] = field(default_factory=dict)


@dataclass
class Draft:
    """A scenario being merged from its chain of files."""

    file: Path
    settings: dict[str, tuple[Any, Location]] = field(default_factory=dict)
    components: dict[str, ComponentEntry] = field(default_factory=dict)
    robot: dict[str, tuple[Any, Location]] = field(default_factory=dict)
    connections: dict[str, tuple[SignalRef, SignalRef, Location]] = field(default_factory=dict)
    phases: list[tuple[dict, LocatedDocument, int]] | None = None
    record: tuple[dict, LocatedDocument] | None = None
    metrics: dict[str, tuple[dict, LocatedDocument]] = field(default_factory=dict)
