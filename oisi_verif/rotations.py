"""Rotation helpers for compiled (numba) kernels: quaternion (w, x, y, z) <-> matrix.

One implementation for the contact model, its unit step and the F/T sensor (the arm's
``arm.kernels.quat_wxyz_of`` additionally normalises its result and stays there).
"""

from __future__ import annotations

import math

from numba import njit

__all__ = ["quat_rot", "quat_of", "rotvec_rot", "rot_rotvec"]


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
        q[0], q[1], q[2], q[3] = (
            0.25 * S,
            (R[2, 1] - R[1, 2]) / S,
            (R[0, 2] - R[2, 0]) / S,
            (R[1, 0] - R[0, 1]) / S,
        )
    elif R[0, 0] > R[1, 1] and R[0, 0] > R[2, 2]:
        S = math.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2]) * 2
        q[0], q[1], q[2], q[3] = (
            (R[2, 1] - R[1, 2]) / S,
            0.25 * S,
            (R[0, 1] + R[1, 0]) / S,
            (R[0, 2] + R[2, 0]) / S,
        )
    elif R[1, 1] > R[2, 2]:
        S = math.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2]) * 2
        q[0], q[1], q[2], q[3] = (
            (R[0, 2] - R[2, 0]) / S,
            (R[0, 1] + R[1, 0]) / S,
            0.25 * S,
            (R[1, 2] + R[2, 1]) / S,
        )
    else:
        S = math.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1]) * 2
        q[0], q[1], q[2], q[3] = (
            (R[1, 0] - R[0, 1]) / S,
            (R[0, 2] + R[2, 0]) / S,
            (R[1, 2] + R[2, 1]) / S,
            0.25 * S,
        )
    if q[0] < 0:
        for i in range(4):
            q[i] = -q[i]


@njit(cache=True)
def rotvec_rot(wx, wy, wz, out):
    """Rotation matrix of the rotation vector (wx, wy, wz) into out (3x3)."""
    th = math.sqrt(wx * wx + wy * wy + wz * wz)
    if th < 1e-12:
        a, b = 1.0, 0.5
    else:
        a = math.sin(th) / th
        b = (1.0 - math.cos(th)) / (th * th)
    out[0, 0] = 1.0 - b * (wy * wy + wz * wz)
    out[0, 1] = -a * wz + b * wx * wy
    out[0, 2] = a * wy + b * wx * wz
    out[1, 0] = a * wz + b * wx * wy
    out[1, 1] = 1.0 - b * (wx * wx + wz * wz)
    out[1, 2] = -a * wx + b * wy * wz
    out[2, 0] = -a * wy + b * wx * wz
    out[2, 1] = a * wx + b * wy * wz
    out[2, 2] = 1.0 - b * (wx * wx + wy * wy)


@njit(cache=True)
def rot_rotvec(Rm, out):
    """Rotation vector of the rotation matrix Rm into out (3)."""
    tr = Rm[0, 0] + Rm[1, 1] + Rm[2, 2]
    c = 0.5 * (tr - 1.0)
    if c > 1.0:
        c = 1.0
    if c < -1.0:
        c = -1.0
    th = math.acos(c)
    vx = Rm[2, 1] - Rm[1, 2]
    vy = Rm[0, 2] - Rm[2, 0]
    vz = Rm[1, 0] - Rm[0, 1]
    if th < 1e-9:
        out[0], out[1], out[2] = 0.5 * vx, 0.5 * vy, 0.5 * vz
        return
    if th > math.pi - 1e-6:
        # near pi: axis from the symmetric part
        xx = math.sqrt(max(0.0, (Rm[0, 0] + 1.0) * 0.5))
        yy = math.sqrt(max(0.0, (Rm[1, 1] + 1.0) * 0.5))
        zz = math.sqrt(max(0.0, (Rm[2, 2] + 1.0) * 0.5))
        if xx >= yy and xx >= zz:
            yy = math.copysign(yy, Rm[0, 1] + Rm[1, 0])
            zz = math.copysign(zz, Rm[0, 2] + Rm[2, 0])
        elif yy >= zz:
            xx = math.copysign(xx, Rm[0, 1] + Rm[1, 0])
            zz = math.copysign(zz, Rm[1, 2] + Rm[2, 1])
        else:
            xx = math.copysign(xx, Rm[0, 2] + Rm[2, 0])
            yy = math.copysign(yy, Rm[1, 2] + Rm[2, 1])
        n = math.sqrt(xx * xx + yy * yy + zz * zz)
        out[0], out[1], out[2] = th * xx / n, th * yy / n, th * zz / n
        return
    k = th / (2.0 * math.sin(th))
    out[0], out[1], out[2] = k * vx, k * vy, k * vz
