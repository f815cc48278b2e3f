"""Imports run one way: contract and maths libraries <- components <- runner and tools.

Read statically from every module's import statements (``ast``), so a wrong-way import fails
here even when it sits in a function body:
- nothing under ``components`` imports ``runner``;
- the libraries (the contract, the card, documents, models, planning) import no component room;
- a component module imports no module that defines another component type.
"""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

from components.registry import COMPONENT_ROOMS, component_types

ROOT = Path(__file__).resolve().parents[1]
LIBRARIES = ("components.base", "components.layout", "components.cache", "components.codegen",
             "components.ranges", "components.card", "components.documents",
             "components.models", "components.planning")


def module_name(path: Path) -> str:
    """Dotted module name of a file under the repository root."""
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imported(path: Path) -> set[str]:
    """Every module a file imports (absolute names; relative imports resolved)."""
    package = module_name(path) if path.name == "__init__.py" else \
        module_name(path).rsplit(".", 1)[0]
    return imports_of(path.read_text(), package)


def imports_of(source: str, package: str) -> set[str]:
    """Every module a source text in ``package`` imports."""
    names = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join(package.split(".")[:len(package.split(".")) - node.level + 1]
                                + ([base] if base else []))
            names.add(base)
            names.update(f"{base}.{alias.name}" for alias in node.names)
    return names


def within(name: str, prefixes: tuple[str, ...]) -> bool:
    """True when ``name`` is one of the packages or modules ``prefixes`` or inside one."""
    return any(name == p or name.startswith(p + ".") for p in prefixes)


SOURCES = sorted((ROOT / "components").rglob("*.py"))


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: module_name(p))
def test_components_never_import_the_runner(path):
    wrong = sorted(n for n in imported(path) if within(n, ("runner",)))
    assert not wrong, f"{module_name(path)} imports {wrong}"


@pytest.mark.parametrize("path", [p for p in SOURCES if within(module_name(p), LIBRARIES)],
                         ids=lambda p: module_name(p))
def test_libraries_import_no_component_room(path):
    wrong = sorted(n for n in imported(path) if within(n, COMPONENT_ROOMS))
    assert not wrong, f"{module_name(path)} imports {wrong}"


def component_modules() -> set[str]:
    """The modules that define the built-in component types."""
    return {cls.__module__ for cls in component_types().values()
            if cls.__module__.startswith("components.")}


@pytest.mark.parametrize("path", [p for p in SOURCES if within(module_name(p), COMPONENT_ROOMS)],
                         ids=lambda p: module_name(p))
def test_a_component_imports_no_other_component(path):
    others = component_modules() - {module_name(path)}
    wrong = sorted(n for n in imported(path) if n in others
                   or any(n.startswith(m + ".") and n.rsplit(".", 1)[1][:1].isupper()
                          for m in others))
    assert not wrong, f"{module_name(path)} imports components of {wrong}"


def test_the_check_sees_wrong_way_imports_in_function_bodies_and_relative_ones():
    source = "def f():\n    from runner.master import System\nfrom ..plant import airframe\n"
    found = imports_of(source, "components.models")
    assert "runner.master" in found and "components.plant.airframe" in found


def test_every_component_room_defines_components():
    rooms = {m.split(".")[1] for m in component_modules()}
    assert {"plant", "sensors", "control", "guidance", "estimator", "sources"} <= rooms
