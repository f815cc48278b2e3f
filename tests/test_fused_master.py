"""The fused macro step (runner.fusion): the same numbers as the one-by-one run, and the master's
other promises kept (state snapshots, guards, the option that turns it off)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from components.law import NoiseRows
from runner.build import build, master_options
from runner.master import MasterOptions, Simulation
from runner.progress import Progress
from runner.run import _Run, simulate
from runner.scenario import Overrides, load_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"

# each recorded signal of the fused run against the one-by-one run (issue: at most 1e-9)
EQUAL_RUNS = {"hover": None, "track": None, "mission": None}  # scenario -> stop (None: its own)


@pytest.mark.parametrize("name", EQUAL_RUNS)
def test_a_fused_run_gives_the_numbers_of_the_one_by_one_run(name):
    stop = EQUAL_RUNS[name]
    fused, alone = (simulate(load_scenario(SCENARIOS / f"{name}.yaml",
                                           Overrides(stop=stop, fuse=fuse)), progress=False)
                    for fuse in (None, False))
    assert fused.ok and alone.ok
    assert fused.record.shape == alone.record.shape and fused.record.shape[0] > 100
    assert np.max(np.abs(fused.record - alone.record)) <= 1e-9
    assert fused.metrics == alone.metrics


def test_every_port_of_a_fused_track_is_the_one_by_one_tracks():
    # not only the recorded signals: every port of every component at the end, sensors' included
    stores = []
    for fuse in (None, False):
        scenario = load_scenario(SCENARIOS / "track.yaml", Overrides(stop=3.0, fuse=fuse))
        run = _Run(scenario, build(scenario), None)
        assert run.to_the_end(Progress(scenario.stop, enabled=False)) == (None, None)
        stores.append(run.system.store)
    assert np.array_equal(*stores, equal_nan=True)


def _simulation(name: str, fuse: bool | None = None, stop: float = 2.0) -> Simulation:
    scenario = load_scenario(SCENARIOS / f"{name}.yaml", Overrides(stop=stop, fuse=fuse))
    simulation = Simulation(build(scenario), master_options(scenario))
    simulation.setup(0.0)
    simulation.initialize()
    return simulation


def _steps(simulation: Simulation, first: int, count: int) -> np.ndarray:
    h = simulation.stepper.h
    for k in range(first, first + count):
        simulation.step(k, k * h)
    return simulation.system.store.copy()


def _fused(simulation: Simulation) -> set[str]:
    """The names of the components the stepper's plan fuses."""
    return {m.component.name for s in simulation.stepper.segments for m, _ in s.members}


def _assert_a_restored_state_steps_the_same(simulation: Simulation, first: int) -> None:
    """Steps from ``first`` after every component's state is restored are the same again."""
    saved = [c.get_state() for c in simulation.system.components]
    ahead = _steps(simulation, first, 40)
    for component, state in zip(simulation.system.components, saved):
        component.set_state(state)
    assert np.array_equal(_steps(simulation, first, 40), ahead)


def test_the_track_plan_is_fused_and_a_state_restored_steps_the_same_again():
    simulation = _simulation("track")
    _steps(simulation, 0, 4)  # the estimator's first step is its own: then it is a law too
    assert {"airframe", "actuator", "estimator", "se3", "mixer", "reference", "imu",
            "mocap"} <= _fused(simulation)
    _assert_a_restored_state_steps_the_same(simulation, 4)


def test_the_whole_mission_is_fused_and_a_restored_state_steps_the_same():
    simulation = _simulation("mission")
    _steps(simulation, 0, 200)  # the estimator steps by itself while it aligns (under 1 s)
    everyone = {c.name for c in simulation.system.components}
    assert _fused(simulation) == everyone  # the table crawl among them
    _assert_a_restored_state_steps_the_same(simulation, 200)


def test_no_fuse_steps_every_component_by_its_own_do_step():
    simulation = _simulation("track", fuse=False)
    _steps(simulation, 0, 4)
    assert simulation.stepper.segments == []
    assert all(e[0] == "one" for entries in simulation.stepper.stepped for e in entries)


