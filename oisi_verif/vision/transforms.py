"""Rigid-body transform helpers (SE(3) as 4x4 numpy arrays).

Quaternions are scalar-first ``(w, x, y, z)`` everywhere in this layer (the order of
the unit variables ``*.quat.w``, ``*.quat.x``, ...); scipy's ``Rotation`` is
scalar-last, so every conversion goes through the two functions below.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

__all__ = [
    "make_T",
    "inv_T",
    "skew",
    "quat_to_R",
    "R_to_quat",
    "rotvec_to_R",
    "R_to_rotvec",
    "rot_x",
    "rot_y",
    "rot_z",
    "rotation_angle",
    "pose_to_T",
    "T_to_pose",
]


def make_T(R: np.ndarray, p) -> np.ndarray:
    """Homogeneous transform from a rotation matrix ``R`` and a translation ``p`` [m]."""
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


def inv_T(T: np.ndarray) -> np.ndarray:
    """Inverse of a rigid transform (``T_A^B`` from ``T_B^A``)."""
    R = T[:3, :3]
    Ti = np.eye(4)
    Ti[:3, :3] = R.T
    Ti[:3, 3] = -R.T @ T[:3, 3]
    return Ti


def quat_to_R(q_wxyz) -> np.ndarray:
    """Rotation matrix of a scalar-first quaternion (normalised here)."""
    w, x, y, z = (float(c) for c in q_wxyz)
    n = np.sqrt(w * w + x * x + y * y + z * z)
    if not np.isfinite(n) or n < 1e-12:
        raise ValueError(f"quaternion {q_wxyz!r} has no direction (norm {n})")
    return Rotation.from_quat([x / n, y / n, z / n, w / n]).as_matrix()


def R_to_quat(R: np.ndarray, ref=None) -> np.ndarray:
    """Scalar-first unit quaternion of ``R``.

    Of the two signs, the one closest to ``ref`` (``q . ref >= 0``) when given, so that a
    published quaternion signal does not jump between ``q`` and ``-q`` (a module facing
    the camera has ``w ~ 0``); else ``w >= 0``.
    """
    x, y, z, w = Rotation.from_matrix(R).as_quat()
    q = np.array([w, x, y, z])
    if ref is not None and np.dot(q, np.asarray(ref, dtype=float)) != 0.0:
        return -q if np.dot(q, np.asarray(ref, dtype=float)) < 0 else q
    return -q if q[0] < 0 else q


def skew(v) -> np.ndarray:
    """``[v]_x``: the matrix of the cross product ``v x .``."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def rotvec_to_R(r) -> np.ndarray:
    """Rotation matrix of a rotation vector (axis times angle [rad]), Rodrigues' formula
    (series near zero; scipy's ``Rotation`` costs ten times more per call in the
    refinement loop)."""
    r = np.asarray(r, dtype=float).ravel()
    th2 = float(r @ r)
    K = skew(r)
    if th2 < 1e-12:
        return np.eye(3) + K + 0.5 * K @ K
    th = np.sqrt(th2)
    return np.eye(3) + (np.sin(th) / th) * K + ((1.0 - np.cos(th)) / th2) * (K @ K)


def R_to_rotvec(R: np.ndarray) -> np.ndarray:
    return Rotation.from_matrix(R).as_rotvec()


def rot_x(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rotation_angle(R_a: np.ndarray, R_b: np.ndarray) -> float:
    """Angle [rad] of the relative rotation ``R_a^T R_b`` (geodesic distance on SO(3))."""
    c = (np.trace(R_a.T @ R_b) - 1.0) / 2.0
    return float(np.arccos(np.clip(c, -1.0, 1.0)))


def pose_to_T(pos, quat_wxyz) -> np.ndarray:
    """Transform from a position [m] and a scalar-first quaternion."""
    return make_T(quat_to_R(quat_wxyz), np.asarray(pos, dtype=float))


def T_to_pose(T: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(position [m], scalar-first quaternion)`` of a transform."""
    return T[:3, 3].copy(), R_to_quat(T[:3, :3])
