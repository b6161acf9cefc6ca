"""Rotation helpers for compiled (numba) kernels: quaternion (w, x, y, z) <-> matrix.

One implementation for the contact model, its unit step and the F/T sensor (the arm's
``arm.kernels.quat_wxyz_of`` additionally normalises its result and stays there).
"""

from __future__ import annotations

import math

from numba import njit

__all__ = ["quat_rot", "quat_of"]


@njit(cache=True)
def quat_rot(q0, q1, q2, q3, R):
    """Rotation matrix of the quaternion (w, x, y, z), normalised; False for zero."""
    n = math.sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    if n == 0.0:
        return False
    w, x, y, z = q0 / n, q1 / n, q2 / n, q3 / n
    R[0, 0] = 1 - 2 * (y * y + z * z)
    R[0, 1] = 2 * (x * y - z * w)
    R[0, 2] = 2 * (x * z + y * w)
    R[1, 0] = 2 * (x * y + z * w)
    R[1, 1] = 1 - 2 * (x * x + z * z)
    R[1, 2] = 2 * (y * z - x * w)
    R[2, 0] = 2 * (x * z - y * w)
    R[2, 1] = 2 * (y * z + x * w)
    R[2, 2] = 1 - 2 * (x * x + y * y)
    return True


@njit(cache=True)
def quat_of(R, q):
    """Quaternion (w, x, y, z), w >= 0, of the rotation matrix R."""
    tr = R[0, 0] + R[1, 1] + R[2, 2]
    if tr > 0:
        S = math.sqrt(tr + 1.0) * 2
        q[0], q[1], q[2], q[3] = (0.25 * S, (R[2, 1] - R[1, 2]) / S, (R[0, 2] - R[2, 0]) / S,
                                  (R[1, 0] - R[0, 1]) / S)
    elif R[0, 0] > R[1, 1] and R[0, 0] > R[2, 2]:
        S = math.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2]) * 2
        q[0], q[1], q[2], q[3] = ((R[2, 1] - R[1, 2]) / S, 0.25 * S, (R[0, 1] + R[1, 0]) / S,
                                  (R[0, 2] + R[2, 0]) / S)
    elif R[1, 1] > R[2, 2]:
        S = math.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2]) * 2
        q[0], q[1], q[2], q[3] = ((R[0, 2] - R[2, 0]) / S, (R[0, 1] + R[1, 0]) / S, 0.25 * S,
                                  (R[1, 2] + R[2, 1]) / S)
    else:
        S = math.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1]) * 2
        q[0], q[1], q[2], q[3] = ((R[1, 0] - R[0, 1]) / S, (R[0, 2] + R[2, 0]) / S,
                                  (R[1, 2] + R[2, 1]) / S, 0.25 * S)
    if q[0] < 0:
        for i in range(4):
            q[i] = -q[i]
