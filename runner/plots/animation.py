"""The run as an animation: the robot drawn from its card (``runner.plots.robot``) moving
through the run in 3D with its trail, over the planned path, the flown reference, the ground
paths and the obstacles, with the time, the mode (or phase) and key figures overlaid.

Time: a frame every ``speed / fps`` seconds of simulated time, so the video lasts the run's
time over ``speed``. The wings beat at the recorded module frequencies, slowed down so that a
beat at the top frequency spans FRAMES_PER_BEAT frames (real beats at 20 Hz would alias into
noise at any frame rate a GIF can hold). The robot is drawn enlarged when the path is long
against it (ROBOT_SHARE of the view), and the overlay says by how much.

Drawing: the still scene (axes, paths, obstacles) is drawn once and each frame draws only what
moves (trail, robot, overlay) over a copy of it, as matplotlib's blitting does: the view does
not turn, so the still part's pixels do not change.

Writers: GIF through Pillow, the frames kept as palette images and saved at the end; MP4
through ffmpeg, the one the ``imageio-ffmpeg`` package ships (``pip install 'triflap[video]'``)
or one on PATH, fed raw frames. Either is written beside the file and renamed into place once
whole, so a failed or interrupted animation leaves no file that looks complete.
"""
from __future__ import annotations

import math
import os
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Protocol

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from PIL import Image
from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection

from components.card import robot
from runner.plots.flight_figures import OBSTACLE_COLOUR, box_faces, fit_3d, scene_extent
from runner.plots.recording import Recording
from runner.plots.robot import RobotGeometry, placed
from runner.plots.scene import Scene
from runner.plots.style import Skipped, categories

POSITION = "airframe.position"
FREQUENCY = "actuator.frequency"
FRAME_SIZE = (8.0, 6.0)  # in
FRAME_DPI = 80  # 640 x 480 pixels
FRAMES_PER_BEAT = 6  # at the top frequency
ROBOT_SHARE = 0.15  # of the view's longest side, at least
FORMATS = (".gif", ".mp4")


class VideoError(Exception):
    """The animation cannot be written in the asked format (no ffmpeg for MP4)."""


@dataclass(frozen=True)
class Timing:
    """Simulated seconds per video second, and frames per video second."""

    speed: float = 2.0
    fps: int = 15

    def frame_times(self, end: float) -> np.ndarray:
        """The simulated time of each frame, from 0 to ``end``."""
        count = int(math.floor(end * self.fps / self.speed + 1e-9)) + 1
        return np.arange(count) * self.speed / self.fps


class FrameSink(Protocol):
    """Where the frames go: ``add`` each one (RGBA, rows x columns x 4), then ``close``."""

    def add(self, rgba: np.ndarray) -> None: ...

    def close(self) -> None: ...


def frame_sink(path: Path, fps: int) -> FrameSink:
    """The writer for the file's extension; VideoError without ffmpeg for MP4."""
    if path.suffix == ".gif":
        return _GifFrames(path, fps)
    return _Mp4Frames(path, fps, _ffmpeg())


def _ffmpeg() -> str:
    try:
        import imageio_ffmpeg
        return imageio_ffmpeg.get_ffmpeg_exe()
    except (ImportError, RuntimeError):
        found = shutil.which("ffmpeg")
        if found is None:
            raise VideoError("writing MP4 needs ffmpeg: pip install 'triflap[video]' (the "
                             "imageio-ffmpeg package), or write a .gif") from None
        return found


def _aside(path: Path) -> Path:
    return path.with_name(path.name + ".partial")


class _GifFrames:
    """The frames as palette images, saved as one looping GIF when closed (Pillow). The
    palette is the first frame's (the still scene and the robot hold the colours that every
    frame shows): mapping a frame onto it costs a millisecond, a palette of its own fifty."""

    def __init__(self, path: Path, fps: int) -> None:
        self.path, self.duration_ms = path, round(1000 / fps)
        self.frames: list[Image.Image] = []

    def add(self, rgba: np.ndarray) -> None:
        image = Image.fromarray(rgba[..., :3])
        if not self.frames:
            self.frames.append(image.quantize(method=Image.Quantize.FASTOCTREE))
            return
        self.frames.append(image.quantize(palette=self.frames[0], dither=Image.Dither.NONE))

    def close(self) -> None:
        first, *rest = self.frames
        first.save(_aside(self.path), format="GIF", save_all=True, append_images=rest,
                   duration=self.duration_ms, loop=0)
        os.replace(_aside(self.path), self.path)


