"""The figures of what drove the robot and how the run went: module frequencies and
throttles, the battery, the phase and mode timeline, the crawl on the ground, and the signals
picked with ``--signals``."""
from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from components.card import robot
from runner.plots.recording import Recording
from runner.plots.scene import Scene
from runner.plots.style import (MODE_SIGNAL, Skipped, categories, label, shade_phases, shown,
                                time_figure)

MODULES = ("f1 back", "f2 left", "f3 right")
FREQUENCY = "actuator.frequency"
FREQUENCY_COMMAND = ("supervisor.frequency_command", "mixer.frequency_command",
                     "*.frequency_command")
THROTTLE = ("mixer.throttle", "drive.throttle", "*.throttle")
CURRENT = ("battery.current", "actuator.total_current")
CROSSTRACK = "*.crosstrack_error"
CRAWL_SPEED = "crawl.forward_speed"
ON_GROUND = "airframe.on_ground"
CENTI = 100.0  # m to cm: the crawl's report unit
MAX_SIGNAL_AXES = 12
PHASE_RESULT_COLOURS = {True: "tab:green", False: "tab:red"}


def modules_figure(recording: Recording, scene: Scene) -> Figure:
    """Each module's flapping frequency with its command, and the module throttles."""
    rows = [(FREQUENCY, recording.first(*FREQUENCY_COMMAND), "frequency"),
            (recording.first(*THROTTLE), None, "throttle")]
    rows = [row for row in rows if row[0] is not None and recording.has(row[0])]
    if not rows:
        raise Skipped(f"not recorded: {FREQUENCY} or a throttle (*.throttle)")
    figure, axes = time_figure(f"{recording.title}: module frequencies and throttles",
                               len(rows))
    for each, (signal, command, quantity) in zip(axes, rows):
        values = recording.signal(signal)
        for k in range(values.shape[1]):
            line, = each.plot(recording.time, values[:, k], lw=0.9,
                              label=f"{MODULES[k]} ({signal})")
            if command is not None:
                each.plot(recording.time, recording.signal(command)[:, k], "--", lw=0.7,
                          color=line.get_color(), label=f"{MODULES[k]} command")
        if quantity == "frequency":
            each.axhline(robot.MAX_FREQUENCY, color="r", ls=":", lw=0.8, label="_limit")
        each.set_ylabel(label(quantity, recording.unit(signal)))
        each.legend(fontsize=7, loc="upper right", ncol=2)
    shade_phases(axes, recording)
    return figure


def battery_figure(recording: Recording, scene: Scene) -> Figure:
    """The cell's terminal voltage, the current drawn and the charge left."""
    rows = [(signal, quantity) for signal, quantity in
            (("battery.voltage", "voltage"), (recording.first(*CURRENT), "current"),
             ("battery.soc", "charge"))
            if signal is not None and recording.has(signal)]
    if not rows:
        raise Skipped("not recorded: battery.voltage, a current (battery.current, "
                      "actuator.total_current) or battery.soc")
    figure, axes = time_figure(f"{recording.title}: battery voltage, current and charge",
                               len(rows))
    for each, (signal, quantity) in zip(axes, rows):
        values, unit = shown(recording, signal)
        if quantity == "charge":
            values, unit = values * 100.0, "%"
        each.plot(recording.time, values, lw=1.0, label=signal)
        each.set_ylabel(label(quantity, unit))
        each.legend(fontsize=7, loc="upper right")
    shade_phases(axes, recording)
    return figure


def timeline_figure(recording: Recording, scene: Scene) -> Figure:
    """The phases as bars (green: met its end, red: did not, with how it ended) and the mode."""
    phases = [p for p in recording.phases if p.get("start") is not None]
    if not phases:
        raise Skipped("no phase was reached")
    has_mode = recording.has(MODE_SIGNAL)
    figure, axes = time_figure(f"{recording.title}: phases and their results"
                               + (", and the mode" if has_mode else ""), 1 + has_mode)
    bars = axes[0]
    for k, phase in enumerate(phases):
        end = phase["end"] if phase.get("end") is not None else recording.time[-1]
        bars.broken_barh([(phase["start"], end - phase["start"])], (k - 0.4, 0.8),
                         color=PHASE_RESULT_COLOURS[bool(phase["ok"])], alpha=0.7)
        bars.annotate(f" {phase['reason']}", (end, k), va="center", fontsize=7)
    bars.set_yticks(range(len(phases)), [p["name"] for p in phases])
    bars.set_ylim(len(phases) - 0.5, -0.5)
    bars.set_ylabel("phase")
    if has_mode:
        cats = categories(recording)
        axes[1].step(recording.time, cats.of_sample, where="post", lw=1.2)
        axes[1].set_yticks(sorted(cats.names), [cats.names[k] for k in sorted(cats.names)])
        axes[1].set_ylabel("mode")
    return figure


def ground_figure(recording: Recording, scene: Scene) -> Figure:
    """The crawl: its speed and the cross-track error to the ground path."""
    crosstrack = [name for name in recording.signal_names
                  if name.endswith(".crosstrack_error")]
    if not crosstrack and not recording.has(CRAWL_SPEED):
        raise Skipped(f"not a ground run: neither {CRAWL_SPEED} nor a cross-track error "
                      f"({CROSSTRACK}) was recorded")
    speed = _crawl_speed(recording)
    rows = (speed is not None) + bool(crosstrack)
    figure, axes = time_figure(f"{recording.title}: crawl speed and cross-track error", rows)
    if speed is not None:
        values, source = speed
        axes[0].plot(recording.time, values * CENTI, lw=0.9, label=source)
        axes[0].set_ylabel(label("crawl speed", "cm/s"))
        axes[0].legend(fontsize=7, loc="upper right")
    for name in crosstrack:
        axes[-1].plot(recording.time, recording.signal(name) * CENTI, lw=0.9, label=name)
    if crosstrack:
        axes[-1].set_ylabel(label("cross-track error", "cm"))
        axes[-1].legend(fontsize=7, loc="upper right")
    shade_phases(axes, recording)
    return figure


def _crawl_speed(recording: Recording) -> tuple[np.ndarray, str] | None:
    """The crawl's forward speed, else the horizontal speed while on the ground (NaN in the
    air); with where it came from."""
    if recording.has(CRAWL_SPEED):
        return recording.signal(CRAWL_SPEED), CRAWL_SPEED
    if not (recording.has("airframe.velocity") and recording.has(ON_GROUND)):
        return None
    horizontal = np.linalg.norm(recording.signal("airframe.velocity")[:, :2], axis=1)
    on_ground = recording.signal(ON_GROUND) > 0.5
    if not on_ground.any():
        return None
    return np.where(on_ground, horizontal, np.nan), "horizontal speed on the ground"


def signals_figure(recording: Recording, scene: Scene) -> Figure:
    """Each signal picked with --signals on its own time axes (vectors by element)."""
    names = recording.signal_names[:MAX_SIGNAL_AXES]
    if not names:
        raise Skipped("no recorded signal matches --signals")
    figure, axes = time_figure(f"{recording.title}: selected signals", len(names))
    for each, name in zip(axes, names):
        values, unit = shown(recording, name)
        values = values.reshape(len(recording.time), -1)
        for k in range(values.shape[1]):
            each.plot(recording.time, values[:, k], lw=0.9,
                      label=name if values.shape[1] == 1 else f"{name}[{k + 1}]")
        each.set_ylabel(label(name.split(".")[-1], unit))
        each.legend(fontsize=7, loc="upper right", ncol=3)
    shade_phases(axes, recording)
    return figure
