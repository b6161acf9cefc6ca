"""Solid queries of the contact model: a point against the guide-ring or plate solid.

Each solid is a union of convex pieces (:mod:`.contact` explains the semantics); a query
returns the (depth [m], outward unit normal) of every piece the point is inside, with the
pieces' convex edges rounded (``edge_radius``). The envelope functions are cheap,
conservative tests that a point cannot touch (the broad phase).

The ring and plate parameter vectors ``g`` (layouts below; the plate's by the ``PL_*``
index constants) are built by :class:`~oisi_verif.interface.contact.ContactModel`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .contact_layout import BB, BB_STRIDE, PIECE_MAX

__all__ = [
    "BB_SIZE",
    "PIECE_MAX",
    "ring_query",
    "plate_query",
    "plate_vector",
    "ring_vector",
    "RG_R_O",
    "RG_R_I",
    "RG_H",
    "RG_HH",
    "RG_TAN_BETA",
    "RG_TAN_ALPHA",
    "RG_Z_C",
    "RG_Z_OUT",
    "RG_COS_BETA",
    "RG_EXT",
    "RG_D_CUT",
    "RG_AT_SETBACK",
    "RG_EDGE_RADIUS",
    "RG_R_HOUSING",
    "RG_SIZE",
    "PL_R_ISLAND",
    "PL_R_RIM",
    "PL_TAN_BETA",
    "PL_COS_BETA",
    "PL_SIN_BETA",
    "PL_COS_SLOT",
    "PL_SIN_SLOT",
    "PL_RELIEF",
    "PL_RELIEF_SLOPE",
    "PL_COS_RELIEF",
    "PL_SIN_RELIEF",
    "PL_D_CUT",
    "PL_EDGE_RADIUS",
    "PL_SIZE",
]

_P8 = math.pi / 8.0
_P4 = math.pi / 4.0
_P2 = math.pi / 2.0
#: sin(pi/8) (the same double as math.sin(math.pi / 8)): a point of the folded octant is
#: in the lobe sector when its angle from the lobe axis is below pi/8, ay < r sin(pi/8)
_SIN_P8 = 0.3826834323650898

# Ring parameter vector g (ContactModel.ga / .gc for the passive ring; ring frame,
# GuideRingDesign's symbols), built by ring_vector:
RG_R_O = 0  #: R_o, outer radius of the ring [m]
RG_R_I = 1  #: R_i, inner radius [m]
RG_H = 2  #: H, lobe (crest) height [m]
RG_HH = 3  #: h, lobe height difference [m]
RG_TAN_BETA = 4  #: tan(beta), slope of the radial cone
RG_TAN_ALPHA = 5  #: tan(alpha), slope of the circumferential faces
RG_Z_C = 6  #: z_c, height of the central flat [m]
RG_Z_OUT = 7  #: z_out, height of the housing face [m]
RG_COS_BETA = 8  #: cos(beta)
RG_EXT = 9  #: overlap of neighbouring pieces beyond their boundaries [m]
RG_D_CUT = 10  #: depth beyond which a piece's faces count as interior [m]
RG_AT_SETBACK = 11  #: set-back of the anti-torsional faces [m]
RG_EDGE_RADIUS = 12  #: fillet radius of the convex edges [m]
RG_R_HOUSING = 13  #: outer radius of the housing face outside R_o [m] (R_o: no
#: housing, the active's body is 2 R_o wide, Table II)
RG_SIZE = 14  #: length of the ring parameter vector

# Plate parameter vector g (geometry.LightweightPlate; plate frame, bridges and land at
# z = 0): the annular V-slot between the island rim R_i and the outer rim R_2 = 2 R_o - R_i,
# both walls at beta, bottom at (R_o, -D); the island top at -e with a relief line from
# (R_i, -e) down to the inner wall (e = 0: no relief); bridges for r >= R_i where the angle
# from the nearest lobe axis is at least theta_s.
PL_R_ISLAND = 0  #: R_i, island rim = top of the inner wall [m]
PL_R_RIM = 1  #: R_2 = 2 R_o - R_i, outer rim = top of the outer wall [m]
PL_TAN_BETA = 2  #: tan(beta), slope of both walls
PL_COS_BETA = 3  #: cos(beta)
PL_SIN_BETA = 4  #: sin(beta)
PL_COS_SLOT = 5  #: cos(theta_s), theta_s = half-angle of a slot arc
PL_SIN_SLOT = 6  #: sin(theta_s)
PL_RELIEF = 7  #: e, depth of the island top below the bridges [m]
PL_RELIEF_SLOPE = 8  #: s, slope of the relief line (tan(beta) when e = 0)
PL_COS_RELIEF = 9  #: 1 / sqrt(1 + s^2)
PL_SIN_RELIEF = 10  #: s / sqrt(1 + s^2)
PL_D_CUT = 11  #: depth beyond which a piece's faces count as interior [m]
PL_EDGE_RADIUS = 12  #: fillet radius of the convex edges [m]
PL_SIZE = 13  #: length of the plate parameter vector


def plate_vector(plate, d_cut: float, edge_radius: float) -> np.ndarray:
    """The plate parameter vector ``g`` (``PL_*`` layout) of a
    :class:`~oisi_verif.interface.geometry.LightweightPlate`; ``d_cut`` [m] and
    ``edge_radius`` [m] as in :class:`~oisi_verif.interface.contact.ContactParams`."""
    g = np.zeros(PL_SIZE)
    beta, s = plate.design.beta, plate.relief_slope
    g[PL_R_ISLAND] = plate.island_radius
    g[PL_R_RIM] = plate.slot_outer_radius
    g[PL_TAN_BETA] = math.tan(beta)
    g[PL_COS_BETA] = math.cos(beta)
    g[PL_SIN_BETA] = math.sin(beta)
    g[PL_COS_SLOT] = math.cos(plate.theta_s)
    g[PL_SIN_SLOT] = math.sin(plate.theta_s)
    g[PL_RELIEF] = plate.island_relief
    g[PL_RELIEF_SLOPE] = s
    g[PL_COS_RELIEF] = 1.0 / math.sqrt(1.0 + s * s)
    g[PL_SIN_RELIEF] = s / math.sqrt(1.0 + s * s)
    g[PL_D_CUT] = d_cut
    g[PL_EDGE_RADIUS] = edge_radius
    return g


def ring_vector(
    design,
    z_centre: float,
    z_out: float,
    d_cut: float,
    at_clearance: float,
    edge_radius: float,
    ext: float,
    r_housing: float,
) -> np.ndarray:
    """The ring parameter vector ``g`` (``RG_*`` layout) of a
    :class:`~oisi_verif.interface.design.GuideRingDesign` with the ring's central-flat and
    housing heights ``z_centre``, ``z_out`` [m]; the detection parameters as in
    :class:`~oisi_verif.interface.contact.ContactParams`, ``ext`` [m] the pieces'
    overlap, ``r_housing`` [m] the housing face's outer radius."""
    g = np.zeros(RG_SIZE)
    g[RG_R_O] = design.R_o
    g[RG_R_I] = design.R_i
    g[RG_H] = design.H
    g[RG_HH] = design.h
    g[RG_TAN_BETA] = math.tan(design.beta)
    g[RG_TAN_ALPHA] = math.tan(design.alpha)
    g[RG_Z_C] = z_centre
    g[RG_Z_OUT] = z_out
    g[RG_COS_BETA] = math.cos(design.beta)
    g[RG_EXT] = ext
    g[RG_D_CUT] = d_cut
    g[RG_AT_SETBACK] = at_clearance
    g[RG_EDGE_RADIUS] = edge_radius
    g[RG_R_HOUSING] = r_housing
    return g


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
#: (layout :class:`~.contact_layout.BB`)
BB_SIZE = int(BB.SIZE)


