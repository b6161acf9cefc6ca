"""The paper's landing argument made computational (section III-B, Fig. 4(b)).

For a mate (active ring) displaced from its seated pose by ``(dx, dy)`` [m] and turned
by ``yaw`` [rad], each guide-surface vertex of either ring is projected along the axis
onto the other ring: the face under it is the surface it meets as the rings approach.
The paper's rule: a vertex on a *circumferential* guide surface pushes the mate
towards the centre; a vertex on a *radial* guide surface is pushed orthogonally to the
line of centres, and if **two adjacent vertices** both meet radial guide surfaces of the
opposite ring their forces cancel and docking fails. Because the design is androgynous
the rule is applied from both sides: active vertices on the passive ring and passive
vertices on the active ring.

For the lightweight plate the rule of eq (4) is used: success iff all four active
vertices project into the V-slot's arcs (onto its inner or outer wall), not onto a flat:
the island (``r <= R_i``), the land beyond the slot (``r >= 2 R_o - R_i``) or a bridge.
On a wall a vertex is pushed towards ``r = R_o``; on a flat it is not, and the active
stalls. The arcs' half-angle ``theta_s = asin(r_b / R_o)`` is chosen so that the
bridges never bind before the island or the land, so the inscribed radius is exactly
``r_b = R_o - R_i`` (eq 4) for any design.

The ``boundary="chord"`` option replaces the curved radial/circumferential boundary
``a = phi(r)/2`` by its chord from the vertex ``(R_o, 0)`` to ``(R_i, phi_r/2)``: the
construction behind eq (2). The inscribed radius of that map reproduces eq (2), which
shows where eq (2)'s approximation lies (see ``docs/interface-geometry.md``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

import numpy as np

from .geometry import Face, GuideRing, LightweightPlate

__all__ = [
    "Outcome",
    "VertexLanding",
    "LandingPrediction",
    "predict",
    "predict_lightweight",
    "inscribed_radius",
    "success_grid",
]


class Outcome(str, Enum):
    SUCCESS = "success"
    FAIL_ACTIVE_ON_PASSIVE = "fail: two adjacent active vertices on passive radial surfaces"
    FAIL_PASSIVE_ON_ACTIVE = "fail: two adjacent passive vertices on active radial surfaces"
    FAIL_ON_ISLAND = "fail: an active vertex lands on the island"
    FAIL_OUTSIDE_SLOT = "fail: an active vertex lands beyond the slot"
    FAIL_ON_BRIDGE = "fail: an active vertex lands on a bridge"


@dataclass(frozen=True)
class VertexLanding:
    """Where one vertex meets the other ring: ``face`` and the axial gap to it [m]."""

    ring: str  # "active" or "passive": the ring the vertex belongs to
    index: int
    x: float  # planform position in the *other* ring's frame [m]
    y: float
    face: Face
    touch_height: float  # axial displacement of the mate from seated at which it touches [m]


@dataclass(frozen=True)
class LandingPrediction:
    outcome: Outcome
    landings: tuple[VertexLanding, ...]

    @property
    def success(self) -> bool:
        return self.outcome is Outcome.SUCCESS

    @property
    def first(self) -> VertexLanding:
        """The vertex that meets the other ring first during an axial approach."""
        return max(self.landings, key=lambda v: v.touch_height)


def _faces_chord(ring: GuideRing, r, theta):
    """Face map with the radial/circumferential boundary replaced by its chord (eq 2)."""
    d = ring.design
    f = ring.face(r, theta)
    a = np.abs(np.mod(np.asarray(theta) + math.pi / 4, math.pi / 2) - math.pi / 4)
    x, y = r * np.cos(a), r * np.sin(a)
    # chord from (R_o, 0) to (R_i cos(phi_r/2), R_i sin(phi_r/2)); radial side is below it
    x1, y1 = d.R_i * math.cos(d.phi_r / 2), d.R_i * math.sin(d.phi_r / 2)
    below = (y * (d.R_o - x1) - y1 * (d.R_o - x)) <= 0.0
    lobe = (f == Face.RADIAL) | (f == Face.CIRCUMFERENTIAL)
    return np.where(lobe, np.where(below, Face.RADIAL, Face.CIRCUMFERENTIAL), f)


def _vertex_faces(ring: GuideRing, dx, dy, yaw, boundary: str):
    """Faces under the 4 active vertices (on the passive) and the 4 passive vertices (on the
    active), for arrays of offsets. Returns (act_faces (..., 4), pas_faces (..., 4),
    act_xy, pas_xy)."""
    dx, dy, yaw = np.broadcast_arrays(
        np.asarray(dx, float), np.asarray(dy, float), np.asarray(yaw, float)
    )
    v = ring.vertices()
    # active vertex k (its own frame at angle k pi/2) seated at passive angle pi/4 - k pi/2;
    # yaw turns the mate about the passive axis, then the offset moves it.
    k = np.arange(4)
    ang_a = math.pi / 4 - k * math.pi / 2
    R_o = ring.design.R_o
    ca = np.cos(yaw[..., None] + ang_a)
    sa = np.sin(yaw[..., None] + ang_a)
    ax = dx[..., None] + R_o * ca
    ay = dy[..., None] + R_o * sa
    # passive vertex k at (R_o, k pi/2); in the active frame: undo offset and yaw, then the
    # seated map (x, y) -> angle pi/4 - angle.
    px = v[:, 0] - dx[..., None]
    py = v[:, 1] - dy[..., None]
    cy, sy = np.cos(-yaw)[..., None], np.sin(-yaw)[..., None]
    qx = cy * px - sy * py
    qy = sy * px + cy * py
    rq = np.hypot(qx, qy)
    thq = math.pi / 4 - np.arctan2(qy, qx)
    ra = np.hypot(ax, ay)
    tha = np.arctan2(ay, ax)
    if boundary == "exact":
        fa, fp = ring.face(ra, tha), ring.face(rq, thq)
    elif boundary == "chord":
        fa, fp = _faces_chord(ring, ra, tha), _faces_chord(ring, rq, thq)
    else:
        raise ValueError(f"boundary must be 'exact' or 'chord', got {boundary!r}")
    return fa, fp, (ax, ay), (rq * np.cos(thq), rq * np.sin(thq))


def _rule(fa, fp):
    """Paper's rule on face arrays (..., 4): True where docking is predicted to succeed."""
    ra = fa == Face.RADIAL
    rp = fp == Face.RADIAL
    adj_a = np.any(ra & np.roll(ra, -1, axis=-1), axis=-1)
    adj_p = np.any(rp & np.roll(rp, -1, axis=-1), axis=-1)
    return ~adj_a & ~adj_p, adj_a, adj_p


