"""CrawlContact and its pymunk side model (docs/robot.md sections 5 and 8)."""
from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from components.card import robot
from components.plant.crawl import CrawlContact, side_layout
from components.models.crawl_model import Leg, ModuleMount, Numerics, SideLayout
from components.models.crawl_table import AmplitudeLaws, interpolated, steady_state, table_path

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
F_MAX = robot.GROUND_MAX_FREQUENCY
LAWS = AmplitudeLaws(robot.LIFT_PER_HZ, robot.INERTIAL_VIBRATION_PER_HZ2,
                     robot.AERO_VIBRATION_PER_HZ2)
STEP = 0.01  # s, communication step of the component runs
RUN = 2.5  # s, component runs to steady state
TEST_TABLE = {"table_points": (5, 2)}  # nodes 0, 2.16, 4.32, 6.48, 8.64 Hz; back 0, 8.64 Hz
RIGHT_BIASED = (0.0, 3.0 / 4.0 * F_MAX, F_MAX)  # back off, left on a table node, right at max
SYMMETRY_DAMPING = 0.15  # 1, leg damping ratio of the symmetry tests
SYMMETRY_FREQUENCY = 10.0  # Hz, a drive that moves the damped symmetric layout
# Pinned figures of the side model. Its calibrated gait is near-resonant and chaotic: a tiny
# numerical change (an order of operations, contacts solved in another order) scatters a
# steady speed by about +-2 %, so speeds are pinned to SPEED (a few percent), and speeds of
# ~0 to SLOW absolutely; loads at rest, with no gait to scatter, to REST.
SPEED = 0.05  # relative
SLOW = 5e-4  # m/s, 1 % of the top speed
REST = 1e-3  # relative
MIRRORED_SPEEDS = (0.008368379298750513, -0.00837200303231378)  # m/s, beta = +-0.3 rad
SYMMETRIC_SPEED = -1.1390199296710223e-06  # m/s, the fore-aft symmetric layout: ~0
STEP_SPEEDS = (0.006789863801926666, 0.008368379298750513, 0.009121397065467583)  # 2e-4..5e-5 s
CALIBRATED_BAND_MEANS = (0.05487175110286222, 0.05522406218208951, 0.054766417758144365)
TOP_SPEED = 0.053395032021180615  # m/s, online, symmetric at the limit
RIGHT_BIASED_RUN = {"side_speed": (-0.0026899628517644556, 0.055415436642593),  # m/s
                    "forward_speed": 0.026817765492639308, "yaw_rate": 0.18983761806100935}
TABLE_RUNS = {"symmetric": (0.05298015523157968, 0.0),  # forward speed m/s, yaw rate rad/s
              "right": (0.0264293497578609, 0.1896486105265627)}
DRIVE_RANGE_SPEEDS = (  # m/s, at 0, 0.72, ..., 8.64 Hz
    1.2999936059481312e-06, -4.644173784518202e-05, -0.0002337314784196219,
    -0.00022136806975622505, -0.0001226843188834896, -0.00012234671826890668,
    -2.030882630136571e-05, -8.557473777203087e-06, 0.0002738841487862821,
    -0.00012145571602637678, -0.00046221617435524047, 0.05236750781378971,
    0.05298015525652539)
ONSET_SPEEDS = (0.0003102337744026546, 0.04830296852248338)  # m/s, 0.1 Hz below, 0.3 above
REST_FOOT_LOADS = (0.12421135949348058, 0.12421135949348058, 0.11834103831729643)  # N
CRAWL_MAP_CMPS = [[0.0, 0.6187], [0.0003, 5.8942]]  # beta 0, 14.4 deg x f = 0, 8.64 Hz
MOVED_RUN = {"foot_load": (0.060498212767653964, 0.060498212767653964, 0.12119588733141473),
             "forward_speed": 0.053395768474649274}  # N, m/s: 50 m along the ground


def default_layout(**changes: float) -> SideLayout:
    """The side model of CrawlContact's defaults with some parameters changed."""
    return side_layout(CrawlContact("crawl", changes).parameters_view)


def steady_speeds(layouts: list[SideLayout], frequencies: list[tuple[float, float]],
                  step: float = robot.CRAWL_STEP) -> np.ndarray:
    """Steady side speeds (m/s) of the layouts at (f_side, f_back)."""
    values = steady_state(layouts, np.array(frequencies), LAWS, robot.CRAWL_TABLE_SETTLE,
                          robot.CRAWL_TABLE_AVERAGE, Numerics(step=step))
    return values[:, 0]


