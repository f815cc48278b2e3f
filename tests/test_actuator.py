"""FlappingActuator: map fit, spin-up, stall, voltage, currents, hover and crawl endurance."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import least_squares

from components.card import robot as card
from components.control.mixer import FrequencyDrive
from components.plant.actuator import FlappingActuator
from components.plant.battery import Battery

# Pinned figures of the model (beside the bounds from the card and docs/robot.md): the module's
# exact first-order solution and the cell's charge balance are deterministic, so rel 1e-6
# allows rounding-level changes only.
PIN = 1e-6

def actuator(**params) -> FlappingActuator:
    """A FlappingActuator set up and initialised at t0 = 0."""
    component = FlappingActuator(params=params)
    component.setup(0.0)
    component.initialize()
    return component


def steady_frequencies(throttle: float, voltage: float = card.REFERENCE_VOLTAGE,
                       load: float = 0.0) -> np.ndarray:
    """Frequencies after 3 s (75 spin-up time constants) at constant inputs, from rest."""
    component = actuator()
    component.throttle = (throttle,) * 3
    component.voltage = voltage
    component.load_torque = (load,) * 3
    component.do_step(0.0, 3.0)
    return component.frequency.copy()


def map_frequency(throttle: np.ndarray) -> np.ndarray:
    """docs/robot.md's quadratic throttle map, zero below its root."""
    return np.maximum(np.polyval(card.THROTTLE_MAP, throttle), 0.0)


# ----- throttle map -------------------------------------------------------------------------
def test_steady_state_reproduces_the_throttle_map_at_the_reference_voltage():
    throttles = np.linspace(card.THROTTLE_MAP_ZERO, 1.0, 81)
    simulated = np.array([steady_frequencies(thr)[0] for thr in throttles])
    error = simulated - map_frequency(throttles)
    assert np.max(np.abs(error)) < 0.3
    assert np.sqrt(np.mean(error ** 2)) < 0.1
    # the model's fit error to the map, pinned: Hz, max and RMS over the 81 throttles
    assert np.max(np.abs(error)) == pytest.approx(0.2624392496747845, rel=PIN)
    assert np.sqrt(np.mean(error ** 2)) == pytest.approx(0.0763650906091205, rel=PIN)
    assert steady_frequencies(0.15)[0] == 0.0  # dead zone: friction holds the crank


def test_card_constants_are_the_documented_least_squares_fit():
    """Re-run the card's fit: f = (d - c0 (1 + s d^2)) / (b + c1 (1 + s d^2)) at v = 1."""
    throttles = np.linspace(card.THROTTLE_MAP_ZERO, 1.0, 161)
    share = card.MOTOR_AERO_TORQUE_SHARE

    def residual(q: np.ndarray) -> np.ndarray:
        b, c0, s = q
        c1 = c0 * share / ((1.0 - share) * card.HOVER_FREQUENCY)
        r = 1.0 + s * throttles ** 2
        model = np.maximum((throttles - c0 * r) / (b + c1 * r), 0.0)
        return model - map_frequency(throttles)

    fit = least_squares(residual, [0.01, 0.2, 1.0], bounds=([0, 0, 0], [1, 1, 10]),
                        xtol=1e-14, ftol=1e-14)
    card_values = [card.MOTOR_FIT_BACK_EMF, card.MOTOR_FIT_FRICTION, card.MOTOR_FIT_SUPPLY_RATIO]
    assert fit.x == pytest.approx(card_values, rel=1e-4)


def test_full_throttle_on_a_full_cell_gives_the_max_frequency():
    component, battery = coupled()
    component.throttle = (1.0, 1.0, 1.0)
    for _ in range(50):  # 0.5 s: 12 time constants, 0.25 % of the charge
        step(component, battery, 0.01)
    assert component.frequency == pytest.approx([card.MAX_FREQUENCY] * 3, abs=0.1)
    assert component.frequency == pytest.approx([25.035615998103484] * 3, rel=PIN)  # model's


# ----- dynamics -----------------------------------------------------------------------------
def test_spin_up_is_first_order_with_the_documented_time_constant():
    component = actuator()
    component.throttle = (card.HOVER_THROTTLE,) * 3
    dt = 1.0e-4
    times = np.arange(1, 4001) * dt
    trace = []
    for t in times:
        component.do_step(t - dt, dt)
        trace.append(component.frequency[0])
    trace = np.array(trace)
    final = steady_frequencies(card.HOVER_THROTTLE)[0]
    measured = np.interp(1.0 - math.exp(-1.0), trace / final, times)
    assert measured == pytest.approx(card.SPIN_UP_TIME_CONSTANT, rel=0.01)
    assert measured == pytest.approx(0.040086584489765174, rel=PIN)  # the model's, s
    assert final == pytest.approx(17.338078015668962, rel=PIN)  # Hz, at the hover throttle
    assert 0.02 < card.SPIN_UP_TIME_CONSTANT < 0.08  # tens of ms for a geared micro drive