def predict(
    ring: GuideRing, dx: float, dy: float, yaw: float = 0.0, boundary: str = "exact"
) -> LandingPrediction:
    """Landing of all eight vertices and the outcome the paper's rule predicts (passive)."""
    fa, fp, (ax, ay), (qx, qy) = _vertex_faces(ring, dx, dy, yaw, boundary)
    ok, adj_a, adj_p = _rule(fa, fp)
    # seated, an active vertex is at z = 0 and a passive vertex at the active's base plane:
    # each touches when the mate is f(other ring at the vertex) above its seat.
    lands = []
    for k in range(4):
        lands.append(
            VertexLanding(
                "active",
                k,
                float(ax[k]),
                float(ay[k]),
                Face(int(fa[k])),
                float(ring.height_xy(ax[k], ay[k])),
            )
        )
    for k in range(4):
        lands.append(
            VertexLanding(
                "passive",
                k,
                float(qx[k]),
                float(qy[k]),
                Face(int(fp[k])),
                float(ring.height_xy(qx[k], qy[k])),
            )
        )
    if bool(adj_a):
        out = Outcome.FAIL_ACTIVE_ON_PASSIVE
    elif bool(adj_p):
        out = Outcome.FAIL_PASSIVE_ON_ACTIVE
    else:
        out = Outcome.SUCCESS
    return LandingPrediction(out, tuple(lands))


#: plate faces a vertex may land on for the eq (4) rule: the two walls of the V-slot
_IN_SLOT = (Face.SLOT, Face.SLOT_OUTER)


def _lightweight_vertices(ring: GuideRing, dx, dy, yaw):
    """Planform positions (x, y) [m], shape (..., 4), of the active's vertices over the
    plate: seated the active is turned over about x, so its vertex k (at k pi/2 in its own
    frame) is at -k pi/2, turned by ``yaw`` and displaced by (dx, dy)."""
    dx, dy, yaw = np.broadcast_arrays(
        np.asarray(dx, float), np.asarray(dy, float), np.asarray(yaw, float)
    )
    k = np.arange(4) * math.pi / 2
    R_o = ring.design.R_o
    return (
        dx[..., None] + R_o * np.cos(yaw[..., None] - k),
        dy[..., None] + R_o * np.sin(yaw[..., None] - k),
    )


