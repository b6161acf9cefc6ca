"""Module pose in the world from one or both cameras: the chain of eq (5) and the
joint refinement over both cameras' corners.

Eq (5):  ``T_G^W = T_E^W T_C1^E T_G^C1 = T_E^W T_C2^E T_G^C2``, where
``T_G^C = T_M^C (T_M^G)^-1`` and ``T_M^C`` comes from PnP on the marker's corners.

Fusion (why a joint refinement rather than averaging the two single-camera poses):
a single camera measures the range of a marker of side ``L`` from its apparent size,
``dZ ~ Z^2 du / (f L)``, and a symmetric corner bias (the sub-pixel refinement pulls
the corners of a sharp square inwards by a few hundredths of a pixel) biases every
single-camera range the same way, so averaging two of them keeps the bias and only
cuts the random part by sqrt(2). Minimising the reprojection error of all corners in
both cameras over one pose ``T_G^W`` also uses the parallax between the views,
``dZ ~ Z^2 du / (f b)`` with the 0.14 m baseline ``b`` 3.5 times the marker side, and
the parallax is immune to a symmetric shrinking of the corners. It also resolves the
two-fold IPPE ambiguity of a small, far planar target (the flipped solution does not
fit the other view), and it satisfies both equalities of eq (5) by construction. The
cost is a small Levenberg-Marquardt problem (7 unknowns, 16 residuals for one marker).

Apparent marker scale (the 7th unknown, ``kappa``). With the range fixed by parallax,
corners pulled inwards by the refinement are no longer explained by a larger range,
and a 6-parameter fit explains the smaller image of the square by *tilting* it (a
foreshortening): measured on the default study that makes the fused orientation error
(mean 0.53 deg) worse than a single camera's (0.27 deg). Because two views make the
size of the square observable, the refinement estimates the object points as
``kappa X`` (``kappa`` = apparent size / nominal size; it also absorbs a printing-scale
error), and the tilt goes away. ``kappa`` is estimated only when two or more cameras
see the markers (with one camera it is not observable and stays 1);
``estimate_scale=False`` gives the plain 6-parameter fit.

Quality figures: the reprojection RMS [px] over all corners, and the covariance
``Sigma = s^2 (J^T J)^-1`` of the 6 parameters (rotation vector of the left
perturbation in W [rad], then position in W [m]), with ``s^2 = |r|^2 / (m - 6)`` the a
posteriori variance of a corner coordinate (``m`` residuals).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from .camera import Camera
from .detect import Detection
from .pose import marker_pose_candidates, solve_marker_pose
from .scene import MarkerSpec
from .transforms import inv_T, make_T, rotvec_to_R

__all__ = ["CameraView", "PoseEstimate", "chain_eq5", "single_camera_estimate", "fuse"]


@dataclass(frozen=True)
class CameraView:
    """What one camera contributes: the camera, its pose ``T_C^W = T_E^W T_C^E`` and the
    detections of the markers of the module being estimated."""

    camera: Camera
    T_C_W: np.ndarray
    detections: tuple[Detection, ...]


@dataclass(frozen=True)
class PoseEstimate:
    """Estimated ``T_G^W`` with its reprojection RMS [px], covariance (6x6: rotation [rad]
    then position [m], both in W; marginal over ``scale`` when that was estimated), the
    number of cameras and corners used and the apparent marker scale ``kappa``."""

    T_G_W: np.ndarray
    rms_px: float
    cov: np.ndarray
    n_cameras: int
    n_points: int
    method: str
    scale: float = 1.0

    @property
    def position_sigma(self) -> np.ndarray:
        """Standard deviation [m] of the position along x, y, z of W."""
        return np.sqrt(np.clip(np.diag(self.cov)[3:], 0.0, None))


def chain_eq5(T_E_W: np.ndarray, T_C_E: np.ndarray, T_G_C: np.ndarray) -> np.ndarray:
    """Eq (5): ``T_G^W = T_E^W T_C^E T_G^C``."""
    return T_E_W @ T_C_E @ T_G_C


def _points(views, markers: dict[int, MarkerSpec]):
    """Per view: (camera, T_W_C, object points in G (N,3), corners (N,2))."""
    out = []
    for v in views:
        obj, uv = [], []
        for det in v.detections:
            mk = markers.get(det.marker_id)
            if mk is None:
                continue
            X_M = mk.object_corners()
            obj.append(X_M @ mk.T_M_G[:3, :3].T + mk.T_M_G[:3, 3])
            uv.append(det.corners)
        if obj:
            out.append((v.camera, inv_T(v.T_C_W), np.vstack(obj), np.vstack(uv)))
    return out


def _residuals(T_G_W: np.ndarray, data) -> np.ndarray:
    res = []
    for cam, T_W_C, X_G, uv in data:
        T = T_W_C @ T_G_W
        X_C = X_G @ T[:3, :3].T + T[:3, 3]
        if np.any(X_C[:, 2] <= 1e-6):
            return np.full(sum(len(d[3]) * 2 for d in data), 1e6)
        res.append((cam.intrinsics.project(X_C) - uv).ravel())
    return np.concatenate(res)


def _perturbed(T0: np.ndarray, x: np.ndarray) -> np.ndarray:
    return make_T(rotvec_to_R(x[:3]) @ T0[:3, :3], T0[:3, 3] + x[3:6])


def _scaled(data, kappa: float):
    return [(cam, T_W_C, X_G * kappa, uv) for cam, T_W_C, X_G, uv in data]


def _refine(T0: np.ndarray, data, method: str, estimate_scale: bool = False) -> PoseEstimate:
    """LM over the left perturbation of ``T0`` (and ``kappa`` when ``estimate_scale``).

    Object points are in G; scaling them by ``kappa`` about the origin of G is the
    scaling of the marker about its centre when ``T_M^G`` has no translation (the
    default); with an offset marker it also scales the offset, which is what a scale
    error of the whole drawing would do.
    """
    n = 7 if estimate_scale else 6
    x0 = np.zeros(n)
    if estimate_scale:
        x0[6] = 1.0
        fun = lambda x: _residuals(_perturbed(T0, x), _scaled(data, x[6]))  # noqa: E731
    else:
        fun = lambda x: _residuals(_perturbed(T0, x), data)  # noqa: E731
    sol = least_squares(fun, x0, method="lm",
                        x_scale=np.array([1e-2] * 3 + [1e-3] * 3 + [1e-3] * (n - 6)))
    T = _perturbed(T0, sol.x)
    r = sol.fun
    m = r.size
    rms = float(np.sqrt(r @ r / (m // 2)))          # RMS image distance per corner [px]
    J = sol.jac
    s2 = float(r @ r) / (m - n) if m > n else float("nan")
    try:
        cov = (s2 * np.linalg.inv(J.T @ J))[:6, :6]
    except np.linalg.LinAlgError:
        cov = np.full((6, 6), np.nan)
    kappa = float(sol.x[6]) if estimate_scale else 1.0
    return PoseEstimate(T, rms, cov, len(data), m // 2, method, kappa)


def single_camera_estimate(view: CameraView, markers: dict[int, MarkerSpec],
                           T_E_W: np.ndarray) -> PoseEstimate | None:
    """One camera, ``cv2.solvePnP`` (IPPE-square) on its largest marker, chained by eq (5).

    This is the estimator the paper describes ("simplified to the PnP problem"); no
    refinement is applied. The covariance is evaluated at the PnP solution.
    """
    best = None
    for det in view.detections:
        mk = markers.get(det.marker_id)
        if mk is None:
            continue
        area = _image_area(det.corners)
        if best is None or area > best[0]:
            best = (area, det, mk)
    if best is None:
        return None
    _, det, mk = best
    mp = solve_marker_pose(det.corners, mk.size, view.camera.intrinsics)
    if mp is None:
        return None
    T_G_C = mp.T_M_C @ inv_T(mk.T_M_G)
    T_G_W = chain_eq5(T_E_W, view.camera.T_C_E, T_G_C)
    data = _points([CameraView(view.camera, view.T_C_W, (det,))], markers)
    r = _residuals(T_G_W, data)
    eps = 1e-7
    J = np.column_stack([(_residuals(_perturbed(T_G_W, e), data) - r) / eps
                         for e in np.eye(6) * eps])
    s2 = float(r @ r) / (r.size - 6)
    try:
        cov = s2 * np.linalg.inv(J.T @ J)
    except np.linalg.LinAlgError:
        cov = np.full((6, 6), np.nan)
    return PoseEstimate(T_G_W, mp.rms_px, cov, 1, 4, f"ippe-square:{view.camera.name}")


def fuse(views, markers: dict[int, MarkerSpec], T_E_W: np.ndarray,
         max_rms_px: float = 1.0, estimate_scale: bool = True) -> PoseEstimate | None:
    """Joint Levenberg-Marquardt refinement of ``T_G^W`` over every detected corner of
    the module's markers in every camera (module docstring). Starts from the IPPE
    candidates of each camera (both solutions of the planar ambiguity) chained by eq (5)
    and keeps the one with the lowest joint cost. ``None`` if no camera sees a marker.

    When the cameras disagree (joint RMS above ``max_rms_px``, i.e. one camera's corners
    are wrong; seen on very oblique views where the corner refinement slips) the estimate
    falls back to the camera whose markers cover the largest image area (the least
    foreshortened, closest view), refined alone (method ``fallback:<camera>``).
    """
    data = _points(views, markers)
    if not data:
        return None
    starts = []
    for v in views:
        for det in v.detections:
            mk = markers.get(det.marker_id)
            if mk is None:
                continue
            for cand in marker_pose_candidates(det.corners, mk.size, v.camera.intrinsics):
                starts.append(chain_eq5(T_E_W, v.camera.T_C_E, cand.T_M_C @ inv_T(mk.T_M_G)))
    # IPPE returns NaN for the second solution of a fronto-parallel square: drop those
    starts = [T for T in starts if np.all(np.isfinite(T))]
    if not starts:
        return None
    costs = [float(np.sum(_residuals(T, data) ** 2)) for T in starts]
    T0 = starts[int(np.argmin(costs))]
    if len(data) > 1:
        est = _refine(T0, data, "joint-lm+scale" if estimate_scale else "joint-lm",
                      estimate_scale)
    else:
        est = _refine(T0, data, "lm:" + data[0][0].name)
    if len(data) == 1 or est.rms_px <= max_rms_px:
        return est
    areas = [_image_area(uv) for _cam, _T, _X, uv in data]
    k = int(np.argmax(areas))
    one = [data[k]]
    costs = [float(np.sum(_residuals(T, one) ** 2)) for T in starts]
    return _refine(starts[int(np.argmin(costs))], one, "fallback:" + data[k][0].name)


def _image_area(uv: np.ndarray) -> float:
    """Total image area [px^2] of the quadrilaterals (4 corners each) in ``uv``."""
    q = uv.reshape(-1, 4, 2)
    d1 = q[:, 2] - q[:, 0]
    d2 = q[:, 3] - q[:, 1]
    return float(np.sum(0.5 * np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])))
