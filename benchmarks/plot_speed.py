"""Wall time to see a run: the figures and report (``triflap plot``) and the animation
(``triflap animate``) of the hover and mission runs, whole.

Each scenario is run once into a temporary folder (not timed), then plotted and animated.

    python benchmarks/plot_speed.py                        # hover and mission, GIF
    python benchmarks/plot_speed.py mission --format mp4   # MP4 (needs the video extra)
    python benchmarks/plot_speed.py hover --speed 4 --fps 10
"""
from __future__ import annotations

import argparse
import contextlib
import io
import tempfile
import time
from pathlib import Path

from runner.cli import main as triflap
from runner.plots.animation import Timing
from runner.plots.recording import read_recording

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
DEFAULT = ("hover", "mission")


def timed(*args: str) -> float:
    """Wall time of one triflap command (its stdout kept quiet); it must succeed."""
    started = time.perf_counter()
    with contextlib.redirect_stdout(io.StringIO()):
        code = triflap(list(args))
    assert code == 0, f"triflap {' '.join(args)} exited {code}"
    return time.perf_counter() - started


def main(names: list[str], video_format: str, speed: str, fps: str) -> None:
    """Print, per scenario, the simulated time, the plot time and the animation time."""
    print(f"{'scenario':10s} {'simulated s':>11s} {'rows':>6s} {'plot s':>7s} "
          f"{'frames':>7s} {'animate s':>10s} {'per frame ms':>13s}")
    with tempfile.TemporaryDirectory() as folder:
        for name in names or DEFAULT:
            results = Path(folder) / name
            with contextlib.redirect_stdout(io.StringIO()):
                triflap(["run", str(SCENARIOS / f"{name}.yaml"), "--out", str(results)])
            rows = sum(1 for _ in open(results / "results.csv")) - 1
            plot_s = timed("plot", str(results))
            video = results / f"{name}.{video_format}"
            animate_s = timed("animate", str(results), "-o", str(video), "--speed", speed,
                              "--fps", fps)
            stop = float(read_recording(results).time[-1])
            frames = Timing(float(speed), int(fps)).frame_times(stop).size
            print(f"{name:10s} {stop:11.1f} {rows:6d} {plot_s:7.2f} {frames:7d} "
                  f"{animate_s:10.1f} {1000 * animate_s / frames:13.0f}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="*", help=f"scenarios (default {' '.join(DEFAULT)})")
    parser.add_argument("--format", default="gif", choices=["gif", "mp4"])
    parser.add_argument("--speed", default="2", help="simulated s per video s (default 2)")
    parser.add_argument("--fps", default="15", help="frames per second (default 15)")
    arguments = parser.parse_args()
    main(arguments.names, arguments.format, arguments.speed, arguments.fps)
