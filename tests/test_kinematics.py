"""Chapter III inverse kinematics, forward kinematics by Newton, and the ik command."""
import json
import math

import numpy as np
import pytest
from rigs import run_subcommand

from peripherals.kinematics import (
    BASE_JOINTS, PLATFORM_JOINTS, ForwardKinematicsError, euler_angles, euler_matrix,
    forward_kinematics, impossible_pair, leg_counts, leg_lengths, platform_points, pose_difference,
)

rng = np.random.default_rng(1983)


def random_poses(n):
    return np.column_stack([rng.uniform(-2, 2, n), rng.uniform(-2, 2, n), rng.uniform(18, 23, n),
                            rng.uniform(-30, 30, n), rng.uniform(-30, 30, n), rng.uniform(-30, 30, n)])


def plain_lengths(pose):
    """Appendix B's statements, written out for one pose with the math module."""
    x0, y0, z0, *angles = pose
    s1, s2, s3 = (math.sin(math.radians(a)) for a in angles)
    c1, c2, c3 = (math.cos(math.radians(a)) for a in angles)
    out = []
    for (x, y, z), (bx, by, bz) in zip(PLATFORM_JOINTS, BASE_JOINTS):
        fx = x * (c1 * c3 - s1 * c2 * s3) - y * (c1 * s3 + s1 * c2 * c3) + z * s1 * s2 + x0
        fy = x * (s1 * c3 + c1 * c2 * s3) - y * (s1 * s3 - c1 * c2 * c3) - z * c1 * s2 + y0
        fz = x * s2 * s3 + y * s2 * c3 + z * c2 + z0
        out.append(math.sqrt((fx - bx) ** 2 + (fy - by) ** 2 + (fz - bz) ** 2))
    return out


def test_euler_matrix_is_a_rotation_and_matches_single_axis_cases():
    a = euler_matrix(*np.radians(rng.uniform(-90, 90, (3, 50))))
    assert np.allclose(a @ np.swapaxes(a, -1, -2), np.eye(3))
    assert np.allclose(np.linalg.det(a), 1)
    t = np.radians(30)
    # alpha alone: D, rotation of the axes about z, counter-clockwise
    assert np.allclose(euler_matrix(t, 0, 0), [[math.cos(t), math.sin(t), 0],
                                               [-math.sin(t), math.cos(t), 0], [0, 0, 1]])
    assert np.allclose(euler_matrix(0, t, 0), [[1, 0, 0], [0, math.cos(t), math.sin(t)],
                                               [0, -math.sin(t), math.cos(t)]])


def test_known_pose_pure_translation():
    lengths = leg_lengths([0, 0, 20, 0, 0, 0])
    dx, dy = PLATFORM_JOINTS[:, 0] - BASE_JOINTS[:, 0], PLATFORM_JOINTS[:, 1] - BASE_JOINTS[:, 1]
    assert np.allclose(lengths, np.sqrt(dx * dx + dy * dy + 400))
    assert np.allclose(lengths, [21.50397, 21.50367, 21.50210, 21.50210, 21.50367, 21.50397], atol=1e-5)
    assert list(leg_counts(lengths)) == [192] * 6


def test_counts_are_int_of_32_l_minus_496():
    assert list(leg_counts([15.5, 25.5, 20.49, 15.53])) == [0, 320, 159, 0]


def test_rotation_about_z_moves_platform_points_counter_clockwise():
    points = platform_points([0, 0, 20, 90, 0, 0])
    # A^T p with alpha = 90: (x, y) -> (-y, x)
    assert np.allclose(points[:, 0], -PLATFORM_JOINTS[:, 1])
    assert np.allclose(points[:, 1], PLATFORM_JOINTS[:, 0])
    assert np.allclose(points[:, 2], 20)


def test_mirror_symmetry_about_the_x_z_plane():
    # The geometry is symmetric under Y -> -Y with legs K <-> 5-K; a pose mirrors to
    # (X0, -Y0, Z0, -alpha, -beta, -gamma) (a reflection reverses every rotation).
    poses = random_poses(40)
    mirrored = poses * [1, -1, 1, -1, -1, -1]
    assert np.allclose(leg_lengths(poses), leg_lengths(mirrored)[:, ::-1])


def test_vectorised_equals_plain_loop():
    poses = random_poses(60)
    assert np.allclose(leg_lengths(poses), [plain_lengths(p) for p in poses], atol=1e-12)
    grid = poses.reshape(3, 20, 6)
    assert leg_lengths(grid).shape == (3, 20, 6)


