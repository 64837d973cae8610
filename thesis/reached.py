"""The pose the legs reached, told next to the pose that was commanded.

The reached pose comes from forward kinematics as a position and a rotation. Its
z-x-z Euler angles (Chapter III) are given as the triple nearest the commanded
one. Near B = 0 that is not enough: there A is the direction the platform tilts,
so a tilt of a hundredth of a degree that is a little off the commanded
direction can put A and G 90 degrees away from the commanded values while the
orientation is within 0.02 degrees of it. In that case the report keeps A as
commanded, gives B and G for it, and names the small tilt those three cannot
show (about the y' axis, the y axis turned by A), with the exact triple beside.

The error is a distance between the origins and the angle of the rotation from
the commanded orientation to the reached one: two numbers that mean the same at
every pose, unlike differences of Euler angles.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from peripherals.kinematics import euler_matrix, pose_difference

# The B = 0 case: the exact A or G this far from the commanded ...
SINGULAR_JUMP_DEG = 10.0
# ... while the whole orientation is this close to it.
SMALL_ERROR_DEG = 1.0


def _wrap_near(angle: float, reference: float) -> float:
    return reference + (angle - reference + 180.0) % 360.0 - 180.0


def _number(value: float, digits: int) -> str:
    """value to `digits` decimals, without a minus sign on a value that rounds to zero."""
    text = f"{value:.{digits}f}"
    return text[1:] if text.startswith("-") and float(text) == 0 else text


def _turn_y(angle_deg: float) -> np.ndarray:
    """The frame turned by angle_deg about its y axis (the same convention as euler_matrix)."""
    c, s = np.cos(np.radians(angle_deg)), np.sin(np.radians(angle_deg))
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def tilted_form(pose, alpha_deg: float, near_gamma: float = 0.0) -> tuple[float, float, float]:
    """(B, G, tilt): the orientation of `pose` as A = alpha_deg, then a tilt about y', then B, then G.

    That is  A_pose = Z(G) X(B) Y(tilt) Z(alpha)  (each a frame rotation as in
    euler_matrix): exact for any orientation, and with tilt = 0 it is the z-x-z triple.
    """
    a, b, g = np.radians(np.asarray(pose, float)[3:])
    m = euler_matrix(a, b, g) @ euler_matrix(np.radians(alpha_deg), 0.0, 0.0).T
    beta = np.degrees(np.arcsin(np.clip(-m[2, 1], -1.0, 1.0)))
    tilt = np.degrees(np.arctan2(m[2, 0], m[2, 2]))
    gamma = np.degrees(np.arctan2(m[0, 1], m[1, 1]))
    return float(beta), _wrap_near(float(gamma), near_gamma), float(tilt)


def tilted_matrix(alpha: float, beta: float, gamma: float, tilt: float) -> np.ndarray:
    """Z(G) X(B) Y(tilt) Z(A), degrees: the orientation tilted_form describes."""
    r = np.radians
    return (euler_matrix(0.0, 0.0, r(gamma)) @ euler_matrix(0.0, r(beta), 0.0) @ _turn_y(tilt)
            @ euler_matrix(r(alpha), 0.0, 0.0))


@dataclass(frozen=True)
class ReachedPose:
    commanded: tuple
    exact: tuple                 # X0, Y0, Z0 and the z-x-z triple nearest the commanded one
    shown: tuple                 # what the report shows (= exact unless near B = 0)
    tilt_deg: float              # the tilt about y' that `shown` leaves out (0 when shown = exact)
    distance_in: float           # error: between the origins
    angle_deg: float             # error: the rotation from the commanded orientation to the reached one

    @property
    def singular(self) -> bool:
        return self.shown != self.exact

    def lines(self) -> list[str]:
        x0, y0, z0, a, b, g = self.shown
        n = _number
        head = (f"pose reached: X0={n(x0, 3)} Y0={n(y0, 3)} Z0={n(z0, 3)} in, "
                f"A={n(a, 2)} B={n(b, 2)} G={n(g, 2)} deg")
        out = []
        if self.singular:
            _, _, _, ea, eb, eg = self.exact
            out.append(head + f", tilted {_number(self.tilt_deg, 2)} deg about y'")
            out.append(f"  (near B = 0 a tiny tilt turns A and G: the same orientation in z-x-z angles "
                       f"is A={_number(ea, 2)} B={_number(eb, 2)} G={_number(eg, 2)})")
        else:
            out.append(head)
        out.append(f"pose error: {self.distance_in:.3f} in and {self.angle_deg:.2f} deg "
                   f"from the commanded pose")
        return out

    def to_dict(self) -> dict:
        return {"exact": list(self.exact), "shown": list(self.shown), "tilt_deg": self.tilt_deg,
                "error_in": self.distance_in, "error_deg": self.angle_deg}


def reached_pose(commanded, reached) -> ReachedPose:
    """The reached pose (X0, Y0, Z0, A, B, G) told against the commanded one."""
    commanded = tuple(float(v) for v in commanded)
    reached = np.asarray(reached, float)
    exact = tuple(float(v) for v in reached[:3]) + tuple(
        _wrap_near(float(v), c) for v, c in zip(reached[3:], commanded[3:]))
    distance, angle = pose_difference(commanded, exact)
    shown, tilt = exact, 0.0
    jump = max(abs(exact[3] - commanded[3]), abs(exact[5] - commanded[5]))
    if jump > SINGULAR_JUMP_DEG and angle < SMALL_ERROR_DEG:
        beta, gamma, tilt = tilted_form(exact, commanded[3], commanded[5])
        shown = exact[:3] + (commanded[3], beta, gamma)
    return ReachedPose(commanded, exact, shown, tilt, distance, angle)
