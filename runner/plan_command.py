"""``triflap plan FILE.yaml``: plan a minimum-snap trajectory, check it, sample it, plot it.

The plan file is described in ``components.planning.spec``. The command prints the segment
durations, the snap cost and the feasibility (every violated module frequency or tilt limit,
with its time); ``--sample`` adds the state at given times, ``--json`` prints one object::

    {"durations": [...], "snap_cost": x, "feasible": bool, "violations": [...],
     "samples": [{"t": t, "position": [...], "velocity": [...], "acceleration": [...]}]}

Exit codes: 0 planned and feasible; 1 planned but infeasible (the report and one line on stderr
say what would fix it: longer durations, or ``retime: true``), or no plan could be made (an
obstacle that cannot be cleared); 2 bad input (the plan file, an option, or --plot without
matplotlib).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

import numpy as np

from components.planning.feasibility import MODULE_NAMES, Feasibility, Vehicle, Violation, check
from components.planning.minsnap import PlanningError
from components.planning.spec import PlanSpec, read_plan, remedy, solve
from components.planning.trajectory import Trajectory
from components.documents.errors import ScenarioError

FAILED = 1
PLOT_SAMPLES = 1000  # points per curve of the plot


def register(commands: argparse._SubParsersAction) -> None:
    """Add the ``plan`` subcommand."""
    plan = commands.add_parser("plan", help="plan a minimum-snap trajectory through waypoints "
                               "and check it against the robot's limits")
    plan.add_argument("plan_file", metavar="FILE.yaml", help="plan file: waypoints, durations "
                      "(or time_weight), obstacles, clearance, start, end, retime")
    plan.add_argument("--sample", type=_times, default=(), metavar="T1,T2,...",
                      help="also print position, velocity and acceleration at these times (s)")
    plan.add_argument("--json", action="store_true", help="print one JSON object")
    plan.add_argument("--plot", metavar="OUT.png", help="write a figure (needs matplotlib)")
    plan.set_defaults(handler=_plan)


def _times(text: str) -> tuple[float, ...]:
    try:
        times = tuple(float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected times in s like 0,0.5,1, got '{text}'"
                                         ) from None
    if not all(math.isfinite(t) for t in times):
        raise argparse.ArgumentTypeError(f"expected finite times, got '{text}'")
    return times


def _plan(args: argparse.Namespace) -> int:
    spec = read_plan(args.plan_file)
    if args.plot:
        _require_matplotlib()
    try:
        trajectory, stretch = solve(spec)
        report = check(trajectory)
    except PlanningError as error:
        print(f"triflap: {args.plan_file}: no plan: {error}", file=sys.stderr)
        return FAILED
    if args.json:
        print(json.dumps(as_json(trajectory, report, args.sample)))
    else:
        _print_report(args.plan_file, spec, trajectory, stretch, report, args.sample)
    if args.plot:
        plot(trajectory, report, spec, args.plot)
        if not args.json:
            print(f"  wrote {args.plot}")
    if not report.feasible:
        print(f"triflap: {args.plan_file}: infeasible: {len(report.violations)} violations; "
              f"{remedy(spec)}", file=sys.stderr)
        return FAILED
    return 0


def as_json(trajectory: Trajectory, report: Feasibility, times: tuple[float, ...]) -> dict:
    """The --json object: durations, snap cost, feasibility, violations, samples."""
    return {"durations": trajectory.durations.tolist(), "snap_cost": trajectory.snap_cost,
            "feasible": report.feasible,
            "violations": [_violation(v) for v in report.violations],
            "samples": [_sample(trajectory, t) for t in times]}


def _violation(violation: Violation) -> dict[str, Any]:
    tilt = violation.quantity == "tilt"
    scale = math.degrees(1.0) if tilt else 1.0  # degrees in reports
    return {"time": violation.time, "quantity": violation.quantity, "module": violation.module,
            "value": violation.value * scale, "limit": violation.limit * scale,
            "unit": "deg" if tilt else "Hz", "start": violation.start, "end": violation.end}


def _sample(trajectory: Trajectory, t: float) -> dict[str, Any]:
    position, velocity, acceleration = trajectory.sample(t, 3).tolist()
    return {"t": t, "position": position, "velocity": velocity, "acceleration": acceleration}


def _print_report(file: str, spec: PlanSpec, trajectory: Trajectory, stretch: float,
                  report: Feasibility, times: tuple[float, ...]) -> None:
    added = trajectory.segment_count - (len(spec.waypoints) - 1)
    timing = ("given durations" if spec.durations is not None else
              f"time optimised (time weight {spec.time_weight:.3g} m2/s8)")
    print(f"{file}: {trajectory.segment_count} segments, {trajectory.duration:.3f} s, {timing}"
          + (f", {added} waypoints added to clear the obstacles" if added else ""))
    print(f"  durations: {', '.join(f'{d:.3f}' for d in trajectory.durations)} s")
    print(f"  snap cost: {trajectory.snap_cost:.4g} m2/s7")
    if stretch != 1.0:
        print(f"  re-timed: every duration x {stretch:.3f} to be feasible")
    profile = report.profile
    extent = (f"module frequencies {profile.frequencies.min():.2f}..."
              f"{profile.frequencies.max():.2f} Hz, tilt up to "
              f"{math.degrees(profile.tilt.max()):.1f} deg")
    if report.feasible:
        print(f"  feasible: yes ({extent})")
    else:
        print(f"  feasible: no ({extent}); {len(report.violations)} violations:")
        for violation in report.violations:
            print(f"    {violation.describe()}")
    for t in times:
        sample = _sample(trajectory, t)
        print(f"  t = {t:g} s: " + ", ".join(
            f"{key} [{', '.join(f'{v:.4f}' for v in sample[key])}] {unit}"
            for key, unit in (("position", "m"), ("velocity", "m/s"),
                              ("acceleration", "m/s2"))))


def _require_matplotlib() -> None:
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise ScenarioError("--plot needs matplotlib, which is not installed "
                            "(pip install matplotlib)") from None


def plot(trajectory: Trajectory, report: Feasibility, spec: PlanSpec, path: str) -> None:
    """A PNG: top and side views with waypoints and obstacles, frequencies and tilt in time."""
    from matplotlib.figure import Figure
    from matplotlib.patches import Rectangle
    figure = Figure(figsize=(11, 8), layout="constrained")
    top, side, frequency, tilt = figure.subplots(2, 2).ravel()
    points = trajectory.position(np.linspace(0.0, trajectory.duration, PLOT_SAMPLES))
    for axes, (i, j), title in ((top, (0, 1), "top view"), (side, (0, 2), "side view")):
        for box in spec.obstacles:
            for shown, style in ((box, {"color": "0.7"}),
                                 (box.inflated(spec.clearance), {"fill": False, "ls": ":"})):
                axes.add_patch(Rectangle((shown.low[i], shown.low[j]),
                                         shown.high[i] - shown.low[i],
                                         shown.high[j] - shown.low[j], **style))
        axes.plot(points[:, i], points[:, j], label="trajectory")
        axes.plot(*trajectory.waypoints[:, [i, j]].T, "o", mfc="none", label="added waypoints")
        axes.plot(*np.array(spec.waypoints)[:, [i, j]].T, "ko", label="waypoints")
        axes.set(title=title, xlabel="xyz"[i] + " (m)", ylabel="xyz"[j] + " (m)", aspect="equal")
    top.legend()
    profile, limits = report.profile, Vehicle()
    for k, name in enumerate(MODULE_NAMES):
        frequency.plot(profile.times, profile.frequencies[:, k], label=f"f{k + 1} ({name})")
    frequency.axhline(limits.max_frequency, color="r", ls="--", label="limit")
    frequency.axhline(limits.min_frequency, color="r", ls="--")
    frequency.set(title="module frequencies", xlabel="t (s)", ylabel="f (Hz)")
    frequency.legend()
    tilt.plot(profile.times, np.degrees(profile.tilt))
    tilt.axhline(math.degrees(limits.max_tilt), color="r", ls="--")
    tilt.set(title="tilt", xlabel="t (s)", ylabel="tilt (deg)")
    figure.savefig(path, dpi=100)