def symmetric_layout(beta: float) -> SideLayout:
    """A fore-aft symmetric side: equal legs at +-6 cm, both tilted by beta, force at the CoM.

    The legs are damped at zeta = 0.15: with the calibrated ~0.5-0.8 % a symmetric stick-slip
    gait can break its symmetry and pick a direction by itself.
    """
    base = default_layout(support_damping_ratio=SYMMETRY_DAMPING,
                          rod_damping_ratio=SYMMETRY_DAMPING)
    z_foot, z_hip = base.front.foot[1], base.front.hip[1]

    def leg(s: float) -> Leg:
        return replace(base.front, foot=(s, z_foot),
                       hip=(s + (z_hip - z_foot) * math.tan(beta), z_hip))
    module = ModuleMount((0.0, base.modules[0].point[1]), 1.0, 1.0)
    return replace(base, front=leg(0.06), rear=leg(-0.06), modules=(module, module))


def run_component(frequencies: tuple[float, float, float], duration: float = RUN,
                  on_ground: float = 1.0, moved: float = 0.0,
                  **params: object) -> tuple[CrawlContact, np.ndarray]:
    """Step CrawlContact with the actuator emulated (online: its side models first moved
    ``moved`` along their ground); its outputs at every step."""
    crawl = CrawlContact("crawl", params, seed=7)
    crawl.setup(0.0)
    crawl.on_ground = on_ground  # the contact at t0, gathered before initialize as the master does
    crawl.initialize()
    for body in crawl.engine.space.space.bodies if moved else ():
        body.position = (body.position.x + moved, body.position.y)
    f = np.array(frequencies)
    history = []
    for k in range(round(duration / STEP)):
        t = k * STEP
        crawl.frequency, crawl.crank_angle = f, np.mod(2.0 * math.pi * f * t, 2.0 * math.pi)
        crawl.lift = robot.LIFT_PER_HZ * f
        crawl.vibration_amplitude = robot.INERTIAL_VIBRATION_PER_HZ2 * f ** 2
        crawl.fluctuation_amplitude = robot.AERO_VIBRATION_PER_HZ2 * f ** 2
        crawl.on_ground = on_ground
        crawl.do_step(t, STEP)
        history.append(crawl.outputs.copy())
    return crawl, np.array(history)


@pytest.fixture(scope="module")
def online_runs() -> dict[str, CrawlContact]:
    """The online component at steady state: symmetric drive at the limit, right-biased."""
    return {"symmetric": run_component((0.0, F_MAX, F_MAX))[0],
            "right": run_component(RIGHT_BIASED)[0]}


@pytest.fixture(scope="module")
def table_runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, CrawlContact]:
    """The same runs in table mode, the table built into a fresh cache."""
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("TRIFLAP_CACHE", str(tmp_path_factory.mktemp("cache")))
        runs = {"symmetric": run_component((0.0, F_MAX, F_MAX), mode="table", **TEST_TABLE)[0],
                "right": run_component(RIGHT_BIASED, mode="table", **TEST_TABLE)[0]}
        assert table_path(runs["right"]._table_spec()).exists()
    return runs


def test_mirrored_inclination_reverses_the_crawl() -> None:
    speeds = steady_speeds([symmetric_layout(b) for b in (0.3, -0.3)],
                           [(SYMMETRY_FREQUENCY, 0.0)] * 2)
    assert abs(speeds[0]) > 0.005
    assert speeds[1] == pytest.approx(-speeds[0], rel=0.1)
    assert speeds == pytest.approx(MIRRORED_SPEEDS, rel=SPEED)  # the model's figures


def test_fore_aft_symmetric_layout_does_not_crawl() -> None:
    speed, moving = steady_speeds([symmetric_layout(0.0), symmetric_layout(0.3)],
                                  [(SYMMETRY_FREQUENCY, 0.0)] * 2)
    assert abs(speed) < 0.05 * abs(moving)
    assert speed == pytest.approx(SYMMETRIC_SPEED, abs=SLOW)  # the model's figures
    assert moving == pytest.approx(MIRRORED_SPEEDS[0], rel=SPEED)


