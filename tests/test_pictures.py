"""The pictures: `thesis --png` and `--animate`, `--printer-png`, `workspace --png`.

Each is checked for its size and for content a person would see: the colours of
the named legs, the ghost of the commanded pose, the reached platform (absent
for the printed listing), the frames of the motion, the dots of the tape, a
title that stays within the figure."""
from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from thesis import animation, picture
from thesis.session import ThesisRun

FAST = 2_000.0               # turns per second: a move of a few hundred pulses, sampled every 2 ms
POSE = (0.0, 0.0, 20.0, 0.0, 0.0, 0.0)


def rgb(colour: str) -> np.ndarray:
    return np.array([int(colour[i:i + 2], 16) for i in (1, 3, 5)])


def pixels_near(image: np.ndarray, colour, tolerance: int = 12) -> int:
    return int(np.sum(np.all(np.abs(image[..., :3].astype(int) - colour) <= tolerance, axis=-1)))


def blend(colour: str, alpha: float) -> np.ndarray:
    """The colour drawn with `alpha` over the white page."""
    return np.round(alpha * rgb(colour) + (1 - alpha) * 255).astype(int)


@pytest.fixture(scope="module")
def outcomes():
    """The pose on both listings, the legs sampled for an animation."""
    found = {}
    for listing in ("printed", "corrected"):
        run = ThesisRun(listing, pps=FAST)
        run.start()
        found[listing] = run.pose(POSE, sample_cycles=animation.sample_period(FAST))
        run.machine.close()
    return found


# -- thesis --png ------------------------------------------------------------------------------

def test_pose_pictures_show_named_legs_ghost_and_reached_platform(outcomes, tmp_path):
    path = tmp_path / "poses.png"
    picture.draw_outcomes([outcomes["printed"], outcomes["corrected"]], str(path))
    image = np.asarray(Image.open(path).convert("RGB"))
    width, row = (int(v * picture.DPI) for v in picture.ROW_SIZE_IN)
    assert image.shape[:2] == (2 * row + 35, width)            # 1200 x 1155: two rows of 1200 x 560
    printed, corrected = image[35:35 + row], image[35 + row:]
    for half in (printed, corrected):
        for colour in picture.LEG_COLOURS:                     # the six legs and their bars
            assert pixels_near(half, rgb(colour), 4) > 300
        assert pixels_near(half, blend(picture.GHOST, 0.7), 10) > 200    # the commanded pose
    assert pixels_near(corrected[:, :680], rgb(picture.REACHED), 14) > 100  # the reached platform
    assert pixels_near(printed[:, :680], rgb(picture.REACHED), 14) < 20     # none: no pose has the lengths


def test_leg_ends_point_at_the_commanded_joints_with_the_real_lengths():
    lengths = [22.0, 21.0, 15.5, 25.5, 20.0, 18.0]
    ends = picture.leg_ends(lengths, POSE)
    from peripherals import kinematics
    base, joints = kinematics.BASE_JOINTS, kinematics.platform_points(np.array(POSE))
    assert np.allclose(np.linalg.norm(ends - base, axis=1), lengths)
    cosines = np.sum((ends - base) * (joints - base), axis=1) / (
        np.linalg.norm(ends - base, axis=1) * np.linalg.norm(joints - base, axis=1))
    assert np.allclose(cosines, 1.0)
    assert picture.base_joint_names() == ["F", "E", "D", "C", "B", "A"]
    assert picture.platform_joint_names() == ["c", "b", "a", "f", "e", "d"]


# -- thesis --animate ------------------------------------------------------------------------

def test_the_legs_are_sampled_in_emulated_time_while_they_move(outcomes):
    samples = outcomes["corrected"].samples
    cycles = [s[0] for s in samples]
    assert cycles == sorted(set(cycles))
    steps = np.diff(cycles)
    assert steps.max() <= animation.sample_period(FAST) + 10           # at least every 2 pulses
    assert samples[0][1] == [15.5] * 6 and samples[-1][1] == [21.5] * 6
    assert samples[-1][2] == [192] * 6