def test_forward_kinematics_inverts_inverse_kinematics():
    for pose in random_poses(25):
        start = pose + rng.normal(0, [0.5, 0.5, 0.5, 5, 5, 5])
        solved = forward_kinematics(leg_lengths(pose), start)
        assert np.allclose(solved, pose, atol=1e-7)


def test_forward_kinematics_at_beta_zero_keeps_the_start_alpha():
    pose = np.array([0.5, -1, 21, 12, 0, -7])
    solved = forward_kinematics(leg_lengths(pose), [0, 0, 20, 12, 3, 0])
    assert np.allclose(solved, pose, atol=1e-7)
    assert np.allclose(leg_lengths(solved), leg_lengths(pose), atol=1e-9)


def test_forward_kinematics_reports_failure():
    with pytest.raises(ForwardKinematicsError) as failure:        # too few steps from far away
        forward_kinematics(leg_lengths([2, -1, 22, 20, 15, -10]), [0, 0, 16, 0, 0, 0], max_iter=2)
    assert not failure.value.impossible and failure.value.residual > 1e-3 and failure.value.iterations == 2
    with pytest.raises(ForwardKinematicsError) as failure:
        forward_kinematics([15.5, 25.5, 15.5, 25.5, 15.5, 25.5], [0, 0, 20, 0, 0, 0], max_iter=8)
    assert failure.value.residual > 1e-3
    with pytest.raises(ForwardKinematicsError):
        # legs Fc and Ad: base joints 1.5 in apart, platform joints 4.86 in: 30 and 1 cannot meet
        forward_kinematics([30, 20, 20, 20, 20, 1], [0, 0, 20, 0, 0, 0], max_iter=50)
    # The as-printed program at pose 0,0,20 leaves leg Ad at 15.5 in with Fc at 22.4 in:
    # 6.9 in apart, more than 1.5 + 4.86, so no pose exists (the real legs would bind).
    with pytest.raises(ForwardKinematicsError) as failure:
        forward_kinematics([22.40625, 22.40625, 21.59375, 21.59375, 22.40625, 15.5], [0, 0, 20, 0, 0, 0])
    assert failure.value.impossible and "legs 0 (Fc) and 5 (Ad)" in str(failure.value)
    assert impossible_pair(leg_lengths([1, 2, 20, 10, 20, -5])) is None


def test_euler_angles_picks_the_triple_nearest_the_start():
    a = euler_matrix(*np.radians([20, -10, 5]))
    assert np.allclose(euler_angles(a, near=(20, -10, 5)), (20, -10, 5))
    assert np.allclose(euler_angles(a, near=(200, 10, 185)), (200, 10, 185))


def run_ik(argv, capsys):
    return run_subcommand("ik", argv, capsys)


def test_ik_command_text_and_json(capsys):
    code, out, _ = run_ik(["0", "0", "20", "0", "0", "0"], capsys)
    assert code == 0 and out.count(" 192") == 6 and out.strip().endswith("feasible")
    code, out, _ = run_ik(["1", "-2", "19", "10", "-15", "20", "--json"], capsys)
    data = json.loads(out)
    assert code == 0 and np.allclose(data["lengths_in"], leg_lengths([1, -2, 19, 10, -15, 20]))
    assert data["counts"] == [int(math.floor(32 * x)) - 496 for x in data["lengths_in"]]
    code, out, _ = run_ik(["0", "0", "30", "0", "0", "0"], capsys)
    assert code == 0 and "INFEASIBLE" in out


@pytest.mark.parametrize("argv", [["1", "2"], ["0", "0", "20", "0", "0", "x"],
                                  ["0", "0", "nan", "0", "0", "0"]])
def test_ik_command_bad_input_is_one_line_and_exit_2(argv, capsys):
    code, out, err = run_ik(argv, capsys)
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1


def test_pose_difference_measures_translation_and_rotation():
    assert pose_difference([0, 0, 20, 10, 0, 5], [3, 4, 20, 15, 0, 0]) == pytest.approx((5.0, 0.0), abs=1e-6)
    assert pose_difference([0, 0, 20, 0, 0, 0], [0, 0, 20, 0, 7, 0])[1] == pytest.approx(7.0)
    # Count truncation at a small beta: Euler angles move by ~1 degree, the rotation by ~0.5.
    pose = np.array([1.0, -0.5, 21.0, 5.0, -4.0, 3.0])
    reached = forward_kinematics((leg_counts(leg_lengths(pose)) + 496) / 32, pose)
    assert np.abs(reached[3:] - pose[3:]).max() > 0.5
    shift, turn = pose_difference(reached, pose)
    assert shift < 0.05 and turn < 0.6
