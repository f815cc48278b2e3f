"""Component types by name: the built-in component rooms of this package plus the entry-point
group ``triflap.components`` (``name = "package.module:Class"``) through which other packages
add types. A built-in type's name stays the built-in's: it is found in the index without
reading the installed packages' entry points (which a scan of every distribution costs), and
an entry point of the same name is not used.

Only the rooms that hold stepping components are scanned (``COMPONENT_ROOMS``); the contract,
the card, the maths libraries and the planning tool are imported only by what uses them. The
index of the built-in types (``components.type_index``: each type's module and summary) lets a
scenario import the modules of the types it names alone, and ``triflap list`` import none;
``python3 -m components.registry`` writes it again from the rooms (a test fails when it is not
current).
"""
from __future__ import annotations

import importlib
import sys
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING

from components.type_index import BUILTIN_TYPES

if TYPE_CHECKING:  # the contract (and numpy) is imported when a type is, importlib.metadata
    from importlib.metadata import EntryPoint  # when a name is not a built-in type's

    from components.base import Component

ENTRY_POINT_GROUP = "triflap.components"
INDEX_FILE = Path(__file__).with_name("type_index.py")

COMPONENT_ROOMS = ("components.plant", "components.sensors", "components.estimator",
                   "components.control", "components.guidance", "components.sources")


@lru_cache(maxsize=1)
def _load_builtin_modules() -> None:
    import pkgutil
    for room in COMPONENT_ROOMS:
        package = importlib.import_module(room)
        for module in pkgutil.walk_packages(getattr(package, "__path__", ()), prefix=room + "."):
            importlib.import_module(module.name)


@lru_cache(maxsize=1)
def _entry_points() -> dict[str, EntryPoint]:
    from importlib.metadata import entry_points
    return {point.name: point for point in entry_points(group=ENTRY_POINT_GROUP)}


@lru_cache(maxsize=None)
def _loaded(point: EntryPoint) -> type[Component]:
    from components.base import Component
    cls = point.load()
    if not (isinstance(cls, type) and issubclass(cls, Component)):
        raise TypeError(f"entry point '{point.name}' ({point.value}) is not a Component")
    return cls


def _registered() -> dict[str, type[Component]]:
    """The types defined in this process so far: none before the contract is imported."""
    base = sys.modules.get("components.base")
    return dict(base.Component._registry) if base else {}


def component_types() -> dict[str, type[Component]]:
    """Every known component type, by the name a scenario gives in ``type:``.

    Modules and entry points are read once per process (``refresh()`` reads them again).
    """
    _load_builtin_modules()
    types = {name: _loaded(point) for name, point in _entry_points().items()}
    types.update(_registered())
    return dict(sorted(types.items()))


def component_type(name: str) -> type[Component] | None:
    """The type a scenario names, importing its module alone; None when no type has the name."""
    if name in BUILTIN_TYPES:
        importlib.import_module(BUILTIN_TYPES[name][0])
    registered = _registered().get(name)
    if registered is not None:
        return registered
    point = _entry_points().get(name)
    return _loaded(point) if point is not None else None


def type_names() -> set[str]:
    """The names of the known types, read without importing a built-in one."""
    return {*BUILTIN_TYPES, *_registered(), *_entry_points()}


def type_summaries() -> dict[str, str]:
    """Each known type's summary (its docstring's first line), without importing a built-in
    type's module."""
    summaries = {name: summary(_loaded(point)) for name, point in _entry_points().items()}
    summaries.update({name: summary(cls) for name, cls in _registered().items()})
    summaries.update({name: summary for name, (_, summary) in BUILTIN_TYPES.items()})
    return dict(sorted(summaries.items()))


def summary(cls: type) -> str:
    """The first line of a class's docstring, or nothing."""
    lines = (cls.__doc__ or "").strip().splitlines()
    return lines[0] if lines else ""


def index_source() -> str:
    """The text of ``components.type_index`` for the types the component rooms define now."""
    _load_builtin_modules()
    rows = "".join(f"    {name!r}: ({cls.__module__!r},\n{' ' * 8}{summary(cls)!r}),\n"
                   for name, cls in sorted(_registered().items()) if _in_rooms(cls.__module__))
    return (f'"""The built-in component types: each one\'s module and summary (its docstring\'s '
            f'first line).\n\nWritten by ``python3 -m components.registry``; do not edit."""\n\n'
            f"BUILTIN_TYPES: dict[str, tuple[str, str]] = {{\n{rows}}}\n")


def _in_rooms(module: str) -> bool:
    return any(module == room or module.startswith(room + ".") for room in COMPONENT_ROOMS)


def refresh() -> None:
    """Forget what was read, so newly installed entry points are found."""
    _load_builtin_modules.cache_clear()
    _entry_points.cache_clear()
    _loaded.cache_clear()


if __name__ == "__main__":
    INDEX_FILE.write_text(index_source())
