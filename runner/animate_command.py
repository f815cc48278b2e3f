"""``triflap animate RESULTS_DIR -o FILE.(gif|mp4) [--speed X] [--fps N]``: the run as an
animation of the robot (runner.plots.animation).

GIF needs Pillow only; MP4 needs ffmpeg, from the ``video`` extra (``pip install
'triflap[video]'``, the imageio-ffmpeg package) or on PATH. A bar shows the frames on a
terminal.

Exit codes: 0 written; 1 the file could not be written; 2 bad input (a folder without a run's
results, an extension other than .gif or .mp4, a bad --speed or --fps, MP4 without ffmpeg, a
run that did not record airframe.position).
"""
from __future__ import annotations

import argparse
from pathlib import Path

from components.documents.errors import Location, ScenarioError
from runner.outputs import prepare_folder

MAX_FPS = 60


def register(commands: argparse._SubParsersAction) -> None:
    """Add the ``animate`` subcommand."""
    animate = commands.add_parser("animate", help="the run as an animation of the robot "
                                  "(GIF, or MP4 with ffmpeg)")
    animate.add_argument("results", metavar="RESULTS_DIR", help="a run's output folder")
    animate.add_argument("-o", "--out", required=True, metavar="FILE.gif|FILE.mp4",
                         help="the animation file")
    animate.add_argument("--speed", type=float, default=2.0,
                         help="simulated seconds per second of video (default 2)")
    animate.add_argument("--fps", type=int, default=15, help="frames per second (default 15)")
    animate.set_defaults(handler=_animate)


def _animate(args: argparse.Namespace) -> int:
    from runner.plots.animation import FORMATS, Timing, VideoError, animate, frame_sink
    from runner.plots.recording import read_recording
    from runner.plots.scene import read_scene
    from runner.plots.style import Skipped
    from runner.progress import Progress
    out = Path(args.out)
    if out.suffix not in FORMATS:
        raise ScenarioError(f"-o {args.out}: expected a .gif or .mp4 file")
    if not (args.speed > 0 and args.speed < float("inf")) or not 1 <= args.fps <= MAX_FPS:
        raise ScenarioError(f"expected --speed > 0 and --fps in 1..{MAX_FPS}, got "
                            f"{args.speed:g} and {args.fps}")
    recording = read_recording(Path(args.results))
    try:
        frame_sink(out, args.fps)  # no ffmpeg for MP4: said before any frame is drawn
    except VideoError as error:
        raise ScenarioError(f"-o {args.out}: {error}") from None
    prepare_folder(out.parent, Location("command line", 0, "-o"))
    scene = read_scene(recording.summary)
    if scene.note:
        print(f"  note: {scene.note}")
    timing = Timing(args.speed, args.fps)
    frames = Progress(timing.frame_times(float(recording.time[-1])).size, True, "frame",
                      "animating", check_every=1)
    try:
        count = animate(recording, scene, out, timing, lambda done, _: frames.update(done))
    except Skipped as skipped:
        raise ScenarioError(f"{args.results}: cannot animate the run: {skipped}") from None
    finally:
        frames.close()
    print(f"  wrote {out} ({count} frames, {count / args.fps:.3g} s at {args.fps} fps)")
    return 0
