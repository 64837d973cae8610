"""Kinematics of the Stewart platform (Chapter III), vectorised with numpy.

Frames: the base (fixed, XYZ) carries the six base joints A-F, the platform
(moving, xyz) the six platform joints a-f, all in their frame's z = 0 plane
(Table III-1). The platform origin is at (X0, Y0, Z0) in the fixed frame and its
orientation is given by z-x-z Euler angles (Goldstein): alpha about z, beta about
the new x', gamma about the new z'', each counter-clockwise, with A = B C D.
A platform point p is at  A^T p + (X0, Y0, Z0)  in the fixed frame, and a leg's
length is the distance from that point to its base joint.

A pose is an array whose last axis is (X0, Y0, Z0, alpha, beta, gamma), lengths
in inches and angles in degrees. Legs are in the program's order K = 0..5:
Fc, Eb, Da, Cf, Be, Ad.
"""
from __future__ import annotations

import numpy as np

from peripherals.leg import MAX_LENGTH_IN, MIN_LENGTH_IN, length_counts

LEG_NAMES = ("Fc", "Eb", "Da", "Cf", "Be", "Ad")
POSE_NAMES = ("X0", "Y0", "Z0", "alpha", "beta", "gamma")


class PoseError(ValueError):
    """Text that is not a pose: six finite numbers X0,Y0,Z0,A,B,G (inches, degrees)."""


def parse_pose(text) -> tuple[float, ...]:
    """A pose from "X0,Y0,Z0,A,B,G" (commas or spaces) or a list of six strings."""
    parts = text if isinstance(text, (list, tuple)) else text.replace(",", " ").split()
    if len(parts) == 1 and "," in parts[0]:
        parts = parts[0].split(",")
    parts = [p for p in (str(p).strip() for p in parts) if p]
    if len(parts) != 6:
        raise PoseError(f"a pose is six numbers X0,Y0,Z0,A,B,G (inches, degrees), not {' '.join(parts)!r}")
    values = []
    for name, part in zip(POSE_NAMES, parts):
        try:
            value = float(part)
        except ValueError:
            raise PoseError(f"{name}: not a number: {part!r}") from None
        if not np.isfinite(value):
            raise PoseError(f"{name}: not a finite number: {part!r}")
        values.append(value)
    return tuple(values)

# Table III-1, inches. Base joints (capital letters) in the fixed frame ...
BASE_JOINTS = np.array([
    [+9.5, -0.75, 0.0],
    [-4.1, -8.6, 0.0],
    [-5.4, -7.85, 0.0],
    [-5.4, +7.85, 0.0],
    [-4.1, +8.6, 0.0],
    [+9.5, +0.75, 0.0],
])
# ... and platform joints (lower case) in the moving frame.
PLATFORM_JOINTS = np.array([
    [+1.78, -2.43, 0.0],
    [+1.22, -2.76, 0.0],
    [-3.0, -0.328, 0.0],
    [-3.0, +0.328, 0.0],
    [+1.22, +2.76, 0.0],
    [+1.78, +2.43, 0.0],
])

MAX_STEP_IN = 2.0          # forward kinematics: largest Newton step in position ...
MAX_STEP_RAD = 0.3         # ... and in rotation


def euler_matrix(alpha, beta, gamma) -> np.ndarray:
    """A = B C D for angles in radians (any broadcastable shapes) -> (..., 3, 3)."""
    alpha, beta, gamma = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (alpha, beta, gamma)))
    sa, ca = np.sin(alpha), np.cos(alpha)
    sb, cb = np.sin(beta), np.cos(beta)
    sg, cg = np.sin(gamma), np.cos(gamma)
    a = np.empty(alpha.shape + (3, 3))
    a[..., 0, 0] = cg * ca - cb * sa * sg
    a[..., 0, 1] = cg * sa + cb * ca * sg
    a[..., 0, 2] = sg * sb
    a[..., 1, 0] = -sg * ca - cb * sa * cg
    a[..., 1, 1] = -sg * sa + cb * ca * cg
    a[..., 1, 2] = cg * sb
    a[..., 2, 0] = sb * sa
    a[..., 2, 1] = -sb * ca
    a[..., 2, 2] = cb
    return a