def test_the_exact_solution_does_not_depend_on_the_step():
    coarse, fine = actuator(), actuator()
    for component in (coarse, fine):
        component.throttle = (0.3, 0.6, 1.0)
    coarse.do_step(0.0, 0.1)
    for k in range(100):
        fine.do_step(k * 1e-3, 1e-3)
    assert coarse.frequency == pytest.approx(fine.frequency, rel=1e-9)
    assert coarse.crank_angle == pytest.approx(fine.crank_angle, rel=1e-9)


def test_coasting_down_after_the_throttle_is_cut():
    component = actuator(initial_frequency=(20.0, 20.0, 20.0))
    component.throttle = (0.0, 0.3, 0.6)
    component.do_step(0.0, 0.02)
    assert np.all(component.frequency < 20.0)
    assert component.frequency == pytest.approx(  # the model's coast-down, Hz after 20 ms
        [7.935231335458863, 13.597472556192587, 19.554197978940504], rel=PIN)
    assert component.current[0] == 0.0  # no duty, no current
    component.do_step(0.02, 2.0)
    assert component.frequency[0] == 0.0  # friction stops a crank without drive
    assert component.frequency[1] == pytest.approx(5.810598366621886, rel=PIN)  # the model's
    assert component.frequency[2] == pytest.approx(steady_frequencies(0.6)[0], rel=1e-9)


def test_large_load_torque_stalls_the_module_and_its_lift():
    component = actuator(initial_frequency=(17.3, 17.3, 17.3))
    component.throttle = (1.0, 1.0, 1.0)
    component.load_torque = (0.02, 0.0, -0.02)  # above the drive's stall torque, either sign
    component.do_step(0.0, 0.5)
    assert component.frequency[[0, 2]].tolist() == [0.0, 0.0]
    assert component.lift[[0, 2]].tolist() == [0.0, 0.0]
    assert component.radial_vibration[[0, 2]].tolist() == [0.0, 0.0]
    assert component.lift_fluctuation[[0, 2]].tolist() == [0.0, 0.0]
    assert component.frequency[1] > 20.0
    assert component.frequency[1] == pytest.approx(24.751540332213164, rel=PIN)  # the model's
    component.do_step(0.5, 0.5)  # stays stalled while the load holds
    assert component.frequency[0] == 0.0
    component.load_torque = (0.0, 0.0, 0.0)
    component.do_step(1.0, 0.5)
    assert component.frequency[0] > 20.0  # and restarts once it is released
    assert component.frequency == pytest.approx(  # the model's, Hz 0.5 s after the release
        [24.74945359637206, 24.752439249661702, 24.74945359637206], rel=PIN)


def test_moderate_load_torque_slows_the_module():
    free, loaded = steady_frequencies(0.7)[0], steady_frequencies(0.7, load=2e-3)[0]
    assert 0.0 < loaded < free - 1.0
    assert (free, loaded) == pytest.approx((21.41817975058654, 16.062845849024566), rel=PIN)


def test_lower_supply_voltage_lowers_the_frequency():
    voltages = [0.0, 2.5, 3.0, card.REFERENCE_VOLTAGE, 4.2]
    frequencies = [steady_frequencies(0.7, voltage=v)[0] for v in voltages]
    assert frequencies[0] == 0.0
    assert np.all(np.diff(frequencies) > 0.5)
    assert frequencies == pytest.approx(  # the model's, Hz at throttle 0.7
        [0.0, 9.179161318586027, 15.298670534586284, 21.41817975058654, 29.985492652986892],
        rel=PIN)


# ----- outputs ------------------------------------------------------------------------------
def test_lift_current_and_crank_angle_outputs():
    component = actuator()
    component.throttle = (card.HOVER_THROTTLE, 0.0, 1.5)  # 1.5 clips to full throttle
    component.do_step(0.0, 1.0)
    f = component.frequency
    assert component.lift == pytest.approx(card.LIFT_PER_HZ * f)
    assert f[2] == pytest.approx(steady_frequencies(1.0)[0])
    assert component.current[1] == 0.0
    winding = component.drive.current(2 * math.pi * f[0], card.HOVER_THROTTLE,
                                      card.REFERENCE_VOLTAGE)
    assert component.current[0] == pytest.approx(card.HOVER_THROTTLE * winding)
    assert component.total_current == pytest.approx(sum(component.current)
                                                    + card.AVIONICS_CURRENT)
    assert np.all((component.crank_angle >= 0.0) & (component.crank_angle < 2 * math.pi))


