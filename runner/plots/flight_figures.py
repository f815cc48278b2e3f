"""The figures of where the robot went and how it held itself: the path in 3D and in plan
view against the reference, the attitude with its setpoints, the position and velocity errors
against the reference."""
from __future__ import annotations

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Rectangle
from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection

from runner.plots.recording import Recording
from runner.plots.scene import Scene
from runner.plots.style import (Skipped, categories, category_colours, label, require,
                                shade_phases, shown, time_figure)

POSITION = "airframe.position"
VELOCITY = "airframe.velocity"
REFERENCE = "*.position_reference"
VELOCITY_REFERENCE = "*.velocity_reference"
ANGLES = ("roll", "pitch", "yaw")
AXES_NAMES = ("x", "y", "z")
OBSTACLE_COLOUR = (0.6, 0.6, 0.6, 0.35)
# the faces of an axis-aligned box by its corners' indices, corner k = bits (x, y, z) of k
MIN_BOX_SIDE = 0.25  # of the 3D view's longest side: a flat path still shows its height
BOX_FACES = ((0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5))


def path_figure(recording: Recording, scene: Scene) -> Figure:
    """The flown path in 3D and in plan view, coloured by mode (or phase), over the planned
    path, the flown reference, the ground paths and the obstacle boxes."""
    require(recording, POSITION)
    position = recording.signal(POSITION)
    figure = Figure(figsize=(14, 5.5), layout="constrained")
    figure.suptitle(f"{recording.title}: path in 3D and in plan view")
    space = figure.add_subplot(1, 2, 1, projection="3d")
    plan = figure.add_subplot(1, 2, 2)
    handles = _coloured_path(recording, position, space, plan)
    _references(recording, scene, space, plan)
    for low, high in scene.obstacles:
        space.add_collection3d(Poly3DCollection(box_faces(low, high), color=OBSTACLE_COLOUR))
        plan.add_patch(Rectangle(low[:2], *(high - low)[:2], color=OBSTACLE_COLOUR))
    if scene.obstacles:
        handles.append(Rectangle((0, 0), 1, 1, color=OBSTACLE_COLOUR, label="obstacle"))
    space.set(xlabel="x (m)", ylabel="y (m)", zlabel="z (m)", title="3D")
    fit_3d(space, scene_extent(position, scene))
    plan.set(xlabel="x (m)", ylabel="y (m)", title="plan view", aspect="equal")
    plan.autoscale_view()
    figure.legend(handles=handles + plan.get_legend_handles_labels()[0], fontsize=8,
                  loc="outside lower center", ncol=6)
    return figure


def fit_3d(space, points: np.ndarray) -> None:
    """Limits around the points, each axis's box side at least MIN_BOX_SIDE of the longest."""
    lows, highs = points.min(axis=0), points.max(axis=0)
    sides = np.maximum(highs - lows, 1e-3)
    space.set(xlim=(lows[0], lows[0] + sides[0]), ylim=(lows[1], lows[1] + sides[1]),
              zlim=(lows[2], lows[2] + sides[2]))
    space.set_box_aspect(np.maximum(sides, MIN_BOX_SIDE * sides.max()))


def _coloured_path(recording: Recording, position: np.ndarray, space, plan) -> list:
    """The path as segments coloured by category; the legend's handles."""
    cats = categories(recording)
    colours = category_colours(cats)
    segment_colours = [colours[k] for k in cats.of_sample[:-1]]
    segments = np.stack([position[:-1], position[1:]], axis=1)
    space.add_collection3d(Line3DCollection(segments, colors=segment_colours, linewidths=1.5))
    plan.add_collection(LineCollection(segments[:, :, :2], colors=segment_colours,
                                       linewidths=1.5))
    return [Line2D([], [], color=colours[k], label=f"{cats.kind}: {name}")
            for k, name in sorted(cats.names.items())]


def _references(recording: Recording, scene: Scene, space, plan) -> None:
    """The planned paths, the flown reference and the ground paths (one legend entry each)."""
    for k, path in enumerate(scene.planned_paths):
        space.plot(*path.T, "k:", lw=1)
        plan.plot(*path[:, :2].T, "k:", lw=1, label="_planned" if k else "planned path")
    reference = recording.first(REFERENCE)
    if reference is not None:
        flown = recording.signal(reference)
        space.plot(*flown.T, "k--", lw=0.8)
        plan.plot(*flown[:, :2].T, "k--", lw=0.8, label=f"reference ({reference})")
    for k, path in enumerate(scene.ground_paths):
        space.plot(path[:, 0], path[:, 1], np.zeros(len(path)), color="tab:brown", lw=0.8)
        plan.plot(*path.T, color="tab:brown", lw=0.8, label="_ground" if k else "ground path")


def scene_extent(position: np.ndarray, scene: Scene) -> np.ndarray:
    """Every point the 3D view must hold: the path, the planned paths, the boxes."""
    points = [position, *scene.planned_paths, *(np.array(box) for box in scene.obstacles)]
    return np.vstack(points)


def box_faces(low: np.ndarray, high: np.ndarray) -> list[np.ndarray]:
    corners = np.array([[(high if k >> (2 - i) & 1 else low)[i] for i in range(3)]
                        for k in range(8)])
    return [corners[list(face)] for face in BOX_FACES]


def attitude_figure(recording: Recording, scene: Scene) -> Figure:
    """Roll, pitch and yaw against time, with their setpoints and estimates where recorded."""
    recorded = [angle for angle in ANGLES if recording.has(f"airframe.{angle}")]
    if not recorded:
        raise Skipped("not recorded: airframe.roll, airframe.pitch, airframe.yaw")
    figure, axes = time_figure(f"{recording.title}: attitude (Z-X-Y Euler angles)",
                               len(recorded))
    for each, angle in zip(axes, recorded):
        values, unit = shown(recording, f"airframe.{angle}")
        each.plot(recording.time, values, label=f"airframe.{angle}")
        for other, style in ((recording.first(f"*.{angle}_setpoint"), "--"),
                             (recording.first(f"estimator.{angle}"), ":")):
            if other is not None:
                each.plot(recording.time, shown(recording, other)[0], style, label=other)
        each.set_ylabel(label(angle, unit))
        each.legend(fontsize=7, loc="upper right")
    shade_phases(axes, recording)
    return figure


def errors_figure(recording: Recording, scene: Scene) -> Figure:
    """Position (and velocity) minus the reference, per axis and as a norm."""
    reference = recording.first(REFERENCE)
    if reference is None:
        raise Skipped("not recorded: a position reference (*.position_reference)")
    require(recording, POSITION)
    pairs = [(POSITION, reference, "position error")]
    velocity_reference = recording.first(VELOCITY_REFERENCE)
    if velocity_reference is not None and recording.has(VELOCITY):
        pairs.append((VELOCITY, velocity_reference, "velocity error"))
    figure, axes = time_figure(f"{recording.title}: errors against the reference "
                               f"({reference})", len(pairs))
    for each, (flown, wanted, quantity) in zip(axes, pairs):
        error = recording.signal(flown) - recording.signal(wanted)
        for k, name in enumerate(AXES_NAMES):
            each.plot(recording.time, error[:, k], lw=0.9, label=name)
        each.plot(recording.time, np.linalg.norm(error, axis=1), "k", lw=1.2, label="norm")
        each.set_ylabel(label(quantity, recording.unit(flown)))
        each.legend(fontsize=7, loc="upper right", ncol=4)
    shade_phases(axes, recording)
    return figure