def _split(pose):
    pose = np.asarray(pose, dtype=float)
    if pose.shape[-1] != 6:
        raise ValueError("a pose is (X0, Y0, Z0, alpha, beta, gamma)")
    angles = np.radians(pose[..., 3:])
    return pose[..., :3], euler_matrix(angles[..., 0], angles[..., 1], angles[..., 2])


def platform_points(pose, platform=PLATFORM_JOINTS) -> np.ndarray:
    """Fixed-frame positions of the platform joints: (..., 6) pose -> (..., 6, 3)."""
    origin, a = _split(pose)
    # p_fixed[k, i] = sum_j A[j, i] p[k, j]  (A transposed applied to each joint)
    return np.einsum("...ji,kj->...ki", a, platform) + origin[..., None, :]


def leg_lengths(pose, base=BASE_JOINTS, platform=PLATFORM_JOINTS) -> np.ndarray:
    """Leg lengths in inches: (..., 6) pose -> (..., 6)."""
    return np.linalg.norm(platform_points(pose, platform) - base, axis=-1)


leg_counts = length_counts


def feasible_lengths(lengths, low=MIN_LENGTH_IN, high=MAX_LENGTH_IN) -> np.ndarray:
    """True where all six legs of a pose lie within [low, high] inches."""
    lengths = np.asarray(lengths)
    return np.all((lengths >= low) & (lengths <= high), axis=-1)


# -- forward kinematics ------------------------------------------------------------------------------

class ForwardKinematicsError(ValueError):
    """Newton's iteration did not reach the requested lengths."""

    def __init__(self, message: str, residual: float, iterations: int, impossible: bool = False) -> None:
        super().__init__(message)
        self.residual = residual
        self.iterations = iterations
        self.impossible = impossible      # True: provably no pose has these lengths


def impossible_pair(lengths, base=BASE_JOINTS, platform=PLATFORM_JOINTS):
    """A pair of legs (i, j) whose lengths no pose can give, or None.

    Legs i and j join base points b_i, b_j to platform points p_i, p_j, so
    |L_i - L_j| <= |b_i - b_j| + |p_i - p_j| (triangle inequality) for every pose.
    """
    lengths = np.asarray(lengths, dtype=float)
    slack = (np.linalg.norm(base[:, None] - base[None], axis=-1)
             + np.linalg.norm(platform[:, None] - platform[None], axis=-1)
             - np.abs(lengths[:, None] - lengths[None]))
    i, j = np.unravel_index(np.argmin(slack), slack.shape)
    return (int(min(i, j)), int(max(i, j))) if slack[i, j] < -1e-9 else None


def _rotation(w: np.ndarray) -> np.ndarray:
    """Rodrigues: the rotation by the vector w (radians) about fixed axes."""
    angle = np.linalg.norm(w)
    if angle < 1e-15:
        return np.eye(3)
    k = w / angle
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * kx + (1 - np.cos(angle)) * kx @ kx


def _wrap_near(angle: float, reference: float) -> float:
    return reference + (angle - reference + 180.0) % 360.0 - 180.0