def test_fuse_false_in_a_scenario_turns_it_off(tmp_path):
    scenario = tmp_path / "plant.yaml"
    scenario.write_text(f"name: plant\nextends: {SCENARIOS / 'base.yaml'}\nfuse: false\n"
                        "stop: 0.1\n")
    assert master_options(load_scenario(scenario)).fuse is False
    assert master_options(load_scenario(SCENARIOS / "base.yaml")).fuse is True


def test_a_guard_that_fails_hands_the_step_to_the_component():
    """The airframe is a law while no hand-over is asked; asked (handover 1), its do_step,
    which takes the handed state, runs instead inside the fused macro step, and the whole-step
    C loop stops at it and goes on after it."""
    simulation = _simulation("track")
    _steps(simulation, 0, 10)
    system = simulation.system
    system.set_input("airframe.handover", 1.0)
    system.set_input("airframe.handover_position", [0.5, -0.25, 2.0])
    _steps(simulation, 10, 3)
    assert system.component("airframe").position.tolist() == [0.5, -0.25, 2.0]
    system.set_input("airframe.handover", 0.0)
    _steps(simulation, 13, 3)
    assert system.component("airframe").position[2] != 2.0  # it flies on from there


def test_a_disarmed_controller_is_zero_inside_its_compiled_law():
    simulation = _simulation("track")
    _steps(simulation, 0, 10)
    system = simulation.system
    system.set_input("se3.armed", 0.0)
    _steps(simulation, 10, 4)
    assert np.all(system.component("se3").outputs == 0.0)
    system.set_input("se3.armed", 1.0)
    _steps(simulation, 14, 4)
    assert system.component("se3").thrust > 0.0


def test_noise_rows_are_the_generators_draws_in_order_across_refills():
    rows = NoiseRows(np.random.default_rng(3), width=5, rows=4)
    taken = [rows.take().copy() for _ in range(3)]
    rows.refill()  # keeps the one row not yet taken, draws behind it
    taken += [rows.take().copy() for _ in range(6)]
    expected = np.random.default_rng(3).standard_normal((9, 5))
    assert np.array_equal(np.array(taken), expected)


def test_whole_steps_in_c_record_the_rows_of_the_step_by_step_loop():
    """The plant alone is wholly fused: its steps run in C, rows and metric samples included."""
    fused, alone = (simulate(load_scenario(SCENARIOS / "base.yaml",
                                           Overrides(stop=2.0, fuse=fuse)), progress=False)
                    for fuse in (None, False))
    assert np.array_equal(fused.record, alone.record) and fused.record.shape[0] == 201


def test_master_options_default_to_fused():
    assert MasterOptions(0.005).fuse is True


def test_jacobi_fused_gathers_once_at_the_start_of_the_step_as_one_by_one():
    fused, alone = (simulate(load_scenario(SCENARIOS / "track.yaml",
                                           Overrides(stop=1.0, algorithm="jacobi", fuse=fuse)),
                             progress=False) for fuse in (None, False))
    assert np.array_equal(fused.record, alone.record)


def test_whole_steps_stopped_by_a_guard_go_on_in_python_with_the_same_numbers(tmp_path):
    """A phase asks the wholly fused plant for a hand-over: the C loop stops at the airframe's
    guard every step of it, Python takes the hand-over and the loop goes on."""
    scenario = tmp_path / "held.yaml"
    scenario.write_text(
        f"name: held\nextends: {SCENARIOS / 'base.yaml'}\n"
        "phases:\n"
        "  - {name: free, duration: 0.5}\n"
        "  - {name: held, duration: 0.5, set: {airframe.handover: 1,\n"
        "                                      airframe.handover_position: [0, 0, 1]}}\n"
        "  - {name: released, duration: 0.5, set: {airframe.handover: 0}}\n")
    fused, alone = (simulate(load_scenario(scenario, Overrides(fuse=fuse)), progress=False)
                    for fuse in (None, False))
    assert fused.ok and np.array_equal(fused.record, alone.record)
    z = fused.record[:, 1 + fused.record_names.index("airframe.position[3]")]
    assert np.all(z[(fused.record[:, 0] > 0.5) & (fused.record[:, 0] <= 1.0)] == 1.0)
