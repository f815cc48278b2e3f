"""The animation of a run (runner.plots.animation): the robot drawn from its card, a GIF of the
expected frames and size read back with Pillow, and bad input in one line with exit 2."""
from __future__ import annotations

import builtins
import math

import numpy as np
import pytest
from PIL import Image

from components.card import robot
from runner.plots import animation
from runner.plots.animation import FRAME_DPI, FRAME_SIZE, Timing
from runner.plots.robot import RobotGeometry, placed


def test_the_drawn_legs_end_at_the_cards_feet_and_the_wings_reach_half_the_span():
    geometry = RobotGeometry()
    feet = geometry.frame_segments()[3:, 1]
    card_feet = np.reshape(robot.FOOT_POINTS, (3, 3))  # left, right, rear
    assert np.allclose(feet, card_feet[[2, 0, 1]])
    wings = geometry.wings(np.array([0.0, 1.0, 2.0]))
    roots, tips = wings[:, 0], wings[:, 1]
    assert np.allclose(np.linalg.norm(tips - roots, axis=1), robot.WING_SPAN / 2.0)
    assert np.allclose(wings[:, 0, 2] - wings[:, 3, 2], robot.WING_CHORD)


def test_placing_turns_the_body_by_its_yaw_and_moves_it_to_its_position():
    moved = placed(np.array([[1.0, 0.0, 0.0]]), np.array([1.0, 2.0, 3.0]), 0.0, 0.0,
                   math.pi / 2.0, scale=2.0)
    assert np.allclose(moved, [[1.0, 4.0, 3.0]])


def test_the_frames_span_the_run_at_speed_over_fps():
    assert Timing(2.0, 10).frame_times(3.0).tolist() == pytest.approx(
        [0.2 * k for k in range(16)])


def test_the_gif_has_a_frame_per_step_of_the_speed_and_the_frame_size(recorded_runs, cli,
                                                                     tmp_path):
    out = tmp_path / "mission.gif"
    code, stdout, err = cli("animate", recorded_runs["mission"], "-o", out, "--speed", "1",
                            "--fps", "4")
    assert (code, err) == (0, "")
    with Image.open(out) as gif:
        assert gif.n_frames == 3 * 4 + 1  # 0 to 3 s every 0.25 s
        assert gif.size == (int(FRAME_SIZE[0] * FRAME_DPI), int(FRAME_SIZE[1] * FRAME_DPI))
    assert f"wrote {out} (13 frames" in stdout


def lines_of_error(err: str) -> bool:
    return err.count("\n") == 1 and err.startswith("triflap: error: ")


@pytest.mark.parametrize("name", ["run.avi", "run"])
def test_an_unknown_extension_is_one_line_and_exit_2(name, recorded_runs, cli, tmp_path):
    code, _, err = cli("animate", recorded_runs["hover"], "-o", tmp_path / name)
    assert code == 2 and lines_of_error(err) and "expected a .gif or .mp4 file" in err
    assert not (tmp_path / name).exists()


def test_a_folder_without_a_run_is_one_line_and_exit_2(cli, tmp_path):
    code, _, err = cli("animate", tmp_path, "-o", tmp_path / "x.gif")
    assert code == 2 and lines_of_error(err) and "not the results folder of a run" in err


def test_mp4_without_any_ffmpeg_says_how_to_get_one(recorded_runs, cli, tmp_path, monkeypatch):
    real_import = builtins.__import__

    def without_imageio_ffmpeg(name, *args, **kwargs):
        if name == "imageio_ffmpeg":
            raise ImportError(name)
        return real_import(name, *args, **kwargs)
    monkeypatch.setattr(builtins, "__import__", without_imageio_ffmpeg)
    monkeypatch.setattr(animation.shutil, "which", lambda _: None)
    code, _, err = cli("animate", recorded_runs["hover"], "-o", tmp_path / "x.mp4")
    assert code == 2 and lines_of_error(err)
    assert "pip install 'triflap[video]'" in err


def test_mp4_through_the_packaged_ffmpeg(recorded_runs, cli, tmp_path):
    pytest.importorskip("imageio_ffmpeg")
    out = tmp_path / "hover.mp4"
    code, _, err = cli("animate", recorded_runs["hover"], "-o", out, "--speed", "2",
                       "--fps", "2")
    assert (code, err) == (0, "")
    assert out.read_bytes()[4:8] == b"ftyp"  # an MP4 container
