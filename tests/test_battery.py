"""Battery: exact charge balance, loaded terminal voltage, cut-off latch, feedthrough."""
from __future__ import annotations

import numpy as np
import pytest

from components.card import robot as card
from components.documents.errors import ScenarioError
from components.plant.battery import Battery


def battery(**params) -> Battery:
    """A Battery set up and initialised at t0 = 0."""
    cell = Battery(params=params)
    cell.setup(0.0)
    cell.initialize()
    return cell


@pytest.mark.parametrize("h", [0.01, 0.37, 5.0])
def test_constant_current_removes_current_times_time(h):
    cell = battery()
    current, duration = 2.5, 100.0
    cell.current = current
    steps = int(round(duration / h))
    for k in range(steps):
        cell.do_step(k * h, h)
    removed = (1.0 - cell.soc) * card.BATTERY_CAPACITY
    assert removed == pytest.approx(current * steps * h, rel=1e-9)  # rounding only


def test_capacity_is_380_mah():
    assert Battery().capacity == pytest.approx(0.380 * 3600.0)


def test_terminal_voltage_is_ocv_less_the_resistive_drop():
    cell = battery(initial_soc=0.5)
    assert cell.voltage == pytest.approx(3.84)  # the table's 50 % point, no load
    cell.current = 3.0
    cell.do_step(0.0, 0.0)
    assert cell.voltage == pytest.approx(3.84 - card.BATTERY_INTERNAL_RESISTANCE * 3.0)
    full = battery()
    assert full.voltage == pytest.approx(4.2)
    assert full.open_circuit_voltage(0.425) == pytest.approx(0.5 * (3.80 + 3.82))


def test_voltage_falls_as_the_cell_discharges():
    cell = battery()
    cell.current = 3.4
    volts = []
    for k in range(40):
        cell.do_step(k * 10.0, 10.0)
        volts.append(cell.voltage)
    assert np.all(np.diff(volts) <= 0.0)
    assert volts[0] - volts[-1] > 0.3
    # the model's figures, pinned (the table's interpolation, deterministic: rel 1e-6): V
    # after 10 s and after 400 s at 3.4 A
    assert (volts[0], volts[-1]) == pytest.approx((3.83514619883041, 2.969766081871345),
                                                  rel=1e-6)


def test_depleted_latches_at_the_cut_off_and_the_charge_stops_at_empty():
    cell = battery(initial_soc=0.02)
    assert cell.depleted == 0.0
    cell.current = 6.0  # OCV 3.41 V less 0.6 V: under the 3.0 V cut-off
    cell.do_step(0.0, 0.01)
    assert cell.depleted == 1.0
    cell.current = 0.0
    cell.do_step(0.01, 0.01)
    assert cell.depleted == 1.0  # latched, though the unloaded cell recovers
    assert cell.voltage > card.BATTERY_CUTOFF_VOLTAGE
    assert cell.voltage == pytest.approx(3.405701754385965, rel=1e-6)  # the model's, unloaded
    cell.current = 1.0
    cell.do_step(0.02, 100.0)
    assert cell.soc == 0.0
    assert cell.voltage == pytest.approx(3.27 - card.BATTERY_INTERNAL_RESISTANCE)


def test_voltage_feeds_the_current_through_and_soc_does_not():
    feedthrough = Battery().feedthrough()
    assert feedthrough["voltage"] == ("current",)
    assert feedthrough["soc"] == ()


@pytest.mark.parametrize("soc, volts", [
    ((0.0, 0.6, 0.5) + (1.0,) * 18, card.BATTERY_OCV_VOLTAGE),
    (card.BATTERY_OCV_SOC, (4.2,) + card.BATTERY_OCV_VOLTAGE[1:]),
])
def test_bad_ocv_tables_are_refused(soc, volts):
    with pytest.raises(ScenarioError, match="ocv"):
        battery(ocv_soc=soc, ocv_voltage=volts)
