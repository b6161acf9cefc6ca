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

Lightweight plate (reading of eq 4, see the doc): a flat plate (top at ``z = 0``) with
a circular slot between a central island of radius ``R_i`` and an outer wall of radius
``R_s = 2 R_o - R_i + clearance``. The island rim bears on the active ring's radial guide
surfaces; the active's vertices must fall in the slot, not on the island: for an
offset along a lobe axis this fails beyond ``R_o - R_i`` (eq 4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from .design import TABLE_III, GuideRingDesign

__all__ = ["Face", "GuideRing", "LightweightPlate", "rot_x", "rot_z", "fold_angle"]


class Face(IntEnum):
    """Which surface of a ring lies at a planform point."""

    RADIAL = 1               # lobe radial guide surface (cone, angle beta)
    CIRCUMFERENTIAL = 2      # lobe circumferential guide surface (angle alpha)
    GROOVE_RADIAL = 3        # groove floor (complement of the mate's radial surface)
    GROOVE_CIRCUMFERENTIAL = 4
    CENTRE = 5               # central area r < R_i
    OUTSIDE = 6              # housing outside r > R_o
    SLOT = 7                 # lightweight plate: slot floor
    ISLAND = 8               # lightweight plate: island top (r < R_i)
    PLATE = 9                # lightweight plate: top outside the slot


def rot_x(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_z(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def fold_angle(theta):
    """Signed angle from the nearest lobe axis, in ``[-pi/4, pi/4)`` [rad]."""
    return np.mod(np.asarray(theta, dtype=float) + math.pi / 4.0, math.pi / 2.0) - math.pi / 4.0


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
        return float(np.min(self.height(np.full(721, d.R_i), np.linspace(0, math.pi / 2, 721)))) \
            - self.clearance

    def phi(self, r):
        """Central angle of the radial guide surface at radius ``r`` [rad] (eq 3 at any r)."""
        d = self.design
        r = np.asarray(r, dtype=float)
        return math.pi / 4.0 - (d.H - d.h - 2.0 * self.tan_beta * (d.R_o - r)) / (r * self.tan_alpha)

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

    def crest_edges(self, spacing: float = 2.5e-3,
                    rim_spacing: float | None = None) -> dict[str, np.ndarray]:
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
        r = np.linspace(d.R_o, d.R_i, nr)[1:]          # vertex excluded (own entry)
        ridges = []
        for k in range(4):
            for s in (-1.0, 1.0):
                th = k * math.pi / 2.0 + s * 0.5 * self.phi(r)
                ridges.append(np.column_stack([r * np.cos(th), r * np.sin(th),
                                               d.H - self.tan_beta * (d.R_o - r)]))
        rr = np.linspace(d.R_i, d.R_o, nr)
        at = []
        for th in self.anti_torsional_angles():
            # on the (set-back) face, just on the lobe side so the sample belongs to the lobe
            a = th - np.sign(fold_angle(th)) * (np.arcsin(self.at_clearance / rr) + 1e-9)
            at.append(np.column_stack([rr * np.cos(a), rr * np.sin(a),
                                       np.full(nr, 0.5 * (d.H + d.h))]))

        def rim(radius: float) -> np.ndarray:
            n = max(16, int(math.ceil(2 * math.pi * radius / rim_spacing)))
            n = 8 * int(math.ceil(n / 8))               # keep the 45-degree symmetry
            th = (np.arange(n) + 0.5) * 2 * math.pi / n
            return np.column_stack([radius * np.cos(th), radius * np.sin(th),
                                    self.height(np.full(n, radius), th)])

        return {"vertices": self.vertices(), "ridges": np.vstack(ridges),
                "anti_torsional": np.vstack(at), "outer_rim": rim(d.R_o),
                "inner_rim": rim(d.R_i)}

    def contact_points(self, spacing: float = 2.5e-3,
                       rim_spacing: float | None = None) -> np.ndarray:
        """All crest samples in one (N, 3) array [m] (vertices first)."""
        return np.vstack(list(self.crest_edges(spacing, rim_spacing).values()))

    # --------------------------------------------------------------- mating
    def seated_transform(self) -> tuple[np.ndarray, np.ndarray]:
        """``(R, p)``: a point of the mating ring in *its* frame maps to ``R q + p`` here.

        The mate is the same ring turned over (about x) and by 45 deg about z, its base
        at height H: then its surface ``H - f(r, pi/4 - theta)`` coincides with ``f``.
        """
        return rot_z(math.pi / 4.0) @ rot_x(math.pi), np.array([0.0, 0.0, self.design.H])

    def mate_transform(self, dx: float = 0.0, dy: float = 0.0, dz: float = 0.0,
                       yaw: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Pose of the mate displaced from seated by (dx, dy, dz) [m] and yaw [rad] about z."""
        R0, p0 = self.seated_transform()
        Rz = rot_z(yaw)
        return Rz @ R0, Rz @ p0 + np.array([dx, dy, dz])

    def mate_height(self, x, y, dx=0.0, dy=0.0, yaw=0.0):
        """Lower surface of the mate seated with offset (dx, dy, yaw), in this ring's frame [m].

        The mate's solid lies above it. At zero offset it equals :meth:`height_xy` (androgyny).
        """
        R, p = self.mate_transform(dx, dy, 0.0, yaw)
        q = (np.stack([np.asarray(x) - p[0], np.asarray(y) - p[1]], axis=-1))
        # planar part of R^T (R maps mate -> here; the flip negates the mate's y)
        xm = R[0, 0] * q[..., 0] + R[1, 0] * q[..., 1]
        ym = R[0, 1] * q[..., 0] + R[1, 1] * q[..., 1]
        return p[2] - self.height_xy(xm, ym)


@dataclass(frozen=True)
class LightweightPlate:
    """The lightweight interface: plate with a circular slot around a central island.

    Plate frame: origin at the centre of the plate top (``z = 0``), z towards the
    mate. Island ``r < R_i - island_play`` and plate ``r > slot_outer_radius`` at
    ``z = 0``; slot floor at ``z = -slot_depth``. Docking: the island rim rides down the
    active's radial guide surfaces (centring), slips into the active ring's central
    bore (radius R_i; the island is a spigot with ``island_play`` radial play) and the
    active's vertices come to rest on the slot floor: that is the seat. Defaults
    (assumptions, see the doc): the slot is ``tan(beta)(R_o - R_i) + clearance`` deep, so
    the spigot engages ``clearance`` deep; its outer radius ``2 R_o - R_i + clearance``
    keeps every vertex of an offset up to ``R_o - R_i`` inside it.
    """

    design: GuideRingDesign = TABLE_III
    clearance: float = 2.0e-3
    island_play: float = 0.2e-3

    @property
    def island_radius(self) -> float:
        return self.design.R_i - self.island_play

    @property
    def slot_outer_radius(self) -> float:
        d = self.design
        return 2.0 * d.R_o - d.R_i + self.clearance

    @property
    def slot_depth(self) -> float:
        d = self.design
        return math.tan(d.beta) * (d.R_o - d.R_i) + self.clearance

    def height(self, r, theta=None):
        r = np.asarray(r, dtype=float)
        inside = (r > self.island_radius) & (r < self.slot_outer_radius)
        return np.where(inside, -self.slot_depth, 0.0)

    def height_xy(self, x, y):
        return self.height(np.hypot(np.asarray(x, float), np.asarray(y, float)))

    def face(self, r, theta=None):
        r = np.asarray(r, dtype=float)
        f = np.where(r <= self.island_radius, Face.ISLAND, Face.SLOT)
        return np.where(r >= self.slot_outer_radius, Face.PLATE, f).astype(int)

    def face_xy(self, x, y):
        return self.face(np.hypot(np.asarray(x, float), np.asarray(y, float)))

    def crest_edges(self, spacing: float = 2.5e-3) -> dict[str, np.ndarray]:
        """Samples [m] on the island rim and on the slot's outer rim, plate frame."""
        out = {}
        for name, radius in (("island_rim", self.island_radius),
                             ("slot_rim", self.slot_outer_radius)):
            n = 8 * int(math.ceil(max(16, int(math.ceil(2 * math.pi * radius / spacing))) / 8))
            th = (np.arange(n) + 0.5) * 2 * math.pi / n
            out[name] = np.column_stack([radius * np.cos(th), radius * np.sin(th), np.zeros(n)])
        return out

    def contact_points(self, spacing: float = 2.5e-3) -> np.ndarray:
        return np.vstack(list(self.crest_edges(spacing).values()))

    def seated_transform(self) -> tuple[np.ndarray, np.ndarray]:
        """``(R, p)`` of the active ring seated on the plate: turned over, its vertices on
        the slot floor (base at ``H - slot_depth``), the island in its central bore."""
        return rot_x(math.pi), np.array([0.0, 0.0, self.design.H - self.slot_depth])

    def mate_transform(self, dx: float = 0.0, dy: float = 0.0, dz: float = 0.0,
                       yaw: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        R0, p0 = self.seated_transform()
        Rz = rot_z(yaw)
        return Rz @ R0, Rz @ p0 + np.array([dx, dy, dz])
