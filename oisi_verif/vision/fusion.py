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
cost is a small Levenberg-Marquardt problem (7 unknowns, 16 residuals for one marker),
solved here with an analytic Jacobian (about 1 ms).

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


def _residuals(T_G_W: np.ndarray, data, kappa: float = 1.0) -> np.ndarray:
    """Reprojection residuals [px] of every corner (object points scaled by ``kappa``)."""
    return _residuals_jacobian(T_G_W, data, kappa, jacobian=False)[0]


def _residuals_jacobian(
    T_G_W: np.ndarray, data, kappa: float = 1.0, *, jacobian: bool = True, with_scale: bool = False
):
    """Residuals ``r`` (2 per corner) and their Jacobian ``J`` with respect to
    ``(omega, delta_p[, delta_kappa])``: the pose is perturbed on the left in W,
    ``X_W = exp([omega]) R kappa X_G + p + delta_p``, so at zero perturbation
    ``dX_W/domega = -[X_W - p]_x``, ``dX_W/ddelta_p = I``, ``dX_W/dkappa = R X_G``.
    The projection's derivative includes OpenCV's distortion model. A point behind a
    camera gives a large constant residual (and a zero Jacobian row)."""
    R, p = T_G_W[:3, :3], T_G_W[:3, 3]
    n = 7 if with_scale else 6
    rs, Js = [], []
    for cam, T_W_C, X_G, uv in data:
        intr = cam.intrinsics
        A = X_G @ R.T  # R X_G
        X_W = kappa * A + p
        R_CW = T_W_C[:3, :3]
        X_C = X_W @ R_CW.T + T_W_C[:3, 3]
        z = X_C[:, 2]
        if np.any(z <= 1e-6):
            rs.append(np.full(2 * len(uv), 1e6))
            Js.append(np.zeros((2 * len(uv), n)))
            continue
        x, y = X_C[:, 0] / z, X_C[:, 1] / z
        xd, yd = intr.distort_normalized(x, y)
        r = np.column_stack(
            (intr.fx * xd + intr.cx - uv[:, 0], intr.fy * yd + intr.cy - uv[:, 1])
        ).ravel()
        rs.append(r)
        if not jacobian:
            continue
        # d(xd, yd)/d(x, y)
        if intr.has_distortion:
            k1, k2, p1, p2, k3 = intr.dist
            r2 = x * x + y * y
            rad = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3))
            drad = k1 + r2 * (2.0 * k2 + 3.0 * k3 * r2)
            a11 = rad + 2.0 * x * x * drad + 2.0 * p1 * y + 6.0 * p2 * x
            a12 = 2.0 * x * y * drad + 2.0 * p1 * x + 2.0 * p2 * y
            a21 = a12
            a22 = rad + 2.0 * y * y * drad + 6.0 * p1 * y + 2.0 * p2 * x
        else:
            a11 = a22 = np.ones_like(x)
            a12 = a21 = np.zeros_like(x)
        iz = 1.0 / z
        N = len(uv)
        # d(u, v)/dX_C = diag(fx, fy) d(xd, yd)/d(x, y) [[1/z, 0, -x/z], [0, 1/z, -y/z]]
        Fc = np.empty((N, 2, 3))
        Fc[:, 0, 0] = intr.fx * a11 * iz
        Fc[:, 0, 1] = intr.fx * a12 * iz
        Fc[:, 0, 2] = -intr.fx * (a11 * x + a12 * y) * iz
        Fc[:, 1, 0] = intr.fy * a21 * iz
        Fc[:, 1, 1] = intr.fy * a22 * iz
        Fc[:, 1, 2] = -intr.fy * (a21 * x + a22 * y) * iz
        G = Fc @ R_CW  # d(u, v)/dX_W, (N, 2, 3)
        q = (X_W - p)[:, None, :]
        J = np.empty((N, 2, n))
        # each row g of G: g (-[q]_x) = -(g x q) = q x g
        J[..., 0] = q[..., 1] * G[..., 2] - q[..., 2] * G[..., 1]
        J[..., 1] = q[..., 2] * G[..., 0] - q[..., 0] * G[..., 2]
        J[..., 2] = q[..., 0] * G[..., 1] - q[..., 1] * G[..., 0]
        J[..., 3:6] = G
        if with_scale:
            J[..., 6] = (G * A[:, None, :]).sum(axis=2)
        Js.append(J.reshape(2 * N, n))
    r = np.concatenate(rs)
    return r, (np.vstack(Js) if jacobian else None)


