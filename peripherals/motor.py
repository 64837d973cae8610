"""The motor controller channel of one leg (section 4-5, Figure 4-9, Table IV-4).

The comparator outputs drive the two opto-coupled transistor bridges: A>B high
runs the DC motor forward (the screw jack lengthens), A<B high runs it backward,
A=B high stops it. Any other combination (not produced by a working comparator)
leaves both bridges off.
"""
from __future__ import annotations

FORWARD = "forward"
BACKWARD = "backward"
STOP = "stop"

DIRECTION = {FORWARD: 1, BACKWARD: -1, STOP: 0}


def motor_mode(gt: int, eq: int, lt: int) -> str:
    if gt and not eq and not lt:
        return FORWARD
    if lt and not eq and not gt:
        return BACKWARD
    return STOP