@njit(cache=True)
def _bb_reset(bb):
    bb[BB.D1] = 1e30
    bb[BB.D2] = 1e30
    bb[BB.D3] = 1e30


@njit(cache=True)
def _bb_add(bb, d, nx, ny, nz):
    """Keep the three faces of a piece the point is least deep behind:
    bb = [d1, n1, d2, n2, d3, n3] (layout :class:`~.contact_layout.BB`), d1 <= d2 <= d3."""
    if d < bb[BB.D1]:
        bb[BB.D3], bb[BB.N3], bb[BB.N3 + 1], bb[BB.N3 + 2] = (
            bb[BB.D2],
            bb[BB.N2],
            bb[BB.N2 + 1],
            bb[BB.N2 + 2],
        )
        bb[BB.D2], bb[BB.N2], bb[BB.N2 + 1], bb[BB.N2 + 2] = (
            bb[BB.D1],
            bb[BB.N1],
            bb[BB.N1 + 1],
            bb[BB.N1 + 2],
        )
        bb[BB.D1], bb[BB.N1], bb[BB.N1 + 1], bb[BB.N1 + 2] = d, nx, ny, nz
    elif d < bb[BB.D2]:
        bb[BB.D3], bb[BB.N3], bb[BB.N3 + 1], bb[BB.N3 + 2] = (
            bb[BB.D2],
            bb[BB.N2],
            bb[BB.N2 + 1],
            bb[BB.N2 + 2],
        )
        bb[BB.D2], bb[BB.N2], bb[BB.N2 + 1], bb[BB.N2 + 2] = d, nx, ny, nz
    elif d < bb[BB.D3]:
        bb[BB.D3], bb[BB.N3], bb[BB.N3 + 1], bb[BB.N3 + 2] = d, nx, ny, nz