def test_vibration_harmonics_scale_with_frequency_squared():
    component = actuator(initial_crank_angle=(0.0, math.pi / 2, math.pi))
    component.throttle = (0.6, 0.6, 0.6)
    component.do_step(0.0, 1.0)
    f, phi = component.frequency, component.crank_angle
    first = card.INERTIAL_VIBRATION_PER_HZ2 * f ** 2
    second = card.AERO_VIBRATION_PER_HZ2 * f ** 2
    assert component.vibration_amplitude == pytest.approx(first)
    assert component.radial_vibration == pytest.approx(first * np.sin(phi))
    assert component.lift_fluctuation == pytest.approx(second * np.cos(2 * phi))
    slow = actuator()
    slow.throttle = (0.4, 0.4, 0.4)
    slow.do_step(0.0, 1.0)
    ratio = component.vibration_amplitude[0] / slow.vibration_amplitude[0]
    assert ratio == pytest.approx((f[0] / slow.frequency[0]) ** 2)


def test_outputs_depend_on_the_state_only():
    assert all(not inputs for inputs in FlappingActuator().feedthrough().values())


def test_state_round_trip():
    component = actuator()
    component.throttle = (0.5, 0.6, 0.7)
    component.do_step(0.0, 0.05)
    saved = component.get_state()
    component.do_step(0.05, 0.05)
    after = component.outputs.copy()
    component.set_state(saved)
    component.do_step(0.05, 0.05)
    assert component.outputs == pytest.approx(after)


def test_bad_parameters_are_named():
    with pytest.raises(ValueError, match="winding_resistance"):
        actuator(winding_resistance=0.0)


# ----- energy -------------------------------------------------------------------------------
def coupled() -> tuple[FlappingActuator, Battery]:
    """An actuator fed by a full battery."""
    component, battery = actuator(), Battery()
    battery.setup(0.0)
    battery.initialize()
    return component, battery


def step(component: FlappingActuator, battery: Battery, h: float) -> None:
    """One Gauss-Seidel step: the actuator on the held cell voltage, then the cell."""
    component.voltage = battery.voltage
    component.do_step(0.0, h)
    battery.current = component.total_current
    battery.do_step(0.0, h)


def test_hover_endurance_is_six_and_a_half_minutes():
    """Hover on a closed frequency loop until full throttle no longer reaches hover."""
    component, battery = coupled()
    h, gain = 0.1, 0.015  # s, 1/Hz: integral action, ~0.45 of the map slope per step
    throttle, t, currents = card.HOVER_THROTTLE, 0.0, []
    while t < 2.0 * card.HOVER_ENDURANCE:
        component.throttle = (throttle,) * 3
        step(component, battery, h)
        t += h
        currents.append(component.total_current)
        shortfall = card.HOVER_FREQUENCY - component.frequency[0]
        if throttle == 1.0 and shortfall > 0.05:
            break
        throttle = min(max(throttle + gain * shortfall, 0.0), 1.0)
    assert t == pytest.approx(card.HOVER_ENDURANCE, rel=0.05)
    assert battery.soc < 0.1  # it is the sag at the end of charge that ends hover
    assert np.mean(currents[20:]) == pytest.approx(3.4, abs=0.2)  # A, as the card states
    # the model's figures, pinned: the endurance to the 0.1 s step (3926 steps), the charge
    # left, the mean current
    assert t == pytest.approx(392.6, rel=PIN)
    assert battery.soc == pytest.approx(0.02744277375542226, rel=PIN)
    assert np.mean(currents[20:]) == pytest.approx(3.39124435481072, rel=PIN)
    # the card's figures of the supervisor's charge rule, to their last digit
    assert card.FLIGHT_CURRENT == pytest.approx(np.mean(currents[20:]), abs=5e-4)
    assert card.RESERVE_SOC == pytest.approx(battery.soc, abs=5e-5)


def test_crawl_endurance_at_the_ground_drive_limit():
    """The left and right modules held at the ground drive limit by a FrequencyDrive on the
    cell's voltage, the back module off, until the cell is depleted."""
    component, battery = coupled()
    drive = FrequencyDrive()
    drive.setup(0.0)
    drive.frequency_command = (0.0, card.GROUND_MAX_FREQUENCY, card.GROUND_MAX_FREQUENCY)
    h, t, currents = 0.1, 0.0, []
    while not battery.depleted and t < card.BATTERY_CAPACITY / card.AVIONICS_CURRENT:
        drive.voltage = battery.voltage
        drive.do_step(t, h)
        component.throttle = drive.throttle
        step(component, battery, h)
        t += h
        currents.append(component.total_current)
    assert component.frequency == pytest.approx([0.0] + [card.GROUND_MAX_FREQUENCY] * 2, abs=0.01)
    assert battery.soc == 0.0  # the charge runs out while the drive still holds the limit
    assert card.CRAWL_CURRENT == pytest.approx(np.mean(currents), abs=5e-4)  # the card's figure
    # the model's figures, pinned: the crawl endurance to the 0.1 s step, the mean current
    assert t == pytest.approx(1094.5, rel=PIN)  # 10945 steps: 18.2 min
    assert np.mean(currents) == pytest.approx(1.2499472268266203, rel=PIN)