def _lightweight_ok(ring: GuideRing, plate: LightweightPlate, dx, dy, yaw):
    """Eq (4) rule on arrays of offsets: (success, faces under the four vertices)."""
    x, y = _lightweight_vertices(ring, dx, dy, yaw)
    f = plate.face_xy(x, y)
    return np.all(np.isin(f, _IN_SLOT), axis=-1), f


def predict_lightweight(
    ring: GuideRing, plate: LightweightPlate, dx: float, dy: float, yaw: float = 0.0
) -> LandingPrediction:
    """Eq (4) rule: success iff all four active vertices project onto the V-slot's walls.

    ``touch_height`` of a vertex is the plate height under it above the V bottom, where
    it sits when seated."""
    ok, f = _lightweight_ok(ring, plate, dx, dy, yaw)
    x, y = _lightweight_vertices(ring, dx, dy, yaw)
    z = plate.height_xy(x, y) + plate.slot_depth
    lands = tuple(
        VertexLanding("active", i, float(x[i]), float(y[i]), Face(int(f[i])), float(z[i]))
        for i in range(4)
    )
    if bool(ok):
        out = Outcome.SUCCESS
    elif np.any(f == Face.ISLAND):
        out = Outcome.FAIL_ON_ISLAND
    elif np.any(f == Face.BRIDGE):
        out = Outcome.FAIL_ON_BRIDGE
    else:
        out = Outcome.FAIL_OUTSIDE_SLOT
    return LandingPrediction(out, lands)


def success_grid(
    ring: GuideRing,
    dx,
    dy,
    yaw=0.0,
    *,
    variant: str = "passive",
    boundary: str = "exact",
    plate: LightweightPlate | None = None,
) -> np.ndarray:
    """Boolean array: rule predicts success at each offset (arrays broadcast)."""
    if variant == "passive":
        fa, fp, _, _ = _vertex_faces(ring, dx, dy, yaw, boundary)
        return _rule(fa, fp)[0]
    if variant == "lightweight":
        return _lightweight_ok(ring, plate or LightweightPlate(ring.design), dx, dy, yaw)[0]
    raise ValueError(f"variant must be 'passive' or 'lightweight', got {variant!r}")


@dataclass(frozen=True)
class InscribedResult:
    """Inscribed radius [m] of the predicted success region and its boundary per ray."""

    radius: float
    angle_of_min: float  # ray angle where the minimum lies [rad]
    angles: np.ndarray  # [rad]
    boundary: np.ndarray  # first failing radius along each ray [m]


def inscribed_radius(
    ring: GuideRing,
    *,
    variant: str = "passive",
    yaw: float = 0.0,
    rays: int = 720,
    boundary: str = "exact",
    resolution: float = 1e-6,
    plate: LightweightPlate | None = None,
) -> InscribedResult:
    """Smallest offset radius at which the rule first predicts failure, over ``rays`` rays.

    Along each ray: a scan in 800 steps up to R_o (2 R_o for the plate) finds the first failing radius, refined
    by bisection to ``resolution`` [m].
    """
    ang = np.arange(rays) * 2 * math.pi / rays
    r_max = ring.design.R_o * (2.0 if variant == "lightweight" else 1.0)
    radii = np.linspace(0.0, r_max, 801)
    A, Rr = np.meshgrid(ang, radii, indexing="ij")
    ok = success_grid(
        ring, Rr * np.cos(A), Rr * np.sin(A), yaw, variant=variant, boundary=boundary, plate=plate
    )
    first_bad = np.argmax(~ok, axis=1)
    none_bad = np.all(ok, axis=1)
    lo = np.where(first_bad > 0, radii[np.maximum(first_bad - 1, 0)], 0.0)
    hi = np.where(none_bad, r_max, radii[first_bad])
    while np.max(hi - lo) > resolution:
        mid = 0.5 * (lo + hi)
        good = success_grid(
            ring,
            mid * np.cos(ang),
            mid * np.sin(ang),
            yaw,
            variant=variant,
            boundary=boundary,
            plate=plate,
        )
        lo = np.where(good, mid, lo)
        hi = np.where(good, hi, mid)
    b = 0.5 * (lo + hi)
    b = np.where(none_bad, np.inf, b)
    i = int(np.argmin(b))
    return InscribedResult(float(b[i]), float(ang[i]), ang, b)