def test_speed_converges_as_the_pymunk_step_shrinks() -> None:
    speeds = [steady_speeds([symmetric_layout(0.3)], [(SYMMETRY_FREQUENCY, 0.0)], step)[0]
              for step in (2e-4, 1e-4, 5e-5)]  # a regular (damped) gait: ~linear in dt
    assert abs(speeds[2] - speeds[1]) < 0.7 * abs(speeds[1] - speeds[0])
    # the model's figures; their differences (ratio 0.48) are the scatter's size, not pinned
    assert speeds == pytest.approx(STEP_SPEEDS, rel=SPEED)


def test_calibrated_gait_is_step_independent_within_its_scatter() -> None:
    band = np.linspace(0.95, 1.0, 6) * F_MAX  # the band mean: single points scatter by ~3 %
    means = [steady_speeds([default_layout()] * len(band), [(f, 0.0) for f in band], step).mean()
             for step in (2e-4, 1e-4, 5e-5)]
    assert max(means) - min(means) < 0.02 * np.mean(means)
    # the model's figures; their spread (0.8 %) is the scatter itself, so only bounded
    assert means == pytest.approx(CALIBRATED_BAND_MEANS, rel=SPEED)


def test_same_seed_gives_bitwise_the_same_run() -> None:
    first = run_component(RIGHT_BIASED, duration=0.3)[1]
    second = run_component(RIGHT_BIASED, duration=0.3)[1]
    assert np.array_equal(first, second)


def test_restored_state_continues_bitwise() -> None:
    crawl = run_component(RIGHT_BIASED, duration=0.2)[0]
    state = crawl.get_state()
    first = [crawl.do_step(0.2, STEP) or crawl.outputs.copy() for _ in range(10)]
    crawl.set_state(state)
    second = [crawl.do_step(0.2, STEP) or crawl.outputs.copy() for _ in range(10)]
    assert np.array_equal(first, second)


def test_top_speed_at_the_drive_limit_is_calibrated(online_runs) -> None:
    crawl = online_runs["symmetric"]
    assert crawl.forward_speed == pytest.approx(robot.MAX_CRAWL_SPEED, rel=0.1)
    assert crawl.forward_speed == pytest.approx(TOP_SPEED, rel=SPEED)  # the model's figure
    assert crawl.traction_velocity[0] == pytest.approx(-crawl.forward_speed)
    assert crawl.traction_velocity[1] == 0.0
    assert abs(crawl.yaw_rate) < 1e-9  # both sides identical
    assert crawl.contact == 1.0


def test_crawls_forward_only_over_the_drive_range() -> None:
    frequencies = np.linspace(0.0, F_MAX, 13)
    speeds = steady_speeds([default_layout()] * len(frequencies), [(f, 0.0) for f in frequencies])
    assert speeds.min() > -0.02 * robot.MAX_CRAWL_SPEED
    assert speeds[-1] > 0.5 * robot.MAX_CRAWL_SPEED
    assert speeds == pytest.approx(DRIVE_RANGE_SPEEDS, rel=SPEED, abs=SLOW)  # the model's


def test_the_gait_starts_at_the_cards_onset_frequency() -> None:
    """robot.CRAWL_ONSET_FREQUENCY, the ground gains' design point: still just below it, well
    under way 0.3 Hz above it."""
    onset = robot.CRAWL_ONSET_FREQUENCY
    below, above = steady_speeds([default_layout()] * 2, [(onset - 0.1, 0.0), (onset + 0.3, 0.0)])
    assert abs(below) < 0.01 * robot.MAX_CRAWL_SPEED
    assert above > 0.5 * robot.MAX_CRAWL_SPEED
    assert below == pytest.approx(ONSET_SPEEDS[0], abs=SLOW)  # the model's figures
    assert above == pytest.approx(ONSET_SPEEDS[1], rel=SPEED)


def test_stronger_right_module_turns_counter_clockwise(online_runs) -> None:
    crawl = online_runs["right"]
    left, right = crawl.side_speed
    assert right > left
    assert crawl.forward_speed > 0.0 and crawl.traction_velocity[0] < 0.0
    assert crawl.yaw_rate > 0.0 and crawl.traction_yaw_rate == crawl.yaw_rate
    assert crawl.yaw_rate == pytest.approx((right - left) / robot.CRAWL_YAW_TRACK, rel=0.2)
    # the model's figures (the left side, at 3/4 of the limit, is below the gait's onset)
    assert left == pytest.approx(RIGHT_BIASED_RUN["side_speed"][0], abs=SLOW)
    assert right == pytest.approx(RIGHT_BIASED_RUN["side_speed"][1], rel=SPEED)
    assert crawl.forward_speed == pytest.approx(RIGHT_BIASED_RUN["forward_speed"], rel=SPEED)
    assert crawl.yaw_rate == pytest.approx(RIGHT_BIASED_RUN["yaw_rate"], rel=SPEED)


