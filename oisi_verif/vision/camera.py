"""Camera model: Intel RealSense D405 colour cameras and their mounting on the active
interface (the ``T_C1^E``, ``T_C2^E`` of eq (5)).

Pixel convention (OpenCV's): integer pixel coordinates ``(u, v)`` are pixel *centres*;
the image spans ``[-0.5, W - 0.5] x [-0.5, H - 0.5]``; so a principal point in the
middle of a ``W x H`` image is ``((W - 1) / 2, (H - 1) / 2)``.

Intrinsics (../shared/docs/REFERENCES.md, "Vision"): the D405 colour stream at
1280 x 720 has a nominal field of view of about 87 x 58 deg, so
``f_x = 640 / tan(43.5 deg) = 674.4 px`` and ``f_y = 360 / tan(29 deg) = 649.4 px``.
The two focal lengths differ because the nominal FOV figures are rounded; we keep both
as published rather than invent a square pixel. Distortion follows OpenCV's
Brown-Conrady model ``(k1, k2, p1, p2, k3)``; it is zero by default (the D405 reports
near-zero coefficients for its rectified colour stream -- *uncertain*, hence optional).

Mounting (an assumption: the paper's Fig. 3(c) shows the two cameras "on either side"
of the 95 mm active interface without dimensions): the D405 body is 42 mm wide, so the
optical centres sit at ``x_E = -/+ b/2`` with a baseline ``b = 0.14 m`` (interface
radius 47.5 mm + half a camera body 21 mm + 1.5 mm clearance, each side), in the
plane of the docking face (``z_E = 0``). Both cameras are toed in about ``y_E`` so their
optical axes cross on the interface axis at ``z_E = 0.25 m``, the middle of the
0.1-0.5 m working range; with parallel axes a marker on the interface axis at 0.1 m
would fall outside the 43.5 deg half field of view. Camera axes: ``x_C`` along
``x_E`` (before toe-in), ``y_C`` along ``y_E``, ``z_C`` along ``z_E``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .transforms import inv_T, make_T, rot_y

__all__ = ["Intrinsics", "Camera", "StereoRig", "d405_intrinsics", "d405_rig"]

#: D405 colour stream nominal field of view [deg] (REFERENCES.md, Vision)
D405_HFOV_DEG = 87.0
D405_VFOV_DEG = 58.0


@dataclass(frozen=True)
class Intrinsics:
    """Pinhole intrinsics [px] and OpenCV distortion ``(k1, k2, p1, p2, k3)``."""

    width: int = 1280
    height: int = 720
    fx: float = 674.4
    fy: float = 649.4
    cx: float = 639.5
    cy: float = 359.5
    dist: tuple[float, float, float, float, float] = (0.0, 0.0, 0.0, 0.0, 0.0)

    @property
    def K(self) -> np.ndarray:
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    @property
    def dist_coeffs(self) -> np.ndarray:
        return np.asarray(self.dist, dtype=float)

    @property
    def has_distortion(self) -> bool:
        return any(abs(d) > 0.0 for d in self.dist)

    def distort_normalized(self, xn: np.ndarray, yn: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """OpenCV's Brown-Conrady model on normalised coordinates ``x/z, y/z``."""
        if not self.has_distortion:
            return xn, yn
        k1, k2, p1, p2, k3 = self.dist
        r2 = xn * xn + yn * yn
        radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3))
        xd = xn * radial + 2.0 * p1 * xn * yn + p2 * (r2 + 2.0 * xn * xn)
        yd = yn * radial + p1 * (r2 + 2.0 * yn * yn) + 2.0 * p2 * xn * yn
        return xd, yd

    def undistort_normalized(
        self, xd: np.ndarray, yd: np.ndarray, max_iter: int = 50, tol: float = 1e-13
    ) -> tuple[np.ndarray, np.ndarray]:
        """Inverse of ``distort_normalized`` by fixed-point iteration (OpenCV's scheme),
        run until the update is below ``tol``; exact to round-off for the mild
        distortion of the D405 (checked in the tests by a round trip)."""
        if not self.has_distortion:
            return xd, yd
        k1, k2, p1, p2, k3 = self.dist
        x, y = xd.copy(), yd.copy()
        for _ in range(max_iter):
            r2 = x * x + y * y
            radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3))
            dx = 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x)
            dy = p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y
            xn = (xd - dx) / radial
            yn = (yd - dy) / radial
            step = max(float(np.max(np.abs(xn - x))), float(np.max(np.abs(yn - y))))
            x, y = xn, yn
            if step < tol:
                break
        return x, y

    def undistort_pixels(self, uv: np.ndarray) -> np.ndarray:
        """Ideal (undistorted) pixel coordinates of observed pixels ``uv`` ``(N, 2)``."""
        x, y = self.undistort_normalized(
            (uv[:, 0] - self.cx) / self.fx, (uv[:, 1] - self.cy) / self.fy
        )
        return np.column_stack((self.fx * x + self.cx, self.fy * y + self.cy))

    def project(self, X_C: np.ndarray) -> np.ndarray:
        """Pixel coordinates ``(N, 2)`` of points ``X_C`` ``(N, 3)`` [m] in the camera frame.

        Same model as ``cv2.projectPoints`` (checked in the tests); points behind the
        camera give meaningless pixels, callers check ``z > 0`` first.
        """
        X_C = np.asarray(X_C, dtype=float)
        z = X_C[:, 2]
        xd, yd = self.distort_normalized(X_C[:, 0] / z, X_C[:, 1] / z)
        return np.column_stack((self.fx * xd + self.cx, self.fy * yd + self.cy))

    def fov_deg(self) -> tuple[float, float]:
        """Full horizontal and vertical field of view [deg] of the undistorted pinhole."""
        return (
            float(np.degrees(2 * np.arctan((self.width / 2) / self.fx))),
            float(np.degrees(2 * np.arctan((self.height / 2) / self.fy))),
        )


