"""Superellipse bodies and their closed-form Minkowski sums (paper Sec. IV-C, ref. [25]).

A superellipse in its own frame is ``|x/a|^(2/eps) + |y/b|^(2/eps) <= 1`` with semi-axes
``a``, ``b`` [m] and shape exponent ``0 < eps < 2`` (convex; ``eps = 1`` an ellipse,
``eps -> 0`` a rectangle, ``eps -> 2`` a rhombus). It is posed in the plane (the world
frame of the truss: x, y in the truss plane) by a rotation ``theta`` [rad] and a centre
``(cx, cy)`` [m].

Closed forms used (Ruan & Chirikjian, CAD 2021; Yan & Chirikjian, Geom. Dedicata 2015):

- support function, with ``q = 2 / (2 - eps)``::

      h0(n) = (|a n_x|^q + |b n_y|^q)^(1/q),      h(n) = h0(R^T n) + n . c      (S1)

- boundary point with outward normal ``n`` (any length; the map is 0-homogeneous)::

      x0_i(n) = a_i sgn(n_i) |a_i n_i|^(eps/(2-eps)) / (sum_j |a_j n_j|^q)^(eps/2),
      x(n) = R x0(R^T n) + c                                                   (S2)

- boundary of a Minkowski sum ``A (+) B``: ``x(n) = x_A(n) + x_B(n)``, support
  ``h_A + h_B``                                                                (S3)
- configuration obstacle of a robot body ``B`` (posed relative to its reference point)
  around an obstacle ``O``: ``O (+) (-B)``, boundary ``x_O(n) - x_B(-n)``       (S4)

Point tests use the support functions only: for a convex set ``C`` and a point ``p``,

      g(p) = max over unit n of ( n . p - h_C(n) )                              (S5)

is the Euclidean distance from ``p`` to ``C`` when ``p`` is outside and minus the distance
to the boundary when inside; ``p`` is in ``C`` iff ``g(p) <= 0``. The maximum over the angle
of ``n`` is found by dense sampling and a bounded golden-section refinement around the best
sampled local maxima, vectorised over points. The result can only under-estimate ``g``
(every evaluated value is a value of the function), so an error makes a point look closer
or deeper, which is the safe side for collision checks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "Superellipse",
    "MinkowskiSum",
    "configuration_obstacle",
    "support_gap",
    "unit_normals",
]

_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


def unit_normals(angles: np.ndarray) -> np.ndarray:
    """Unit vectors ``(cos t, sin t)`` for ``angles`` [rad]; shape ``angles.shape + (2,)``."""
    angles = np.asarray(angles, dtype=float)
    return np.stack((np.cos(angles), np.sin(angles)), axis=-1)


@dataclass(frozen=True)
class Superellipse:
    """A convex superellipse posed in the truss plane.

    ``a``, ``b``: semi-axes [m] along the body's own x and y; ``eps``: shape exponent
    (0 < eps < 2); ``theta``: rotation of the body frame [rad]; ``cx``, ``cy``: centre [m].
    """

    a: float
    b: float
    eps: float = 1.0
    theta: float = 0.0
    cx: float = 0.0
    cy: float = 0.0

    def __post_init__(self) -> None:
        for name in ("a", "b"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0.0):
                raise ValueError(
                    f"superellipse semi-axis {name} must be a positive length in m, got {v!r}"
                )
        if not (math.isfinite(self.eps) and 0.0 < self.eps < 2.0):
            raise ValueError(
                f"superellipse eps must be in (0, 2) for a convex body, got {self.eps!r}"
            )
        for name in ("theta", "cx", "cy"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"superellipse {name} must be finite")

    # ----------------------------------------------------------------- frames
    @property
    def center(self) -> np.ndarray:
        return np.array([self.cx, self.cy])

    @property
    def rotation(self) -> np.ndarray:
        c, s = math.cos(self.theta), math.sin(self.theta)
        return np.array([[c, -s], [s, c]])

    @property
    def q(self) -> float:
        """Exponent of the support function (S1), ``2 / (2 - eps)``."""
        return 2.0 / (2.0 - self.eps)

    @property
    def bounding_radius(self) -> float:
        """Radius [m] of a centred disc containing the body (exact for eps >= 1)."""
        # the farthest boundary point from the centre is on an axis (eps <= 1) or on the
        # diagonal direction of the axes box (eps > 1 bulges less than the box corner)
        return math.hypot(self.a, self.b) if self.eps < 1.0 else max(self.a, self.b)

    def moved(self, dx: float, dy: float) -> Superellipse:
        """The same body translated by ``(dx, dy)`` [m]."""
        return Superellipse(self.a, self.b, self.eps, self.theta, self.cx + dx, self.cy + dy)

    def reflected(self) -> Superellipse:
        """``-B = {-x : x in B}``: a superellipse is centrally symmetric, so only c flips."""
        return Superellipse(self.a, self.b, self.eps, self.theta, -self.cx, -self.cy)

    def _to_body(self, n: np.ndarray) -> np.ndarray:
        # R^T n for row vectors n (..., 2)
        c, s = math.cos(self.theta), math.sin(self.theta)
        nx, ny = n[..., 0], n[..., 1]
        return np.stack((c * nx + s * ny, -s * nx + c * ny), axis=-1)

    # ---------------------------------------------------------- closed forms
    def support(self, n: np.ndarray) -> np.ndarray:
        """Support function h(n) = max over x in B of n . x  [m], eq. (S1); n shape (..., 2)."""
        n = np.asarray(n, dtype=float)
        nb = self._to_body(n)
        u = np.abs(nb[..., 0]) * self.a
        w = np.abs(nb[..., 1]) * self.b
        m = np.maximum(u, w)
        safe = np.where(m > 0.0, m, 1.0)
        q = self.q
        h0 = m * ((u / safe) ** q + (w / safe) ** q) ** (1.0 / q)
        return h0 + n[..., 0] * self.cx + n[..., 1] * self.cy

    def boundary_point(self, n: np.ndarray) -> np.ndarray:
        """Boundary point [m] whose outward normal is ``n`` (any length), eq. (S2)."""
        n = np.asarray(n, dtype=float)
        nb = self._to_body(n)
        u = np.abs(nb[..., 0]) * self.a
        w = np.abs(nb[..., 1]) * self.b
        m = np.maximum(u, w)
        if np.any(m == 0.0):
            raise ValueError("boundary_point needs non-zero normals")
        u, w = u / m, w / m  # 0-homogeneous: scale so the larger term is 1 (no overflow)
        p = self.eps / (2.0 - self.eps)
        den = (u**self.q + w**self.q) ** (self.eps / 2.0)
        x0 = self.a * np.sign(nb[..., 0]) * u**p / den
        y0 = self.b * np.sign(nb[..., 1]) * w**p / den
        c, s = math.cos(self.theta), math.sin(self.theta)
        return np.stack((c * x0 - s * y0 + self.cx, s * x0 + c * y0 + self.cy), axis=-1)

    def implicit(self, points: np.ndarray) -> np.ndarray:
        """``|x/a|^(2/eps) + |y/b|^(2/eps)`` in the body frame: < 1 inside, 1 on the boundary."""
        p = np.asarray(points, dtype=float) - self.center
        pb = self._to_body(p)
        e = 2.0 / self.eps
        return np.abs(pb[..., 0] / self.a) ** e + np.abs(pb[..., 1] / self.b) ** e

    def parametric(self, t: np.ndarray) -> np.ndarray:
        """Boundary by the classical angle parametrisation (not the normal map):
        ``x = a sgn(cos t)|cos t|^eps``, ``y = b sgn(sin t)|sin t|^eps`` [m]."""
        t = np.asarray(t, dtype=float)
        ct, st = np.cos(t), np.sin(t)
        x0 = self.a * np.sign(ct) * np.abs(ct) ** self.eps
        y0 = self.b * np.sign(st) * np.abs(st) ** self.eps
        c, s = math.cos(self.theta), math.sin(self.theta)
        return np.stack((c * x0 - s * y0 + self.cx, s * x0 + c * y0 + self.cy), axis=-1)

    def boundary(self, count: int = 256) -> np.ndarray:
        """``count`` boundary points [m] from equally spaced normal angles, eq. (S2)."""
        return self.boundary_point(unit_normals(np.linspace(0, 2 * np.pi, count, endpoint=False)))

    def signed_distance(self, points: np.ndarray, **kw) -> np.ndarray:
        """Signed distance [m] of points to this body (eq. S5); negative inside."""
        return MinkowskiSum((self,)).signed_distance(points, **kw)


@dataclass(frozen=True)
class MinkowskiSum:
    """The Minkowski sum of superellipses ``terms[0] (+) terms[1] (+) ...`` (eq. S3)."""

    terms: tuple[Superellipse, ...]

    def __post_init__(self) -> None:
        if not self.terms:
            raise ValueError("a Minkowski sum needs at least one body")

    def support(self, n: np.ndarray) -> np.ndarray:
        """h(n) = sum of the terms' support functions [m]."""
        h = self.terms[0].support(n)
        for t in self.terms[1:]:
            h = h + t.support(n)
        return h

    def boundary_point(self, n: np.ndarray) -> np.ndarray:
        """x(n) = sum of the terms' boundary points with the same normal [m] (eq. S3)."""
        x = self.terms[0].boundary_point(n)
        for t in self.terms[1:]:
            x = x + t.boundary_point(n)
        return x

    def boundary(self, count: int = 256) -> np.ndarray:
        return self.boundary_point(unit_normals(np.linspace(0, 2 * np.pi, count, endpoint=False)))

    @property
    def center(self) -> np.ndarray:
        return sum((t.center for t in self.terms), np.zeros(2))

    @property
    def bounding_radius(self) -> float:
        return sum(t.bounding_radius for t in self.terms)

    def signed_distance(
        self, points: np.ndarray, *, samples: int = 256, refine: int = 2, iterations: int = 32
    ) -> np.ndarray:
        """Signed distance [m] from each point to the sum (eq. S5); negative inside."""
        return support_gap(
            points, self.support, samples=samples, refine=refine, iterations=iterations
        )

    def contains(self, points: np.ndarray, *, margin: float = 0.0, **kw) -> np.ndarray:
        """True where the point is inside the sum grown by ``margin`` [m] (boundary counts)."""
        return self.signed_distance(points, **kw) <= margin


