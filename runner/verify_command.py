"""``triflap verify [SCENARIO]``: the flight controllers' sampled closed loop at hover, checked
over a parameter box (method: ``runner.analysis.hover_loop``).

Without SCENARIO both controllers are verified with the robot card's gains: the remote-control
cascade (PositionController -> AttitudeController) and the SE(3) law. With one, the scenario's
own: a Se3Controller, and/or a PositionController with an AttitudeController (wired as the
scenario wires them), with its airframe, actuator and mixer parameters and its control period
(step x every). For each: the spectral radius of the closed loop, its slowest mode, the modes
left out as uncontrolled by design (yaw, a horizontal position whose loop is open), and the
gain and phase margins per axis; then the same at the 16 vertices of the box (mass +-10 %,
inertia +-30 %, k_F +-10 %, with and without one extra sample of delay) with the worst values
and where they occur. ``--json`` prints::

    {"controllers": {"cascade": {"nominal": {...}, "box": {...}, "stable": bool}, ...}}

A margin is null when the loop never reaches that crossover (an infinite margin).

Exit codes: 0 stable at every point of the box; 1 unstable somewhere (a counted mode with
|z| >= 1); 2 bad input (a missing or invalid scenario, one without a known flight controller).
"""
from __future__ import annotations

import argparse
import json
import math
from dataclasses import asdict
from typing import Any

from runner.analysis.hover_loop import (AXES, HOVER_HEIGHT, BoxPoint, ControlSetup, Wire,
                                        default_setups, verify)
from runner.analysis.linear import Mode, PointResult, Verification
from components.documents.errors import Location
from runner.scenario import load_scenario
from runner.specs import ComponentSpec, ConnectionSpec, Scenario

FAILED = 1
SE3, POSITION, ATTITUDE = "Se3Controller", "PositionController", "AttitudeController"
MILLISECONDS = 1000.0


def register(commands: argparse._SubParsersAction) -> None:
    """Add the ``verify`` subcommand."""
    verify_parser = commands.add_parser(
        "verify", help="check the flight controllers' closed loop at hover: spectral radius, "
        "slowest mode, margins per axis, over a mass/inertia/k_F/delay box")
    verify_parser.add_argument("scenario", nargs="?", help="scenario whose controllers to "
                               "verify (default: the cascade and SE(3) with the card's gains)")
    verify_parser.add_argument("--json", action="store_true", help="print one JSON object")
    verify_parser.set_defaults(handler=_verify)


def _verify(args: argparse.Namespace) -> int:
    scenario = None if args.scenario is None else load_scenario(args.scenario)
    setups = default_setups() if scenario is None else setups_of(scenario)
    try:
        results = [verify(setup) for setup in setups]
    except ValueError as error:  # a controller refusing its parameters, or no hover trim
        raise Location(scenario.file if scenario else "verify", 1, "components").error(
            str(error)) from None
    if args.json:
        print(json.dumps(as_json(results)))
    else:
        for setup, result in zip(setups, results):
            print_report(setup, result)
    return 0 if all(r.stable for r in results) else FAILED


# ----- scenario -> setups ------------------------------------------------------------------------
def setups_of(scenario: Scenario) -> list[ControlSetup]:
    """The flight controllers of a scenario, with its plant; ScenarioError when it has none."""
    first: dict[str, ComponentSpec] = {}
    for spec in scenario.components.values():
        first.setdefault(spec.type_name, spec)
    params = {kind: dict(first[kind].params) if kind in first else {}
              for kind in ("Airframe", "Mixer", "FlappingActuator")}
    plant = {"airframe": params["Airframe"], "mixer": params["Mixer"]}
    if "lift_per_hz" in params["FlappingActuator"]:
        plant["lift_per_hz"] = params["FlappingActuator"]["lift_per_hz"]
    setups = []
    if POSITION in first and ATTITUDE in first:
        position, attitude = first[POSITION], first[ATTITUDE]
        if position.every != attitude.every:
            raise position.location.error("verify needs the cascade's two controllers on one "
                                          f"rate (every: {position.every}, {attitude.every})")
        wires = tuple(_wire(c) for c in scenario.connections
                      if (c.source.instance, c.target.instance) == (position.name, attitude.name))
        setups.append(ControlSetup("cascade", tuple((s.name, s.type_name, dict(s.params))
                                                    for s in (position, attitude)), wires,
                                   period=scenario.step * attitude.every, **plant))
    if SE3 in first:
        se3 = first[SE3]
        setups.append(ControlSetup("se3", ((se3.name, SE3, dict(se3.params)),),
                                   period=scenario.step * se3.every, **plant))
    if not setups:
        raise Location(scenario.file, 1, "components").error(
            f"no flight controller to verify: expected a {SE3}, or a {POSITION} with an "
            f"{ATTITUDE}")
    return setups


def _wire(connection: ConnectionSpec) -> Wire:
    source, target = connection.source, connection.target
    return Wire(source.instance, source.variable, target.instance, target.variable,
                None if source.element is None else source.element - 1,
                None if target.element is None else target.element - 1)


# ----- JSON --------------------------------------------------------------------------------------
def _finite(value: float) -> float | None:
    return value if math.isfinite(value) else None


