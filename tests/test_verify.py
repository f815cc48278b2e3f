"""``triflap verify``: the sampled closed loop at hover, its margins, and the parameter box."""
from __future__ import annotations

import contextlib
import dataclasses
import io
import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from components.models import rigid_body as model
from components.card import robot
from components.plant.airframe import Airframe
from runner.analysis.hover_loop import (AXES, BoxPoint, ControlSetup, DigitalController, MixerMap,
                                        box_points, default_setups, hover_lifts, hover_plant,
                                        verify)
from runner.analysis.linear import SampledLoop, margins, zero_order_hold
from runner.cli import main
from runner.scenario import load_scenario
from runner.verify_command import setups_of

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
H = 1.0 / robot.CONTROL_RATE
# The figures `triflap verify --json` gives with the card's gains, pinned beside the stability
# bounds so a change that moves them shows. Linear algebra and root finding on a deterministic
# linearisation: rel 1e-6 allows rounding-level changes only.
PIN = 1e-6
NOMINAL = {  # controller -> spectral radius, slowest time constant (s), and per axis:
    # (phase margin deg, gain margin dB, gain crossover rad/s, phase crossover rad/s)
    "cascade": {"spectral_radius": 0.9959226431055391, "time_constant_s": 2.4475658107670957,
                "altitude": (72.50887445497833, 34.15374687627741, 3.9031697733636603,
                             68.62595114768371),
                "roll": (37.85153241809852, 19.158716336595386, 18.437521443798982,
                         100.1232361694389),
                "pitch": (37.85152539177668, 19.158718602636807, 18.437516934882023,
                          100.12323530996294),
                "x": (82.52670322839809, 14.64858134590471, 1.6666213147005347,
                      11.556541995934335),
                "y": (82.52670317155199, 14.648583778175672, 1.6666213157187015,
                      11.556542708426482)},
    "se3": {"spectral_radius": 0.9932490501414081, "time_constant_s": 1.4762673921858558,
            "altitude": (84.07265520858041, 34.46272961380978, 3.8342974289680187,
                         69.72181067812731),
            "roll": (48.57913238537894, 24.495932629031458, 9.968505811788065,
                     64.94050727721739),
            "pitch": (48.57912911520499, 24.495934697878962, 9.968503496365237,
                      64.94050600012334),
            "x": (75.27656232359466, 14.26439550456173, 1.6831325940944777, 6.2350329126740744),
            "y": (75.27656241764052, 14.264397948296581, 1.683132573123038, 6.235033592990407)},
}
BOX_WORST = {  # controller -> worst spectral radius, and per axis (phase margin, gain margin)
    "cascade": {"spectral_radius": 0.99620002031035,
                "altitude": (68.1651756577337, 23.108720963602988),
                "roll": (21.126949635852995, 6.222050461203617),
                "pitch": (21.126940566936135, 6.222052610298224),
                "x": (79.42491621635617, 10.483178801171448),
                "y": (79.42491618259241, 10.483182385204907)},
    "se3": {"spectral_radius": 0.9936683935330322,
            "altitude": (79.55723944368765, 23.433913072189835),
            "roll": (35.83508636929222, 11.159384814737711),
            "pitch": (35.83508761921836, 11.159386692145098),
            "x": (69.31226341843262, 11.196527086497436),
            "y": (69.3122639158213, 11.196529655767822)},
}


@pytest.fixture(scope="module")
def default_report() -> tuple[int, dict]:
    """``triflap verify --json`` with the card's gains: (exit code, parsed output)."""
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        code = main(["verify", "--json"])
    return code, json.loads(out.getvalue())


def cascade_with(**attitude_params) -> ControlSetup:
    """The default cascade with some attitude-controller parameters replaced."""
    cascade = default_setups()[0]
    return dataclasses.replace(cascade, controllers=(
        cascade.controllers[0], ("attitude", "AttitudeController", attitude_params)))


# ----- the default gains -------------------------------------------------------------------------
def test_default_gains_are_stable_nominally_and_over_the_box(default_report):
    code, report = default_report
    assert code == 0
    assert set(report["controllers"]) == {"cascade", "se3"}
    for name, result in report["controllers"].items():
        assert result["stable"], name
        assert 0.9 < result["nominal"]["spectral_radius"] < 1.0, name
        assert result["box"]["worst_spectral_radius"]["value"] < 1.0, name
        assert not result["box"]["unstable_points"], name
        for axis, margin in result["nominal"]["margins"].items():
            assert margin["closed"], (name, axis)
            assert margin["phase_margin_deg"] > 30.0 and margin["gain_margin_db"] > 6.0, (
                name, axis)