@pytest.mark.parametrize("case", ["symmetric", "right"])
def test_table_mode_matches_online_mode(online_runs, table_runs, case: str) -> None:
    online, table = online_runs[case], table_runs[case]
    assert table.forward_speed == pytest.approx(online.forward_speed, rel=0.1)
    scale = online.forward_speed / robot.CRAWL_YAW_TRACK  # a yaw rate of the same size
    assert abs(table.yaw_rate - online.yaw_rate) <= 0.1 * max(abs(online.yaw_rate), scale)
    speed, yaw_rate = TABLE_RUNS[case]  # the model's figures: the table's are pymunk speeds
    assert table.forward_speed == pytest.approx(speed, rel=SPEED)
    assert table.yaw_rate == pytest.approx(yaw_rate, rel=SPEED, abs=1e-9)


def test_table_interpolates_bilinearly_and_clips_to_the_grid(table_runs) -> None:
    crawl = table_runs["right"]
    spec = crawl._table_spec()
    f_side, f_back = spec.grid()  # the table the component's law reads, as built for it:
    values = crawl._constants[crawl._slots["table"]].reshape(f_side.size, f_back.size, 3)
    table = _interpolation(values, *crawl._constants[crawl._slots["spacing"]],
                           spec.max_frequency)  # the spacing the component packed for its law
    assert table(f_side[1], f_back[0]) == pytest.approx(values[1, 0])
    middle = ((f_side[1] + f_side[2]) / 2.0, (f_back[0] + f_back[1]) / 2.0)
    assert table(*middle) == pytest.approx(values[1:3, 0:2].mean(axis=(0, 1)))
    assert table(-1.0, 2.0 * F_MAX) == pytest.approx(values[0, -1])
    assert table(2.0 * F_MAX, -1.0) == pytest.approx(values[-1, 0])


def _interpolation(values: np.ndarray, side_spacing: float, back_spacing: float,
                   max_frequency: float):
    """``interpolated`` on numbers: (f_side, f_back) -> the three values."""
    table, f_side, f_back = ca.MX.sym("table", values.size), ca.MX.sym("s"), ca.MX.sym("b")
    function = ca.Function("table", [table, f_side, f_back], [ca.vertcat(*interpolated(
        table, values.shape[:2], (side_spacing, back_spacing), max_frequency, f_side, f_back))])
    return lambda side, back: np.array(function(values.ravel(), side, back)).ravel()


def test_off_the_ground_gives_no_traction_and_hands_the_body_all_the_vibration() -> None:
    crawl, history = run_component((0.0, F_MAX, F_MAX), duration=0.5, on_ground=0.0)
    share = crawl.index("vibration_share")
    assert not np.delete(history, share, axis=1).any()
    assert np.all(history[:, share] == 1.0)
    crawl.on_ground = 1.0
    crawl.do_step(0.5, STEP)
    assert crawl.contact == 1.0


def test_vibration_share_hands_over_within_a_beat_without_a_jump() -> None:
    crawl, landed = run_component((0.0, F_MAX, F_MAX), duration=1.0, on_ground=1.0)
    share = landed[:, crawl.index("vibration_share")]
    assert share[0] == 0.0 and np.all(share == 0.0)  # on the ground from t0: the feet take it
    lifted = []
    for k in range(200):  # lifted off: the share rises with the crawl's lag, one beat
        crawl.on_ground = 0.0
        crawl.do_step(1.0 + k * STEP, STEP)
        lifted.append(crawl.vibration_share)
    lifted = np.array(lifted)
    step_limit = 1.0 - math.exp(-STEP / robot.CRAWL_SPEED_LAG)
    assert np.max(np.abs(np.diff(np.r_[0.0, lifted]))) == pytest.approx(step_limit, rel=1e-12)
    steps = round(robot.CRAWL_SPEED_LAG / STEP)  # about one lag time: 1 - 1/e of the way
    expected = 1.0 - math.exp(-steps * STEP / robot.CRAWL_SPEED_LAG)
    assert lifted[steps - 1] == pytest.approx(expected, rel=1e-9)