def _point(point: BoxPoint) -> dict[str, Any]:
    return {"mass": point.mass, "inertia": point.inertia, "lift_per_hz": point.lift_per_hz,
            "delay_samples": point.delay, "label": point.describe()}


def _mode(mode: Mode | None, period: float) -> dict[str, Any] | None:
    if mode is None:
        return None
    return {"z": [mode.z.real, mode.z.imag], "magnitude": abs(mode.z),
            "time_constant_s": _finite(mode.time_constant(period)),
            "frequency_rad_s": mode.frequency(period), "states": list(mode.states)}


def _nominal(result: PointResult) -> dict[str, Any]:
    return {"point": _point(result.point), "period_s": result.period,
            "hover_height_m": HOVER_HEIGHT, "spectral_radius": result.spectral_radius,
            "stable": result.stable, "slowest_mode": _mode(result.slowest, result.period),
            "uncontrolled_modes": [_mode(m, result.period) for m in result.uncontrolled],
            "margins": {axis: asdict(m) for axis, m in result.margins.items()}}


def _worst(value: float | None, result: PointResult | None) -> dict[str, Any]:
    return {"value": value, "point": None if result is None else _point(result.point)}


def _box(verification: Verification) -> dict[str, Any]:
    worst = verification.worst_spectral_radius()
    return {"points": [{"point": _point(r.point), "spectral_radius": r.spectral_radius,
                        "stable": r.stable} for r in verification.results],
            "worst_spectral_radius": _worst(worst.spectral_radius, worst),
            "worst_margins": {axis: {key: _worst(*verification.worst_margin(axis, key))
                                     for key in ("gain_margin_db", "phase_margin_deg")}
                              for axis in AXES},
            "unstable_points": [_point(r.point) for r in verification.results if not r.stable]}


def as_json(results: list[Verification]) -> dict[str, Any]:
    """The --json object."""
    return {"controllers": {v.name: {"nominal": _nominal(v.nominal), "box": _box(v),
                                     "stable": v.stable} for v in results}}


# ----- table -------------------------------------------------------------------------------------
def _number(value: float | None, width: int = 8, digits: int = 1, none: str = "inf") -> str:
    """A right-aligned figure; ``none`` (an infinite margin by default) when there is none."""
    return f"{none:>{width}s}" if value is None else f"{value:{width}.{digits}f}"


def _describe_mode(mode: Mode, period: float) -> str:
    tau = mode.time_constant(period)
    oscillation = f", {mode.frequency(period):.2f} rad/s" if mode.z.imag else ""
    return (f"|z| {abs(mode.z):.5f} (tau {tau:.3g} s{oscillation}): "
            + ", ".join(mode.states))


def _print_margins(result: PointResult) -> None:
    print(f"    {'axis':9s} {'GM dB':>8s} {'at rad/s':>9s} {'GM- dB':>8s} {'PM deg':>8s} "
          f"{'at rad/s':>9s}")
    for axis, m in result.margins.items():
        if not m.closed:
            print(f"    {axis:9s} loop open (no feedback on this axis)")
            continue
        print(f"    {axis:9s} {_number(m.gain_margin_db)} {_number(m.phase_crossover_rad_s, 9, 2)} "
              f"{_number(m.gain_reduction_db, none='-')} {_number(m.phase_margin_deg)} "
              f"{_number(m.gain_crossover_rad_s, 9, 2)}")


def _print_box(verification: Verification) -> None:
    worst = verification.worst_spectral_radius()
    print(f"  box, {len(verification.results)} points (nominal and the vertices of mass "
          "+-10 %, inertia +-30 %, k_F +-10 %, delay +0/+1 sample):")
    print(f"    worst spectral radius {worst.spectral_radius:.5f} at {worst.point.describe()}")
    for axis in AXES:
        gain, at_gain = verification.worst_margin(axis, "gain_margin_db")
        phase, at_phase = verification.worst_margin(axis, "phase_margin_deg")
        if at_gain is None and at_phase is None:
            continue
        print(f"    {axis:9s} worst GM {_number(gain, 6)} dB"
              + (f" ({at_gain.point.describe()})" if at_gain else "")
              + f"; worst PM {_number(phase, 6)} deg"
              + (f" ({at_phase.point.describe()})" if at_phase else ""))
    for result in verification.results:
        if not result.stable:
            print(f"    UNSTABLE at {result.point.describe()}: "
                  + _describe_mode(result.slowest, result.period))


def print_report(setup: ControlSetup, verification: Verification) -> None:
    """The readable table of one controller."""
    nominal = verification.nominal
    chain = " -> ".join(f"{kind} '{name}'" for name, kind, _ in setup.controllers)
    print(f"{setup.name}: {chain}; control period {setup.period * MILLISECONDS:g} ms, "
          "linearised at hover out of ground contact (the same loop at any height in the air)")
    print(f"  nominal: spectral radius {nominal.spectral_radius:.5f} "
          f"({'stable' if nominal.stable else 'UNSTABLE'})")
    if nominal.slowest is not None:
        print(f"    slowest mode {_describe_mode(nominal.slowest, nominal.period)}")
    for mode in nominal.uncontrolled:
        print(f"    not counted (uncontrolled by design) z = {mode.z.real:.6f}: "
              + ", ".join(mode.states))
    _print_margins(nominal)
    _print_box(verification)
    print(f"  stable over the box: {'yes' if verification.stable else 'NO'}")
