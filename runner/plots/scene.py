"""What the figures draw around the flown path, from the run's scenario: the planned paths of
its ``Reference`` instances (sampled), their obstacle boxes, and the paths of its
``GroundPath`` instances.

The scenario is read again from the file that summary.json names (``scenario_file``), with the
run's ``--set`` assignments (``settings``), or taken as it is by ``triflap run --plot``. A file
that is gone or no longer loads leaves the scene empty, with a note that says why: the figures
then show the flown path alone.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from components.documents.errors import ScenarioError
from components.guidance.ground_path import GroundPath
from components.guidance.reference import Reference, plan_of
from components.planning.spec import flyable
from runner.build import instantiate
from runner.scenario import Overrides, load_scenario
from runner.specs import Scenario

PATH_SAMPLES = 400  # points per drawn path


@dataclass
class Scene:
    """Planned paths ((n, 3) in W), obstacle boxes ((low, high) corners), ground paths ((n, 2)),
    and a note when the scenario could not be read."""

    planned_paths: list[np.ndarray] = field(default_factory=list)
    obstacles: list[tuple[np.ndarray, np.ndarray]] = field(default_factory=list)
    ground_paths: list[np.ndarray] = field(default_factory=list)
    note: str = ""


def read_scene(summary: dict[str, Any]) -> Scene:
    """The scene of the scenario that summary.json names; empty, with a note, when it is gone
    or does not load."""
    file = summary.get("scenario_file")
    if not file:
        return Scene(note="summary.json names no scenario file: no reference or obstacles")
    if not Path(file).is_file():
        return Scene(note=f"the scenario file {file} is gone: no reference or obstacles")
    settings = tuple(tuple(item.split("=", 1)) for item in summary.get("settings", ()))
    try:
        return scene_of(load_scenario(file, Overrides(settings)))
    except ScenarioError as error:
        return Scene(note=f"the scenario no longer loads ({error}): no reference or obstacles")


def scene_of(scenario: Scenario) -> Scene:
    """The planned paths, obstacles and ground paths of a loaded scenario's instances."""
    scene = Scene()
    for spec in scenario.components.values():
        if spec.fmu is not None:
            continue
        component = instantiate(spec, scenario.seed)
        if isinstance(component, Reference):
            _add_plan(scene, component)
        elif isinstance(component, GroundPath):
            _add_ground_path(scene, component)
    return scene


def _add_plan(scene: Scene, reference: Reference) -> None:
    spec, place = plan_of(reference.parameters_view, reference.parameter_places())
    trajectory, _ = flyable(spec, place)
    path = trajectory.position(np.linspace(0.0, trajectory.duration, PATH_SAMPLES))
    if not any(_same(path, known) for known in scene.planned_paths):
        scene.planned_paths.append(path)
    for box in spec.obstacles:
        corners = (np.asarray(box.low, float), np.asarray(box.high, float))
        if not any(_same(np.array(corners), np.array(known)) for known in scene.obstacles):
            scene.obstacles.append(corners)


def _add_ground_path(scene: Scene, ground_path: GroundPath) -> None:
    polyline = ground_path.polyline()  # from the parameters: no compiled law built to draw it
    path = np.array([polyline.point_at(s)
                     for s in np.linspace(0.0, polyline.length, PATH_SAMPLES)])
    if not any(_same(path, known) for known in scene.ground_paths):
        scene.ground_paths.append(path)


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and bool(np.allclose(a, b))