class _Mp4Frames:
    """Raw frames piped to ffmpeg (H.264, yuv420p); renamed into place when ffmpeg is done."""

    def __init__(self, path: Path, fps: int, ffmpeg: str) -> None:
        self.path, self.fps, self.ffmpeg = path, fps, ffmpeg
        self.process: subprocess.Popen | None = None

    def add(self, rgba: np.ndarray) -> None:
        if self.process is None:
            rows, columns = rgba.shape[:2]
            self.process = subprocess.Popen(
                [self.ffmpeg, "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgba",
                 "-s", f"{columns}x{rows}", "-r", str(self.fps), "-i", "-", "-c:v", "libx264",
                 "-pix_fmt", "yuv420p", "-f", "mp4", str(_aside(self.path))],
                stdin=subprocess.PIPE, stderr=subprocess.PIPE)
        self.process.stdin.write(np.ascontiguousarray(rgba).tobytes())

    def close(self) -> None:
        _, errors = self.process.communicate()
        if self.process.returncode:
            raise OSError(f"ffmpeg failed: {errors.decode(errors='replace').strip()[-300:]}")
        os.replace(_aside(self.path), self.path)


def animate(recording: Recording, scene: Scene, path: Path, timing: Timing = Timing(),
            progress: Callable[[int, int], None] | None = None) -> int:
    """Write the animation of the run to ``path`` (.gif or .mp4); the number of frames.
    ``progress(done, total)`` is called after each frame."""
    if not recording.has(POSITION):
        raise Skipped(f"not recorded: {POSITION}")
    scenery = _Scenery(recording, scene, timing)
    sink = frame_sink(path, timing.fps)
    times = timing.frame_times(float(recording.time[-1] - recording.time[0]))
    canvas = FigureCanvasAgg(scenery.figure)
    canvas.draw()  # the still scene, once: the moving artists are animated, left out
    still = canvas.copy_from_bbox(scenery.figure.bbox)
    for k, t in enumerate(times):
        scenery.show(recording.time[0] + t)
        canvas.restore_region(still)
        scenery.draw_moving()
        sink.add(np.asarray(canvas.buffer_rgba()))
        if progress is not None:
            progress(k + 1, times.size)
    sink.close()
    return times.size


