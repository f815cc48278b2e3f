"""Scenarios: load YAML files (with ``extends``), merge them, validate them, resolve them.

A scenario file may extend a base file. The child's ``components`` entries merge into the
base's by instance name: an entry without ``type``/``fmu`` overrides parameters, inputs,
``every`` and ``feedthrough`` of the base instance; an entry with ``type`` or ``fmu`` replaces
the instance (its rate and the base parameters the new component also declares carry over, so
an FMU exported from the same component swaps in with the scenario's values and timing); ``name:
null`` removes the instance and every connection touching it. A child's connection into an input the
base already wires replaces the base's; ``disconnect`` removes base connections into the inputs it
lists. ``phases`` and ``record`` replace the base's when given; ``metrics`` merge by name; scalar
settings (step, stop, seed, algorithm, ...) override. ``robot`` (the robot's physical
parameters, ``runner.physical``) merges by name; ``--set robot.NAME=value`` sets one.

Everything is checked before a run starts; each problem is a ScenarioError naming the file,
line and key path where it was written. The resolved ``Scenario`` is plain, picklable data
with absolute paths, so a sweep worker can rebuild it without the original files' directory.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from components.documents import yamlfile
from runner import schema
from components.documents.errors import Location
from components.documents.paths import named_file
from runner.draft import COMMAND_LINE, ROBOT, ComponentEntry, Draft
from runner.resolve import resolve_scenario
from runner.signals import parse_signal
from runner.specs import Scenario
from components.documents.yamlfile import LocatedDocument

SETTINGS = ("name", "description", "step", "stop", "seed", "algorithm", "loops",
            "loop_tolerance", "loop_iterations", "fuse")


@dataclass(frozen=True)
class Overrides:
    """What the command line changes: ``--set`` assignments, stop, seed, algorithm, and
    ``fuse`` (False: step every component one by one, ``--no-fuse``)."""

    assignments: tuple[tuple[str, str], ...] = ()
    stop: float | None = None
    seed: int | None = None
    algorithm: str | None = None
    fuse: bool | None = None


def load_scenario(path: str | Path, overrides: Overrides | None = None) -> Scenario:
    """Load, merge, validate and resolve a scenario file; ScenarioError on bad input."""
    draft = _read_chain(Path(path), [])
    _apply_overrides(draft, overrides or Overrides())
    return resolve_scenario(draft)


def _read_chain(path: Path, chain: list[Path]) -> Draft:
    document = yamlfile.load(path)
    schema.check(document)
    data = document.data
    resolved = path.resolve()
    if resolved in chain:
        raise document.at("extends").error(
            "extends itself through " + " -> ".join(str(p) for p in chain + [resolved]))
    if "extends" in data:
        base_path = named_file(data["extends"], path.parent, document.at("extends"),
                               "base file not found")
        draft = _read_chain(base_path, chain + [resolved])
        draft.file = path
    else:
        draft = Draft(file=path)
    _merge(draft, document)
    return draft


def _merge(draft: Draft, document: LocatedDocument) -> None:
    data = document.data
    for key in SETTINGS:
        if key in data:
            draft.settings[key] = (data[key], document.at(key))
    for name, value in (data.get("robot") or {}).items():
        draft.robot[name] = (value, document.at("robot", name))
    for name, entry in (data.get("components") or {}).items():
        _merge_component(draft, name, entry, document)
    for index, target in enumerate(data.get("disconnect", [])):
        if draft.connections.pop(target, None) is None:
            raise document.at("disconnect", index).error(
                f"'{target}' is not connected in the base scenario")
    own: set[str] = set()
    for index, (source, target) in enumerate(data.get("connections", [])):
        location = document.at("connections", index)
        if target in own:
            raise location.error(f"input wired twice: '{target}' already has a connection "
                                 "in this file")
        own.add(target)
        draft.connections[target] = (parse_signal(source), parse_signal(target), location)
    if "phases" in data:
        draft.phases = [(phase, document, i) for i, phase in enumerate(data["phases"])]
    if "record" in data:
        draft.record = (data["record"], document)
    for name, metric in (data.get("metrics") or {}).items():
        draft.metrics[name] = (metric, document)


def _merge_component(draft: Draft, name: str, entry: dict | None,
                     document: LocatedDocument) -> None:
    at = lambda *keys: document.at("components", name, *keys)  # noqa: E731
    if name == ROBOT:
        raise at().error(f"'{ROBOT}' names the robot's physical parameters (the top-level key "
                         f"'{ROBOT}:'); give the instance another name")
    if entry is None:
        if draft.components.pop(name, None) is None:
            raise at().error(f"cannot remove '{name}': the base scenario has no such instance")
        draft.connections = {k: c for k, c in draft.connections.items()
                             if name not in (c[0].instance, c[1].instance)}
        return
    if "type" in entry or "fmu" in entry:
        previous = draft.components.get(name)
        component = ComponentEntry(name, at())
        if previous is not None:
            component.inherited_params = {**previous.inherited_params, **previous.params}
            component.every = previous.every
        if "type" in entry:
            component.type_name = entry["type"]
        else:
            component.fmu = named_file(entry["fmu"], Path(document.file).parent, at("fmu"),
                                       "FMU file not found").resolve()
        draft.components[name] = component
    elif name not in draft.components:
        raise at().error(f"unknown instance '{name}': give 'type' or 'fmu' to add a component")
    component = draft.components[name]
    for key in ("params", "inputs"):
        given = getattr(component, key)
        for var, value in (entry.get(key) or {}).items():
            given.pop(var, None)  # kept in the order given: a later alternative replaces
            given[var] = (value, at(key, var))
    if "every" in entry:
        component.every = (entry["every"], at("every"))
    if "feedthrough" in entry:
        component.feedthrough = (entry["feedthrough"], at("feedthrough"))


OVERRIDE_FLAGS = {"stop": "--stop", "seed": "--seed", "algorithm": "--algorithm",
                  "fuse": "--no-fuse"}  # the setting each Overrides field sets, by its flag


def _apply_overrides(draft: Draft, overrides: Overrides) -> None:
    for key, flag in OVERRIDE_FLAGS.items():
        value = getattr(overrides, key)
        if value is not None:
            draft.settings[key] = (value, Location(COMMAND_LINE, 0, flag))
    for signal, text in overrides.assignments:
        location = Location(COMMAND_LINE, 0, f"--set {signal}")
        try:
            ref = parse_signal(signal)
        except ValueError:
            raise location.error("expected --set instance.variable=value") from None
        if ref.instance != ROBOT and ref.instance not in draft.components:
            raise location.error(f"unknown instance '{ref.instance}'")
        value = yamlfile.read_value(text, location)
        if ref.instance == ROBOT:
            draft.robot[ref.variable] = (value, location)
        else:
            draft.components[ref.instance].command_line[ref.variable] = (value, location)