def test_foot_loads_share_the_weight_at_rest() -> None:
    crawl = run_component((0.0, 0.0, 0.0), duration=0.6)[0]
    weight = robot.MASS * robot.STANDARD_GRAVITY
    assert sum(crawl.foot_load) == pytest.approx(weight, rel=0.02)
    assert crawl.foot_load[2] == pytest.approx(weight / 3.0, rel=0.1)
    assert crawl.foot_load == pytest.approx(REST_FOOT_LOADS, rel=REST)  # the model's figures


def test_bad_mode_is_rejected() -> None:
    with pytest.raises(ValueError, match="'mode' of crawl .*: expected one of online, table"):
        CrawlContact("crawl", {"mode": "fast"})


@pytest.mark.parametrize("setting, message", [
    ("crawl.mode=fast", "mode: expected one of online, table, got 'fast'"),
    ("crawl.pymunk_step=0", "pymunk_step: expected a value > 0"),
    ("crawl.table_points=[1, 3]", "table_points: expected a value >= 2 (points per axis")])
def test_bad_parameters_are_refused_by_check_at_their_place(cli, setting, message) -> None:
    code, out, err = cli("check", SCENARIOS / "ground.yaml", "--set", setting)
    assert code == 2 and not out
    assert err.startswith(f"triflap: error: command line: --set crawl.{message}")
    assert err.count("\n") == 1


def test_crawl_map_prints_json(cli) -> None:
    code, out, _ = cli("crawl-map", "--freq", f"0:{F_MAX}:2", "--beta-deg", "0:14.4:2",
                         "--json")
    assert code == 0
    result = json.loads(out)
    assert result["frequency_hz"] == pytest.approx([0.0, F_MAX])
    assert result["beta_deg"] == pytest.approx([0.0, 14.4])
    assert np.array(result["speed_cmps"]).shape == (2, 2)
    assert result["speed_cmps"][1][1] == pytest.approx(robot.MAX_CRAWL_SPEED * 100, rel=0.1)
    for row, pinned in zip(result["speed_cmps"], CRAWL_MAP_CMPS):  # the model's figures
        assert row == pytest.approx(pinned, rel=SPEED, abs=100 * SLOW)


def test_crawl_map_prints_a_table(cli) -> None:
    code, out, _ = cli("crawl-map", "--freq", "2:2:1")
    assert code == 0 and "cm/s" in out and "2.00" in out


def test_crawl_map_plots(cli, tmp_path) -> None:
    pytest.importorskip("matplotlib")
    code, _, _ = cli("crawl-map", "--freq", "0:8:2", "--plot", tmp_path / "map.png")
    assert code == 0 and (tmp_path / "map.png").stat().st_size > 0


@pytest.mark.parametrize("args", [("--freq", "1:2"), ("--freq", "a:b:3"), ("--freq", "0:40:3"),
                                  ("--beta-deg", "0:10:0"), ("--beta-deg", "90"),
                                  ("--dh-mm", "0:1:2")])
def test_crawl_map_rejects_bad_arguments(cli, args: tuple[str, str]) -> None:
    code, out, err = cli("crawl-map", *args)
    assert code == 2 and not out
    assert len(err.strip().splitlines()) == 1 and args[0] in err


@pytest.mark.parametrize("old, new", [("--beta", "--beta-deg"), ("--dh", "--dh-mm")])
def test_crawl_map_flags_name_their_unit_and_the_old_names_say_so(cli, old, new) -> None:
    code, out, err = cli("crawl-map", old, "1")
    assert code == 2 and not out
    assert err.strip().splitlines() == [err.strip()] and f"{old} is now {new}" in err
    _, help_text, _ = cli("crawl-map", "--help")
    assert new in help_text and f"{old} " not in help_text



def test_the_ground_outlasts_the_crawl() -> None:
    """50 m from where they started (a quarter-hour's crawl) the side models still stand on
    their ground and crawl."""
    crawl, _ = run_component((0.0, F_MAX, F_MAX), moved=50.0)
    carried = robot.MASS * robot.STANDARD_GRAVITY - 2.0 * robot.LIFT_PER_HZ * F_MAX  # less lift
    assert sum(crawl.foot_load) == pytest.approx(carried, rel=0.1)
    assert crawl.forward_speed == pytest.approx(robot.MAX_CRAWL_SPEED, rel=0.15)
    # the model's figures: the loads carried under the gait scatter with it
    assert crawl.foot_load == pytest.approx(MOVED_RUN["foot_load"], rel=SPEED)
    assert crawl.forward_speed == pytest.approx(MOVED_RUN["forward_speed"], rel=SPEED)
