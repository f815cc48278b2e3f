"""``triflap crawl-map``: crawl speed against flapping frequency (and leg inclination).

Each point is the side model of ``components.plant.crawl`` (pymunk, CrawlContact's defaults) run to
steady state under a symmetric drive: left and right modules at f, the back module off, so the
robot crawls straight at the side speed. ``--beta-deg a:b:n`` adds a row per inclination.

The flags carry their unit in their name where it is not the parameter's SI unit: the leg
inclination in degrees (``--beta-deg``; CrawlContact's ``leg_inclination`` is in rad) and the rear
leg raise in mm (``--dh-mm``; ``rear_leg_raise`` is in m). The old ``--beta`` and ``--dh`` are
refused with the new name, so a command written for them does not silently change meaning.
"""
from __future__ import annotations

import argparse
import json
import math
from typing import Any

import numpy as np

from components.card import robot
from components.plant.crawl import CrawlContact, side_layout
from components.models.crawl_model import Numerics
from components.models.crawl_table import AmplitudeLaws, steady_state
from components.documents.errors import ScenarioError

DEFAULT_FREQUENCIES = f"0:{robot.GROUND_MAX_FREQUENCY:.4f}:9"
MAX_POINTS = 200  # per range
BETA_LIMIT = 60.0  # deg, |beta| below this
DH_LIMIT = 20.0  # mm, |dH| below this
RENAMED = {"--beta": "--beta-deg", "--dh": "--dh-mm"}  # the flags before their unit was named


def register(commands: Any) -> None:
    """Add the ``crawl-map`` subcommand."""
    parser = commands.add_parser(
        "crawl-map", help="crawl speed vs flapping frequency from the pymunk side model")
    parser.add_argument("--beta-deg", metavar="DEG|a:b:n", help="leg inclination beta in "
                        "degrees: a value or a:b:n "
                        f"(default {math.degrees(robot.CRAWL_LEG_INCLINATION):.1f})")
    parser.add_argument("--dh-mm", metavar="MM", help="rear leg raise dH in mm "
                        f"(default {robot.REAR_LEG_RAISE * 1e3:g})")
    for old in RENAMED:
        parser.add_argument(old, dest=_renamed_dest(old), help=argparse.SUPPRESS)
    parser.add_argument("--freq", default=DEFAULT_FREQUENCIES, metavar="a:b:n",
                        help=f"flapping frequencies a:b:n, Hz (default {DEFAULT_FREQUENCIES})")
    parser.add_argument("--plot", metavar="OUT.png", help="also draw the map into a PNG file")
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    parser.set_defaults(handler=crawl_map)


def crawl_map(args: argparse.Namespace) -> int:
    """Compute the map and print it (and plot it when asked)."""
    _refuse_renamed(args)
    betas = parse_range("--beta-deg", args.beta_deg, math.degrees(robot.CRAWL_LEG_INCLINATION),
                        -BETA_LIMIT, BETA_LIMIT, open_ends=True)
    dh = parse_range("--dh-mm", args.dh_mm, robot.REAR_LEG_RAISE * 1e3, -DH_LIMIT, DH_LIMIT,
                     True)
    if len(dh) != 1:
        raise ScenarioError("--dh-mm: expected one value in mm")
    frequencies = parse_range("--freq", args.freq, None, 0.0, robot.MAX_FREQUENCY, False)
    speeds = speed_map(betas, float(dh[0]), frequencies)
    result = {"beta_deg": np.round(betas, 6).tolist(),
              "frequency_hz": np.round(frequencies, 6).tolist(),
              "speed_cmps": np.round(speeds * 100.0, 4).tolist()}
    print(json.dumps(result) if args.json else table_text(result, float(dh[0])))
    if args.plot:
        plot_map(result, args.plot)
    return 0


def _renamed_dest(old: str) -> str:
    return "renamed_" + old.lstrip("-")


