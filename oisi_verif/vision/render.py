"""Synthetic camera images of the scene: ArUco labels warped into the image, lit by the
LED and the ambient light, blurred, exposed and quantised (see ``sensor.py``).

Geometry. The label lies on a plane, so (without lens distortion) texture pixels map to
image pixels by the homography ``H`` fixed by the four projected corners of the black
square; ``cv2.warpPerspective`` samples the texture at ``H^-1`` of every destination
pixel (bilinear). With distortion, each destination pixel is first undistorted
(``Intrinsics.undistort_pixels``) and ``cv2.remap`` samples the texture at ``H^-1`` of it.

Half-pixel convention. OpenCV places integer pixel coordinates at pixel *centres*, in
the image as in the texture. A texture of ``n`` cells of ``c`` pixels, with a quiet zone
of ``m`` pixels, has its black square covering texture pixels ``m .. m + n c - 1``,
whose outer *edges* are at ``m - 0.5`` and ``m + n c - 0.5``; those edge coordinates
(not ``m`` and ``m + n c``) are what the homography maps to the projected corners, which
are continuous pixel coordinates of the same convention (``Intrinsics.project``).
Writing the region of interest at integer offset ``(x0, y0)`` subtracts ``(x0, y0)``
from the destination points and nothing else. The shading grid is sampled where
``cv2.resize`` places the centres of a coarse image, ``x_j = (j + 1/2) w / g_w - 1/2``.

Sampling. The texture is generated with as many pixels a cell as the cell covers in
the image (at least 2), so bilinear sampling of a black/white edge gives a ramp one
pixel wide centred on the true edge: the fraction of the pixel covered, i.e. area
sampling, without a bias on the edge position.

Speed. Only the bounding region of the visible labels (plus the blur support) is
rendered; the rest of the frame receives no light. Read noise is drawn over the whole
frame only when it reaches 0.5 DN (high gain in the dark); below that a dark pixel
quantises to 0 almost always and nothing downstream can see the difference (the
detector's adaptive-threshold constant is 7 DN).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from .camera import Camera
from .scene import MarkerSpec, Scene
from .sensor import (
    Exposure,
    SensorParams,
    auto_exposure,
    background_noise_sigma_dn,
    blur,
    defocus_sigma_px,
    expose,
)

__all__ = ["Renderer", "RenderedImage"]

#: closest depth [m] at which a label is drawn (the D405 sees nothing sharp nearer)
NEAR_CLIP = 0.02
#: spacing [px] of the grid on which the smooth illumination is evaluated
SHADING_STEP_PX = 8


@dataclass(frozen=True)
class RenderedImage:
    """One synthetic frame: ``image`` (H, W) uint8, the exposure used, the region of
    interest ``roi = (x0, y0, x1, y1)`` that received light (``None`` if nothing was in
    view) and the PSF ``sigma_px``."""

    image: np.ndarray
    exposure: Exposure
    roi: tuple[int, int, int, int] | None
    sigma_px: float


@dataclass
class _Item:
    marker: MarkerSpec
    T_M_C: np.ndarray
    n_W: np.ndarray
    depth: float
    sigma: float


class Renderer:
    """Renders camera images of a ``Scene``; holds a texture cache (per instance)."""

    def __init__(self, sensor: SensorParams | None = None):
        self.sensor = sensor or SensorParams()
        self._textures: dict[tuple, np.ndarray] = {}

    # ------------------------------------------------------------------ textures
    def _texture(self, marker: MarkerSpec, cell_px: int) -> np.ndarray:
        key = (
            marker.dictionary,
            marker.marker_id,
            marker.margin_cells,
            marker.rho_black,
            marker.rho_white,
            cell_px,
        )
        tex = self._textures.get(key)
        if tex is None:
            if len(self._textures) > 256:  # bounded: distances sweep many cell sizes
                self._textures.clear()
            tex = marker.texture(cell_px)
            self._textures[key] = tex
        return tex

    # -------------------------------------------------------------------- render
    def render(
        self, camera: Camera, T_E_W: np.ndarray, scene: Scene, rng: np.random.Generator | None
    ) -> RenderedImage:
        """Image seen by ``camera`` with the end effector at ``T_E_W``."""
        intr = camera.intrinsics
        W, H = intr.width, intr.height
        T_C_W = camera.T_C_W(T_E_W)
        T_W_C = np.linalg.inv(T_C_W)
        items: list[_Item] = []
        bbox = None
        for module in scene.modules:
            for marker in module.markers:
                T_M_C = T_W_C @ module.T_M_W(marker)
                n_C = T_M_C[:3, 2]
                if -n_C @ T_M_C[:3, 3] <= 0.0:  # seen from behind
                    continue
                outline = self._label_outline(marker) @ T_M_C[:3, :3].T + T_M_C[:3, 3]
                if np.any(outline[:, 2] < NEAR_CLIP):
                    continue
                uv = intr.project(outline)
                depth = float(T_M_C[2, 3])
                sigma = defocus_sigma_px(self.sensor, depth)
                pad = int(np.ceil(3.0 * sigma)) + 2
                x0 = max(int(np.floor(uv[:, 0].min())) - pad, 0)
                y0 = max(int(np.floor(uv[:, 1].min())) - pad, 0)
                x1 = min(int(np.ceil(uv[:, 0].max())) + pad + 1, W)
                y1 = min(int(np.ceil(uv[:, 1].max())) + pad + 1, H)
                if x1 <= x0 or y1 <= y0:
                    continue
                items.append(_Item(marker, T_M_C, module.T_M_W(marker)[:3, 2], depth, sigma))
                bbox = (
                    (x0, y0, x1, y1)
                    if bbox is None
                    else (min(bbox[0], x0), min(bbox[1], y0), max(bbox[2], x1), max(bbox[3], y1))
                )

        rate = None
        if bbox is not None:
            x0, y0, x1, y1 = bbox
            rate = np.zeros((y1 - y0, x1 - x0), np.float32)
            for it in items:
                rate += self._marker_rate(camera, T_C_W, scene, it, bbox, T_E_W)
        if rate is not None and np.any(rate > 0.0):
            lit = rate[rate > 0.0]
            peak = float(np.percentile(lit, 98.0))
        else:
            peak = 0.0
        exposure = auto_exposure(self.sensor, peak)
        sigma_bg = background_noise_sigma_dn(self.sensor, exposure)
        if sigma_bg >= 0.5:
            bg = np.float32(sigma_bg) * rng.standard_normal((H, W), dtype=np.float32)
            image = np.clip(np.rint(bg), 0, 2**self.sensor.bits - 1).astype(np.uint8)
        else:
            image = np.zeros((H, W), np.uint8)
        if rate is not None:
            x0, y0, x1, y1 = bbox
            image[y0:y1, x0:x1] = expose(rate, self.sensor, exposure, rng)
        sigma = max((it.sigma for it in items), default=0.0)
        return RenderedImage(image, exposure, bbox, sigma)

    # ------------------------------------------------------------------- helpers
    @staticmethod
    def _label_outline(marker: MarkerSpec, per_edge: int = 4) -> np.ndarray:
        """Points along the label border (marker frame), enough to bound it when distorted."""
        c = marker.label_corners()
        t = np.linspace(0.0, 1.0, per_edge, endpoint=False)[:, None]
        return np.vstack([c[i] + t * (c[(i + 1) % 4] - c[i]) for i in range(4)])

    def _marker_rate(
        self,
        camera: Camera,
        T_C_W: np.ndarray,
        scene: Scene,
        it: _Item,
        bbox: tuple[int, int, int, int],
        T_E_W: np.ndarray,
    ) -> np.ndarray:
        """Electron rate [e-/s] of one marker over the region ``bbox`` (after the PSF)."""
        intr = camera.intrinsics
        x0, y0, x1, y1 = bbox
        w, h = x1 - x0, y1 - y0
        marker = it.marker
        corners_C = marker.object_corners() @ it.T_M_C[:3, :3].T + it.T_M_C[:3, 3]
        n = marker.cells
        # texture resolution ~ one texture pixel per image pixel (module docstring)
        if intr.has_distortion:
            uv_ideal = np.column_stack(
                (
                    intr.fx * corners_C[:, 0] / corners_C[:, 2] + intr.cx,
                    intr.fy * corners_C[:, 1] / corners_C[:, 2] + intr.cy,
                )
            )
        else:
            uv_ideal = intr.project(corners_C)
        edge_px = np.mean(np.linalg.norm(np.roll(uv_ideal, -1, axis=0) - uv_ideal, axis=1))
        c = max(2, int(round(edge_px / n)))
        tex = self._texture(marker, c)
        m = (tex.shape[0] - n * c) // 2
        a, b = m - 0.5, m + n * c - 0.5
        tex_pts = np.array([[a, a], [b, a], [b, b], [a, b]], np.float64)
        Hm = cv2.getPerspectiveTransform(tex_pts.astype(np.float32), uv_ideal.astype(np.float32))
        if not intr.has_distortion:
            T = np.array([[1.0, 0.0, -x0], [0.0, 1.0, -y0], [0.0, 0.0, 1.0]])
            rho = cv2.warpPerspective(
                tex,
                T @ Hm,
                (w, h),
                flags=cv2.INTER_LINEAR,
                borderMode=cv2.BORDER_CONSTANT,
                borderValue=0.0,
            )
        else:
            gx, gy = np.meshgrid(
                np.arange(x0, x1, dtype=np.float64), np.arange(y0, y1, dtype=np.float64)
            )
            ideal = self._undistort_px(intr, np.column_stack((gx.ravel(), gy.ravel())))
            src = cv2.perspectiveTransform(ideal.reshape(-1, 1, 2), np.linalg.inv(Hm))
            mx = src[:, 0, 0].reshape(h, w).astype(np.float32)
            my = src[:, 0, 1].reshape(h, w).astype(np.float32)
            rho = cv2.remap(
                tex, mx, my, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=0.0
            )
        shading = self._shading(intr, T_C_W, scene, it, bbox, T_E_W)
        return blur(rho * shading, it.sigma)

    @staticmethod
    def _undistort_px(intr, uv: np.ndarray) -> np.ndarray:
        return intr.undistort_pixels(np.asarray(uv, dtype=np.float64))

    def _shading(self, intr, T_C_W, scene, it: _Item, bbox, T_E_W) -> np.ndarray:
        """Electron rate per unit reflectance [e-/s] on the region: illuminance of the
        marker plane along each pixel's ray, times cos^4 vignetting and the sensor
        constant. Evaluated on a coarse grid and interpolated (the field is smooth)."""
        x0, y0, x1, y1 = bbox
        w, h = x1 - x0, y1 - y0
        gw = max(2, int(np.ceil(w / SHADING_STEP_PX)))
        gh = max(2, int(np.ceil(h / SHADING_STEP_PX)))
        xs = x0 + (np.arange(gw) + 0.5) * w / gw - 0.5  # centres as cv2.resize sees them
        ys = y0 + (np.arange(gh) + 0.5) * h / gh - 0.5
        gx, gy = np.meshgrid(xs, ys)
        uv = np.column_stack((gx.ravel(), gy.ravel()))
        if intr.has_distortion:
            uv = self._undistort_px(intr, uv)
        rays = np.column_stack(
            ((uv[:, 0] - intr.cx) / intr.fx, (uv[:, 1] - intr.cy) / intr.fy, np.ones(len(uv)))
        )
        n_C = it.T_M_C[:3, 2]
        denom = rays @ n_C
        with np.errstate(divide="ignore", invalid="ignore"):
            s = (n_C @ it.T_M_C[:3, 3]) / denom
        hit = np.isfinite(s) & (s > 0.0)
        s = np.where(hit, s, 1.0)
        X_C = rays * s[:, None]
        X_W = X_C @ T_C_W[:3, :3].T + T_C_W[:3, 3]
        E = scene.lighting.illuminance(X_W, it.n_W, T_E_W)
        cos4 = 1.0 / (1.0 + rays[:, 0] ** 2 + rays[:, 1] ** 2) ** 2
        g = np.where(hit, E * cos4 * self.sensor.electrons_per_lux_second, 0.0)
        g = g.reshape(gh, gw).astype(np.float32)
        return cv2.resize(g, (w, h), interpolation=cv2.INTER_LINEAR)