@njit(cache=True)
def _dot(bb, i, j):
    """n_i . n_j of the faces i, j (0, 1, 2) kept in bb."""
    ni, nj = BB_STRIDE * i + BB.N1, BB_STRIDE * j + BB.N1
    return bb[ni] * bb[nj] + bb[ni + 1] * bb[nj + 1] + bb[ni + 2] * bb[nj + 2]


@njit(cache=True)
def _det3(a00, a01, a02, a10, a11, a12, a20, a21, a22):
    return (
        a00 * (a11 * a22 - a12 * a21)
        - a01 * (a10 * a22 - a12 * a20)
        + a02 * (a10 * a21 - a11 * a20)
    )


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
    d1 = bb[BB.D1]
    if bb[BB.D2] > 1e29 or rho <= 0.0:
        return _push(cd, cn, nc, d1, bb[BB.N1], bb[BB.N1 + 1], bb[BB.N1 + 2])
    d2 = bb[BB.D2]
    e1 = rho - d1
    e2 = rho - d2
    c = bb[BB.N1] * bb[BB.N2] + bb[BB.N1 + 1] * bb[BB.N2 + 1] + bb[BB.N1 + 2] * bb[BB.N2 + 2]
    s2 = 1.0 - c * c
    three = bb[BB.D3] < 1e29
    e3 = (rho - bb[BB.D3]) if three else -1e30
    c13 = _dot(bb, 0, 2) if three else 0.0
    c23 = _dot(bb, 1, 2) if three else 0.0
    if (e1 <= 0.0 and e2 <= 0.0 and e3 <= 0.0) or s2 < 1e-9:
        return _push(cd, cn, nc, d1, bb[BB.N1], bb[BB.N1 + 1], bb[BB.N1 + 2])
    # single faces (face 1 first, as before); face 3 must hold at the projection
    if e2 <= e1 * c and e3 <= e1 * c13 + 1e-15:
        return _push(cd, cn, nc, d1, bb[BB.N1], bb[BB.N1 + 1], bb[BB.N1 + 2])
    if e1 <= e2 * c and e3 <= e2 * c23 + 1e-15:
        return _push(cd, cn, nc, d2, bb[BB.N2], bb[BB.N2 + 1], bb[BB.N2 + 2])
    if e3 > 0.0 and e1 <= e3 * c13 and e2 <= e3 * c23:
        return _push(cd, cn, nc, bb[BB.D3], bb[BB.N3], bb[BB.N3 + 1], bb[BB.N3 + 2])
    # edge of faces 1 and 2 (the former formula, kept to the last bit)
    l1 = (e1 - c * e2) / s2
    l2 = (e2 - c * e1) / s2
    if (l1 >= 0.0 and l2 >= 0.0 and e3 <= l1 * c13 + l2 * c23 + 1e-15) or not three:
        dist = math.sqrt(l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * c)
        if dist >= rho or dist <= 0.0:
            return nc  # in the rounded-off corner: free
        inv = 1.0 / dist
        return _push(
            cd,
            cn,
            nc,
            rho - dist,
            (l1 * bb[BB.N1] + l2 * bb[BB.N2]) * inv,
            (l1 * bb[BB.N1 + 1] + l2 * bb[BB.N2 + 1]) * inv,
            (l1 * bb[BB.N1 + 2] + l2 * bb[BB.N2 + 2]) * inv,
        )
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
    if m1 < 0.0:  # degenerate: the edge of faces 1 and 2
        m1, m2, m3 = max(l1, 0.0), max(l2, 0.0), 0.0
    wx = m1 * bb[BB.N1] + m2 * bb[BB.N2] + m3 * bb[BB.N3]
    wy = m1 * bb[BB.N1 + 1] + m2 * bb[BB.N2 + 1] + m3 * bb[BB.N3 + 1]
    wz = m1 * bb[BB.N1 + 2] + m2 * bb[BB.N2 + 2] + m3 * bb[BB.N3 + 2]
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
    Convex edges are rounded with radius ``g[RG_EDGE_RADIUS]``.
    """
    R_o, R_i, H, hh = g[RG_R_O], g[RG_R_I], g[RG_H], g[RG_HH]
    tb, ta, zc, zout, cb = g[RG_TAN_BETA], g[RG_TAN_ALPHA], g[RG_Z_C], g[RG_Z_OUT], g[RG_COS_BETA]
    ext, dcut, cat, rho = g[RG_EXT], g[RG_D_CUT], g[RG_AT_SETBACK], g[RG_EDGE_RADIUS]
    if z >= H:
        return k
    r = math.sqrt(x * x + y * y)
    nc = 0
    if r > R_o - ext and z < zout and r < g[RG_R_HOUSING]:  # housing outside R_o
        nc = _push(cd, cn, nc, zout - z, 0.0, 0.0, 1.0)
    if r < R_i + ext and z < zc:  # central flat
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
        dwall = r * math.sin(_P8 - a) - cat  # to the (set-back) AT face
        if a < _P8 and dwall > 0.0:  # lobe piece (intersection)
            cone = H - tb * (R_o - r)
            circ = 0.5 * (H + hh) + ta * r * (_P8 - a)
            if z < cone and z < circ:
                _bb_reset(bb)
                _bb_add(bb, (cone - z) * cb, -tb * cb * cr, -tb * cb * sr, cb)
                gr = ta * (_P8 - a)
                gt = -ta * s
                inv = 1.0 / math.sqrt(gr * gr + gt * gt + 1.0)
                _bb_add(
                    bb,
                    (circ - z) * inv,
                    (-gr * cr - gt * etx) * inv,
                    (-gr * sr - gt * ety) * inv,
                    inv,
                )
                if z > 0.5 * (H - hh):  # anti-torsional face on side s
                    thw = kq * _P2 + s * _P8
                    _bb_add(bb, dwall, -s * math.sin(thw), s * math.cos(thw), 0.0)
                _walls(bb, z, r, cr, sr, R_o, R_i, zc, zout)
                nc = _bb_contact(bb, rho, cd, cn, nc)
        if a > _P8 - sa - cat / r:  # groove floor (radial)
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
                _bb_add(
                    bb,
                    (flank - z) * inv,
                    (-gr * cr - gt * etx) * inv,
                    (-gr * sr - gt * ety) * inv,
                    inv,
                )
                _walls(bb, z, r, cr, sr, R_o, R_i, zc, zout)
                nc = _bb_contact(bb, rho, cd, cn, nc)
        if a > _P4 - sa:  # groove flank of the neighbour lobe
            a2 = _P2 - a
            flank = 0.5 * (H - hh) + ta * r * (_P8 - a2)
            if z < flank:
                gr = ta * (_P8 - a2)
                gt = ta * s
                inv = 1.0 / math.sqrt(gr * gr + gt * gt + 1.0)
                _bb_reset(bb)
                _bb_add(
                    bb,
                    (flank - z) * inv,
                    (-gr * cr - gt * etx) * inv,
                    (-gr * sr - gt * ety) * inv,
                    inv,
                )
                _walls(bb, z, r, cr, sr, R_o, R_i, zc, zout)
                nc = _bb_contact(bb, rho, cd, cn, nc)
    return _filter(cd, cn, nc, dcut, dep, nrm, k, kmax)


@njit(cache=True)
def _fold_octant(x, y):
    """(ax, ay, swapped): the point folded into the octant 0 <= angle <= pi/4 of its
    nearest lobe axis by the plate's mirror symmetries (|x|, |y|, then the diagonal)."""
    ax = abs(x)
    ay = abs(y)
    if ay > ax:
        return ay, ax, True
    return ax, ay, False


