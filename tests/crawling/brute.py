"""Independent brute-force geometry for the crawling tests.

Nothing here uses the support function or the normal map of the code under test: bodies
are sampled with the classical angle parametrisation (or their implicit inequality), sums
are convex hulls of all pairwise sums of samples (scipy.spatial.ConvexHull), distances are
to the edges of those polygons.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull


def sample_body(a, b, eps, theta, cx, cy, count=600):
    """Boundary samples of a posed superellipse, classical parametrisation."""
    t = np.linspace(0.0, 2 * np.pi, count, endpoint=False)
    ct, st = np.cos(t), np.sin(t)
    x0 = a * np.sign(ct) * np.abs(ct) ** eps
    y0 = b * np.sign(st) * np.abs(st) ** eps
    c, s = np.cos(theta), np.sin(theta)
    return np.column_stack((c * x0 - s * y0 + cx, s * x0 + c * y0 + cy))


def sum_polygon(*sample_sets):
    """Convex polygon (vertices counter-clockwise) of the Minkowski sum of sample sets."""
    pts = sample_sets[0]
    for other in sample_sets[1:]:
        pts = (pts[:, None, :] + other[None, :, :]).reshape(-1, 2)
    hull = ConvexHull(pts)
    return pts[hull.vertices]


def polygon_signed_distance(poly, points):
    """Signed distance of points to a convex CCW polygon: + outside, - inside."""
    points = np.atleast_2d(points)
    a = poly
    b = np.roll(poly, -1, axis=0)
    ab = b - a  # (E, 2)
    ap = points[:, None, :] - a[None, :, :]  # (N, E, 2)
    t = np.clip((ap * ab).sum(-1) / (ab * ab).sum(-1), 0.0, 1.0)
    d = np.linalg.norm(ap - t[..., None] * ab, axis=-1).min(axis=1)
    cross = ab[None, :, 0] * ap[..., 1] - ab[None, :, 1] * ap[..., 0]
    inside = (cross >= 0.0).all(axis=1)
    return np.where(inside, -d, d)


def point_in_polygon(poly, points):
    return polygon_signed_distance(poly, points) <= 0.0


def body_polygon(a, b, eps, theta, cx, cy, count=300):
    """Convex CCW polygon inscribed in a posed superellipse."""
    pts = sample_body(a, b, eps, theta, cx, cy, count)
    return pts[ConvexHull(pts).vertices]


def polygons_overlap(p, q):
    """Separating-axis test for two convex polygons (edge normals of both)."""
    for poly in (p, q):
        edges = np.roll(poly, -1, axis=0) - poly
        normals = np.column_stack((edges[:, 1], -edges[:, 0]))
        pp, qq = p @ normals.T, q @ normals.T
        if np.any((pp.max(0) < qq.min(0)) | (qq.max(0) < pp.min(0))):
            return False
    return True


def polygons_distance(p, q):
    """Euclidean distance between two disjoint convex polygons (vertex-edge pairs)."""
    return float(min(polygon_signed_distance(p, q).min(), polygon_signed_distance(q, p).min()))