def d405_intrinsics(
    width: int = 1280,
    height: int = 720,
    dist: tuple[float, float, float, float, float] = (0.0,) * 5,
) -> Intrinsics:
    """Nominal D405 colour intrinsics from the published field of view (module docstring)."""
    fx = (width / 2) / np.tan(np.radians(D405_HFOV_DEG / 2))
    fy = (height / 2) / np.tan(np.radians(D405_VFOV_DEG / 2))
    return Intrinsics(
        width,
        height,
        float(fx),
        float(fy),
        (width - 1) / 2,
        (height - 1) / 2,
        tuple(float(d) for d in dist),
    )


@dataclass(frozen=True)
class Camera:
    """One camera: intrinsics and its mounting ``T_C^E`` on the end effector."""

    name: str
    intrinsics: Intrinsics
    T_C_E: np.ndarray = field(repr=False)

    def T_C_W(self, T_E_W: np.ndarray) -> np.ndarray:
        """Camera pose in the world, first two factors of eq (5): ``T_E^W T_C^E``."""
        return T_E_W @ self.T_C_E

    def T_W_C(self, T_E_W: np.ndarray) -> np.ndarray:
        return inv_T(self.T_C_W(T_E_W))


@dataclass(frozen=True)
class StereoRig:
    """The two cameras of the vision module (C1 at ``-x_E``, C2 at ``+x_E``)."""

    cameras: tuple[Camera, ...]
    baseline: float
    convergence_distance: float

    def __iter__(self):
        return iter(self.cameras)

    def __len__(self) -> int:
        return len(self.cameras)


def d405_rig(
    baseline: float = 0.14,
    convergence_distance: float = 0.25,
    setback: float = 0.0,
    intrinsics: Intrinsics | None = None,
) -> StereoRig:
    """Two D405 cameras on either side of the active interface (module docstring).

    ``baseline`` [m]: distance between the optical centres, along ``x_E``.
    ``convergence_distance`` [m]: distance along ``z_E`` at which the optical axes cross
    (``inf`` or ``0`` for parallel axes). ``setback`` [m]: optical centres this far behind
    the docking face (``z_E = -setback``).
    """
    intr = intrinsics or d405_intrinsics()
    half = baseline / 2.0
    if convergence_distance and np.isfinite(convergence_distance):
        toe = float(np.arctan2(half, convergence_distance + setback))
    else:
        toe = 0.0
    cams = []
    # C1 at -x_E turns its axis towards +x_E: a positive rotation about y_E does that
    for name, sx in (("C1", -1.0), ("C2", 1.0)):
        R = rot_y(-sx * toe)
        cams.append(Camera(name, intr, make_T(R, [sx * half, 0.0, -setback])))
    return StereoRig(tuple(cams), float(baseline), float(convergence_distance))