@njit(cache=True)
def _unfold(nx, ny, x, y, swapped):
    """A folded direction (nx, ny) back to the point's own octant (see :func:`_fold_octant`)."""
    if swapped:
        nx, ny = ny, nx
    if x < 0.0:
        nx = -nx
    if y < 0.0:
        ny = -ny
    return nx, ny


@njit(cache=True)
def _plate_levels(r, g):
    """(vi, vo): heights [m] of the island piece and of the outside piece at radius r
    (their maximum is the V surface in a slot arc)."""
    R_i, tb, e = g[PL_R_ISLAND], g[PL_TAN_BETA], g[PL_RELIEF]
    vi = min(-e, tb * (R_i - r))
    if e > 0.0:
        vi = min(vi, -e - g[PL_RELIEF_SLOPE] * (r - R_i))
    return vi, min(0.0, tb * (r - g[PL_R_RIM]))


@njit(cache=True)
def _in_bridge(x, y, r, g):
    """True where (x, y) is over a bridge: r >= R_i and at least theta_s from the nearest
    lobe axis (folded-octant test, no atan2: ay cos(theta_s) >= ax sin(theta_s))."""
    ax = abs(x)
    ay = abs(y)
    return (
        r >= g[PL_R_ISLAND] and min(ax, ay) * g[PL_COS_SLOT] - max(ax, ay) * g[PL_SIN_SLOT] >= 0.0
    )