def test_default_gains_give_the_pinned_spectral_radii_and_margins(default_report):
    _, report = default_report
    for name, result in report["controllers"].items():
        nominal, box, pinned, worst = (result["nominal"], result["box"], NOMINAL[name],
                                       BOX_WORST[name])
        assert nominal["spectral_radius"] == pytest.approx(pinned["spectral_radius"], rel=PIN)
        assert nominal["slowest_mode"]["time_constant_s"] == pytest.approx(
            pinned["time_constant_s"], rel=PIN), name
        assert box["worst_spectral_radius"]["value"] == pytest.approx(worst["spectral_radius"],
                                                                      rel=PIN), name
        for axis in AXES:
            margin = nominal["margins"][axis]
            found = (margin["phase_margin_deg"], margin["gain_margin_db"],
                     margin["gain_crossover_rad_s"], margin["phase_crossover_rad_s"])
            assert found == pytest.approx(pinned[axis], rel=PIN), (name, axis)
            worst_margins = box["worst_margins"][axis]
            found = (worst_margins["phase_margin_deg"]["value"],
                     worst_margins["gain_margin_db"]["value"])
            assert found == pytest.approx(worst[axis], rel=PIN), (name, axis)


def test_json_keys(default_report):
    _, report = default_report
    for result in report["controllers"].values():
        assert set(result) == {"nominal", "box", "stable"}
        nominal, box = result["nominal"], result["box"]
        assert {"spectral_radius", "slowest_mode", "uncontrolled_modes", "margins",
                "period_s", "stable"} <= set(nominal)
        assert {"magnitude", "time_constant_s", "states", "z"} <= set(nominal["slowest_mode"])
        assert set(nominal["margins"]) == set(AXES) == {"altitude", "roll", "pitch", "x", "y"}
        assert {"gain_margin_db", "phase_crossover_rad_s", "phase_margin_deg",
                "gain_crossover_rad_s"} <= set(nominal["margins"]["roll"])
        assert len(box["points"]) == 17
        assert set(box["worst_margins"]["pitch"]) == {"gain_margin_db", "phase_margin_deg"}
        assert {"value", "point"} == set(box["worst_spectral_radius"])


def test_yaw_is_reported_and_not_counted(default_report):
    _, report = default_report
    for result in report["controllers"].values():
        (yaw,) = result["nominal"]["uncontrolled_modes"]
        assert yaw["states"][0] == "yaw (q_z)" and abs(yaw["magnitude"] - 1.0) < 1e-6
        assert result["nominal"]["slowest_mode"]["magnitude"] < 1.0


def test_table_by_default(cli):
    code, out, _ = cli("verify", SCENARIOS / "track.yaml")
    assert code == 0
    assert "se3: Se3Controller 'se3'" in out and "cascade" not in out
    assert "stable over the box: yes" in out and "not counted" in out
    # the label says where the loop is linearised, not a height the scenario never flies at
    assert "out of ground contact" in out and "hover at 10 m" not in out


def test_open_horizontal_loops_of_the_hover_scenario_are_excluded_not_unstable():
    (setup,) = setups_of(load_scenario(SCENARIOS / "hover.yaml"))
    # hover.yaml wires only the lift; the attitude setpoints stay at 0
    assert [w.input for w in setup.wires] == ["thrust_command"]
    result = verify(setup, [BoxPoint()]).nominal
    assert result.stable
    free = {mode.states[0] for mode in result.uncontrolled}
    assert free == {"yaw (q_z)", "position x", "position y"}
    assert not result.margins["x"].closed and result.margins["altitude"].closed
    # the model's figures, pinned (rel 1e-6: see PIN)
    assert result.spectral_radius == pytest.approx(0.9893897876434784, rel=PIN)
    for axis, pinned in (("altitude", (72.50887445497833, 34.15374687627748)),
                         ("roll", (38.49656586077728, 19.149481157284217)),
                         ("pitch", (38.49656007877547, 19.14948342309732))):
        margin = result.margins[axis]
        assert (margin.phase_margin_deg, margin.gain_margin_db) == pytest.approx(pinned,
                                                                                 rel=PIN)


