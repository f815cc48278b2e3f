"""A resolved scenario packed with the files it names, for a worker that may not have them.

The resolved ``Scenario`` names its files by absolute path on the client: path parameters (a
plan file, an RC table) and swapped-in FMUs. A ``Shipment`` carries the content of each, and
``unpacked`` on the worker writes the ones it does not hold (or holds with another content)
into a cache folder named by the content's digest and points the scenario at them.
"""
from __future__ import annotations

import dataclasses
import hashlib
import os
import tempfile
from pathlib import Path

from runner.specs import ComponentSpec, Scenario

CACHE = Path(tempfile.gettempdir()) / "triflap-sweep-files"


@dataclasses.dataclass(frozen=True)
class Shipment:
    """A scenario and the content of every file it names (absolute path -> bytes)."""

    scenario: Scenario
    files: dict[str, bytes]


def packed(scenario: Scenario) -> Shipment:
    """The scenario with the content of its files."""
    return Shipment(scenario, {path: Path(path).read_bytes() for path in _named_files(scenario)})


def unpacked(shipment: Shipment) -> Scenario:
    """The scenario with each file it names present on this machine, as shipped."""
    moved = {path: _local_copy(path, content) for path, content in shipment.files.items()}
    if all(path == local for path, local in moved.items()):
        return shipment.scenario
    components = {name: _relocated(spec, moved)
                  for name, spec in shipment.scenario.components.items()}
    return dataclasses.replace(shipment.scenario, components=components)


def _named_files(scenario: Scenario) -> set[str]:
    files = set()
    for spec in scenario.components.values():
        if spec.fmu is not None:
            files.add(spec.fmu)
        files.update(spec.params[var.name] for var in spec.variables
                     if var.is_path and spec.params.get(var.name))
    return files


def _local_copy(path: str, content: bytes) -> str:
    """``path`` itself when it holds ``content`` here, else a cached copy of ``content``."""
    original = Path(path)
    if original.is_file() and original.read_bytes() == content:
        return path
    digest = hashlib.sha256(content).hexdigest()[:20]
    copy = CACHE / digest / original.name
    if not copy.is_file():
        copy.parent.mkdir(parents=True, exist_ok=True)
        partial = copy.with_name(f"{copy.name}.{os.getpid()}.partial")  # workers share it
        partial.write_bytes(content)
        partial.replace(copy)
    return str(copy)


def _relocated(spec: ComponentSpec, moved: dict[str, str]) -> ComponentSpec:
    params = {name: moved.get(value, value) if isinstance(value, str) else value
              for name, value in spec.params.items()}
    fmu = moved.get(spec.fmu, spec.fmu) if spec.fmu is not None else None
    return dataclasses.replace(spec, params=params, fmu=fmu)