@njit(cache=True)
def _island_piece(bb, x, y, z, r, g, cd, cn, nc):
    """The island with its inner wall (every angle): top ``z <= -e``, the inner wall (a
    cone at beta through (R_i, 0)) and, when e > 0, the relief line; convex in the
    point's meridian plane, where depths are exact for surfaces of revolution."""
    R_i, tb, e = g[PL_R_ISLAND], g[PL_TAN_BETA], g[PL_RELIEF]
    cb, sb = g[PL_COS_BETA], g[PL_SIN_BETA]
    cr, sr = (x / r, y / r) if r > 1e-12 else (1.0, 0.0)
    _bb_reset(bb)
    _bb_add(bb, -e - z, 0.0, 0.0, 1.0)
    _bb_add(bb, (tb * (R_i - r) - z) * cb, sb * cr, sb * sr, cb)
    if e > 0.0:
        c1, s1 = g[PL_COS_RELIEF], g[PL_SIN_RELIEF]
        _bb_add(bb, (-e - g[PL_RELIEF_SLOPE] * (r - R_i) - z) * c1, s1 * cr, s1 * sr, c1)
    return _bb_contact(bb, g[PL_EDGE_RADIUS], cd, cn, nc)


@njit(cache=True)
def _outer_piece(bb, x, y, z, r, g, cd, cn, nc):
    """The outside with its outer wall (every angle): ``z <= 0`` and below the outer wall
    (a cone at beta through (R_2, 0), rising outwards); meridian-plane depths."""
    tb, cb, sb = g[PL_TAN_BETA], g[PL_COS_BETA], g[PL_SIN_BETA]
    cr, sr = (x / r, y / r) if r > 1e-12 else (1.0, 0.0)
    _bb_reset(bb)
    _bb_add(bb, -z, 0.0, 0.0, 1.0)
    _bb_add(bb, (tb * (r - g[PL_R_RIM]) - z) * cb, -sb * cr, -sb * sr, cb)
    return _bb_contact(bb, g[PL_EDGE_RADIUS], cd, cn, nc)