def configuration_obstacle(obstacle: Superellipse, body: Superellipse) -> MinkowskiSum:
    """``O (+) (-B)`` (eq. S4): the reference-point positions at which body ``B`` (posed
    relative to its reference point) overlaps obstacle ``O``."""
    return MinkowskiSum((obstacle, body.reflected()))


def support_gap(
    points: np.ndarray, support, *, samples: int = 256, refine: int = 2, iterations: int = 32
) -> np.ndarray:
    """``g(p) = max_theta [n(theta) . p - h(n(theta))]`` for each point (eq. S5) [m].

    ``support(n)`` maps normals of shape (..., 2) to support values of shape (...).
    The angle is sampled at ``samples`` equally spaced values; the ``refine`` best sampled
    local maxima of each point are then refined by ``iterations`` golden-section steps in
    the bracket of one sample spacing either side. Returns an array of shape (N,).
    """
    pts = np.atleast_2d(np.asarray(points, dtype=float))
    if pts.shape[-1] != 2:
        raise ValueError("points must have shape (N, 2)")
    n_pts = pts.shape[0]
    if n_pts == 0:
        return np.zeros(0)
    angles = np.linspace(0.0, 2 * np.pi, samples, endpoint=False)
    normals = unit_normals(angles)  # (M, 2)
    f = pts @ normals.T - support(normals)[None, :]  # (N, M)
    best = f.max(axis=1)
    if refine <= 0 or iterations <= 0:
        return best
    # sampled local maxima on the circle (ties count): refine the best few of them
    is_peak = (f >= np.roll(f, 1, axis=1)) & (f >= np.roll(f, -1, axis=1))
    ranked = np.where(is_peak, f, -np.inf)
    k = min(refine, samples)
    idx = (
        np.argpartition(-ranked, k - 1, axis=1)[:, :k]
        if k < samples
        else np.argsort(-ranked, axis=1)
    )  # (N, k): the k best peaks
    step = 2 * np.pi / samples
    lo = angles[idx] - step
    hi = angles[idx] + step
    px = np.repeat(pts[:, None, 0], k, axis=1)
    py = np.repeat(pts[:, None, 1], k, axis=1)

    def value(t: np.ndarray) -> np.ndarray:
        n = unit_normals(t)
        return n[..., 0] * px + n[..., 1] * py - support(n)

    x1 = hi - _GOLDEN * (hi - lo)
    x2 = lo + _GOLDEN * (hi - lo)
    f1, f2 = value(x1), value(x2)
    for _ in range(iterations):
        left = f1 >= f2  # the maximum lies in [lo, x2], else in [x1, hi]
        hi = np.where(left, x2, hi)
        lo = np.where(left, lo, x1)
        x1n = np.where(left, hi - _GOLDEN * (hi - lo), x2)
        x2n = np.where(left, x1, lo + _GOLDEN * (hi - lo))
        fe = value(np.where(left, x1n, x2n))  # one new evaluation per bracket
        f1, f2 = np.where(left, fe, f2), np.where(left, f1, fe)
        x1, x2 = x1n, x2n
    return np.maximum(best, np.maximum(f1, f2).max(axis=1))