def euler_angles(a: np.ndarray, near=(0.0, 0.0, 0.0)) -> tuple[float, float, float]:
    """z-x-z angles in degrees of the matrix A, the triple nearest `near`.

    Every A has two triples, (alpha, beta, gamma) and (alpha+180, -beta, gamma+180);
    at beta = 0 only alpha + gamma is defined, and alpha is kept as in `near`.
    """
    beta = np.degrees(np.arccos(np.clip(a[2, 2], -1.0, 1.0)))
    if np.hypot(a[2, 0], a[2, 1]) < 1e-9:
        total = np.degrees(np.arctan2(a[0, 1], a[0, 0]))
        alpha = near[0]
        beta = 0.0 if a[2, 2] > 0 else 180.0
        gamma = _wrap_near(total - alpha if beta == 0.0 else alpha - total, near[2])
        return float(alpha), float(beta), float(gamma)
    candidates = []
    for sign in (1.0, -1.0):
        b = sign * beta
        sb = np.sin(np.radians(b))
        alpha = np.degrees(np.arctan2(a[2, 0] / sb, -a[2, 1] / sb))
        gamma = np.degrees(np.arctan2(a[0, 2] / sb, a[1, 2] / sb))
        triple = (_wrap_near(alpha, near[0]), b, _wrap_near(gamma, near[2]))
        candidates.append((sum((x - y) ** 2 for x, y in zip(triple, near)), triple))
    return tuple(float(x) for x in min(candidates)[1])


def forward_kinematics(lengths, start, tol: float = 1e-10, max_iter: int = 100,
                       base=BASE_JOINTS, platform=PLATFORM_JOINTS) -> np.ndarray:
    """The pose whose six leg lengths are `lengths`, by Newton's iteration from `start`.

    A Stewart platform has several poses for the same lengths: this finds the one
    the iteration reaches from the start pose. Raises ForwardKinematicsError when
    the residual is not below `tol` inches after `max_iter` steps, or the
    Jacobian is singular, or at once (`impossible` set) when two legs' lengths
    differ more than any pose allows (the legs would bind). Iterates on the position and a rotation vector (no
    Euler-angle singularity), and reports the Euler triple nearest the start.
    """
    target = np.asarray(lengths, dtype=float)
    start = np.asarray(start, dtype=float)
    pair = impossible_pair(target, base, platform)
    if pair is not None:
        i, j = pair
        raise ForwardKinematicsError(
            f"no pose has these lengths: legs {i} ({LEG_NAMES[i]}) and {j} ({LEG_NAMES[j]}) differ by "
            f"{abs(target[i] - target[j]):.3f} in, more than their joints allow", np.inf, 0, impossible=True)
    origin, a = _split(start)
    m = a.T                                    # platform -> fixed rotation
    residual = np.inf
    for iteration in range(max_iter + 1):
        rotated = platform @ m.T               # M p for each joint
        v = rotated + origin - base
        length = np.linalg.norm(v, axis=1)
        error = target - length
        residual = float(np.max(np.abs(error)))
        if residual < tol:
            angles = euler_angles(m.T, near=tuple(start[3:]))
            return np.concatenate([origin, angles])
        if iteration == max_iter:
            break
        u = v / length[:, None]
        jacobian = np.hstack([u, np.cross(rotated, u)])
        try:
            step = np.linalg.solve(jacobian, error)
        except np.linalg.LinAlgError:
            raise ForwardKinematicsError("singular Jacobian: the start pose is degenerate",
                                         residual, iteration) from None
        if not np.all(np.isfinite(step)):
            break
        # Limit a step far from the solution (the linearisation is poor there).
        scale = min(1.0, MAX_STEP_IN / max(np.linalg.norm(step[:3]), 1e-300),
                    MAX_STEP_RAD / max(np.linalg.norm(step[3:]), 1e-300))
        step = step * scale
        origin = origin + step[:3]
        m = _rotation(step[3:]) @ m
    raise ForwardKinematicsError(f"no convergence after {max_iter} iterations "
                                 f"(largest length error {residual:.3g} in)", residual, max_iter)


def pose_difference(a, b) -> tuple[float, float]:
    """(distance between the origins in inches, angle of the rotation between them in degrees).

    Compare poses with this rather than angle by angle: near beta = 0 the z-x-z
    alpha and gamma are ill-conditioned (a small rotation can move each by a lot
    while their sum barely changes).
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    _, ma = _split(a)
    _, mb = _split(b)
    cosine = (np.trace(ma @ mb.T) - 1.0) / 2.0
    return float(np.linalg.norm(a[:3] - b[:3])), float(np.degrees(np.arccos(np.clip(cosine, -1.0, 1.0))))