def _lm(T0: np.ndarray, data, with_scale: bool, max_iter: int = 50):
    """Levenberg-Marquardt on the left perturbation (re-linearised at every accepted
    step), Marquardt's diagonal scaling. Returns ``(T, kappa, r, J)`` at the solution."""
    T, kappa = T0.copy(), 1.0
    r, J = _residuals_jacobian(T, data, kappa, with_scale=with_scale)
    cost = float(r @ r)
    mu = 1e-3
    for _ in range(max_iter):
        H = J.T @ J
        g = J.T @ r
        try:
            delta = -np.linalg.solve(H + mu * np.diag(np.diag(H) + 1e-12), g)
        except np.linalg.LinAlgError:
            break
        T_new = make_T(rotvec_to_R(delta[:3]) @ T[:3, :3], T[:3, 3] + delta[3:6])
        k_new = kappa + (delta[6] if with_scale else 0.0)
        r_new, J_new = _residuals_jacobian(T_new, data, k_new, with_scale=with_scale)
        c_new = float(r_new @ r_new)
        if c_new < cost:
            small = cost - c_new < 1e-12 * (1.0 + cost) or (
                np.linalg.norm(delta[:3]) < 1e-10 and np.linalg.norm(delta[3:6]) < 1e-12
            )
            T, kappa, r, J, cost = T_new, k_new, r_new, J_new, c_new
            mu = max(mu / 3.0, 1e-9)
            if small:
                break
        else:
            mu *= 4.0
            if mu > 1e8:
                break
    return T, kappa, r, J


def _refine(T0: np.ndarray, data, method: str, estimate_scale: bool = False) -> PoseEstimate:
    """LM over the left perturbation of ``T0`` (and ``kappa`` when ``estimate_scale``).

    Object points are in G; scaling them by ``kappa`` about the origin of G is the
    scaling of the marker about its centre when ``T_M^G`` has no translation (the
    default); with an offset marker it also scales the offset, which is what a scale
    error of the whole drawing would do.
    """
    n = 7 if estimate_scale else 6
    T, kappa, r, J = _lm(T0, data, estimate_scale)
    m = r.size
    rms = float(np.sqrt(r @ r / (m // 2)))  # RMS image distance per corner [px]
    s2 = float(r @ r) / (m - n) if m > n else float("nan")
    try:
        cov = (s2 * np.linalg.inv(J.T @ J))[:6, :6]
    except np.linalg.LinAlgError:
        cov = np.full((6, 6), np.nan)
    return PoseEstimate(T, rms, cov, len(data), m // 2, method, float(kappa))


def single_camera_estimate(
    view: CameraView, markers: dict[int, MarkerSpec], T_E_W: np.ndarray
) -> PoseEstimate | None:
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
    r, J = _residuals_jacobian(T_G_W, data)
    s2 = float(r @ r) / (r.size - 6)
    try:
        cov = s2 * np.linalg.inv(J.T @ J)
    except np.linalg.LinAlgError:
        cov = np.full((6, 6), np.nan)
    return PoseEstimate(T_G_W, mp.rms_px, cov, 1, 4, f"ippe-square:{view.camera.name}")


def fuse(
    views,
    markers: dict[int, MarkerSpec],
    T_E_W: np.ndarray,
    max_rms_px: float = 1.0,
    estimate_scale: bool = True,
) -> PoseEstimate | None:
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
        est = _refine(T0, data, "joint-lm+scale" if estimate_scale else "joint-lm", estimate_scale)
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