@njit(cache=True)
def _bridge_piece(bb, x, y, z, r, g, cd, cn, nc):
    """The bridge over the point: ``z <= 0``, its two radial end faces at theta_s from
    the lobe axes on either side (outward normals towards the slot arcs) and, above the
    island top (z > -e), its inner face at R_i; computed in the folded octant."""
    ax, ay, sw = _fold_octant(x, y)
    cs, ss = g[PL_COS_SLOT], g[PL_SIN_SLOT]
    n1x, n1y = _unfold(ss, -cs, x, y, sw)
    n2x, n2y = _unfold(-cs, ss, x, y, sw)
    _bb_reset(bb)
    _bb_add(bb, -z, 0.0, 0.0, 1.0)
    _bb_add(bb, ay * cs - ax * ss, n1x, n1y, 0.0)
    _bb_add(bb, ax * cs - ay * ss, n2x, n2y, 0.0)
    if z > -g[PL_RELIEF]:
        _bb_add(bb, r - g[PL_R_ISLAND], -x / r, -y / r, 0.0)
    return _bb_contact(bb, g[PL_EDGE_RADIUS], cd, cn, nc)


@njit(cache=True)
def plate_query(x, y, z, g, dep, nrm, k, kmax, cd, cn, bb):
    """Contacts of the point (x, y, z) (plate frame) with the lightweight plate solid.

    The solid is the union of three kinds of pieces, edges rounded with
    ``g[PL_EDGE_RADIUS]`` (layout: the ``PL_*`` constants):

    - island (:func:`_island_piece`) and outside (:func:`_outer_piece`), every angle;
      where they overlap (below the V bottom) a point gets a contact from each wall;
    - bridge (:func:`_bridge_piece`), for a point over a bridge *and above the V surface
      level*. Below that level a point over a bridge is treated as one in a slot arc, so
      the end faces act only where they exist (between the V and the top) and the plate
      top is never counted twice.

    Appends (depth [m], outward unit normal, plate frame) from index ``k``; returns the
    new count.
    """
    if z >= 0.0:
        return k
    r = math.sqrt(x * x + y * y)
    vi, vo = _plate_levels(r, g)
    nc = 0
    if z > max(vi, vo) and _in_bridge(x, y, r, g):
        nc = _bridge_piece(bb, x, y, z, r, g, cd, cn, nc)
    else:
        if z < vi:
            nc = _island_piece(bb, x, y, z, r, g, cd, cn, nc)
        if z < vo:
            nc = _outer_piece(bb, x, y, z, r, g, cd, cn, nc)
    return _filter(cd, cn, nc, g[PL_D_CUT], dep, nrm, k, kmax)