# ----- flagged instabilities and bad input -------------------------------------------------------
def test_a_rate_gain_twenty_times_too_large_fails_with_exit_1(cli, scenario_file):
    gain = 20 * robot.ATTITUDE_RATE_KP
    path = scenario_file(f"""
        name: too_fast
        extends: {SCENARIOS / 'flight.yaml'}
        components:
          attitude: {{params: {{rate_kp: [{gain}, {gain}]}}}}
        """)
    code, out, _ = cli("verify", path)
    assert code == 1
    assert "UNSTABLE" in out and "stable over the box: NO" in out


def test_a_negative_rate_gain_is_unstable():
    result = verify(cascade_with(rate_kp=(-robot.ATTITUDE_RATE_KP,) * 2), [BoxPoint()])
    assert not result.stable and result.nominal.spectral_radius > 1.0
    assert result.nominal.margins["roll"].phase_margin_deg < 0.0
    # the model's figures, pinned (rel 1e-6: see PIN)
    assert result.nominal.spectral_radius == pytest.approx(1.1346383418141026, rel=PIN)
    assert result.nominal.margins["roll"].phase_margin_deg == pytest.approx(-163.56546549458992,
                                                                            rel=PIN)


def test_missing_scenario_exits_2(cli, tmp_path):
    code, _, err = cli("verify", tmp_path / "missing.yaml")
    assert code == 2 and "not found" in err


def test_a_controller_refusing_its_parameters_exits_2(cli, scenario_file):
    path = scenario_file(f"""
        name: bad_filter
        extends: {SCENARIOS / 'flight.yaml'}
        components:
          attitude: {{params: {{derivative_filter: -1.0}}}}
        """)
    code, out, err = cli("verify", path)
    assert code == 2 and "derivative_filter" in err and "Traceback" not in err + out


def test_scenario_without_a_flight_controller_exits_2(cli):
    code, _, err = cli("verify", SCENARIOS / "thrust_bench.yaml")
    assert code == 2 and "no flight controller" in err


# ----- the method on known loops -----------------------------------------------------------------
def test_zero_order_hold_of_a_double_integrator_is_exact():
    inertia = 2.0
    phi, gamma = zero_order_hold(np.array([[0.0, 1.0], [0.0, 0.0]]),
                                 np.array([[0.0], [1.0 / inertia]]), H)
    np.testing.assert_allclose(phi, [[1.0, H], [0.0, 1.0]], atol=1e-15)
    np.testing.assert_allclose(gamma.ravel(), [H * H / (2 * inertia), H / inertia], atol=1e-15)


@pytest.mark.parametrize("delay", [0, 1])
def test_margins_of_a_rate_loop_on_a_double_integrator_match_the_analytic(delay):
    """u = -k J w on J theta'' = u held over h: L(z) = k h / (z^delay (z - 1)).

    |L| = k h / (2 sin(wh / 2)) crosses 1 at wh = 2 asin(k h / 2); arg L = -90 deg - (delay +
    1/2) wh, so PM = 90 deg - (delay + 1/2) w_c h; the phase crossover is at wh = pi / (2 delay
    + 1), where GM = 2 sin(pi / (4 delay + 2)) / (k h).
    """
    inertia, gain = 2.0, 20.0
    phi, gamma = zero_order_hold(np.array([[0.0, 1.0], [0.0, 0.0]]),
                                 np.array([[0.0], [1.0 / inertia]]), H)
    c = np.array([[0.0, 1.0]])
    if delay:  # the command waits one sample in a register
        phi = np.block([[phi, gamma], [np.zeros((1, 3))]])
        gamma, c = np.array([[0.0], [0.0], [1.0]]), np.array([[0.0, 1.0, 0.0]])
    loop = SampledLoop(phi, gamma, c, np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)),
                       np.array([[-gain * inertia]]))
    found = margins(*loop.cut_command([0]), H)
    crossing = 2.0 * math.asin(gain * H / 2.0)
    phase_crossing = math.pi / (2 * delay + 1)
    assert found.gain_crossover_rad_s == pytest.approx(crossing / H, rel=1e-6)
    assert found.phase_margin_deg == pytest.approx(90.0 - math.degrees((delay + 0.5) * crossing),
                                                   abs=1e-4)
    assert found.phase_crossover_rad_s == pytest.approx(phase_crossing / H, rel=1e-6)
    assert found.gain_margin_db == pytest.approx(
        20.0 * math.log10(2.0 * math.sin(phase_crossing / 2.0) / (gain * H)), abs=1e-4)
    assert found.gain_reduction_db is None