class _Scenery:
    """The figure of the animation: the still scene, and the robot, trail and overlay that
    each frame moves."""

    def __init__(self, recording: Recording, scene: Scene, timing: Timing) -> None:
        self.recording = recording
        self.geometry = RobotGeometry()
        self.position = recording.signal(POSITION)
        self.attitude = np.column_stack([recording.signal(f"airframe.{angle}")
                                         if recording.has(f"airframe.{angle}")
                                         else np.zeros(recording.time.size)
                                         for angle in ("roll", "pitch", "yaw")])
        self.beats = _stroke_phases(recording, timing)
        self.categories = categories(recording)
        self.figure = Figure(figsize=FRAME_SIZE, dpi=FRAME_DPI)
        self.axes = self.figure.add_axes((0.0, 0.0, 1.0, 0.9), projection="3d")
        extent = scene_extent(self.position, scene)
        self.scale = max(1.0, ROBOT_SHARE * float(np.ptp(extent, axis=0).max())
                         / (2.0 * (self.geometry.arm_length + self.geometry.wing_length)))
        self._still(scene, extent)
        self.trail, = self.axes.plot([], [], [], color="tab:blue", lw=1.2)
        self.frame = Line3DCollection(self.geometry.frame_segments(), colors="k",
                                      linewidths=1.5)
        self.wings = Poly3DCollection(self.geometry.wings(np.zeros(3)),
                                      facecolors=(0.3, 0.5, 0.9, 0.5), edgecolors="navy",
                                      linewidths=0.5)
        self.axes.add_collection3d(self.frame, autolim=False)
        self.axes.add_collection3d(self.wings, autolim=False)
        self.overlay = self.figure.text(0.02, 0.98, "", va="top", family="monospace",
                                        fontsize=9)
        self.moving = (self.trail, self.frame, self.wings, self.overlay)
        for artist in self.moving:
            artist.set_animated(True)
        slowdown = robot.MAX_FREQUENCY * timing.speed * FRAMES_PER_BEAT / timing.fps
        self.figure.text(0.98, 0.98, f"{recording.title}\nx{timing.speed:g} speed, wings "
                         f"slowed x{slowdown:.3g}\nrobot drawn x{self.scale:.3g}",
                         va="top", ha="right", fontsize=8)

    def _still(self, scene: Scene, extent: np.ndarray) -> None:
        axes = self.axes
        axes.plot(*self.position.T, color="0.75", lw=0.6)
        for path in scene.planned_paths:
            axes.plot(*path.T, "k:", lw=0.8)
        for path in scene.ground_paths:
            axes.plot(path[:, 0], path[:, 1], np.zeros(len(path)), color="tab:brown", lw=0.6)
        for low, high in scene.obstacles:
            axes.add_collection3d(Poly3DCollection(box_faces(low, high), color=OBSTACLE_COLOUR))
        axes.set(xlabel="x (m)", ylabel="y (m)", zlabel="z (m)")
        fit_3d(axes, extent)

    def show(self, t: float) -> None:
        """Move the robot, trail and overlay to the sample at or before time t."""
        k = max(int(np.searchsorted(self.recording.time, t, side="right")) - 1, 0)
        self.trail.set_data_3d(*self.position[:k + 1].T)
        pose = (self.position[k], *self.attitude[k], self.scale)
        self.frame.set_segments(placed(self.geometry.frame_segments(), *pose))
        self.wings.set_verts(placed(self.geometry.wings(self.beats[k]), *pose))
        self.overlay.set_text(self._figures(k, t))

    def draw_moving(self) -> None:
        """Draw what moves over the still scene: the robot's collections are projected by the
        view first (Axes3D does that only in a full draw)."""
        for artist in self.moving:
            if hasattr(artist, "do_3d_projection") and artist is not self.trail:
                artist.do_3d_projection()
            self.figure.draw_artist(artist)

    def _figures(self, k: int, t: float) -> str:
        cats = self.categories
        position = self.position[k]
        lines = [f"t = {t:7.2f} s   {cats.kind}: {cats.names[int(cats.of_sample[k])]}",
                 f"position ({position[0]:+.2f}, {position[1]:+.2f}, {position[2]:+.2f}) m"]
        if self.recording.has("airframe.velocity"):
            speed = float(np.linalg.norm(self.recording.signal("airframe.velocity")[k]))
            lines.append(f"speed {speed:.2f} m/s")
        if self.recording.has(FREQUENCY):
            lines.append("f " + " ".join(f"{f:5.1f}" for f in
                                         self.recording.signal(FREQUENCY)[k]) + " Hz")
        return "\n".join(lines)


def _stroke_phases(recording: Recording, timing: Timing) -> np.ndarray:
    """(n, 3): each module's shown stroke phase at each sample: the recorded frequency,
    slowed so that the top frequency beats once every FRAMES_PER_BEAT frames."""
    if not recording.has(FREQUENCY):
        return np.zeros((recording.time.size, 3))
    frequency = recording.signal(FREQUENCY)
    # shown radians per beat: a frame (speed / fps simulated seconds) at the top frequency
    # advances the stroke by 2 pi / FRAMES_PER_BEAT
    per_beat = 2.0 * math.pi * timing.fps / (robot.MAX_FREQUENCY * FRAMES_PER_BEAT * timing.speed)
    steps = np.diff(recording.time, prepend=recording.time[0])[:, None]
    return np.cumsum(frequency * steps, axis=0) * per_beat