def test_animation_frames_follow_the_motion_and_hold_the_end(outcomes):
    frames = animation.pose_frames(outcomes["corrected"])
    moving = [f for f in frames if not f["final"]]
    assert 2 <= len(moving) <= animation.MOVE_FRAMES
    assert len(frames) == len(moving) + 1 + animation.HOLD_FRAMES
    assert [f["time_s"] for f in moving] == sorted(f["time_s"] for f in moving)
    assert frames[-1]["lengths"] == [21.5] * 6 and frames[-1]["reached"] is not None
    # the printed listing ends with no pose: the legs are drawn towards the ghost
    assert animation.pose_frames(outcomes["printed"])[-1]["reached"] is None


def test_gif_is_readable_with_the_frames_and_the_moving_legs(outcomes, tmp_path):
    path = tmp_path / "move.gif"
    count = animation.animate([outcomes["printed"], outcomes["corrected"]], str(path))
    expected = sum(len(animation.pose_frames(o)) for o in outcomes.values())
    assert count == expected
    gif = Image.open(path)
    assert gif.format == "GIF" and gif.size == (960, 544)
    durations, frames = [], []
    for i in range(gif.n_frames):
        gif.seek(i)
        durations.append(gif.info["duration"])
        frames.append(np.asarray(gif.convert("RGB")))
    # identical held frames are merged by the GIF writer: the time adds up all the same
    assert sum(durations) == count * 1000 // animation.FPS
    first_printed, last_printed = frames[0], frames[len(animation.pose_frames(outcomes["printed"])) - 11]
    assert np.any(first_printed != last_printed)                   # the legs moved
    last = frames[-1]
    for colour in picture.LEG_COLOURS:
        assert pixels_near(last, rgb(colour), 14) > 200
    assert pixels_near(last[:, :570], rgb(picture.REACHED), 14) > 100     # the corrected pose is reached
    assert pixels_near(last_printed[:, :570], rgb(picture.REACHED), 14) < 40


def test_thesis_command_writes_both_pictures(tmp_path, capsys):
    from cli.main import main
    png, gif = tmp_path / "p.png", tmp_path / "a.gif"
    assert main(["thesis", "--program", "corrected", "--pose", "0,0,20,0,0,0", "--pps", str(FAST),
                 "--png", str(png), "--animate", str(gif)]) == 0
    capsys.readouterr()
    assert Image.open(png).size == (1200, 595)
    assert Image.open(gif).size == (960, 544) and Image.open(gif).n_frames > 3


# -- --printer-png ------------------------------------------------------------------------------

def test_printer_png_draws_the_tape_as_printed(tmp_path, capsys):
    from aim65.devices.printer_paper import DEFAULT_SCALE, Paper
    from cli.main import main
    keys = tmp_path / "k.txt"
    keys.write_text("\n\nPRINT 2+2\n")
    tape, text = tmp_path / "tape.png", tmp_path / "tape.txt"
    assert main(["basic", "--keys", str(keys), "--printer", str(text), "--printer-png", str(tape)]) == 0
    capsys.readouterr()
    lines = text.read_text().splitlines()
    assert lines[-1] == " 4" and "MEMORY SIZE?" in lines
    image = np.asarray(Image.open(tape).convert("L"))
    assert image.shape[::-1] == Paper.picture_size(len(lines), DEFAULT_SCALE)
    # one band of dots per printed line; the line " 4" has dots in its second character only
    band = 9 * DEFAULT_SCALE
    top = 2 * DEFAULT_SCALE + (len(lines) - 1) * band
    last = image[top:top + band] < 128
    columns = np.nonzero(last.any(axis=0))[0]
    cell = 6 * DEFAULT_SCALE                                   # 5 dots and a gap
    margin = 4 * DEFAULT_SCALE
    assert (columns.min() - margin) // cell == 1 and (columns.max() - margin) // cell == 1


# -- workspace --png ----------------------------------------------------------------------------

def test_workspace_section_title_stays_within_the_figure(tmp_path, capsys):
    from cli.main import main
    path = tmp_path / "x0.png"
    assert main(["workspace", "--plane", "x=0", "--png", str(path)]) == 0
    capsys.readouterr()
    image = np.asarray(Image.open(path).convert("L"))
    assert image.shape == (495, 704)
    title = image[:50] < 128                                   # the two title lines
    columns = np.nonzero(title.any(axis=0))[0]
    assert columns.min() > 20 and columns.max() < 704 - 20     # nothing cut at either side
    rows = np.nonzero(title.any(axis=1))[0]
    assert rows.min() > 2
    plot = image[60:] < 100
    assert plot.sum() > 5000                                   # the '+' of the feasible points