def test_box_is_the_nominal_point_and_16_vertices():
    points = box_points()
    assert points[0] == BoxPoint() and len(set(points)) == 17
    assert {p.mass for p in points[1:]} == {0.9, 1.1} and {p.delay for p in points} == {0, 1}
    assert {round(p.inertia, 6) for p in points[1:]} == {0.7, 1.3}
    assert points[-1].describe() == "mass +10 %, inertia +30 %, k_F +10 %, delay +1"


def test_hover_is_an_equilibrium_of_the_casadi_model():
    frame = Airframe("airframe")
    prm = frame.model_parameters()
    lifts = hover_lifts(prm["module_points"], frame.mass * frame.gravity)
    assert lifts == pytest.approx([robot.HOVER_LIFT] * 3, rel=1e-12)
    x0 = model.rigid_state([0, 0, 10.0], [0, 0, 0], [1, 0, 0, 0], [0, 0, 0])
    u0 = np.zeros(model.size(model.INPUTS))
    u0[:3] = lifts
    rate = np.asarray(model.dynamics()(x0, u0, model.pack(model.PARAMETERS, prm))).ravel()
    assert np.max(np.abs(rate)) < 1e-12


def test_controller_memory_is_found_without_knowing_the_pid():
    cascade, se3 = default_setups()
    hover = hover_plant(cascade, BoxPoint()).output0
    assert DigitalController(se3, hover).memory.get().size == 0  # a static law
    memory = DigitalController(cascade, hover).memory.get()
    # angle I and position I have k_i = 0 and never move: only the rate and velocity integrals,
    # the derivative filters and the previous samples remain
    assert 0 < memory.size < 40


def in_the_air(rigid: np.ndarray) -> np.ndarray:
    """The model's full state of these rigid-body states (bristles relaxed: they act on nothing
    in the air)."""
    return model.rigid_state(rigid[:3], rigid[3:6], rigid[6:10], rigid[10:13])


def rigid_rates(rigid: np.ndarray, u: np.ndarray, prm: np.ndarray) -> np.ndarray:
    """The rigid-body part of the model's state derivative."""
    return np.asarray(model.dynamics()(in_the_air(rigid), u, prm)).ravel()[:model.RIGID_STATES]


def test_linear_loop_predicts_the_components_on_the_nonlinear_plant():
    """20 samples of the real controllers on the CasADi rigid body and the module lag, from
    a small roll-rate and height error, against the linear closed loop."""
    setup = default_setups()[0]
    plant, mixer = hover_plant(setup, BoxPoint()), MixerMap(setup.mixer)
    controller = DigitalController(setup, plant.output0)
    z = controller.state0
    az, bz, cz, dz = controller.linearise(z, plant.output0)
    loop = SampledLoop(plant.phi, plant.gamma @ mixer.matrix(controller.step(z, plant.output0)[1]),
                       plant.output, az, bz, cz, dz)
    prm = model.pack(model.PARAMETERS, Airframe("airframe").model_parameters())
    start = np.concatenate([[0, 0, 10.0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0], plant.frequencies])
    error = np.zeros(start.size)
    error[[2, 10]] = 0.01, 0.02  # 1 cm high, rolling at 0.02 rad/s
    state, linear = start + error, np.concatenate([error, np.zeros(z.size)])

    def motion(t, s, command):
        u = np.zeros(model.size(model.INPUTS))
        u[:3] = setup.lift_per_hz * s[13:]
        return np.concatenate([rigid_rates(s[:13], u, prm),
                               (command - s[13:]) / setup.spin_up_time])
    for _ in range(20):
        y = np.asarray(model.output_map()(in_the_air(state[:13]),
                                          np.zeros(model.size(model.INPUTS)), prm)).ravel()
        z, command = controller.step(z, y)
        state = solve_ivp(motion, (0.0, H), state, args=(mixer(command),), rtol=1e-10,
                          atol=1e-12).y[:, -1]
        linear = loop.matrix() @ linear
    np.testing.assert_allclose(state - start, linear[:start.size], atol=2e-5)
