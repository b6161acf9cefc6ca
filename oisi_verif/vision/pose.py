"""Single-camera marker pose by PnP (``cv2.solvePnP`` with ``cv2.SOLVEPNP_IPPE_SQUARE``).

The flag is always used by name: its numeric value differs between OpenCV 4.x and 5.x.
Object points are the marker corners in the detector's order (REFERENCES.md):
``(-L/2, L/2, 0), (L/2, L/2, 0), (L/2, -L/2, 0), (-L/2, -L/2, 0)``.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import cv2
import numpy as np

from .camera import Intrinsics
from .transforms import make_T, rotvec_to_R

log = logging.getLogger(__name__)

__all__ = [
    "MarkerPose",
    "marker_object_points",
    "solve_marker_pose",
    "marker_pose_candidates",
    "reprojection_rms",
]


@dataclass(frozen=True)
class MarkerPose:
    """``T_M^C`` of one marker seen by one camera and its reprojection RMS [px]."""

    T_M_C: np.ndarray
    rms_px: float


def marker_object_points(size: float) -> np.ndarray:
    """Corners [m] of a square marker of side ``size`` in the marker frame (IPPE order)."""
    h = size / 2.0
    return np.array([[-h, h, 0.0], [h, h, 0.0], [h, -h, 0.0], [-h, -h, 0.0]])


def reprojection_rms(
    intr: Intrinsics, T_M_C: np.ndarray, obj: np.ndarray, corners: np.ndarray
) -> float:
    X = obj @ T_M_C[:3, :3].T + T_M_C[:3, 3]
    if np.any(X[:, 2] <= 0.0):
        return float("inf")
    d = intr.project(X) - corners
    return float(np.sqrt(np.mean(np.sum(d * d, axis=1))))


def solve_marker_pose(corners: np.ndarray, size: float, intr: Intrinsics) -> MarkerPose | None:
    """``T_M^C`` from the four detected corners (IPPE-square); ``None`` if PnP fails.

    OpenCV 5.1's IPPE-square returns success with a NaN pose for some exactly symmetric
    corner sets (two corners with bit-identical coordinates, as noise-free renders of a
    square straight ahead give); the general planar IPPE (``cv2.SOLVEPNP_IPPE``, same
    method without the square shortcut) is used then.
    """
    obj = marker_object_points(size)
    uv = corners.reshape(4, 1, 2).astype(np.float64)
    ok, rvec, tvec = cv2.solvePnP(obj, uv, intr.K, intr.dist_coeffs, flags=cv2.SOLVEPNP_IPPE_SQUARE)
    if ok and not (np.all(np.isfinite(rvec)) and np.all(np.isfinite(tvec))):
        log.debug("IPPE-square gave a NaN pose for corners %s; using IPPE", corners.tolist())
        ok, rvec, tvec = cv2.solvePnP(obj, uv, intr.K, intr.dist_coeffs, flags=cv2.SOLVEPNP_IPPE)
    if not ok or not (np.all(np.isfinite(rvec)) and np.all(np.isfinite(tvec))):
        return None
    T = make_T(rotvec_to_R(rvec.ravel()), tvec.ravel())
    return MarkerPose(T, reprojection_rms(intr, T, obj, corners))


def marker_pose_candidates(corners: np.ndarray, size: float, intr: Intrinsics) -> list[MarkerPose]:
    """Both IPPE-square solutions (the planar pose ambiguity), best first (NaN solutions
    dropped, general IPPE when IPPE-square gives none; see ``solve_marker_pose``)."""
    obj = marker_object_points(size)
    uv = corners.reshape(4, 1, 2).astype(np.float64)
    n, rvecs, tvecs, _err = cv2.solvePnPGeneric(
        obj, uv, intr.K, intr.dist_coeffs, flags=cv2.SOLVEPNP_IPPE_SQUARE
    )
    if not any(np.all(np.isfinite(r)) for r in rvecs[:n]):
        n, rvecs, tvecs, _err = cv2.solvePnPGeneric(
            obj, uv, intr.K, intr.dist_coeffs, flags=cv2.SOLVEPNP_IPPE
        )
    out = []
    for r, t in zip(rvecs[:n], tvecs[:n]):
        if not (np.all(np.isfinite(r)) and np.all(np.isfinite(t))):
            continue  # degenerate second solution (fronto-parallel)
        T = make_T(rotvec_to_R(np.ravel(r)), np.ravel(t))
        out.append(MarkerPose(T, reprojection_rms(intr, T, obj, corners)))
    return sorted(out, key=lambda p: p.rms_px)
