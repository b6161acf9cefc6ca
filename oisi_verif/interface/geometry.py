"""Explicit parametric geometry of the androgynous guide ring and of the lightweight plate.

Reconstruction (see ``docs/interface-geometry.md`` for the derivation and every
assumption). Ring frame: origin at the centre of the ring base, z along the
interface axis pointing out of the face towards the mate, lobes on the x and y
axes. The ring occupies ``R_i <= r <= R_o``; its solid lies *below* the surface
``z = f(r, theta)``. With the folded angle ``a = |((theta + pi/4) mod pi/2) - pi/4|``:

- lobe half (``a < pi/8``):
  ``f = min(H - tan(beta) (R_o - r),                      # radial guide surface (cone)
            (H + h)/2 + tan(alpha) r (pi/8 - a))``        # circumferential guide surface
- groove half (``a > pi/8``):
  ``f = max(tan(beta) (R_o - r),                          # groove floor (radial)
            (H - h)/2 + tan(alpha) r (pi/8 - a))``        # groove flank (circumferential)
- anti-torsional surfaces: vertical radial faces at ``a = pi/8`` from ``(H-h)/2`` to ``(H+h)/2``;
- guide-surface vertices at ``(R_o, k pi/2, H)``;
- radial/circumferential boundary ``a = phi(r)/2``,
  ``phi(r) = pi/4 - (H - h - 2 tan(beta)(R_o - r)) / (r tan(alpha))``: eq (3) at every
  radius, ``phi(R_o) = 0`` (the vertex, eq 1) and ``phi(R_i) = phi_r``.

It is exactly androgynous: ``f(r, theta) + f(r, theta - pi/4) = H``, so the mating ring
(the same ring turned over and by 45 deg) fills it without gap. Outside the ring the
housing is assumed at ``z_out = -clearance`` and inside it (central area with the
locking module and the Hall sensor) a flat at ``z_c = min f(R_i, .) - clearance``; the
clearances keep those faces out of contact when seated (assumption, 1 mm).

Lightweight plate (reading of eq 4, see the doc): an annular V-slot centred on the
active's vertex circle ``R_o``, its inner wall inclined at beta from the plate top at
``R_i`` down to ``(R_o, -D)``, ``D = tan(beta)(R_o - R_i)``, and its outer wall back up
to ``2 R_o - R_i``; the V is interrupted by four flat bridges on the diagonals (where
the seated active's grooves are) that join the island to the outside. Seated, the
active's radial guide surfaces lie on the inner wall and its vertices in the V bottom. A
vertex projected into the slot lands on a slope that pushes it towards ``r = R_o``; one
projected onto a flat (island, outside, bridge) does not: for an offset along a lobe
axis that happens beyond ``R_o - R_i`` (eq 4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from ..errors import ConfigError
from .design import TABLE_III, GuideRingDesign

__all__ = [
    "Face",
    "GuideRing",
    "LightweightPlate",
    "lobe_interference",
    "rot_x",
    "rot_z",
    "fold_angle",
]


class Face(IntEnum):
    """Which surface of a ring lies at a planform point."""

    RADIAL = 1  # lobe radial guide surface (cone, angle beta)
    CIRCUMFERENTIAL = 2  # lobe circumferential guide surface (angle alpha)
    GROOVE_RADIAL = 3  # groove floor (complement of the mate's radial surface)
    GROOVE_CIRCUMFERENTIAL = 4
    CENTRE = 5  # central area r < R_i
    OUTSIDE = 6  # housing outside r > R_o
    SLOT = 7  # lightweight plate: slot, inner wall (R_i < r <= R_o)
    ISLAND = 8  # lightweight plate: island top (r <= R_i)
    PLATE = 9  # lightweight plate: top outside the slot (r >= 2 R_o - R_i)
    BRIDGE = 10  # lightweight plate: bridge across the slot (flat top)
    SLOT_OUTER = 11  # lightweight plate: slot, outer wall (R_o < r < 2 R_o - R_i)


def rot_x(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_z(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def fold_angle(theta):
    """Signed angle from the nearest lobe axis, in ``[-pi/4, pi/4)`` [rad]."""
    return np.mod(np.asarray(theta, dtype=float) + math.pi / 4.0, math.pi / 2.0) - math.pi / 4.0


def _trapezoid_weights(seg: np.ndarray) -> np.ndarray:
    """Weights [m] of the points of an open polyline with segment lengths ``seg`` [m] in a
    line integral by the trapezoidal rule: half of each adjacent segment."""
    w = np.zeros(len(seg) + 1)
    w[:-1] += 0.5 * seg
    w[1:] += 0.5 * seg
    return w


def _lower_surface(ring: GuideRing, R: np.ndarray, p: np.ndarray, x, y):
    """Height [m] of the lower surface of ``ring`` placed at ``(R, p)`` (ring frame ->
    here, the ring turned over so its solid lies above), at (x, y) here [m]: the ring-frame
    point under (x, y) is the planar part of R^T (x - p), and a ring point of height f is
    at z = p_z - f."""
    qx = np.asarray(x, dtype=float) - p[0]
    qy = np.asarray(y, dtype=float) - p[1]
    xm = R[0, 0] * qx + R[1, 0] * qy
    ym = R[0, 1] * qx + R[1, 1] * qy
    return p[2] - ring.height_xy(xm, ym)


@dataclass(frozen=True)
class GuideRing:
    """The guide ring of ``design`` with ``clearance`` [m] to the housing faces.

    ``at_clearance`` [m]: each anti-torsional face of a lobe is set back into the lobe by
    this distance (parallel to the radial plane), the groove flank continuing up to it.
    Zero gives the exact reconstruction (androgynous, zero-clearance fit); a real part
    needs some clearance there, or two zero-clearance vertical faces jam the insertion
    (see the doc). The mate then has a tangential play of twice this value per face.
    """

    design: GuideRingDesign = TABLE_III
    clearance: float = 1.0e-3
    at_clearance: float = 0.0

    # ----------------------------------------------------------- parameters
    @property
    def tan_alpha(self) -> float:
        return math.tan(self.design.alpha)

    @property
    def tan_beta(self) -> float:
        return math.tan(self.design.beta)

    @property
    def z_out(self) -> float:
        """Housing face outside ``R_o`` [m]."""
        return -self.clearance

    @property
    def z_centre(self) -> float:
        """Flat of the central area ``r < R_i`` [m]: the lowest ring height at R_i minus clearance."""
        d = self.design
        return (
            float(np.min(self.height(np.full(721, d.R_i), np.linspace(0, math.pi / 2, 721))))
            - self.clearance
        )

    def phi(self, r):
        """Central angle of the radial guide surface at radius ``r`` [rad] (eq 3 at any r)."""
        d = self.design
        r = np.asarray(r, dtype=float)
        return math.pi / 4.0 - (d.H - d.h - 2.0 * self.tan_beta * (d.R_o - r)) / (
            r * self.tan_alpha
        )

    # -------------------------------------------------------------- surface
    def lobe_faces(self, r, a):
        """(cone, circumferential) heights of the lobe half at radius r, folded angle |a| [m]."""
        d = self.design
        cone = d.H - self.tan_beta * (d.R_o - r)
        circ = 0.5 * (d.H + d.h) + self.tan_alpha * r * (math.pi / 8.0 - a)
        return cone, circ

    def groove_faces(self, r, a):
        """(floor, flank) heights of the groove half at radius r, folded angle |a| [m]."""
        d = self.design
        floor = self.tan_beta * (d.R_o - r)
        flank = 0.5 * (d.H - d.h) + self.tan_alpha * r * (math.pi / 8.0 - a)
        return floor, flank

    def _in_lobe(self, r, a):
        """Inside the lobe sector (folded angle a), anti-torsional set-back applied."""
        if self.at_clearance == 0.0:
            return a < math.pi / 8.0
        return (a < math.pi / 8.0) & (r * np.sin(math.pi / 8.0 - a) > self.at_clearance)

    def height(self, r, theta):
        """Surface height ``f(r, theta)`` [m]; central flat inside R_i, housing outside R_o."""
        d = self.design
        r = np.asarray(r, dtype=float)
        a = np.abs(fold_angle(theta))
        cone, circ = self.lobe_faces(r, a)
        floor, flank = self.groove_faces(r, a)
        z = np.where(self._in_lobe(r, a), np.minimum(cone, circ), np.maximum(floor, flank))
        z = np.where(r > d.R_o, self.z_out, z)
        if np.any(r < d.R_i):
            z = np.where(r < d.R_i, self.z_centre, z)
        return z

    def face(self, r, theta):
        """:class:`Face` code at each planform point (polar coordinates, m and rad)."""
        d = self.design
        r = np.asarray(r, dtype=float)
        a = np.abs(fold_angle(theta))
        cone, circ = self.lobe_faces(r, a)
        floor, flank = self.groove_faces(r, a)
        lobe = np.where(cone <= circ, Face.RADIAL, Face.CIRCUMFERENTIAL)
        groove = np.where(floor >= flank, Face.GROOVE_RADIAL, Face.GROOVE_CIRCUMFERENTIAL)
        f = np.where(self._in_lobe(r, a), lobe, groove)
        f = np.where(r > d.R_o, Face.OUTSIDE, f)
        f = np.where(r < d.R_i, Face.CENTRE, f)
        return f.astype(int)

    def height_xy(self, x, y):
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        return self.height(np.hypot(x, y), np.arctan2(y, x))

    def face_xy(self, x, y):
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        return self.face(np.hypot(x, y), np.arctan2(y, x))

    # ------------------------------------------------------------- features
    def vertices(self) -> np.ndarray:
        """The four guide-surface vertices ``(R_o, k pi/2, H)`` in the ring frame, (4, 3) [m]."""
        d = self.design
        k = np.arange(4) * math.pi / 2.0
        return np.column_stack([d.R_o * np.cos(k), d.R_o * np.sin(k), np.full(4, d.H)])

    def anti_torsional_angles(self) -> np.ndarray:
        """Angles of the eight anti-torsional faces [rad]: ``+-pi/8 + k pi/2``."""
        k = np.arange(4) * math.pi / 2.0
        return np.sort(np.concatenate([k - math.pi / 8.0, k + math.pi / 8.0]))

    def crest_edges(
        self, spacing: float = 2.5e-3, rim_spacing: float | None = None
    ) -> dict[str, np.ndarray]:
        """Sample points [m] on the convex (crest) edges, ring frame, ``{name: (N, 3)}``.

        - ``vertices``: the guide-surface vertices;
        - ``ridges``: radial/circumferential boundaries of the lobes (8 curves);
        - ``anti_torsional``: top edges of the anti-torsional faces (8 segments);
        - ``outer_rim`` / ``inner_rim``: ring edges at R_o and R_i (the housing and the
          central flat are lower, so both rims are convex edges).
        ``spacing`` is the largest distance between neighbouring samples (``rim_spacing``
        on the rims, default ``spacing``).
        """
        rim_spacing = spacing if rim_spacing is None else rim_spacing
        d = self.design
        nr = max(2, int(math.ceil((d.R_o - d.R_i) / spacing)) + 1)
        r = np.linspace(d.R_o, d.R_i, nr)[1:]  # vertex excluded (own entry)
        ridges = []
        for k in range(4):
            for s in (-1.0, 1.0):
                th = k * math.pi / 2.0 + s * 0.5 * self.phi(r)
                ridges.append(
                    np.column_stack(
                        [r * np.cos(th), r * np.sin(th), d.H - self.tan_beta * (d.R_o - r)]
                    )
                )
        rr = np.linspace(d.R_i, d.R_o, nr)
        at = []
        for th in self.anti_torsional_angles():
            # on the (set-back) face, just on the lobe side so the sample belongs to the lobe
            a = th - np.sign(fold_angle(th)) * (np.arcsin(self.at_clearance / rr) + 1e-9)
            at.append(
                np.column_stack([rr * np.cos(a), rr * np.sin(a), np.full(nr, 0.5 * (d.H + d.h))])
            )

        def rim(radius: float) -> np.ndarray:
            n = max(16, int(math.ceil(2 * math.pi * radius / rim_spacing)))
            n = 8 * int(math.ceil(n / 8))  # keep the 45-degree symmetry
            th = (np.arange(n) + 0.5) * 2 * math.pi / n
            return np.column_stack(
                [radius * np.cos(th), radius * np.sin(th), self.height(np.full(n, radius), th)]
            )

        return {
            "vertices": self.vertices(),
            "ridges": np.vstack(ridges),
            "anti_torsional": np.vstack(at),
            "outer_rim": rim(d.R_o),
            "inner_rim": rim(d.R_i),
        }

    def contact_points(
        self, spacing: float = 2.5e-3, rim_spacing: float | None = None
    ) -> np.ndarray:
        """All crest samples in one (N, 3) array [m] (vertices first)."""
        return np.vstack(list(self.crest_edges(spacing, rim_spacing).values()))

    def crest_lengths(
        self, spacing: float = 2.5e-3, rim_spacing: float | None = None
    ) -> np.ndarray:
        """Length of crest edge [m] each sample of :meth:`contact_points` stands for (0 for
        the vertices, which are points): half the distance to each neighbour along its
        edge (the trapezoidal rule of a line integral over the edge). Ridges start at their
        vertex (whose half of the first segment is lost: a point has no length), the
        anti-torsional edges are open segments, the rims closed loops."""
        d = self.design
        e = self.crest_edges(spacing, rim_spacing)
        nr = max(2, int(math.ceil((d.R_o - d.R_i) / spacing)) + 1)

        def open_line(pts: np.ndarray, start: np.ndarray | None = None) -> np.ndarray:
            full = pts if start is None else np.vstack([start, pts])
            w = _trapezoid_weights(np.linalg.norm(np.diff(full, axis=0), axis=1))
            return w if start is None else w[1:]

        def closed_loop(pts: np.ndarray) -> np.ndarray:
            seg = np.linalg.norm(np.roll(pts, -1, axis=0) - pts, axis=1)
            return 0.5 * (seg + np.roll(seg, 1))

        vert = self.vertices()
        ridges = e["ridges"].reshape(8, nr - 1, 3)
        w_r = [open_line(ridges[i], vert[i // 2]) for i in range(8)]
        at = e["anti_torsional"].reshape(8, nr, 3)
        w_at = [open_line(at[i]) for i in range(8)]
        return np.concatenate(
            [
                np.zeros(len(vert)),
                *w_r,
                *w_at,
                closed_loop(e["outer_rim"]),
                closed_loop(e["inner_rim"]),
            ]
        )

    # --------------------------------------------------------------- mating
    def seated_transform(self) -> tuple[np.ndarray, np.ndarray]:
        """``(R, p)``: a point of the mating ring in *its* frame maps to ``R q + p`` here.

        The mate is the same ring turned over (about x) and by 45 deg about z, its base
        at height H: then its surface ``H - f(r, pi/4 - theta)`` coincides with ``f``.
        """
        return rot_z(math.pi / 4.0) @ rot_x(math.pi), np.array([0.0, 0.0, self.design.H])

    def mate_transform(
        self, dx: float = 0.0, dy: float = 0.0, dz: float = 0.0, yaw: float = 0.0
    ) -> tuple[np.ndarray, np.ndarray]:
        """Pose of the mate displaced from seated by (dx, dy, dz) [m] and yaw [rad] about z."""
        R0, p0 = self.seated_transform()
        Rz = rot_z(yaw)
        return Rz @ R0, Rz @ p0 + np.array([dx, dy, dz])

    def mate_height(self, x, y, dx=0.0, dy=0.0, yaw=0.0):
        """Lower surface of the mate seated with offset (dx, dy, yaw), in this ring's frame [m].

        The mate's solid lies above it. At zero offset it equals :meth:`height_xy` (androgyny).
        """
        return _lower_surface(self, *self.mate_transform(dx, dy, 0.0, yaw), x, y)


#: Young's modulus of aluminium [Pa] (REFERENCES.md, contact mechanics: E = 70 GPa).
E_ALUMINIUM = 70.0e9
#: Density of 6061 aluminium [kg/m^3] (6061 datasheet value).
RHO_6061 = 2700.0


@dataclass(frozen=True)
class LightweightPlate:
    """The lightweight interface: a plate with four bridged arcs of an annular V-slot.

    Plate frame: origin at the centre of the plate (bridges and land at ``z = 0``), z
    towards the mate, x and y on the axes on which the seated active's lobes lie. With
    ``D = tan(beta) (R_o - R_i)`` and ``R_2 = 2 R_o - R_i``, along a radial line inside
    a slot arc (``|a| < theta_s``, ``a`` the angle from the nearest lobe axis):

    - island, ``r <= R_i``: flat at ``z = -e`` (``island_relief``);
    - inner wall, ``R_i < r <= R_o``: the cone ``z = -tan(beta) (r - R_i)`` on which the
      seated active's radial guide surfaces (turned over) lie, conformal, except in a
      relief band ``R_i < r < R_i + w`` (``relief_width``) where a straight relief from
      ``(R_i, -e)`` meets it: there they clear the plate by at most ``e``;
    - outer wall, ``R_o < r < R_2``: ``z = -tan(beta) (R_2 - r)``; the V bottom at
      ``(R_o, -D)`` is where the seated active's vertices sit;
    - ``r >= R_2``: ``z = 0`` (land of width ``land``, then the truss face, assumed flat).

    Bridges, ``theta_s <= a <= pi/4`` and ``r >= R_i`` (centred on the diagonals, where
    the seated active's grooves are), are flat at ``z = 0`` and join the island to the
    outside; their ends are vertical radial faces. A vertex projected into a slot arc
    lands on a slope that pushes it towards ``r = R_o``, which centres the active; one
    projected onto the island, the land or a bridge lands on a flat: eq (4)'s rule.
    ``theta_s`` defaults to ``asin((R_o - R_i) / R_o)``, the smallest half-angle for which
    a vertex displaced by less than ``r_b = R_o - R_i`` in any direction stays off the
    bridges (so they do not cut eq 4); it must exceed :meth:`lobe_dip_half_angle` at
    ``R_o``, within which the seated lobes reach below the bridges' top.

    The relief (defaults e = 0.3 mm, w = 8 mm; assumptions, see the doc): with the
    conformal inner wall right up to the island rim (e = 0), an active displaced towards a
    diagonal rests on the rim with the radial guide surfaces and the circumferential
    surfaces next to them of its two far lobes, up to 0.18 mm before its vertices reach the
    outer wall (:func:`lobe_interference`), and with mu = 0.3 it is trapped there (tangential
    pushes of the circumferential surfaces and friction); e clears that with margin, w is
    the band in which the interference exceeds 0.05 mm.

    Construction for :meth:`mass` (assumption, see the doc): formed (or back-pocketed)
    6061 sheet of uniform ``thickness`` under the functional surface, vertical bridge-end
    walls of the same sheet, a flat ``land`` outside the outer rim.

    ``bridge_spacing`` [m]: largest distance between the contact samples on the bridge
    ends (:meth:`crest_edges`). The active's outer rim crosses a bridge end at one point,
    which a sample must find within the contact model's 0.5 mm edge fillet: 1 mm. With
    the 3 mm of the other edges the active's rim samples rest on the bridge top beside the
    edge instead, and the simulated yaw capture halves (1 mm and finer agree).
    """

    design: GuideRingDesign = TABLE_III
    slot_half_angle: float = float("nan")
    island_relief: float = 0.3e-3
    relief_width: float = 8.0e-3
    thickness: float = 2.0e-3
    land: float = 3.0e-3
    density: float = RHO_6061
    bridge_spacing: float = 1.0e-3

    def __post_init__(self) -> None:
        lo, hi = self.lobe_dip_half_angle(self.design.R_o), math.pi / 4.0
        if not lo < self.theta_s < hi:
            raise ConfigError(
                f"slot half-angle must lie in ({math.degrees(lo):.4g}, 45) deg "
                f"(the seated lobes dip below the plate top within "
                f"{math.degrees(lo):.4g} deg), got "
                f"{math.degrees(self.theta_s):.4g} deg",
                field="slot_half_angle",
            )
        for name in ("thickness", "density", "bridge_spacing"):
            if not getattr(self, name) > 0.0:
                raise ConfigError(f"must be > 0, got {getattr(self, name)!r}", field=name)
        if not self.land >= 0.0:
            raise ConfigError(f"must be >= 0, got {self.land!r}", field="land")
        d = self.design
        if not self.island_relief >= 0.0:
            raise ConfigError(f"must be >= 0, got {self.island_relief!r}", field="island_relief")
        if self.island_relief > 0.0 and not (
            0.0 < self.relief_width <= d.R_o - d.R_i
            and self.island_relief < self.tan_beta * self.relief_width
        ):
            raise ConfigError(
                f"must lie in (e / tan(beta), R_o - R_i] = "
                f"({self.island_relief / self.tan_beta * 1e3:.4g}, "
                f"{(d.R_o - d.R_i) * 1e3:.4g}] mm, got "
                f"{self.relief_width * 1e3:.4g} mm",
                field="relief_width",
            )

    # ----------------------------------------------------------- dimensions
    @property
    def island_radius(self) -> float:
        """Island rim, where the island flat ends and the inner wall (or its relief) starts,
        ``R_i`` [m]."""
        return self.design.R_i

    @property
    def slot_outer_radius(self) -> float:
        """Outer rim = top of the outer wall, ``R_2 = 2 R_o - R_i`` [m]."""
        return 2.0 * self.design.R_o - self.design.R_i

    @property
    def outer_radius(self) -> float:
        """Edge of the plate, ``R_2 + land`` [m]."""
        return self.slot_outer_radius + self.land

    @property
    def tan_beta(self) -> float:
        return math.tan(self.design.beta)

    @property
    def slot_depth(self) -> float:
        """V depth ``D = tan(beta) (R_o - R_i)`` [m]."""
        return self.tan_beta * (self.design.R_o - self.design.R_i)

    @property
    def theta_s(self) -> float:
        """Half-angle of each slot arc about a lobe axis [rad] (default ``asin(r_b / R_o)``)."""
        if math.isnan(self.slot_half_angle):
            d = self.design
            return math.asin((d.R_o - d.R_i) / d.R_o)
        return self.slot_half_angle

    @property
    def bridge_half_width(self) -> float:
        """Half-angle of each bridge about its diagonal, ``pi/4 - theta_s`` [rad]."""
        return math.pi / 4.0 - self.theta_s

    def lobe_dip_half_angle(self, r):
        """Half-angle about its axis within which a seated lobe is below ``z = 0`` at ``r``.

        The turned-over lobe's circumferential surface is at
        ``z = H - D - (H + h)/2 - tan(alpha) r (pi/8 - a)``, negative for
        ``a < pi/8 - ((H - h)/2 - D) / (tan(alpha) r)`` [rad]; at ``R_o`` this is
        ``pi D / (4 (H - h))`` (eq 1). The radial guide surface (``a < phi(r)/2``) is
        below zero at every ``r > R_i``.
        """
        d = self.design
        return math.pi / 8.0 - (0.5 * (d.H - d.h) - self.slot_depth) / (
            math.tan(d.alpha) * np.asarray(r, dtype=float)
        )

    @property
    def yaw_play(self) -> float:
        """Yaw [rad] the seated active can turn before a lobe meets a bridge end,
        ``theta_s - lobe_dip_half_angle(R_o)`` (sharp edges)."""
        return self.theta_s - float(self.lobe_dip_half_angle(self.design.R_o))

    # -------------------------------------------------------------- surface
    def in_slot_sector(self, theta):
        """True where the angle [rad] lies within ``theta_s`` of a lobe axis (not a bridge)."""
        return np.abs(fold_angle(theta)) < self.theta_s

    @property
    def relief_slope(self) -> float:
        """Slope of the relief between ``(R_i, -e)`` and the inner wall at ``R_i + w``."""
        if self.island_relief == 0.0:
            return self.tan_beta
        return (self.tan_beta * self.relief_width - self.island_relief) / self.relief_width

    def island_piece(self, r):
        """Height [m] of the island with its inner wall, every angle: the minimum of the
        island top ``-e``, the relief line ``-e - s (r - R_i)`` and the inner wall
        ``-tan(beta) (r - R_i)`` (a convex section)."""
        r = np.asarray(r, dtype=float)
        Ri, e = self.design.R_i, self.island_relief
        z = np.minimum(-e, -self.tan_beta * (r - Ri))
        return np.minimum(z, -e - self.relief_slope * (r - Ri)) if e > 0.0 else z

    def outer_piece(self, r):
        """Height [m] of the outside with its outer wall: ``min(0, tan(beta) (r - R_2))``."""
        r = np.asarray(r, dtype=float)
        return np.minimum(0.0, self.tan_beta * (r - self.slot_outer_radius))

    def profile(self, r):
        """Height [m] along a radial line inside a slot arc (no bridges): the higher of
        the island and the outside pieces; the V bottom is where they meet."""
        return np.maximum(self.island_piece(r), self.outer_piece(r))

    def height(self, r, theta=None):
        """Plate surface height [m] at polar (r, theta); ``theta=None``: along a lobe axis.
        Bridges (``z = 0``) cover ``r >= R_i`` outside the slot arcs."""
        z = self.profile(r)
        if theta is None:
            return z
        r = np.asarray(r, dtype=float)
        bridge = ~self.in_slot_sector(theta) & (r >= self.design.R_i)
        return np.where(bridge, 0.0, z)

    def height_xy(self, x, y):
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        return self.height(np.hypot(x, y), np.arctan2(y, x))

    def face(self, r, theta=None):
        """:class:`Face` code (ISLAND, SLOT inner wall, SLOT_OUTER, PLATE, BRIDGE)."""
        d = self.design
        r = np.asarray(r, dtype=float)
        f = np.where(r <= d.R_i, Face.ISLAND, np.where(r <= d.R_o, Face.SLOT, Face.SLOT_OUTER))
        f = np.where(r >= self.slot_outer_radius, Face.PLATE, f)
        if theta is not None:
            f = np.where(
                (f == Face.SLOT) | (f == Face.SLOT_OUTER),
                np.where(self.in_slot_sector(theta), f, Face.BRIDGE),
                f,
            )
        return f.astype(int)

    def face_xy(self, x, y):
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        return self.face(np.hypot(x, y), np.arctan2(y, x))

    # ------------------------------------------------------------- features
    def _arc_samples(
        self, radius: float, z: float, spacing: float, bridges: bool = False
    ) -> np.ndarray:
        """Points on the circle ``radius`` at height ``z`` within the four slot arcs (or
        across the four bridges), no farther apart than ``spacing``, (N, 3) [m]."""
        half = self.bridge_half_width if bridges else self.theta_s
        centre = math.pi / 4.0 if bridges else 0.0
        n = max(2, int(math.ceil(2.0 * half * radius / spacing)))
        t = centre + (np.arange(n) + 0.5) / n * 2.0 * half - half
        th = np.concatenate([k * math.pi / 2.0 + t for k in range(4)])
        return np.column_stack([radius * np.cos(th), radius * np.sin(th), np.full(th.size, z)])

    def bridge_edge_angles(self) -> np.ndarray:
        """Angles of the eight bridge ends [rad]: ``k pi/2 +- theta_s``."""
        k = np.arange(4) * math.pi / 2.0
        return np.sort(np.concatenate([k - self.theta_s, k + self.theta_s]))

    def _bridge_radii(self, spacing: float) -> np.ndarray:
        """Radii [m] of the samples on a bridge end, R_i to R_2, both ends included."""
        d = self.design
        step = min(spacing, self.bridge_spacing)
        n = max(2, int(math.ceil((self.slot_outer_radius - d.R_i) / step)) + 1)
        return np.linspace(d.R_i, self.slot_outer_radius, n)

    def crest_edges(
        self, spacing: float = 2.5e-3, rim_spacing: float | None = None
    ) -> dict[str, np.ndarray]:
        """Sample points [m] on the plate's convex edges, plate frame, ``{name: (N, 3)}``.

        - ``island_rim``: the island's edge at ``(R_i, -e)``, within the slot arcs;
        - ``relief_edge`` (``e > 0``, ``w < R_o - R_i``): the relief meeting the inner
          wall at ``R_i + w``;
        - ``outer_rim``: the top of the outer wall at R_2, within the slot arcs;
        - ``bridge_edges``: the top edges of the eight bridge ends, R_i to R_2 at z = 0
          (their end points are the slot's corners), at most ``bridge_spacing`` apart;
        - ``bridge_steps`` (``e > 0``): the bridges' top edges at R_i, above the island.
        ``spacing`` on the edges near the island (they guide the active), ``rim_spacing``
        (default ``spacing``) on the outer rim, which an active displaced by less than
        ``R_o - R_i`` does not reach.
        """
        rim_spacing = spacing if rim_spacing is None else rim_spacing
        d, e, w = self.design, self.island_relief, self.relief_width
        r = self._bridge_radii(spacing)
        edges = [
            np.column_stack([r * math.cos(th), r * math.sin(th), np.zeros(r.size)])
            for th in self.bridge_edge_angles()
        ]
        out = {"island_rim": self._arc_samples(d.R_i, -e, spacing)}
        if e > 0.0 and w < d.R_o - d.R_i:
            out["relief_edge"] = self._arc_samples(d.R_i + w, -self.tan_beta * w, spacing)
        out["outer_rim"] = self._arc_samples(self.slot_outer_radius, 0.0, rim_spacing)
        out["bridge_edges"] = np.vstack(edges)
        if e > 0.0:
            out["bridge_steps"] = self._arc_samples(d.R_i, 0.0, spacing, bridges=True)
        return out

    def crest_lengths(
        self, spacing: float = 2.5e-3, rim_spacing: float | None = None
    ) -> np.ndarray:
        """Length of edge [m] each sample of :meth:`contact_points` stands for: the arcs'
        samples sit at the centres of equal cells (arc length / count each), the bridge
        ends are open segments (trapezoidal weights). The sum is the edges' length."""
        out = []
        for name, pts in self.crest_edges(spacing, rim_spacing).items():
            if name == "bridge_edges":
                out.append(np.tile(_trapezoid_weights(np.diff(self._bridge_radii(spacing))), 8))
            else:
                half = self.bridge_half_width if name == "bridge_steps" else self.theta_s
                radius = float(np.hypot(pts[0, 0], pts[0, 1]))
                out.append(np.full(len(pts), 4.0 * 2.0 * half * radius / len(pts)))
        return np.concatenate(out)

    def contact_points(
        self, spacing: float = 2.5e-3, rim_spacing: float | None = None
    ) -> np.ndarray:
        """All crest samples in one (N, 3) array [m] (:meth:`crest_edges`)."""
        return np.vstack(list(self.crest_edges(spacing, rim_spacing).values()))

    # --------------------------------------------------------------- mating
    def seated_transform(self) -> tuple[np.ndarray, np.ndarray]:
        """``(R, p)`` of the active ring seated on the plate: turned over about x (its lobes
        on the plate's x and y axes), its base at ``H - D``, so its vertices (``z = H`` in
        its frame) sit in the V bottom at ``(R_o, -D)`` and its radial guide surfaces lie
        on the inner wall."""
        return rot_x(math.pi), np.array([0.0, 0.0, self.design.H - self.slot_depth])

    def mate_transform(
        self, dx: float = 0.0, dy: float = 0.0, dz: float = 0.0, yaw: float = 0.0
    ) -> tuple[np.ndarray, np.ndarray]:
        """Pose of the active displaced from seated by (dx, dy, dz) [m] and yaw [rad] about z."""
        R0, p0 = self.seated_transform()
        Rz = rot_z(yaw)
        return Rz @ R0, Rz @ p0 + np.array([dx, dy, dz])

    def active_height(self, x, y, dx=0.0, dy=0.0, dz=0.0, yaw=0.0, ring=None):
        """Lower surface [m] of the active ``ring`` (default: the design's guide ring) at
        plate-frame (x, y), displaced from seated by (dx, dy, dz, yaw); its solid is above."""
        ring = GuideRing(self.design) if ring is None else ring
        return _lower_surface(ring, *self.mate_transform(dx, dy, dz, yaw), x, y)

    @property
    def magnet_z(self) -> float:
        """Magnet position on the plate axis [m] for the Hall ``docked`` check.

        The active's Hall sensor is on its axis 1 mm behind its central flat (the unit's
        default); on the passive the magnet sits 1 mm under its central flat, a seated gap
        of ``H - 2 (z_c - 1 mm)``. The plate's magnet is placed so that the seated gap is
        the same (one threshold in the active's controller serves both counterparts):
        ``z_m = z_sensor - gap`` = -2 mm for any valid design (the seat depth and the
        central flat both follow D): 1.7 mm under the relieved island top, so a 3 mm
        thick magnet sits in a pocket of the island, 0.2 mm below its top.
        """
        ring = GuideRing(self.design)
        z_sensor_a = ring.z_centre - 1.0e-3  # in the active ring frame
        gap = self.design.H - 2.0 * z_sensor_a  # passive, seated
        z_sensor = self.seated_transform()[1][2] - z_sensor_a  # plate frame, seated
        return z_sensor - gap

    # ---------------------------------------------------------- structure
    def surface_area(self) -> float:
        """Area [m^2] of the sheet: the top surface out to :attr:`outer_radius` (slopes
        counted at their true area, 1/cos(beta)) plus the eight vertical bridge-end walls
        (each ``(R_2 - R_i) D / 2``)."""
        d = self.design
        slot_plan = 4.0 * self.theta_s * (self.slot_outer_radius**2 - d.R_i**2)
        top = math.pi * self.outer_radius**2 + slot_plan * (1.0 / math.cos(d.beta) - 1.0)
        ends = 8.0 * 0.5 * (self.slot_outer_radius - d.R_i) * self.slot_depth
        return top + ends

    def mass(self) -> float:
        """Mass [kg] of the plate as a uniform sheet: ``density * thickness * area``
        (magnet and screws not included: a 6 x 3 mm NdFeB magnet is 0.6 g)."""
        return self.density * self.thickness * self.surface_area()

    def hub_deflection(self, force: float, E: float = E_ALUMINIUM) -> float:
        """Axial deflection [m] of the hub (island + inner walls) under ``force`` [N]
        shared by the four bridges, the plate held at its outer rim ``R_2``.

        Each bridge is a beam from the hub (r = R_i, guided: no rotation, by symmetry) to
        the root (r = R_2, clamped) with width ``b(r) = 2 r sin(pi/4 - theta_s)`` and
        thickness t, so ``EI = c r`` with ``c = 2 sin(pi/4 - theta_s) E t^3 / 12``. The
        guided end makes ``M(r) = F_b (r - x0)``, ``x0 = int r/EI / int 1/EI
        = (R_2 - R_i) / ln(R_2 / R_i)``, and the unit-load method gives
        ``delta = F_b / c [(R_2^2 - R_i^2)/2 - 2 x0 (R_2 - R_i) + x0^2 ln(R_2 / R_i)]``,
        ``F_b = force / 4``. The walls' and the formed edges' stiffening is ignored (the
        estimate is an upper bound on the deflection).
        """
        Ri, R2 = self.design.R_i, self.slot_outer_radius
        c = 2.0 * math.sin(self.bridge_half_width) * E * self.thickness**3 / 12.0
        lg = math.log(R2 / Ri)
        x0 = (R2 - Ri) / lg
        return 0.25 * force / c * (0.5 * (R2**2 - Ri**2) - 2.0 * x0 * (R2 - Ri) + x0 * x0 * lg)


def lobe_interference(
    design: GuideRingDesign = TABLE_III, radii=None, offsets=None, angles=None, n_theta: int = 2880
) -> np.ndarray:
    """How far [m] the seated active's lobes would reach into a conformal inner wall
    (no relief) before its vertices land, at each radius of ``radii`` [m].

    For each lateral offset (``offsets`` [m] x ``angles`` [rad], default 24 up to ``r_b``
    x 10 over 0..45 deg), the active (level, displaced from seated) is lowered until a
    vertex touches the plate (the vertex lift); the lift at which its lower surface
    reaches the conformal wall at radius r is compared with it. The result is the largest
    excess over the offsets: where it is positive the active rests on the inner wall or the
    island rim before its vertices reach the V (see :class:`LightweightPlate`, relief).
    """
    plate = LightweightPlate(design, island_relief=0.0)
    ring = GuideRing(design)
    d = design
    radii = np.linspace(d.R_i, d.R_o, 36) if radii is None else np.asarray(radii, float)
    offsets = np.linspace(0.5e-3, d.r_b, 24) if offsets is None else offsets
    angles = np.radians(np.linspace(0.0, 45.0, 10)) if angles is None else angles
    th = np.linspace(-math.pi, math.pi, n_theta, endpoint=False)
    Rg, Tg = np.meshgrid(radii, th, indexing="ij")
    X, Y = Rg * np.cos(Tg), Rg * np.sin(Tg)
    wall = plate.island_piece(Rg)
    worst = np.full(radii.shape, -np.inf)
    for s in offsets:
        for ang in angles:
            dx, dy = s * math.cos(ang), s * math.sin(ang)
            R, p = plate.mate_transform(dx, dy)
            v = ring.vertices() @ R.T + p
            lift_v = np.max(plate.height_xy(v[:, 0], v[:, 1])) + plate.slot_depth
            need = np.max(wall - plate.active_height(X, Y, dx, dy, 0.0, 0.0, ring), axis=1)
            worst = np.maximum(worst, need - lift_v)
    return worst