@njit(cache=True)
def _plate_clear(x, y, z, g):
    """Plate envelope: above the top, or above the sharp V surface and not over a bridge.
    Exact for the sharp solid, so conservative for the rounded one (rounding removes
    material)."""
    r = math.sqrt(x * x + y * y)
    vi, vo = _plate_levels(r, g)
    return z >= 0.0 or (z > max(vi, vo) and not _in_bridge(x, y, r, g))


@njit(cache=True)
def _clear(kind, x, y, z, g):
    """True when the point is certainly outside the solid (cheap envelope, no atan2).

    Ring: fold the point into the octant [0, pi/4] of its nearest lobe (|x| >= |y|);
    there sin(a) = ay / r and a >= sin(a), so replacing a by ay / r over-estimates the
    circumferential heights: the envelope is conservative. Plate: :func:`_plate_clear`.
    """
    if kind == 0:
        if z >= g[RG_H]:
            return True
        r = math.sqrt(x * x + y * y)
        if r > g[RG_R_O]:
            return z >= g[RG_Z_OUT] or r >= g[RG_R_HOUSING]
        if r < g[RG_R_I]:
            return z >= g[RG_Z_C]
        ax = abs(x)
        ay = abs(y)
        if ay > ax:
            ay = ax
        ta = g[RG_TAN_ALPHA]
        if ay < r * _SIN_P8:  # lobe sector
            env = min(
                g[RG_H] - g[RG_TAN_BETA] * (g[RG_R_O] - r),
                0.5 * (g[RG_H] + g[RG_HH]) + ta * (r * _P8 - ay),
            )
        else:
            env = max(
                g[RG_TAN_BETA] * (g[RG_R_O] - r), 0.5 * (g[RG_H] - g[RG_HH]) + ta * (r * _P8 - ay)
            )
        return z >= env
    return _plate_clear(x, y, z, g)


@njit(cache=True)
def _envelope(kind, X, Y, Z, g, F, margin):
    """F[i] = 0 where the point (X, Y, Z)[i] is certainly outside the solid: the envelope
    of :func:`_clear`, evaluated for all points without branches (selects) so that the
    loop vectorises; F[i] = 1 where the exact query is needed. ``margin`` [m]: points
    less than this above the envelope count as inside too (the distance a point can travel
    in the coming substep, so that the event control sees every contact that may start
    in it)."""
    if kind == 0:
        R_o, R_i, H, hh = g[RG_R_O], g[RG_R_I], g[RG_H], g[RG_HH]
        tb, ta, zc, zout = g[RG_TAN_BETA], g[RG_TAN_ALPHA], g[RG_Z_C], g[RG_Z_OUT]
        R_h = g[RG_R_HOUSING]
        for i in range(X.shape[0]):
            x, y, z = X[i], Y[i], Z[i] - margin
            r = math.sqrt(x * x + y * y)
            ay = min(abs(y), abs(x))
            lobe = min(H - tb * (R_o - r), 0.5 * (H + hh) + ta * (r * _P8 - ay))
            groove = max(tb * (R_o - r), 0.5 * (H - hh) + ta * (r * _P8 - ay))
            env = lobe if ay < r * _SIN_P8 else groove
            env = zout if r > R_o else env
            env = -1e30 if r >= R_h else env
            env = zc if r < R_i else env
            F[i] = 1.0 if (z < env and z < H) else 0.0
    else:
        for i in range(X.shape[0]):
            x, y, z = X[i], Y[i], Z[i] - margin
            r = math.sqrt(x * x + y * y)
            vi, vo = _plate_levels(r, g)
            F[i] = 0.0 if (z >= 0.0 or (z > max(vi, vo) and not _in_bridge(x, y, r, g))) else 1.0


@njit(cache=True)
def _query(kind, x, y, z, g, dep, nrm, k, kmax, cd, cn, bn):
    if kind == 0:
        return ring_query(x, y, z, g, dep, nrm, k, kmax, cd, cn, bn)
    return plate_query(x, y, z, g, dep, nrm, k, kmax, cd, cn, bn)
