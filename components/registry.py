"""Component types by name: the built-in component rooms of this package plus the entry-point
group ``triflap.components`` (``name = "package.module:Class"``) through which other packages
add types.

Only the rooms that hold stepping components are scanned (``COMPONENT_ROOMS``); the contract,
the card, the maths libraries and the planning tool are imported only by what uses them.
"""
from __future__ import annotations

import importlib
import pkgutil
from functools import lru_cache
from importlib.metadata import entry_points

from components.base import Component

ENTRY_POINT_GROUP = "triflap.components"


COMPONENT_ROOMS = ("components.plant", "components.sensors", "components.estimator",
                   "components.control", "components.guidance", "components.sources")


@lru_cache(maxsize=1)
def _load_builtin_modules() -> None:
    for room in COMPONENT_ROOMS:
        package = importlib.import_module(room)
        for module in pkgutil.walk_packages(getattr(package, "__path__", ()), prefix=room + "."):
            importlib.import_module(module.name)


@lru_cache(maxsize=1)
def _load_entry_points() -> dict[str, type[Component]]:
    found: dict[str, type[Component]] = {}
    for point in entry_points(group=ENTRY_POINT_GROUP):
        cls = point.load()
        if not (isinstance(cls, type) and issubclass(cls, Component)):
            raise TypeError(f"entry point '{point.name}' ({point.value}) is not a Component")
        found[point.name] = cls
    return found


def component_types() -> dict[str, type[Component]]:
    """Every known component type, by the name a scenario gives in ``type:``.

    Modules and entry points are read once per process (``refresh()`` reads them again).
    """
    _load_builtin_modules()
    types = dict(Component._registry)
    types.update(_load_entry_points())
    return dict(sorted(types.items()))


def refresh() -> None:
    """Forget what was read, so newly installed entry points are found."""
    _load_builtin_modules.cache_clear()
    _load_entry_points.cache_clear()