def _refuse_renamed(args: argparse.Namespace) -> None:
    """ScenarioError for a flag given by its old name, naming the new one and its unit."""
    for old, new in RENAMED.items():
        if getattr(args, _renamed_dest(old)) is not None:
            unit = new.rsplit("-", 1)[1]
            raise ScenarioError(f"{old} is now {new}: the value in {unit}, as the name says "
                                "(CrawlContact's parameters are in SI units: rad, m)")


def parse_range(option: str, text: str | None, default: float | None, low: float, high: float,
                open_ends: bool) -> np.ndarray:
    """Values of ``a:b:n`` (n evenly spaced from a to b) or of one number; ScenarioError else."""
    if text is None:
        return np.array([default])
    parts = text.split(":")
    try:
        numbers = [float(p) for p in parts]
    except ValueError:
        raise ScenarioError(f"{option}: expected a number or a:b:n, got '{text}'") from None
    if len(parts) not in (1, 3) or not all(map(math.isfinite, numbers)):
        raise ScenarioError(f"{option}: expected a number or a:b:n, got '{text}'")
    if len(parts) == 3 and (numbers[2] != int(numbers[2]) or not 1 <= numbers[2] <= MAX_POINTS):
        raise ScenarioError(f"{option}: n in a:b:n must be an integer from 1 to {MAX_POINTS}")
    values = np.linspace(numbers[0], numbers[1], int(numbers[2])) if len(parts) == 3 \
        else np.array(numbers)
    inside = (values > low) & (values < high) if open_ends else (values >= low) & (values <= high)
    if not inside.all():
        bounds = f"({low:g}, {high:g})" if open_ends else f"[{low:g}, {high:g}]"
        raise ScenarioError(f"{option}: values must lie in {bounds}, got '{text}'")
    return values


def speed_map(betas: np.ndarray, dh_mm: float, frequencies: np.ndarray) -> np.ndarray:
    """Steady crawl speed (m/s), one row per inclination (deg), one column per frequency."""
    layouts, drives = [], []
    for beta in betas:
        component = CrawlContact("crawl", {"leg_inclination": math.radians(beta),
                                           "rear_leg_raise": dh_mm * 1e-3})
        layout = side_layout(component.parameters_view)
        layouts += [layout] * len(frequencies)
        drives += [(f, 0.0) for f in frequencies]
    p = component.parameters_view
    laws = AmplitudeLaws(p["lift_per_hz"], p["inertial_vibration"], p["aero_vibration"])
    numerics = Numerics(p["pymunk_step"], p["solver_iterations"], p["collision_slop"],
                        p["sample_interval"])
    values = steady_state(layouts, np.array(drives), laws, p["table_settle_time"],
                          p["table_average_time"], numerics)
    return values[:, 0].reshape(len(betas), len(frequencies))


def table_text(result: dict, dh_mm: float) -> str:
    """The map as a text table, frequencies down, inclinations across."""
    header = "f (Hz)  " + "".join(f"beta {b:5.1f} deg " for b in result["beta_deg"])
    lines = [f"crawl speed, cm/s: symmetric drive (left = right = f, back off), dH = {dh_mm:g} mm",
             header]
    for k, f in enumerate(result["frequency_hz"]):
        lines.append(f"{f:6.2f}  " + "".join(f"{row[k]:14.2f} " for row in result["speed_cmps"]))
    return "\n".join(lines)


def plot_map(result: dict, path: str) -> None:
    """Speed against frequency, one line per inclination, into a PNG (needs matplotlib)."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise ScenarioError("--plot needs matplotlib, which is not installed "
                            "(pip install matplotlib)") from None
    figure, axes = plt.subplots(figsize=(6, 4))
    for beta, row in zip(result["beta_deg"], result["speed_cmps"]):
        axes.plot(result["frequency_hz"], row, marker="o", label=f"beta {beta:.1f} deg")
    axes.set_xlabel("flapping frequency (Hz)")
    axes.set_ylabel("crawl speed (cm/s)")
    axes.grid(True)
    axes.legend()
    try:
        figure.savefig(path, dpi=120)
    except OSError as error:
        raise ScenarioError(f"--plot: cannot write '{path}': {error.strerror}") from None
    finally:
        plt.close(figure)
