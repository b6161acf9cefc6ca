"""Contact mechanics of a rigid active interface against the passive ring or the lightweight plate.

Physics (all SI):

- **bodies**: the active interface is one rigid body (6 DoF; mass, inertia and centre of
  mass from :class:`BodyParams`); the counterpart (passive ring or lightweight plate) is
  fixed and its frame is the world frame. The active ring frame ``A`` is the ring frame
  of :mod:`.geometry` (origin at the ring base centre, z out of the face).
- **contacts from the geometry, both directions**: sample points on the convex features of
  each side (guide-surface vertices, lobe ridges, anti-torsional top edges, rims;
  :meth:`GuideRing.crest_edges`) are tested against the *solid* of the other side. A solid
  is a union of pieces (lobe, groove floor, groove flanks, housing, central flat); a point
  inside a lobe piece leaves through its nearest face (intersection semantics at
  ridges), a point inside several pieces gets one contact per piece (union semantics in
  grooves and concave corners), pieces the point is deeper than ``d_cut`` inside are
  ignored when a shallow one exists (those faces are interior). Convex edges of a piece
  are rounded (``edge_radius``): a point near an edge gets the normal of the rounded
  edge, between the two faces, instead of either face's (edge-on-edge contacts).
  The anti-torsional faces are set back by ``at_clearance`` (running-fit play).
- **normal law** (Hunt-Crossley): ``F_n = K d^n (1 + c_hc d')``, ``F_n >= 0``
  (REFERENCES.md: Hertz K for Al-Al, R = 2 mm: 2.3e9 N/m^1.5, n = 1.5).
- **friction**: regularised Coulomb ``F_t = -mu F_n v_t / sqrt(|v_t|^2 + v_eps^2)``.
- **mount**: a 6-DoF spring-damper between the mount pose (the arm flange) and the
  sensor frame of the active interface, stiffness/damping diagonal in the mount frame
  (lateral, axial, tilt, yaw), plus an optional applied wrench.
- **integration**: linearly implicit Euler on the Newton-Euler equations with the contact
  stiffness, contact damping, friction (as a velocity-dependent damper with lagged
  coefficient) and mount stiffness in the implicit matrix, ``substep`` [s] internal step;
  rotation by the exponential map. The mount pose moves within a step with its twist.
  A cheap envelope test (no atan2) skips points that cannot touch; in free flight the
  rest of a step is taken at once; a body at rest under a static mount sleeps.

Profiling (``benchmarks/docking_trial.py``) showed the contact queries and the 6x6
assembly dominate (some 4000 substeps x 380 sample points per 2 s trial), so the kernels
are compiled with numba (``cache=True``, compiled once per machine into ``__pycache__``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from ..linalg import cholesky, cholesky_solve
from ..rotations import quat_of, quat_rot
from .design import ACTIVE, TABLE_III, GuideRingDesign
from .geometry import GuideRing, LightweightPlate

__all__ = ["ContactParams", "BodyParams", "MountParams", "ContactModel", "quat_to_rot",
           "rot_to_quat", "rotvec_to_rot", "rot_to_rotvec"]

_PI = math.pi
_P8 = math.pi / 8.0
_P4 = math.pi / 4.0
_P2 = math.pi / 2.0

# ---------------------------------------------------------------------------- small math


@njit(cache=True)
def _rodrigues(wx, wy, wz, out):
    """Rotation matrix of the rotation vector (wx, wy, wz) into out (3x3)."""
    th = math.sqrt(wx * wx + wy * wy + wz * wz)
    if th < 1e-12:
        a, b = 1.0, 0.5
    else:
        a = math.sin(th) / th
        b = (1.0 - math.cos(th)) / (th * th)
    out[0, 0] = 1.0 - b * (wy * wy + wz * wz)
    out[0, 1] = -a * wz + b * wx * wy
    out[0, 2] = a * wy + b * wx * wz
    out[1, 0] = a * wz + b * wx * wy
    out[1, 1] = 1.0 - b * (wx * wx + wz * wz)
    out[1, 2] = -a * wx + b * wy * wz
    out[2, 0] = -a * wy + b * wx * wz
    out[2, 1] = a * wx + b * wy * wz
    out[2, 2] = 1.0 - b * (wx * wx + wy * wy)


@njit(cache=True)
def _log_so3(Rm, out):
    """Rotation vector of the rotation matrix Rm into out (3)."""
    tr = Rm[0, 0] + Rm[1, 1] + Rm[2, 2]
    c = 0.5 * (tr - 1.0)
    if c > 1.0:
        c = 1.0
    if c < -1.0:
        c = -1.0
    th = math.acos(c)
    vx = Rm[2, 1] - Rm[1, 2]
    vy = Rm[0, 2] - Rm[2, 0]
    vz = Rm[1, 0] - Rm[0, 1]
    if th < 1e-9:
        out[0], out[1], out[2] = 0.5 * vx, 0.5 * vy, 0.5 * vz
        return
    if th > math.pi - 1e-6:
        # near pi: axis from the symmetric part
        xx = math.sqrt(max(0.0, (Rm[0, 0] + 1.0) * 0.5))
        yy = math.sqrt(max(0.0, (Rm[1, 1] + 1.0) * 0.5))
        zz = math.sqrt(max(0.0, (Rm[2, 2] + 1.0) * 0.5))
        if xx >= yy and xx >= zz:
            yy = math.copysign(yy, Rm[0, 1] + Rm[1, 0])
            zz = math.copysign(zz, Rm[0, 2] + Rm[2, 0])
        elif yy >= zz:
            xx = math.copysign(xx, Rm[0, 1] + Rm[1, 0])
            zz = math.copysign(zz, Rm[1, 2] + Rm[2, 1])
        else:
            xx = math.copysign(xx, Rm[0, 2] + Rm[2, 0])
            yy = math.copysign(yy, Rm[1, 2] + Rm[2, 1])
        n = math.sqrt(xx * xx + yy * yy + zz * zz)
        out[0], out[1], out[2] = th * xx / n, th * yy / n, th * zz / n
        return
    k = th / (2.0 * math.sin(th))
    out[0], out[1], out[2] = k * vx, k * vy, k * vz


# ------------------------------------------------------------------ solid queries
# ring parameter vector g:
#   0 R_o, 1 R_i, 2 H, 3 h, 4 tan(beta), 5 tan(alpha), 6 z_c, 7 z_out, 8 cos(beta), 9 ext,
#   10 d_cut, 11 anti-torsional set-back, 12 edge (fillet) radius
# plate parameter vector g:
#   0 R_island, 1 R_slot, 2 slot depth, 3 -, 4 -, 5 -, 6 -, 7 -, 8 -, 9 ext, 10 d_cut, 11 -,
#   12 edge radius


@njit(cache=True)
def _push(cd, cn, nc, d, nx, ny, nz):
    cd[nc] = d
    cn[nc, 0] = nx
    cn[nc, 1] = ny
    cn[nc, 2] = nz
    return nc + 1


@njit(cache=True)
def _filter(cd, cn, nc, dcut, dep, nrm, k, kmax):
    """Write the piece contacts to the output: the shallow ones (<= dcut), or the
    shallowest if all are deeper (then every other face is interior)."""
    if nc == 0:
        return k
    any_shallow = False
    imin = 0
    for i in range(nc):
        if cd[i] <= dcut:
            any_shallow = True
        if cd[i] < cd[imin]:
            imin = i
    for i in range(nc):
        if (any_shallow and cd[i] <= dcut) or ((not any_shallow) and i == imin):
            if k < kmax:
                dep[k] = cd[i]
                nrm[k, 0] = cn[i, 0]
                nrm[k, 1] = cn[i, 1]
                nrm[k, 2] = cn[i, 2]
                k += 1
    return k


#: length of the face scratch array of the queries: three (depth, normal) entries
BB_SIZE = 12


@njit(cache=True)
def _bb_reset(bb):
    bb[0] = 1e30
    bb[4] = 1e30
    bb[8] = 1e30


@njit(cache=True)
def _bb_add(bb, d, nx, ny, nz):
    """Keep the three faces of a piece the point is least deep behind:
    bb = [d1, n1, d2, n2, d3, n3] (``BB_SIZE`` values), d1 <= d2 <= d3."""
    if d < bb[0]:
        bb[8], bb[9], bb[10], bb[11] = bb[4], bb[5], bb[6], bb[7]
        bb[4], bb[5], bb[6], bb[7] = bb[0], bb[1], bb[2], bb[3]
        bb[0], bb[1], bb[2], bb[3] = d, nx, ny, nz
    elif d < bb[4]:
        bb[8], bb[9], bb[10], bb[11] = bb[4], bb[5], bb[6], bb[7]
        bb[4], bb[5], bb[6], bb[7] = d, nx, ny, nz
    elif d < bb[8]:
        bb[8], bb[9], bb[10], bb[11] = d, nx, ny, nz


@njit(cache=True)
def _dot(bb, i, j):
    """n_i . n_j of the faces i, j (0, 1, 2) kept in bb."""
    return (bb[4 * i + 1] * bb[4 * j + 1] + bb[4 * i + 2] * bb[4 * j + 2]
            + bb[4 * i + 3] * bb[4 * j + 3])


@njit(cache=True)
def _det3(a00, a01, a02, a10, a11, a12, a20, a21, a22):
    return (a00 * (a11 * a22 - a12 * a21) - a01 * (a10 * a22 - a12 * a20)
            + a02 * (a10 * a21 - a11 * a20))


@njit(cache=True)
def _bb_contact(bb, rho, cd, cn, nc):
    """Contact of a point inside a convex piece whose edges are rounded with radius rho.

    The rounded piece is the piece eroded by rho, then dilated by rho. With the nearest
    faces (depths d_i, outward normals n_i; e_i = rho - d_i is how far the point is outside
    eroded face i), the nearest point of the eroded piece is found by the usual active-set
    enumeration of the small projection problem min |u| s.t. n_i . u + e_i <= 0: a single
    face, an edge of two faces, or the vertex of three (the third face matters near a
    vertex of the piece, where two-face rounding gave depths discontinuous at the piece's
    boundary). depth = rho - |u|; normal -u / |u|. Pushes (depth, normal) when the point is
    inside the rounded piece; returns the new candidate count.
    """
    d1 = bb[0]
    if bb[4] > 1e29 or rho <= 0.0:
        return _push(cd, cn, nc, d1, bb[1], bb[2], bb[3])
    d2 = bb[4]
    e1 = rho - d1
    e2 = rho - d2
    c = bb[1] * bb[5] + bb[2] * bb[6] + bb[3] * bb[7]
    s2 = 1.0 - c * c
    three = bb[8] < 1e29
    e3 = (rho - bb[8]) if three else -1e30
    c13 = _dot(bb, 0, 2) if three else 0.0
    c23 = _dot(bb, 1, 2) if three else 0.0
    if (e1 <= 0.0 and e2 <= 0.0 and e3 <= 0.0) or s2 < 1e-9:
        return _push(cd, cn, nc, d1, bb[1], bb[2], bb[3])
    # single faces (face 1 first, as before); face 3 must hold at the projection
    if e2 <= e1 * c and e3 <= e1 * c13 + 1e-15:
        return _push(cd, cn, nc, d1, bb[1], bb[2], bb[3])
    if e1 <= e2 * c and e3 <= e2 * c23 + 1e-15:
        return _push(cd, cn, nc, d2, bb[5], bb[6], bb[7])
    if e3 > 0.0 and e1 <= e3 * c13 and e2 <= e3 * c23:
        return _push(cd, cn, nc, bb[8], bb[9], bb[10], bb[11])
    # edge of faces 1 and 2 (the former formula, kept to the last bit)
    l1 = (e1 - c * e2) / s2
    l2 = (e2 - c * e1) / s2
    if (l1 >= 0.0 and l2 >= 0.0 and e3 <= l1 * c13 + l2 * c23 + 1e-15) or not three:
        dist = math.sqrt(l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * c)
        if dist >= rho or dist <= 0.0:
            return nc                                   # in the rounded-off corner: free
        inv = 1.0 / dist
        return _push(cd, cn, nc, rho - dist, (l1 * bb[1] + l2 * bb[5]) * inv,
                     (l1 * bb[2] + l2 * bb[6]) * inv, (l1 * bb[3] + l2 * bb[7]) * inv)
    # edges 1-3 and 2-3 (feasible for the remaining face), then the vertex
    m1 = m2 = m3 = -1.0
    s13 = 1.0 - c13 * c13
    s23 = 1.0 - c23 * c23
    if s13 >= 1e-9:
        la = (e1 - c13 * e3) / s13
        lb = (e3 - c13 * e1) / s13
        if la >= 0.0 and lb >= 0.0 and e2 <= la * c + lb * c23 + 1e-15:
            m1, m2, m3 = la, 0.0, lb
    if m1 < 0.0 and s23 >= 1e-9:
        la = (e2 - c23 * e3) / s23
        lb = (e3 - c23 * e2) / s23
        if la >= 0.0 and lb >= 0.0 and e1 <= la * c + lb * c13 + 1e-15:
            m1, m2, m3 = 0.0, la, lb
    if m1 < 0.0:
        # vertex: G l = e, G the Gram matrix of the three normals, l >= 0 (Cramer)
        det = _det3(1.0, c, c13, c, 1.0, c23, c13, c23, 1.0)
        if abs(det) > 1e-12:
            v1 = _det3(e1, c, c13, e2, 1.0, c23, e3, c23, 1.0) / det
            v2 = _det3(1.0, e1, c13, c, e2, c23, c13, e3, 1.0) / det
            v3 = _det3(1.0, c, e1, c, 1.0, e2, c13, c23, e3) / det
            if v1 >= 0.0 and v2 >= 0.0 and v3 >= 0.0:
                m1, m2, m3 = v1, v2, v3
    if m1 < 0.0:                 # degenerate: the edge of faces 1 and 2
        m1, m2, m3 = max(l1, 0.0), max(l2, 0.0), 0.0
    wx = m1 * bb[1] + m2 * bb[5] + m3 * bb[9]
    wy = m1 * bb[2] + m2 * bb[6] + m3 * bb[10]
    wz = m1 * bb[3] + m2 * bb[7] + m3 * bb[11]
    dist = math.sqrt(wx * wx + wy * wy + wz * wz)
    if dist >= rho or dist <= 0.0:
        return nc
    inv = 1.0 / dist
    return _push(cd, cn, nc, rho - dist, wx * inv, wy * inv, wz * inv)


@njit(cache=True)
def _walls(bb, z, r, cr, sr, R_o, R_i, zc, zout):
    """Outer/inner ring walls of an annulus piece (exterior above the housing/centre)."""
    if z > zout:
        _bb_add(bb, R_o - r, cr, sr, 0.0)
    if z > zc:
        _bb_add(bb, r - R_i, -cr, -sr, 0.0)


@njit(cache=True)
def ring_query(x, y, z, g, dep, nrm, k, kmax, cd, cn, bb):
    """Contacts of the point (x, y, z) (ring frame) with the guide-ring solid.

    Appends (depth [m], outward unit normal in the ring frame) to ``dep``/``nrm`` from
    index ``k``; returns the new count. ``cd``/``cn``/``bb`` are scratch arrays.
    Convex edges are rounded with radius g[12].
    """
    R_o, R_i, H, hh, tb, ta = g[0], g[1], g[2], g[3], g[4], g[5]
    zc, zout, cb, ext, dcut, cat, rho = g[6], g[7], g[8], g[9], g[10], g[11], g[12]
    if z >= H:
        return k
    r = math.sqrt(x * x + y * y)
    nc = 0
    if r > R_o - ext and z < zout:                      # housing outside R_o
        nc = _push(cd, cn, nc, zout - z, 0.0, 0.0, 1.0)
    if r < R_i + ext and z < zc:                        # central flat
        nc = _push(cd, cn, nc, zc - z, 0.0, 0.0, 1.0)
    if r >= R_i and r <= R_o:
        cr = x / r
        sr = y / r
        th = math.atan2(y, x)
        kq = math.floor((th + _P4) / _P2)
        t = th - kq * _P2
        a = abs(t)
        s = 1.0 if t >= 0.0 else -1.0
        etx, ety = -sr, cr
        sa = ext / r
        dwall = r * math.sin(_P8 - a) - cat             # to the (set-back) AT face
        if a < _P8 and dwall > 0.0:                     # lobe piece (intersection)
            cone = H - tb * (R_o - r)
            circ = 0.5 * (H + hh) + ta * r * (_P8 - a)
            if z < cone and z < circ:
                _bb_reset(bb)
                _bb_add(bb, (cone - z) * cb, -tb * cb * cr, -tb * cb * sr, cb)
                gr = ta * (_P8 - a)
                gt = -ta * s
                inv = 1.0 / math.sqrt(gr * gr + gt * gt + 1.0)
                _bb_add(bb, (circ - z) * inv, (-gr * cr - gt * etx) * inv,
                        (-gr * sr - gt * ety) * inv, inv)
                if z > 0.5 * (H - hh):                  # anti-torsional face on side s
                    thw = kq * _P2 + s * _P8
                    _bb_add(bb, dwall, -s * math.sin(thw), s * math.cos(thw), 0.0)
                _walls(bb, z, r, cr, sr, R_o, R_i, zc, zout)
                nc = _bb_contact(bb, rho, cd, cn, nc)
        if a > _P8 - sa - cat / r:                      # groove floor (radial)
            floor = tb * (R_o - r)
            if z < floor:
                _bb_reset(bb)
                _bb_add(bb, (floor - z) * cb, tb * cb * cr, tb * cb * sr, cb)
                _walls(bb, z, r, cr, sr, R_o, R_i, zc, zout)
                nc = _bb_contact(bb, rho, cd, cn, nc)
            flank = 0.5 * (H - hh) + ta * r * (_P8 - a)  # groove flank of this lobe
            if z < flank:
                gr = ta * (_P8 - a)
                gt = -ta * s
                inv = 1.0 / math.sqrt(gr * gr + gt * gt + 1.0)
                _bb_reset(bb)
                _bb_add(bb, (flank - z) * inv, (-gr * cr - gt * etx) * inv,
                        (-gr * sr - gt * ety) * inv, inv)
                _walls(bb, z, r, cr, sr, R_o, R_i, zc, zout)
                nc = _bb_contact(bb, rho, cd, cn, nc)
        if a > _P4 - sa:                                # groove flank of the neighbour lobe
            a2 = _P2 - a
            flank = 0.5 * (H - hh) + ta * r * (_P8 - a2)
            if z < flank:
                gr = ta * (_P8 - a2)
                gt = ta * s
                inv = 1.0 / math.sqrt(gr * gr + gt * gt + 1.0)
                _bb_reset(bb)
                _bb_add(bb, (flank - z) * inv, (-gr * cr - gt * etx) * inv,
                        (-gr * sr - gt * ety) * inv, inv)
                _walls(bb, z, r, cr, sr, R_o, R_i, zc, zout)
                nc = _bb_contact(bb, rho, cd, cn, nc)
    return _filter(cd, cn, nc, dcut, dep, nrm, k, kmax)


@njit(cache=True)
def plate_query(x, y, z, g, dep, nrm, k, kmax, cd, cn, bb):
    """Contacts of the point (x, y, z) (plate frame) with the lightweight plate solid."""
    R_isl, R_s, D, dcut, rho = g[0], g[1], g[2], g[10], g[12]
    if z >= 0.0:
        return k
    r = math.sqrt(x * x + y * y)
    nc = 0
    if z < -D:                                          # slot floor (and below)
        nc = _push(cd, cn, nc, -D - z, 0.0, 0.0, 1.0)
    if r > 1e-12:
        cr, sr = x / r, y / r
    else:
        cr, sr = 1.0, 0.0
    if r < R_isl:                                       # island (rim rounded)
        _bb_reset(bb)
        _bb_add(bb, -z, 0.0, 0.0, 1.0)
        if z > -D:
            _bb_add(bb, R_isl - r, cr, sr, 0.0)
        nc = _bb_contact(bb, rho, cd, cn, nc)
    if r > R_s:                                         # plate outside the slot
        _bb_reset(bb)
        _bb_add(bb, -z, 0.0, 0.0, 1.0)
        if z > -D:
            _bb_add(bb, r - R_s, -cr, -sr, 0.0)
        nc = _bb_contact(bb, rho, cd, cn, nc)
    return _filter(cd, cn, nc, dcut, dep, nrm, k, kmax)


@njit(cache=True)
def _clear(kind, x, y, z, g):
    """True when the point is certainly outside the solid (cheap envelope, no atan2).

    Ring: fold the point into the octant [0, pi/4] of its nearest lobe (|x| >= |y|);
    there sin(a) = ay / r and a >= sin(a), so replacing a by ay / r over-estimates the
    circumferential heights: the envelope is conservative.
    """
    if kind == 0:
        if z >= g[2]:
            return True
        r = math.sqrt(x * x + y * y)
        if r > g[0]:
            return z >= g[7]
        if r < g[1]:
            return z >= g[6]
        ax = abs(x)
        ay = abs(y)
        if ay > ax:
            ay = ax
        ta = g[5]
        if ay < r * 0.3826834323650898:                  # lobe sector (sin(pi/8))
            env = min(g[2] - g[4] * (g[0] - r), 0.5 * (g[2] + g[3]) + ta * (r * _P8 - ay))
        else:
            env = max(g[4] * (g[0] - r), 0.5 * (g[2] - g[3]) + ta * (r * _P8 - ay))
        return z >= env
    if z >= 0.0:
        return True
    r = math.sqrt(x * x + y * y)
    return z >= -g[2] and r > g[0] + 1e-9 and r < g[1] - 1e-9


@njit(cache=True)
def _envelope(kind, X, Y, Z, g, F):
    """F[i] = 0 where the point (X, Y, Z)[i] is certainly outside the solid: the envelope
    of :func:`_clear`, evaluated for all points without branches (selects) so that the
    loop vectorises; F[i] = 1 where the exact query is needed."""
    if kind == 0:
        R_o, R_i, H, hh, tb, ta, zc, zout = g[0], g[1], g[2], g[3], g[4], g[5], g[6], g[7]
        for i in range(X.shape[0]):
            x, y, z = X[i], Y[i], Z[i]
            r = math.sqrt(x * x + y * y)
            ay = min(abs(y), abs(x))
            lobe = min(H - tb * (R_o - r), 0.5 * (H + hh) + ta * (r * _P8 - ay))
            groove = max(tb * (R_o - r), 0.5 * (H - hh) + ta * (r * _P8 - ay))
            env = lobe if ay < r * 0.3826834323650898 else groove
            env = zout if r > R_o else env
            env = zc if r < R_i else env
            F[i] = 1.0 if (z < env and z < H) else 0.0
    else:
        R_isl, R_s, D = g[0], g[1], g[2]
        for i in range(X.shape[0]):
            x, y, z = X[i], Y[i], Z[i]
            r = math.sqrt(x * x + y * y)
            in_slot = z >= -D and r > R_isl + 1e-9 and r < R_s - 1e-9
            F[i] = 1.0 if (z < 0.0 and not in_slot) else 0.0


@njit(cache=True)
def _query(kind, x, y, z, g, dep, nrm, k, kmax, cd, cn, bn):
    if kind == 0:
        return ring_query(x, y, z, g, dep, nrm, k, kmax, cd, cn, bn)
    return plate_query(x, y, z, g, dep, nrm, k, kmax, cd, cn, bn)


# --------------------------------------------------------------------- the step
# state s: 0:3 c (COM, world), 3:12 R (row-major, ring frame A -> world), 12:15 v, 15:18 w
# mount m: 0:3 x_m, 3:12 R_m, 12:15 v_m, 15:18 w_m, 18:24 applied wrench (world, at sensor point)
# params p:
#   0 mass, 1:4 inertia diag (body), 4:7 r_com (A frame), 7:10 sensor point (A frame),
#   10 K, 11 n, 12 c_hc, 13 mu, 14 v_eps,
#   15 k_lat, 16 k_ax, 17 k_tilt, 18 k_yaw, 19 c_lat, 20 c_ax, 21 c_tilt, 22 c_yaw,
#   23:26 gravity, 26 counterpart top z (cull), 27 active ring top z (cull),
#   28:31 / 31:34 lower / upper corner of the active points' bounding box (A frame),
#   34:37 / 37:40 the same of the counterpart points (C frame),
#   40 largest distance of an active point from the COM,
#   41 touch depth (event control; 0: off), 42 impact fraction, 43 shortest substep / substep
# out o: 0:6 contact wrench on the active (world axes, about the A origin), 6 max depth,
#   7 contact count, 8:14 wrench of the active on the mount (world axes, about the mount
#   point), 14 substeps done, 15 max |F_n| of one contact


@njit(cache=True)
def _mount_block(Mt, Mr, S, T, W):
    """T += -J_s^T Mt J_s - [0; I]^T Mr [0; I] with J_s = [I, -S], S = [r_s]x:
    the blocks [[-Mt, Mt S], [-S Mt, S Mt S - Mr]]."""
    for i in range(3):
        for j in range(3):
            acc_ks = 0.0
            acc_sk = 0.0
            for l in range(3):
                acc_ks += Mt[i, l] * S[l, j]
                acc_sk += S[i, l] * Mt[l, j]
            T[i, j] -= Mt[i, j]
            T[i, 3 + j] += acc_ks
            T[3 + i, j] -= acc_sk
            W[i, j] = acc_ks              # Mt S, for S Mt S below
    for i in range(3):
        for j in range(3):
            acc = 0.0
            for l in range(3):
                acc += S[i, l] * W[l, j]
            T[3 + i, 3 + j] += acc - Mr[i, j]


@njit(cache=True)
def _solve_spd6(A, b, x):
    """x = A^-1 b for a 6x6 symmetric positive definite A (Cholesky, A overwritten)."""
    cholesky(A)
    cholesky_solve(A, b, x)


@njit(cache=True)
def _detect(kind, R, xa0, xa1, xa2, pts_a, pts_c, ga, gc, ztop_c, ztop_a, XA, YA, ZA, FA,
            XC, YC, ZC, FC, dep, nrm, cpt, cm, cd, cn, bn, clr):
    """Contacts at the pose (R, x_A): a broad phase over all points (coordinates in the
    other side's frame, the envelope test of :func:`_clear`, branch-free so that it
    vectorises), then the exact query of the points the envelope does not clear. Fills
    dep/nrm (depth, normal), cm (normal on the active, world), cpt (contact point, world);
    returns the count. ``clr[0]``: the smallest height of a point above the other side's
    top (> 0: nothing can touch yet)."""
    kmax = dep.shape[0]
    na, nc_ = pts_a.shape[0], pts_c.shape[0]
    for i in range(na):
        q0, q1, q2 = pts_a[i, 0], pts_a[i, 1], pts_a[i, 2]
        XA[i] = R[0, 0] * q0 + R[0, 1] * q1 + R[0, 2] * q2 + xa0
        YA[i] = R[1, 0] * q0 + R[1, 1] * q1 + R[1, 2] * q2 + xa1
        ZA[i] = R[2, 0] * q0 + R[2, 1] * q1 + R[2, 2] * q2 + xa2
    for i in range(nc_):
        d0 = pts_c[i, 0] - xa0
        d1 = pts_c[i, 1] - xa1
        d2 = pts_c[i, 2] - xa2
        XC[i] = R[0, 0] * d0 + R[1, 0] * d1 + R[2, 0] * d2
        YC[i] = R[0, 1] * d0 + R[1, 1] * d1 + R[2, 1] * d2
        ZC[i] = R[0, 2] * d0 + R[1, 2] * d1 + R[2, 2] * d2
    # smallest height of a point above the other side's top
    clear_min = 1e30
    for i in range(na):
        clear_min = min(clear_min, ZA[i] - ztop_c)
    for i in range(nc_):
        clear_min = min(clear_min, ZC[i] - ztop_a)
    clr[0] = clear_min
    _envelope(kind, XA, YA, ZA, gc, FA)
    _envelope(0, XC, YC, ZC, ga, FC)
    k = 0
    for i in range(na):
        if FA[i] == 0.0:
            continue
        xw, yw, zw = XA[i], YA[i], ZA[i]
        k0 = k
        k = _query(kind, xw, yw, zw, gc, dep, nrm, k, kmax, cd, cn, bn)
        for j in range(k0, k):
            cm[j, 0], cm[j, 1], cm[j, 2] = nrm[j, 0], nrm[j, 1], nrm[j, 2]
            cpt[j, 0], cpt[j, 1], cpt[j, 2] = xw, yw, zw
        if k > k0:
            FA[i] = -1.0                     # touching now (not a candidate first touch)
    for i in range(nc_):
        if FC[i] == 0.0:
            continue
        k0 = k
        k = ring_query(XC[i], YC[i], ZC[i], ga, dep, nrm, k, kmax, cd, cn, bn)
        for j in range(k0, k):
            # force on the active is minus the active's outward normal (world)
            n0, n1, n2 = nrm[j, 0], nrm[j, 1], nrm[j, 2]
            cm[j, 0] = -(R[0, 0] * n0 + R[0, 1] * n1 + R[0, 2] * n2)
            cm[j, 1] = -(R[1, 0] * n0 + R[1, 1] * n1 + R[1, 2] * n2)
            cm[j, 2] = -(R[2, 0] * n0 + R[2, 1] * n1 + R[2, 2] * n2)
            cpt[j, 0], cpt[j, 1], cpt[j, 2] = pts_c[i, 0], pts_c[i, 1], pts_c[i, 2]
        if k > k0:
            FC[i] = -1.0
    return k


@njit(cache=True)
def _substep_limit(kind, R, c0, c1, c2, v0, v1, v2, w0, w1, w2, pts_c, ga, gc, XA, YA, ZA,
                   FA, XC, YC, ZC, FC, dep, cm, cpt, k, h, d_touch, eta, h_min, sd, sn, cd,
                   cn, bn):
    """The longest substep <= h that keeps contact events resolved (event control).

    (a) First touch: every point inside the envelope that does not touch now (F = 1) is
    queried where it will be after h, moving with the body's twist (active points) or
    relative to it (counterpart points). A predicted contact deeper than ``d_touch`` means
    the substep would start that contact too deep, with a spurious force spike (a
    Hertz impact lasts about a millisecond at the feed speeds here): the substep is cut
    to the predicted time at which the depth is ``d_touch``,
    h - (d_1 - d_touch) / v_n, with v_n the approach speed along the contact normal.
    (b) Impact: for every contact with approach speed ddot > 0,
    h ddot <= eta max(depth, d_touch): the depth may grow by at most a fraction ``eta`` per
    substep, so an impact is resolved in several substeps.
    The result is never below ``h_min``. ``sd``/``sn``: scratch arrays for the queries."""
    hl = h
    for j in range(k):
        rx, ry, rz = cpt[j, 0] - c0, cpt[j, 1] - c1, cpt[j, 2] - c2
        vpx = v0 + w1 * rz - w2 * ry
        vpy = v1 + w2 * rx - w0 * rz
        vpz = v2 + w0 * ry - w1 * rx
        ddot = -(cm[j, 0] * vpx + cm[j, 1] * vpy + cm[j, 2] * vpz)
        if ddot > 0.0:
            hl = min(hl, eta * max(dep[j], d_touch) / ddot)
    kmax = sd.shape[0]
    for i in range(XA.shape[0]):
        if FA[i] != 1.0:
            continue
        rx, ry, rz = XA[i] - c0, YA[i] - c1, ZA[i] - c2
        vpx = v0 + w1 * rz - w2 * ry
        vpy = v1 + w2 * rx - w0 * rz
        vpz = v2 + w0 * ry - w1 * rx
        # cheap exact filters: a point that moves less than d_touch cannot start a contact
        # deeper than that (depth is 1-Lipschitz); one the envelope clears cannot touch
        if h * math.sqrt(vpx * vpx + vpy * vpy + vpz * vpz) <= d_touch:
            continue
        px, py, pz = XA[i] + h * vpx, YA[i] + h * vpy, ZA[i] + h * vpz
        if _clear(kind, px, py, pz, gc):
            continue
        n = _query(kind, px, py, pz, gc, sd, sn, 0, kmax, cd, cn, bn)
        for j in range(n):
            if sd[j] > d_touch:
                vn = -(sn[j, 0] * vpx + sn[j, 1] * vpy + sn[j, 2] * vpz)
                if vn > 0.0:
                    hl = min(hl, h - (sd[j] - d_touch) / vn)
    for i in range(XC.shape[0]):
        if FC[i] != 1.0:
            continue
        # a counterpart point relative to the active: minus the velocity of the body
        # point at its place, in A axes
        rx, ry, rz = pts_c[i, 0] - c0, pts_c[i, 1] - c1, pts_c[i, 2] - c2
        ux = -(v0 + w1 * rz - w2 * ry)
        uy = -(v1 + w2 * rx - w0 * rz)
        uz = -(v2 + w0 * ry - w1 * rx)
        lx = R[0, 0] * ux + R[1, 0] * uy + R[2, 0] * uz
        ly = R[0, 1] * ux + R[1, 1] * uy + R[2, 1] * uz
        lz = R[0, 2] * ux + R[1, 2] * uy + R[2, 2] * uz
        if h * math.sqrt(lx * lx + ly * ly + lz * lz) <= d_touch:
            continue
        px, py, pz = XC[i] + h * lx, YC[i] + h * ly, ZC[i] + h * lz
        if _clear(0, px, py, pz, ga):
            continue
        n = ring_query(px, py, pz, ga, sd, sn, 0, kmax, cd, cn, bn)
        for j in range(n):
            if sd[j] > d_touch:
                vn = -(sn[j, 0] * lx + sn[j, 1] * ly + sn[j, 2] * lz)
                if vn > 0.0:
                    hl = min(hl, h - (sd[j] - d_touch) / vn)
    return max(hl, min(h, h_min))


@njit(cache=True)
def advance(s, m, p, ga, kind, gc, pts_a, pts_c, n_sub, h, o, dep, nrm, cpt, cm):
    """Advance the active body by ``n_sub`` substeps of ``h`` [s]; results in ``o``."""
    na, nc_ = pts_a.shape[0], pts_c.shape[0]
    # one allocation for every temporary (views into it cost no allocation)
    ws = np.empty(394 + 4 * (na + nc_))
    cd, cn, bn = ws[0:8], ws[8:32].reshape(8, 3), ws[319:319 + BB_SIZE]
    R, Rm, Rm0 = ws[40:49].reshape(3, 3), ws[49:58].reshape(3, 3), ws[58:67].reshape(3, 3)
    Rinc, tmp, ev = ws[67:76].reshape(3, 3), ws[76:85].reshape(3, 3), ws[85:88]
    A6, K6 = ws[88:124].reshape(6, 6), ws[124:160].reshape(6, 6)
    D6, F6, rhs = ws[160:196].reshape(6, 6), ws[196:202], ws[202:208]
    Iw, fc, fk = ws[208:217].reshape(3, 3), ws[217:223], ws[223:229]
    Jn, dnu = ws[229:235], ws[235:241]
    Kt, Dt = ws[241:250].reshape(3, 3), ws[250:259].reshape(3, 3)
    Kr, Dr = ws[259:268].reshape(3, 3), ws[268:277].reshape(3, 3)
    S, clr = ws[277:286].reshape(3, 3), ws[286:287]
    sd, sn = ws[287:295], ws[295:319].reshape(8, 3)
    fc[:] = 0.0
    fk[:] = 0.0
    o0 = 394
    XA, YA, ZA, FA = (ws[o0:o0 + na], ws[o0 + na:o0 + 2 * na], ws[o0 + 2 * na:o0 + 3 * na],
                      ws[o0 + 3 * na:o0 + 4 * na])
    o1 = o0 + 4 * na
    XC, YC, ZC, FC = (ws[o1:o1 + nc_], ws[o1 + nc_:o1 + 2 * nc_],
                      ws[o1 + 2 * nc_:o1 + 3 * nc_], ws[o1 + 3 * nc_:o1 + 4 * nc_])
    for i in range(3):
        for j in range(3):
            Rm0[i, j] = m[3 + 3 * i + j]
    mass = p[0]
    Kc, nexp, chc, mu, veps = p[10], p[11], p[12], p[13], p[14]
    ztop_c, ztop_a = p[26], p[27]
    # largest distance of a contact point from the centre of mass, for the speed bound
    rmax = p[40]
    t_done = 0.0
    t_total = n_sub * h
    n_done = 0
    h_nom = h
    while t_done < t_total - 1e-12 * t_total:
        h = min(h_nom, t_total - t_done)
        for i in range(3):
            for j in range(3):
                R[i, j] = s[3 + 3 * i + j]
        c0, c1, c2 = s[0], s[1], s[2]
        v0, v1, v2 = s[12], s[13], s[14]
        w0, w1, w2 = s[15], s[16], s[17]
        # ring frame origin x_A = c - R r_com
        xa0 = c0 - (R[0, 0] * p[4] + R[0, 1] * p[5] + R[0, 2] * p[6])
        xa1 = c1 - (R[1, 0] * p[4] + R[1, 1] * p[5] + R[1, 2] * p[6])
        xa2 = c2 - (R[2, 0] * p[4] + R[2, 1] * p[5] + R[2, 2] * p[6])
        # ---- far apart: a lower bound of the clearance from the point clouds' bounding
        # boxes (active: p[28:34] in A; counterpart: p[34:40] in C), by interval
        # arithmetic on the rotation. When the bound alone proves free flight for the rest
        # of the interval (the test below), the point loops cannot change the outcome and
        # are skipped.
        rest = t_total - t_done
        vb = (math.sqrt(v0 * v0 + v1 * v1 + v2 * v2)
              + rmax * math.sqrt(w0 * w0 + w1 * w1 + w2 * w2))
        za = xa2       # lowest z (world) of an active point
        zc = -(R[0, 2] * xa0 + R[1, 2] * xa1 + R[2, 2] * xa2)   # lowest z (A) of a C point
        for j in range(3):
            za += min(R[2, j] * p[28 + j], R[2, j] * p[31 + j])
            zc += min(R[j, 2] * p[34 + j], R[j, 2] * p[37 + j])
        lb = min(za - ztop_c, zc - ztop_a)
        if lb > 0.0 and 2.0 * vb * rest < lb and rest <= 0.02:
            k = 0
            h = rest
        else:
            k = _detect(kind, R, xa0, xa1, xa2, pts_a, pts_c, ga, gc, ztop_c, ztop_a, XA, YA,
                        ZA, FA, XC, YC, ZC, FC, dep, nrm, cpt, cm, cd, cn, bn, clr)
            # free flight: when every point is above the other side's top by more than it
            # can travel in the rest of the interval (twice the current speed bound), take
            # the rest as one step -- only the soft mount acts then
            if k == 0 and clr[0] > 0.0 and 2.0 * vb * rest < clr[0] and rest <= 0.02:
                h = rest
            elif p[41] > 0.0:
                h = _substep_limit(kind, R, c0, c1, c2, v0, v1, v2, w0, w1, w2, pts_c, ga, gc,
                                   XA, YA, ZA, FA, XC, YC, ZC, FC, dep, cm, cpt, k, h, p[41],
                                   p[42], p[43] * h_nom, sd, sn, cd, cn, bn)
        # ---- forces and their derivatives
        for i in range(6):
            F6[i] = 0.0
            for j in range(6):
                K6[i, j] = 0.0
                D6[i, j] = 0.0
        for i in range(6):
            fc[i] = 0.0
        maxd = 0.0
        maxf = 0.0
        nact = 0
        for j in range(k):
            d = dep[j]
            if d <= 1e-9:
                # below 1 nm the force is under 1e-4 N: not worth the assembly
                continue
            mx, my, mz = cm[j, 0], cm[j, 1], cm[j, 2]
            rx, ry, rz = cpt[j, 0] - c0, cpt[j, 1] - c1, cpt[j, 2] - c2
            vpx = v0 + w1 * rz - w2 * ry
            vpy = v1 + w2 * rx - w0 * rz
            vpz = v2 + w0 * ry - w1 * rx
            vn = mx * vpx + my * vpy + mz * vpz
            ddot = -vn
            dn = d ** nexp
            Fn = Kc * dn * (1.0 + chc * ddot)
            if Fn <= 0.0:
                continue
            nact += 1
            if d > maxd:
                maxd = d
            if Fn > maxf:
                maxf = Fn
            vtx, vty, vtz = vpx - vn * mx, vpy - vn * my, vpz - vn * mz
            cf = mu * Fn / math.sqrt(vtx * vtx + vty * vty + vtz * vtz + veps * veps)
            fx = Fn * mx - cf * vtx
            fy = Fn * my - cf * vty
            fz = Fn * mz - cf * vtz
            tx = ry * fz - rz * fy
            ty = rz * fx - rx * fz
            tz = rx * fy - ry * fx
            F6[0] += fx
            F6[1] += fy
            F6[2] += fz
            F6[3] += tx
            F6[4] += ty
            F6[5] += tz
            # contact wrench about the ring origin (output)
            ax_, ay_, az_ = cpt[j, 0] - xa0, cpt[j, 1] - xa1, cpt[j, 2] - xa2
            fc[0] += fx
            fc[1] += fy
            fc[2] += fz
            fc[3] += ay_ * fz - az_ * fy
            fc[4] += az_ * fx - ax_ * fz
            fc[5] += ax_ * fy - ay_ * fx
            kn = nexp * Kc * d ** (nexp - 1.0) * (1.0 + chc * ddot)
            bnrm = Kc * dn * chc
            Jn[0], Jn[1], Jn[2] = mx, my, mz
            Jn[3], Jn[4], Jn[5] = ry * mz - rz * my, rz * mx - rx * mz, rx * my - ry * mx
            bc = bnrm - cf
            for a_ in range(6):
                ja = Jn[a_]
                for b_ in range(a_, 6):
                    jj = ja * Jn[b_]
                    K6[a_, b_] -= kn * jj
                    D6[a_, b_] -= bc * jj
            # friction damper: -cf * Jv^T Jv (the normal part was added back above)
            rr = rx * rx + ry * ry + rz * rz
            D6[0, 0] -= cf
            D6[1, 1] -= cf
            D6[2, 2] -= cf
            # Jv^T Jv off-diagonal blocks: [[I, -[r]x], [[r]x, |r|^2 I - r r^T]]
            D6[0, 4] -= cf * rz
            D6[0, 5] -= -cf * ry
            D6[1, 3] -= -cf * rz
            D6[1, 5] -= cf * rx
            D6[2, 3] -= cf * ry
            D6[2, 4] -= -cf * rx
            D6[3, 3] -= cf * (rr - rx * rx)
            D6[4, 4] -= cf * (rr - ry * ry)
            D6[5, 5] -= cf * (rr - rz * rz)
            D6[3, 4] -= -cf * rx * ry
            D6[3, 5] -= -cf * rx * rz
            D6[4, 5] -= -cf * ry * rz
        # contacts filled the upper triangle only (symmetric blocks)
        for a_ in range(6):
            for b_ in range(a_):
                K6[a_, b_] = K6[b_, a_]
                D6[a_, b_] = D6[b_, a_]
        # ---- mount spring-damper (mount pose moved along its twist within the step)
        tau = t_done
        _rodrigues(m[15] * tau, m[16] * tau, m[17] * tau, Rinc)
        for i in range(3):
            for j in range(3):
                Rm[i, j] = Rinc[i, 0] * Rm0[0, j] + Rinc[i, 1] * Rm0[1, j] + Rinc[i, 2] * Rm0[2, j]
        xm0, xm1, xm2 = m[0] + m[12] * tau, m[1] + m[13] * tau, m[2] + m[14] * tau
        # sensor point
        sl0, sl1, sl2 = p[7] - p[4], p[8] - p[5], p[9] - p[6]
        rs0 = R[0, 0] * sl0 + R[0, 1] * sl1 + R[0, 2] * sl2
        rs1 = R[1, 0] * sl0 + R[1, 1] * sl1 + R[1, 2] * sl2
        rs2 = R[2, 0] * sl0 + R[2, 1] * sl1 + R[2, 2] * sl2
        vs0 = v0 + w1 * rs2 - w2 * rs1
        vs1 = v1 + w2 * rs0 - w0 * rs2
        vs2 = v2 + w0 * rs1 - w1 * rs0
        e0, e1, e2 = xm0 - (c0 + rs0), xm1 - (c1 + rs1), xm2 - (c2 + rs2)
        de0, de1, de2 = m[12] - vs0, m[13] - vs1, m[14] - vs2
        # world stiffness/damping: Rm diag(.) Rm^T
        for i in range(3):
            for j in range(3):
                Kt[i, j] = (Rm[i, 0] * Rm[j, 0] + Rm[i, 1] * Rm[j, 1]) * p[15] + Rm[i, 2] * Rm[j, 2] * p[16]
                Dt[i, j] = (Rm[i, 0] * Rm[j, 0] + Rm[i, 1] * Rm[j, 1]) * p[19] + Rm[i, 2] * Rm[j, 2] * p[20]
                Kr[i, j] = (Rm[i, 0] * Rm[j, 0] + Rm[i, 1] * Rm[j, 1]) * p[17] + Rm[i, 2] * Rm[j, 2] * p[18]
                Dr[i, j] = (Rm[i, 0] * Rm[j, 0] + Rm[i, 1] * Rm[j, 1]) * p[21] + Rm[i, 2] * Rm[j, 2] * p[22]
        fm0 = Kt[0, 0] * e0 + Kt[0, 1] * e1 + Kt[0, 2] * e2 + Dt[0, 0] * de0 + Dt[0, 1] * de1 + Dt[0, 2] * de2
        fm1 = Kt[1, 0] * e0 + Kt[1, 1] * e1 + Kt[1, 2] * e2 + Dt[1, 0] * de0 + Dt[1, 1] * de1 + Dt[1, 2] * de2
        fm2 = Kt[2, 0] * e0 + Kt[2, 1] * e1 + Kt[2, 2] * e2 + Dt[2, 0] * de0 + Dt[2, 1] * de1 + Dt[2, 2] * de2
        # orientation error: Rm = exp([e]) R  ->  e = log(Rm R^T)
        for i in range(3):
            for j in range(3):
                tmp[i, j] = Rm[i, 0] * R[j, 0] + Rm[i, 1] * R[j, 1] + Rm[i, 2] * R[j, 2]
        _log_so3(tmp, ev)
        dw0, dw1, dw2 = m[15] - w0, m[16] - w1, m[17] - w2
        tm0 = Kr[0, 0] * ev[0] + Kr[0, 1] * ev[1] + Kr[0, 2] * ev[2] + Dr[0, 0] * dw0 + Dr[0, 1] * dw1 + Dr[0, 2] * dw2
        tm1 = Kr[1, 0] * ev[0] + Kr[1, 1] * ev[1] + Kr[1, 2] * ev[2] + Dr[1, 0] * dw0 + Dr[1, 1] * dw1 + Dr[1, 2] * dw2
        tm2 = Kr[2, 0] * ev[0] + Kr[2, 1] * ev[1] + Kr[2, 2] * ev[2] + Dr[2, 0] * dw0 + Dr[2, 1] * dw1 + Dr[2, 2] * dw2
        # applied wrench at the sensor point
        fa0, fa1, fa2 = m[18], m[19], m[20]
        F6[0] += fm0 + fa0 + mass * p[23]
        F6[1] += fm1 + fa1 + mass * p[24]
        F6[2] += fm2 + fa2 + mass * p[25]
        gx, gy, gz = fm0 + fa0, fm1 + fa1, fm2 + fa2
        F6[3] += tm0 + m[21] + rs1 * gz - rs2 * gy
        F6[4] += tm1 + m[22] + rs2 * gx - rs0 * gz
        F6[5] += tm2 + m[23] + rs0 * gy - rs1 * gx
        # mount stiffness/damping in the implicit matrices: J_s = [I, -[r_s]x]
        # -J_s^T K J_s = -[[K, -K S], [S K, -S K S]] with S = [r_s]x (S^T = -S)
        S[0, 0], S[0, 1], S[0, 2] = 0.0, -rs2, rs1
        S[1, 0], S[1, 1], S[1, 2] = rs2, 0.0, -rs0
        S[2, 0], S[2, 1], S[2, 2] = -rs1, rs0, 0.0
        _mount_block(Kt, Kr, S, K6, tmp)
        _mount_block(Dt, Dr, S, D6, tmp)
        # the mount moves on during the substep: its spring force grows by
        # h J_s^T K_t v_m (translation) and h K_r w_m (rotation), taken implicitly too
        for i in range(3):
            fk[i] = Kt[i, 0] * m[12] + Kt[i, 1] * m[13] + Kt[i, 2] * m[14]
        for i in range(3):
            fk[3 + i] = (S[i, 0] * fk[0] + S[i, 1] * fk[1] + S[i, 2] * fk[2]
                         + Kr[i, 0] * m[15] + Kr[i, 1] * m[16] + Kr[i, 2] * m[17])
        # gyroscopic term
        for i in range(3):
            for j in range(3):
                Iw[i, j] = R[i, 0] * R[j, 0] * p[1] + R[i, 1] * R[j, 1] * p[2] + R[i, 2] * R[j, 2] * p[3]
        Lw0 = Iw[0, 0] * w0 + Iw[0, 1] * w1 + Iw[0, 2] * w2
        Lw1 = Iw[1, 0] * w0 + Iw[1, 1] * w1 + Iw[1, 2] * w2
        Lw2 = Iw[2, 0] * w0 + Iw[2, 1] * w1 + Iw[2, 2] * w2
        F6[3] -= w1 * Lw2 - w2 * Lw1
        F6[4] -= w2 * Lw0 - w0 * Lw2
        F6[5] -= w0 * Lw1 - w1 * Lw0
        # ---- linearly implicit Euler: (M - h D - h^2 K) dnu = h (F + h K nu)
        nu = (v0, v1, v2, w0, w1, w2)
        for i in range(6):
            acc = 0.0
            for j in range(6):
                A6[i, j] = -h * D6[i, j] - h * h * K6[i, j]
                acc += K6[i, j] * nu[j]
            rhs[i] = h * (F6[i] + h * (acc + fk[i]))
        for i in range(3):
            A6[i, i] += mass
            for j in range(3):
                A6[3 + i, 3 + j] += Iw[i, j]
        _solve_spd6(A6, rhs, dnu)
        v0 += dnu[0]
        v1 += dnu[1]
        v2 += dnu[2]
        w0 += dnu[3]
        w1 += dnu[4]
        w2 += dnu[5]
        s[0] = c0 + h * v0
        s[1] = c1 + h * v1
        s[2] = c2 + h * v2
        s[12], s[13], s[14], s[15], s[16], s[17] = v0, v1, v2, w0, w1, w2
        _rodrigues(h * w0, h * w1, h * w2, Rinc)
        for i in range(3):
            for j in range(3):
                s[3 + 3 * i + j] = Rinc[i, 0] * R[0, j] + Rinc[i, 1] * R[1, j] + Rinc[i, 2] * R[2, j]
        # ---- outputs of this substep (the last one is kept)
        for i in range(6):
            o[i] = fc[i]
        o[6] = maxd
        o[7] = nact
        # wrench of the active on the mount: minus the spring-damper wrench, about the mount point
        o[8], o[9], o[10] = -fm0, -fm1, -fm2
        o[11], o[12], o[13] = -tm0, -tm1, -tm2
        o[15] = maxf
        t_done += h
        n_done += 1
    o[14] = n_done


@njit(cache=True)
def arrays_equal(a, b):
    """Element-wise equality of two 1-d arrays of the same length (NaN equals nothing)."""
    for i in range(a.shape[0]):
        if a[i] != b[i]:
            return False
    return True


@njit(cache=True)
def step_model(s, mvec, m_last, fl, p, ga, kind, gc, pts_a, pts_c, h, substep, sleep,
               o, dep, nrm, cpt, cm):
    """Advance the model by ``h`` [s] in substeps no longer than ``substep`` [s].

    ``sleep`` = (sleep_time [s], sleep_v [m/s], sleep_w [rad/s]). A body at rest for
    ``sleep_time`` under a static, unchanged mount is an equilibrium: the step is skipped
    (``fl[1] = 1``). Returns 1 when asleep, 0 after a step, -1 when the state is not
    finite (the caller discards the step)."""
    static = True
    for i in range(12, 18):
        if mvec[i] != 0.0:
            static = False
    if sleep[0] > 0.0 and static and fl[0] >= sleep[0] and arrays_equal(mvec, m_last):
        fl[1] = 1.0
        return 1
    fl[1] = 0.0
    for i in range(mvec.shape[0]):
        m_last[i] = mvec[i]
    n = max(1, int(math.ceil(h / substep - 1e-9)))
    advance(s, mvec, p, ga, kind, gc, pts_a, pts_c, n, h / n, o, dep, nrm, cpt, cm)
    for i in range(s.shape[0]):
        if not math.isfinite(s[i]):
            return -1
    vv = s[12] * s[12] + s[13] * s[13] + s[14] * s[14]
    ww = s[15] * s[15] + s[16] * s[16] + s[17] * s[17]
    if static and vv < sleep[1] * sleep[1] and ww < sleep[2] * sleep[2]:
        fl[0] += h
    else:
        fl[0] = 0.0
    # the mount moves on with its twist during the step
    for i in range(3):
        mvec[i] += h * mvec[12 + i]
    if mvec[15] != 0.0 or mvec[16] != 0.0 or mvec[17] != 0.0:
        Ri = np.empty((3, 3))
        _rodrigues(h * mvec[15], h * mvec[16], h * mvec[17], Ri)
        Rn = np.empty(9)
        for i in range(3):
            for j in range(3):
                Rn[3 * i + j] = (Ri[i, 0] * mvec[3 + j] + Ri[i, 1] * mvec[6 + j]
                                 + Ri[i, 2] * mvec[9 + j])
        for k in range(9):
            mvec[3 + k] = Rn[k]
    return 0


@njit(cache=True)
def summarize(s, o, com, sensor, seat_R, seat_p, hall_local, mag, moment, res):
    """All derived outputs of the unit in one pass (see ``ContactModel.summary``).

    res: 0:6 contact wrench in A (about A's origin), 6:12 at the sensor point (A axes),
    12:15 A from seated (counterpart axes), 15 yaw, 16 tilt, 17:20 x_A, 20:29 R (row-major),
    29:32 velocity of A's origin, 32 Hall reading [T] along -z of A.
    """
    R = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            R[i, j] = s[3 + 3 * i + j]
            res[20 + 3 * i + j] = R[i, j]
    xa = np.empty(3)
    for i in range(3):
        xa[i] = s[i] - (R[i, 0] * com[0] + R[i, 1] * com[1] + R[i, 2] * com[2])
        res[17 + i] = xa[i]
        res[12 + i] = xa[i] - seat_p[i]
    for i in range(3):
        res[i] = R[0, i] * o[0] + R[1, i] * o[1] + R[2, i] * o[2]
        res[3 + i] = R[0, i] * o[3] + R[1, i] * o[4] + R[2, i] * o[5]
    # move to the sensor point: M_s = M_A + (A_origin - sensor) x F
    rx, ry, rz = -sensor[0], -sensor[1], -sensor[2]
    fx, fy, fz = res[0], res[1], res[2]
    res[6], res[7], res[8] = fx, fy, fz
    res[9] = res[3] + ry * fz - rz * fy
    res[10] = res[4] + rz * fx - rx * fz
    res[11] = res[5] + rx * fy - ry * fx
    # dR = R seat_R^T
    d00 = R[0, 0] * seat_R[0, 0] + R[0, 1] * seat_R[0, 1] + R[0, 2] * seat_R[0, 2]
    d01 = R[0, 0] * seat_R[1, 0] + R[0, 1] * seat_R[1, 1] + R[0, 2] * seat_R[1, 2]
    d10 = R[1, 0] * seat_R[0, 0] + R[1, 1] * seat_R[0, 1] + R[1, 2] * seat_R[0, 2]
    d11 = R[1, 0] * seat_R[1, 0] + R[1, 1] * seat_R[1, 1] + R[1, 2] * seat_R[1, 2]
    d22 = R[2, 0] * seat_R[2, 0] + R[2, 1] * seat_R[2, 1] + R[2, 2] * seat_R[2, 2]
    res[15] = math.atan2(d10 - d01, d00 + d11)
    res[16] = math.acos(max(-1.0, min(1.0, d22)))
    w0, w1, w2 = s[15], s[16], s[17]
    qx, qy, qz = xa[0] - s[0], xa[1] - s[1], xa[2] - s[2]
    res[29] = s[12] + w1 * qz - w2 * qy
    res[30] = s[13] + w2 * qx - w0 * qz
    res[31] = s[14] + w0 * qy - w1 * qx
    # Hall: dipole field at the sensor, read along -z of A
    px = xa[0] + R[0, 0] * hall_local[0] + R[0, 1] * hall_local[1] + R[0, 2] * hall_local[2] - mag[0]
    py = xa[1] + R[1, 0] * hall_local[0] + R[1, 1] * hall_local[1] + R[1, 2] * hall_local[2] - mag[1]
    pz = xa[2] + R[2, 0] * hall_local[0] + R[2, 1] * hall_local[1] + R[2, 2] * hall_local[2] - mag[2]
    d = math.sqrt(px * px + py * py + pz * pz)
    if d < 1e-6:
        d = 1e-6
    ux, uy, uz = px / d, py / d, pz / d
    mu_ = moment[0] * ux + moment[1] * uy + moment[2] * uz
    k = 1.0e-7 / (d * d * d)
    bx = k * (3.0 * ux * mu_ - moment[0])
    by = k * (3.0 * uy * mu_ - moment[1])
    bz = k * (3.0 * uz * mu_ - moment[2])
    res[32] = -(bx * R[0, 2] + by * R[1, 2] + bz * R[2, 2])


# --------------------------------------------------------------- Python side


def quat_to_rot(qw, qx, qy, qz) -> np.ndarray:
    """Rotation matrix of the (normalised) quaternion (w, x, y, z) (:func:`quat_rot`)."""
    R = np.empty((3, 3))
    if not quat_rot(float(qw), float(qx), float(qy), float(qz), R):
        raise ValueError("zero quaternion")
    return R


def rot_to_quat(R: np.ndarray) -> np.ndarray:
    """Quaternion (w, x, y, z), w >= 0, of the rotation matrix R (:func:`quat_of`)."""
    q = np.empty(4)
    quat_of(np.ascontiguousarray(R, dtype=float), q)
    return q


def rotvec_to_rot(w) -> np.ndarray:
    out = np.empty((3, 3))
    _rodrigues(float(w[0]), float(w[1]), float(w[2]), out)
    return out


def rot_to_rotvec(R: np.ndarray) -> np.ndarray:
    out = np.empty(3)
    _log_so3(np.ascontiguousarray(R, dtype=float), out)
    return out


@dataclass(frozen=True)
class ContactParams:
    """Contact law and detection parameters.

    K [N/m^n], n [-]: Hunt-Crossley stiffness and exponent (Hertz Al-Al, R = 2 mm edge
    radius, REFERENCES.md). c_hc [s/m]: dissipation, 1.5 (1 - e) / v_ref with restitution
    e = 0.8 at v_ref = 0.03 m/s. mu [-]: Coulomb coefficient (REFERENCES.md: 0.1-0.3 for
    anodised or lubricated Al; a scenario parameter). v_eps [m/s]: friction
    regularisation. substep [s]: internal step. edge_spacing [m]: largest distance between
    samples on the ridges and anti-torsional edges, rim_spacing [m] on the rims. d_cut [m]: depth beyond which a piece's faces count as interior.
    at_clearance [m]: set-back of each anti-torsional face (GuideRing.at_clearance), a
    running-fit play without which the vertical faces jam (assumption: 0.2 mm).
    edge_radius [m]: fillet radius of the convex edges of the solids (assumption: 0.5 mm);
    it gives edge contacts a normal between the two faces instead of either face's.
    sleep_v [m/s], sleep_w [rad/s], sleep_time [s]: rest detection (0 disables sleeping).
    touch_depth [m], impact_fraction [-], min_substep_fraction [-]: event control of the
    substep (:func:`_substep_limit`): a new contact starts no deeper than ``touch_depth``
    (0.25 um: 0.3 N of Hertz force), an existing one deepens by at most
    ``impact_fraction`` of its depth per substep, and no substep is shorter than
    ``min_substep_fraction`` of ``substep``; ``touch_depth = 0`` turns the control off
    (fixed substeps).
    """

    K: float = 2.3e9
    n: float = 1.5
    c_hc: float = 10.0
    mu: float = 0.2
    v_eps: float = 1.0e-4
    substep: float = 5.0e-4
    edge_spacing: float = 3.0e-3
    rim_spacing: float = 6.0e-3
    d_cut: float = 1.0e-3
    at_clearance: float = 0.2e-3
    edge_radius: float = 0.5e-3
    sleep_v: float = 2.0e-5
    sleep_w: float = 1.0e-3
    sleep_time: float = 0.02
    touch_depth: float = 0.25e-6
    impact_fraction: float = 0.5
    min_substep_fraction: float = 1.0 / 32.0


@dataclass(frozen=True)
class BodyParams:
    """The active interface as a rigid body, in its ring frame A.

    Defaults: Table II (1 kg, 95 mm diameter, 86 mm height); a uniform cylinder from the
    lobe tips (z = H) back to z = H - 86 mm, so the centre of mass is at z = H - 43 mm
    and the sensor (flange) frame at the back face z = H - 86 mm (assumption).
    """

    mass: float = ACTIVE.mass
    radius: float = 0.5 * ACTIVE.diameter
    length: float = ACTIVE.height
    front_z: float = TABLE_III.H

    @property
    def com(self) -> np.ndarray:
        return np.array([0.0, 0.0, self.front_z - 0.5 * self.length])

    @property
    def sensor(self) -> np.ndarray:
        return np.array([0.0, 0.0, self.front_z - self.length])

    @property
    def inertia(self) -> np.ndarray:
        m, r, L = self.mass, self.radius, self.length
        ixx = m * (3 * r * r + L * L) / 12.0
        return np.array([ixx, ixx, 0.5 * m * r * r])


@dataclass(frozen=True)
class MountParams:
    """6-DoF spring-damper between the mount (flange) pose and the sensor frame.

    Stiffness in the mount frame: lateral (x, y) [N/m], axial (z) [N/m], tilt (about
    x, y) [N m/rad], yaw (about z) [N m/rad]; damping [N s/m], [N m s/rad]. Defaults stand
    for an arm in position control with a compliant wrist/sensor stage (assumption, see
    the doc): laterally soft enough that the axial push can move it over the guide
    surfaces, damping ratio about 0.7 with the 1 kg body.
    """

    k_lat: float = 300.0
    k_ax: float = 4000.0
    k_tilt: float = 20.0
    k_yaw: float = 2.0
    c_lat: float = 24.0
    c_ax: float = 88.0
    c_tilt: float = 0.34
    c_yaw: float = 0.067


@dataclass
class ContactModel:
    """State and parameters of one active interface against one counterpart.

    ``counterpart`` is ``"passive"`` (guide ring) or ``"lightweight"`` (plate). World frame
    = counterpart frame. Poses are of the active *ring frame* A unless named ``sensor``.
    """

    design: GuideRingDesign = TABLE_III
    counterpart: str = "passive"
    contact: ContactParams = field(default_factory=ContactParams)
    body: BodyParams = field(default_factory=BodyParams)
    mount: MountParams = field(default_factory=MountParams)
    gravity: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        if self.counterpart not in ("passive", "lightweight"):
            raise ValueError(f"counterpart must be 'passive' or 'lightweight', got "
                             f"{self.counterpart!r}")
        cp = self.contact
        self.ring = GuideRing(self.design, at_clearance=cp.at_clearance)
        d = self.design
        self.ga = np.array([d.R_o, d.R_i, d.H, d.h, math.tan(d.beta), math.tan(d.alpha),
                            self.ring.z_centre, self.ring.z_out, math.cos(d.beta), 1.0e-3,
                            cp.d_cut, cp.at_clearance, cp.edge_radius])
        self.pts_a = np.ascontiguousarray(self.ring.contact_points(cp.edge_spacing,
                                                                   cp.rim_spacing))
        if self.counterpart == "passive":
            self.kind = 0
            self.gc = self.ga.copy()
            self.pts_c = self.pts_a.copy()
            self.seat_R, self.seat_p = self.ring.seated_transform()
            top_c = d.H
        else:
            self.kind = 1
            self.plate = LightweightPlate(d)
            self.gc = np.zeros(13)
            self.gc[12] = cp.edge_radius
            self.gc[0] = self.plate.island_radius
            self.gc[1] = self.plate.slot_outer_radius
            self.gc[2] = self.plate.slot_depth
            self.gc[9] = 1.0e-3
            self.gc[10] = cp.d_cut
            self.pts_c = np.ascontiguousarray(self.plate.contact_points(cp.rim_spacing))
            self.seat_R, self.seat_p = self.plate.seated_transform()
            top_c = 0.0
        b, mp = self.body, self.mount
        self.p = np.zeros(44)
        self.p[0] = b.mass
        self.p[1:4] = b.inertia
        self.p[4:7] = b.com
        self.p[7:10] = b.sensor
        self.p[10:15] = (cp.K, cp.n, cp.c_hc, cp.mu, cp.v_eps)
        self.p[15:23] = (mp.k_lat, mp.k_ax, mp.k_tilt, mp.k_yaw, mp.c_lat, mp.c_ax, mp.c_tilt,
                         mp.c_yaw)
        self.p[23:26] = self.gravity
        self.p[26] = top_c
        self.p[27] = d.H
        # bounding boxes of the point clouds (far-apart test), speed bound radius
        self.p[28:31], self.p[31:34] = self.pts_a.min(axis=0), self.pts_a.max(axis=0)
        self.p[34:37], self.p[37:40] = self.pts_c.min(axis=0), self.pts_c.max(axis=0)
        self.p[40] = float(np.max(np.linalg.norm(self.pts_a - b.com, axis=1)))
        self.p[41:44] = (cp.touch_depth, cp.impact_fraction, cp.min_substep_fraction)
        n_max = 4 * (self.pts_a.shape[0] + self.pts_c.shape[0])
        self._dep = np.zeros(n_max)
        self._nrm = np.zeros((n_max, 3))
        self._cpt = np.zeros((n_max, 3))
        self._cm = np.zeros((n_max, 3))
        self.s = np.zeros(18)
        self.mvec = np.zeros(24)
        self._m_last = np.full(24, np.nan)
        self._fl = np.zeros(2)               # time at rest [s], sleeping (1.0)
        self._sleep = np.array([cp.sleep_time, cp.sleep_v, cp.sleep_w])
        self.out = np.zeros(16)
        self.set_pose(*self.seated_pose())

    # ------------------------------------------------------------------ poses
    def seated_pose(self, dx=0.0, dy=0.0, dz=0.0, yaw=0.0) -> tuple[np.ndarray, np.ndarray]:
        """Ring-frame pose (R, x_A) of the active displaced from seated (world frame)."""
        if self.counterpart == "passive":
            return self.ring.mate_transform(dx, dy, dz, yaw)
        return self.plate.mate_transform(dx, dy, dz, yaw)

    def sensor_pose_of(self, R: np.ndarray, x_A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Sensor-frame pose for a ring-frame pose (same axes, point offset)."""
        return R, x_A + R @ self.body.sensor

    def ring_pose_of_sensor(self, R: np.ndarray, x_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return R, x_s - R @ self.body.sensor

    def set_pose(self, R: np.ndarray, x_A: np.ndarray, v=(0.0, 0.0, 0.0), w=(0.0, 0.0, 0.0)) -> None:
        """Place the active ring frame at (R, x_A) with COM velocity v and angular velocity w."""
        self.s[0:3] = x_A + R @ self.body.com
        self.s[3:12] = np.asarray(R, dtype=float).ravel()
        self.s[12:15] = v
        self.s[15:18] = w
        self._fl[0] = 0.0

    @property
    def sleeping(self) -> bool:
        """The last step was skipped: the body is at rest under a static mount."""
        return bool(self._fl[1])

    @sleeping.setter
    def sleeping(self, value: bool) -> None:
        self._fl[1] = 1.0 if value else 0.0

    @property
    def R(self) -> np.ndarray:
        return self.s[3:12].reshape(3, 3).copy()

    @property
    def x_A(self) -> np.ndarray:
        return self.s[0:3] - self.R @ self.body.com

    def relative_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """(dp, dR): ring-frame displacement from the seated pose (world axes), rotation
        ``dR = R R_seat^T`` (world)."""
        R = self.R
        return self.x_A - self.seat_p, R @ self.seat_R.T

    def relative_yaw_tilt(self) -> tuple[float, float]:
        """Yaw about the interface axis [rad] and tilt of the axis [rad] from seated."""
        _, dR = self.relative_pose()
        yaw = math.atan2(dR[1, 0] - dR[0, 1], dR[0, 0] + dR[1, 1])
        tilt = math.acos(max(-1.0, min(1.0, dR[2, 2])))
        return yaw, tilt

    # --------------------------------------------------------------- stepping
    def set_mount(self, R_m: np.ndarray, x_m: np.ndarray, v_m=(0.0, 0.0, 0.0),
                  w_m=(0.0, 0.0, 0.0), wrench=(0.0,) * 6) -> None:
        """Mount (flange) pose = target pose of the sensor frame, its twist, applied wrench."""
        self.mvec[0:3] = x_m
        self.mvec[3:12] = np.asarray(R_m, dtype=float).ravel()
        self.mvec[12:15] = v_m
        self.mvec[15:18] = w_m
        self.mvec[18:24] = wrench

    def advance(self, h: float) -> None:
        """Advance by ``h`` [s] in substeps no longer than ``contact.substep``
        (:func:`step_model`).

        Sleeping (as in rigid-body engines): once the body has been at rest
        (|v| < ``contact.sleep_v``, |w| < ``contact.sleep_w``) for ``contact.sleep_time``
        with a static, unchanged mount and applied wrench, the state is an equilibrium
        and the step is skipped; any change of the mount input wakes it.
        """
        code = step_model(self.s, self.mvec, self._m_last, self._fl, self.p, self.ga,
                          self.kind, self.gc, self.pts_a, self.pts_c, h, self.contact.substep,
                          self._sleep, self.out, self._dep, self._nrm, self._cpt, self._cm)
        if code < 0:
            raise FloatingPointError("contact model diverged (non-finite state)")

    # ----------------------------------------------------------------- output
    @property
    def contact_wrench_world(self) -> np.ndarray:
        """Contact wrench on the active [N, N m], world axes, about the ring-frame origin."""
        return self.out[0:6].copy()

    def contact_wrench_interface(self) -> np.ndarray:
        """Contact wrench in the active ring frame A (axes and origin)."""
        R = self.R
        w = self.out[0:6]
        return np.concatenate([R.T @ w[:3], R.T @ w[3:]])

    def contact_wrench_sensor(self) -> np.ndarray:
        """Contact wrench moved to the sensor frame (origin at the sensor point, A axes)."""
        wi = self.contact_wrench_interface()
        r = -self.body.sensor          # from the sensor point to the ring origin, A frame
        return np.concatenate([wi[:3], wi[3:] + np.cross(r, wi[:3])])

    @property
    def max_depth(self) -> float:
        return float(self.out[6])

    @property
    def n_contacts(self) -> int:
        return int(self.out[7])

    @property
    def mount_wrench(self) -> np.ndarray:
        """Wrench of the active interface on the mount (world axes, about the mount point)."""
        return self.out[8:14].copy()
