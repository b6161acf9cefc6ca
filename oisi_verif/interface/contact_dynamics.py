"""Dynamics of the contact model: detection, contact laws, mount, chassis, implicit step.

See :mod:`.contact` for the physics and :mod:`.contact_layout` for the array layouts
(``S`` body state, ``M`` mount, ``P`` parameters, ``Q`` chassis state, ``O`` results,
``LAW`` per-point contact law). All kernels are compiled with numba.

One substep of :func:`advance` (W0 = the rig frame, C = the counterpart frame, which
moves in W0 with the chassis when there is one):

1. **relative pose** of the active ring frame A in C (:func:`_relative`);
2. **broad phase and detection** (:func:`_broad_phase`, :func:`_detect`) in C: a
   bounding-box bound of the clearance, then every sample point of one side against the
   solid of the other; each contact carries its point's contact law;
3. **contact forces and their derivatives** (:func:`_contact_terms`): Hunt-Crossley
   normal force F_n = K d^n (1 + c_hc d'), regularised Coulomb friction, on the relative
   motion of the two bodies; 9 generalised coordinates (the active's twist, the chassis'
   planar twist); the **mount** (:func:`_mount_terms`): the 6-DoF spring-damper to the
   moving mount pose;
4. **substep control** (:func:`_contact_limit`, :func:`_touch_limit`), from the twist
   and the current acceleration: first touches start no deeper than the depth at which
   the touch force is reached, contacts deepen by at most a fraction of their depth per
   substep, impacts are resolved in time (omega h <= ``P.RESOLVE`` for every contact whose
   normal speed exceeds ``P.V_IMPACT``), and no substep exceeds ``P.GROWTH`` times the
   last one the control asked for;
5. **chassis floor friction** (:mod:`.chassis`): stick (chassis fixed, 6 unknowns; the
   holding wrench checked against the static limit surface) or slip (9 unknowns, the
   kinetic friction wrench opposing the sliding twist);
6. **linearly implicit step** (:func:`_implicit_step`): (M - h D - h^2 (theta K + K_m))
   dnu = h (F + h (theta K nu + K_m nu + f_k)) with the mount K_m fully implicit, then
   x += h nu (:func:`_integrate`; exponential map for rotations); the substep's results
   (:func:`_substep_results`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..linalg import cholesky, cholesky_solve
from ..rotations import rot_rotvec as _log_so3
from ..rotations import rotvec_rot as _rodrigues
from .chassis import breakaway_wrench, friction_wrench, inside, limit_axes
from .contact_layout import (
    FL,
    LAW,
    MAT3,
    MATS,
    N_ACTIVE,
    N_W,
    NDOF,
    PIECE_MAX,
    QS,
    RES,
    SPATIAL,
    STAT,
    VEC3,
    WB,
    WR,
    WS,
    G,
    M,
    O,
    P,
    Q,
    S,
)
from .contact_queries import _clear, _envelope, _query, ring_query

__all__ = ["advance", "step_model", "summarize", "arrays_equal"]

#: scratch of :func:`advance` besides the 4 (na + nc) point arrays: K, D, A, Km (NDOF x
#: NDOF), F, fk, rhs, dnu, nu, Jn (NDOF, layout :class:`G`), Jv (3 x NDOF), the 3 x 3
#: blocks (:class:`MATS`), the query scratch (:class:`QS`) and the vectors (:class:`WS`)
N_POINT_ARRAYS = 4  # per side: X, Y, Z, flag
N_SQ = 4  # the NDOF x NDOF matrices
N_VEC = 6  # the NDOF vectors
WS_FIXED = N_SQ * NDOF * NDOF + N_VEC * NDOF + VEC3 * NDOF + MATS.SIZE + QS.SIZE + WS.SIZE
#: free flight: the rest of an interval is taken as one step only when it is at most this
#: long [s] (assumed: 40 nominal substeps; the speed bound ``vb`` of the broad phase holds
#: the twist and the last acceleration, which a changing mount force outdates over longer
#: intervals, so a longer free flight is still taken in substeps)
FREE_FLIGHT_MAX = 0.02


# ------------------------------------------------------------------ small pieces


@njit(cache=True)
def _mount_block(Mt, Mr, Sx, T, W):
    """T += -J_s^T Mt J_s - [0; I]^T Mr [0; I] with J_s = [I, -Sx], Sx = [r_s]x:
    the blocks [[-Mt, Mt Sx], [-Sx Mt, Sx Mt Sx - Mr]] (top-left 6 x 6 of T)."""
    for i in range(3):
        for j in range(3):
            acc_ks = 0.0
            acc_sk = 0.0
            for l in range(3):
                acc_ks += Mt[i, l] * Sx[l, j]
                acc_sk += Sx[i, l] * Mt[l, j]
            T[i, j] -= Mt[i, j]
            T[i, 3 + j] += acc_ks
            T[3 + i, j] -= acc_sk
            W[i, j] = acc_ks  # Mt Sx, for Sx Mt Sx below
    for i in range(3):
        for j in range(3):
            acc = 0.0
            for l in range(3):
                acc += Sx[i, l] * W[l, j]
            T[3 + i, 3 + j] += acc - Mr[i, j]


@njit(cache=True)
def _chassis_frame(s_q, p, Rc, tc):
    """Rotation C -> W0 (about z by the chassis yaw) into ``Rc`` and the origin of C (the
    ring axis on the chassis) in W0 into ``tc``; identity and zero without a chassis."""
    if p[P.CHASSIS] == 0.0:
        for i in range(3):
            for j in range(3):
                Rc[i, j] = 1.0 if i == j else 0.0
            tc[i] = 0.0
        return
    c, sn = math.cos(s_q[Q.PSI]), math.sin(s_q[Q.PSI])
    Rc[0, 0], Rc[0, 1], Rc[0, 2] = c, -sn, 0.0
    Rc[1, 0], Rc[1, 1], Rc[1, 2] = sn, c, 0.0
    Rc[2, 0], Rc[2, 1], Rc[2, 2] = 0.0, 0.0, 1.0
    rx, ry = p[P.CH_RING], p[P.CH_RING + 1]
    tc[0] = s_q[Q.X] + c * rx - sn * ry
    tc[1] = s_q[Q.Y] + sn * rx + c * ry
    tc[2] = 0.0


@njit(cache=True)
def _relative(s, s_q, p, R, Rc, tc, Rrel, crel, vrel, wrel):
    """The active body relative to the counterpart frame C, in C axes: rotation A -> C
    (``Rrel``), COM position ``crel``, and the relative twist at the COM (``vrel``,
    ``wrel``: the active's velocity minus that of the chassis material point at the same
    place, v_rel = v - v_G - w_c x (c - G), w_rel = w - w_c)."""
    for i in range(3):
        for j in range(3):
            Rrel[i, j] = Rc[0, i] * R[0, j] + Rc[1, i] * R[1, j] + Rc[2, i] * R[2, j]
    d0, d1, d2 = s[S.COM] - tc[0], s[S.COM + 1] - tc[1], s[S.COM + 2] - tc[2]
    u0, u1, u2 = s[S.V], s[S.V + 1], s[S.V + 2]
    o0, o1, o2 = s[S.W], s[S.W + 1], s[S.W + 2]
    if p[P.CHASSIS] != 0.0:
        wz = s_q[Q.WZ]
        gx, gy = s[S.COM] - s_q[Q.X], s[S.COM + 1] - s_q[Q.Y]
        u0 -= s_q[Q.VX] - wz * gy
        u1 -= s_q[Q.VY] + wz * gx
        o2 -= wz
    for i in range(3):
        crel[i] = Rc[0, i] * d0 + Rc[1, i] * d1 + Rc[2, i] * d2
        vrel[i] = Rc[0, i] * u0 + Rc[1, i] * u1 + Rc[2, i] * u2
        wrel[i] = Rc[0, i] * o0 + Rc[1, i] * o1 + Rc[2, i] * o2


# ------------------------------------------------------------------ detection


@njit(cache=True)
def _detect(
    kind,
    R,
    xa0,
    xa1,
    xa2,
    pts_a,
    law_a,
    pts_c,
    law_c,
    ga,
    gc,
    ztop_c,
    ztop_a,
    XA,
    YA,
    ZA,
    FA,
    XC,
    YC,
    ZC,
    FC,
    dep,
    nrm,
    cpt,
    cm,
    claw,
    cd,
    cn,
    bn,
    clr,
    reach,
):
    """Contacts at the pose (R, x_A) of A in C: a broad phase over all points (coordinates
    in the other side's frame, the envelope test of :func:`_clear`, branch-free so that it
    vectorises), then the exact query of the points the envelope does not clear. Fills
    dep/nrm (depth, normal), cm (normal on the active, C axes), cpt (contact point, C),
    claw (the contact law of the point, :class:`LAW`); returns the count. ``clr[0]``: the
    smallest height of a point above the other side's top (> 0: nothing can touch yet).
    ``FA``/``FC``: 0 cleared, 1 candidate (within ``reach`` [m] of the envelope -- the
    distance a point can travel in the coming substep -- but not touching), -1 touching.
    """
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
    clear_min = 1e30
    for i in range(na):
        clear_min = min(clear_min, ZA[i] - ztop_c)
    for i in range(nc_):
        clear_min = min(clear_min, ZC[i] - ztop_a)
    clr[0] = clear_min
    _envelope(kind, XA, YA, ZA, gc, FA, reach)
    _envelope(0, XC, YC, ZC, ga, FC, reach)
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
            for a in range(LAW.SIZE):
                claw[j, a] = law_a[i, a]
        if k > k0:
            FA[i] = -1.0
    for i in range(nc_):
        if FC[i] == 0.0:
            continue
        k0 = k
        k = ring_query(XC[i], YC[i], ZC[i], ga, dep, nrm, k, kmax, cd, cn, bn)
        for j in range(k0, k):
            # the force on the active is minus the active's outward normal (C axes)
            n0, n1, n2 = nrm[j, 0], nrm[j, 1], nrm[j, 2]
            cm[j, 0] = -(R[0, 0] * n0 + R[0, 1] * n1 + R[0, 2] * n2)
            cm[j, 1] = -(R[1, 0] * n0 + R[1, 1] * n1 + R[1, 2] * n2)
            cm[j, 2] = -(R[2, 0] * n0 + R[2, 1] * n1 + R[2, 2] * n2)
            cpt[j, 0], cpt[j, 1], cpt[j, 2] = pts_c[i, 0], pts_c[i, 1], pts_c[i, 2]
            for a in range(LAW.SIZE):
                claw[j, a] = law_c[i, a]
        if k > k0:
            FC[i] = -1.0
    return k


@njit(cache=True)
def _contact_limit(k, dep, cm, cpt, claw, c, v, w, ve, we, R, p, h):
    """Substep limit from the current contacts (rules (b) and (c) of the event control,
    :func:`_touch_limit` for (a)); all in W0: ``c`` the COM, ``v``/``w`` the active's twist
    relative to the counterpart, ``ve``/``we`` its mean over the substep expected from the
    current acceleration, ``R`` A -> W0.

    (b) Compression: for every contact the depth grows over the substep by at most a
    fraction ``eta`` of max(depth, d_touch): h d'_e <= eta max(d, d_touch), d'_e the
    expected mean approach speed.
    (c) Impact resolution: for every contact whose normal speed |d'| exceeds
    ``P.V_IMPACT``, omega h <= ``P.RESOLVE`` with omega = sqrt(k_n / m_n), k_n the
    contact's normal stiffness dF_n/dd and m_n the active's effective mass along the
    normal at the point, 1 / m_n = 1/m + (r x n)^T I^-1 (r x n). The implicit step keeps
    a fraction (1 + theta (omega h)^2)^(-1/2) of an oscillation's amplitude per step, so
    over an impact's half period about exp(-pi theta omega h / 2) of its rebound speed
    (theta = 1/2, omega h = 0.05: 3.9 % low); resolving the contact's own period makes the
    restitution of an impact the Hunt-Crossley law's, not the integrator's."""
    eta, resolve, v_imp, chc = p[P.IMPACT_FRACTION], p[P.RESOLVE], p[P.V_IMPACT], p[P.C_HC]
    touch = p[P.TOUCH_FORCE] > 0.0
    hl = h
    inv_m = 1.0 / p[P.MASS]
    i0, i1, i2 = 1.0 / p[P.INERTIA], 1.0 / p[P.INERTIA + 1], 1.0 / p[P.INERTIA + 2]
    for j in range(k):
        if dep[j] <= 0.0:
            continue
        rx, ry, rz = cpt[j, 0] - c[0], cpt[j, 1] - c[1], cpt[j, 2] - c[2]
        mx, my, mz = cm[j, 0], cm[j, 1], cm[j, 2]
        ddot = -(
            mx * (v[0] + w[1] * rz - w[2] * ry)
            + my * (v[1] + w[2] * rx - w[0] * rz)
            + mz * (v[2] + w[0] * ry - w[1] * rx)
        )
        de = -(
            mx * (ve[0] + we[1] * rz - we[2] * ry)
            + my * (ve[1] + we[2] * rx - we[0] * rz)
            + mz * (ve[2] + we[0] * ry - we[1] * rx)
        )
        if touch and de > 0.0:
            hl = min(hl, eta * max(dep[j], claw[j, LAW.D_TOUCH]) / de)
        if resolve > 0.0 and abs(ddot) > v_imp:
            kj, nj = claw[j, LAW.K], claw[j, LAW.N]
            kn = nj * kj * dep[j] ** (nj - 1.0) * max(1.0 + chc * ddot, 0.0)
            # r x n in A axes for the principal inertia
            ux, uy, uz = ry * mz - rz * my, rz * mx - rx * mz, rx * my - ry * mx
            ax = R[0, 0] * ux + R[1, 0] * uy + R[2, 0] * uz
            ay = R[0, 1] * ux + R[1, 1] * uy + R[2, 1] * uz
            az = R[0, 2] * ux + R[1, 2] * uy + R[2, 2] * uz
            inv_mn = inv_m + i0 * ax * ax + i1 * ay * ay + i2 * az * az
            omega = math.sqrt(kn * inv_mn)
            if omega > 0.0:
                hl = min(hl, resolve / omega)
    return hl


@njit(cache=True)
def _touch_limit(
    kind,
    R,
    c,
    ve,
    we,
    pts_c,
    law_a,
    law_c,
    ga,
    gc,
    XA,
    YA,
    ZA,
    FA,
    XC,
    YC,
    ZC,
    FC,
    h,
    p,
    sd,
    sn,
    cd,
    cn,
    bn,
):
    """Substep limit of first touches (rule (a) of the event control), in C: ``R`` A -> C,
    ``c`` the COM, ``ve``/``we`` the mean relative twist expected over the substep (the
    twist plus half the substep times the current acceleration: a body at rest that a
    force pushes into a surface is seen coming).

    Every point inside the envelope that does not touch now (F = 1) is queried where it
    will be after h. A predicted contact deeper than the point's touch depth
    (:class:`LAW`: where its force reaches ``P.TOUCH_FORCE``) would start with a spurious
    force spike: the substep is cut to the predicted time of that depth,
    h - (d_1 - d_touch) / v_n, v_n the approach speed along the contact normal."""
    hl = h
    if p[P.TOUCH_FORCE] <= 0.0:
        return hl
    kmax = sd.shape[0]
    for i in range(XA.shape[0]):
        if FA[i] != 1.0:
            continue
        d_touch = law_a[i, LAW.D_TOUCH]
        rx, ry, rz = XA[i] - c[0], YA[i] - c[1], ZA[i] - c[2]
        vpx = ve[0] + we[1] * rz - we[2] * ry
        vpy = ve[1] + we[2] * rx - we[0] * rz
        vpz = ve[2] + we[0] * ry - we[1] * rx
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
        d_touch = law_c[i, LAW.D_TOUCH]
        # a counterpart point relative to the active: minus the relative velocity of the
        # body point at its place, in A axes
        rx, ry, rz = pts_c[i, 0] - c[0], pts_c[i, 1] - c[1], pts_c[i, 2] - c[2]
        ux = -(ve[0] + we[1] * rz - we[2] * ry)
        uy = -(ve[1] + we[2] * rx - we[0] * rz)
        uz = -(ve[2] + we[0] * ry - we[1] * rx)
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
    return hl


@njit(cache=True)
def _expected_twist(p, F, Iw, Rc, hc, vrel, wrel, vw, ww, ve, we, vec, wec):
    """The relative twist in W0 (``vw``, ``ww``) and its mean over a substep ``hc`` expected
    from the current acceleration M^-1 F (explicit, the chassis' acceleration neglected)
    in W0 (``ve``, ``we``) and in C (``vec``, ``wec``)."""
    m = p[P.MASS]
    # I_w^-1 F_rot by Cramer's rule (3 x 3, symmetric positive definite)
    a00, a01, a02 = Iw[0, 0], Iw[0, 1], Iw[0, 2]
    a11, a12, a22 = Iw[1, 1], Iw[1, 2], Iw[2, 2]
    c00 = a11 * a22 - a12 * a12
    c01 = a02 * a12 - a01 * a22
    c02 = a01 * a12 - a02 * a11
    c11 = a00 * a22 - a02 * a02
    c12 = a01 * a02 - a00 * a12
    c22 = a00 * a11 - a01 * a01
    det = a00 * c00 + a01 * c01 + a02 * c02
    t0, t1, t2 = F[G.AX], F[G.AY], F[G.AZ]
    al0 = (c00 * t0 + c01 * t1 + c02 * t2) / det
    al1 = (c01 * t0 + c11 * t1 + c12 * t2) / det
    al2 = (c02 * t0 + c12 * t1 + c22 * t2) / det
    for i in range(3):
        vw[i] = Rc[i, 0] * vrel[0] + Rc[i, 1] * vrel[1] + Rc[i, 2] * vrel[2]
        ww[i] = Rc[i, 0] * wrel[0] + Rc[i, 1] * wrel[1] + Rc[i, 2] * wrel[2]
        ve[i] = vw[i] + 0.5 * hc * F[i] / m
    we[0] = ww[0] + 0.5 * hc * al0
    we[1] = ww[1] + 0.5 * hc * al1
    we[2] = ww[2] + 0.5 * hc * al2
    for i in range(3):
        vec[i] = Rc[0, i] * ve[0] + Rc[1, i] * ve[1] + Rc[2, i] * ve[2]
        wec[i] = Rc[0, i] * we[0] + Rc[1, i] * we[1] + Rc[2, i] * we[2]


# ------------------------------------------------------------------ forces


@njit(cache=True)
def _contact_terms(k, dep, cm, cpt, claw, s, s_q, p, xa, nd, F, K, D, fc, Jv, Jn, stats):
    """Contact forces and their derivatives (W0; contacts already in W0).

    For each contact: relative velocity v_rel = v_A(x) - v_C(x) at the contact point x,
    depth rate d' = -n . v_rel, F_n = K_j d^n_j (1 + c_hc d') (>= 0), friction
    f_t = -mu F_n v_t / sqrt(|v_t|^2 + v_eps^2), force f = F_n n + f_t on the active and -f
    on the chassis at x. Adds the generalised forces to ``F`` (9: the active's wrench at its
    COM, the chassis' planar wrench at its COM), the stiffness -k_n J_n^T J_n and the
    dampings -(b_n - c_f) J_n^T J_n - c_f J_v^T J_v to ``K``/``D`` (upper triangles of the
    leading ``nd`` x ``nd`` block; ``nd`` = 6 without a chassis), the contact wrench on the
    active about its ring origin ``xa`` to ``fc`` (:class:`WR`). ``stats``: :class:`STAT`
    (max depth, count, max F_n, downward force on the chassis [N], power dissipated by the
    normal damping and the friction [W], elastic energy of the contacts [J]). ``Jv``,
    ``Jn``: scratch (columns :class:`G`)."""
    chc, mu, veps = p[P.C_HC], p[P.MU], p[P.V_EPS]
    chassis = p[P.CHASSIS] != 0.0
    c0, c1, c2 = s[S.COM], s[S.COM + 1], s[S.COM + 2]
    v0, v1, v2 = s[S.V], s[S.V + 1], s[S.V + 2]
    w0, w1, w2 = s[S.W], s[S.W + 1], s[S.W + 2]
    gx = gy = vgx = vgy = wz = 0.0
    if chassis:
        gx, gy = s_q[Q.X], s_q[Q.Y]
        vgx, vgy, wz = s_q[Q.VX], s_q[Q.VY], s_q[Q.WZ]
    for j in range(nd):
        Jv[0, j] = 0.0
        Jv[1, j] = 0.0
        Jv[2, j] = 0.0
    Jv[0, G.LX] = Jv[1, G.LY] = Jv[2, G.LZ] = 1.0
    if chassis:
        Jv[0, G.CX] = -1.0
        Jv[1, G.CY] = -1.0
    maxd = maxf = down = pdiss = eel = 0.0
    nact = 0
    for j in range(k):
        d = dep[j]
        if d <= 1e-9:
            continue  # below 1 nm a point's force is negligible
        mx, my, mz = cm[j, 0], cm[j, 1], cm[j, 2]
        rx, ry, rz = cpt[j, 0] - c0, cpt[j, 1] - c1, cpt[j, 2] - c2
        vpx = v0 + w1 * rz - w2 * ry
        vpy = v1 + w2 * rx - w0 * rz
        vpz = v2 + w0 * ry - w1 * rx
        qx = qy = 0.0
        if chassis:
            qx, qy = cpt[j, 0] - gx, cpt[j, 1] - gy
            vpx -= vgx - wz * qy
            vpy -= vgy + wz * qx
        vn = mx * vpx + my * vpy + mz * vpz
        ddot = -vn
        kj, nj = claw[j, LAW.K], claw[j, LAW.N]
        dn = d**nj
        Fn = kj * dn * (1.0 + chc * ddot)
        if Fn <= 0.0:
            continue
        nact += 1
        maxd = max(maxd, d)
        maxf = max(maxf, Fn)
        vtx, vty, vtz = vpx - vn * mx, vpy - vn * my, vpz - vn * mz
        vt2 = vtx * vtx + vty * vty + vtz * vtz
        cf = mu * Fn / math.sqrt(vt2 + veps * veps)
        pdiss += kj * dn * chc * ddot * ddot + cf * vt2
        eel += kj * dn * d / (nj + 1.0)
        fx = Fn * mx - cf * vtx
        fy = Fn * my - cf * vty
        fz = Fn * mz - cf * vtz
        F[G.LX] += fx
        F[G.LY] += fy
        F[G.LZ] += fz
        F[G.AX] += ry * fz - rz * fy
        F[G.AY] += rz * fx - rx * fz
        F[G.AZ] += rx * fy - ry * fx
        ax_, ay_, az_ = cpt[j, 0] - xa[0], cpt[j, 1] - xa[1], cpt[j, 2] - xa[2]
        fc[WR.FX] += fx
        fc[WR.FY] += fy
        fc[WR.FZ] += fz
        fc[WR.TX] += ay_ * fz - az_ * fy
        fc[WR.TY] += az_ * fx - ax_ * fz
        fc[WR.TZ] += ax_ * fy - ay_ * fx
        Jn[G.LX], Jn[G.LY], Jn[G.LZ] = mx, my, mz
        Jn[G.AX], Jn[G.AY], Jn[G.AZ] = ry * mz - rz * my, rz * mx - rx * mz, rx * my - ry * mx
        if chassis:
            F[G.CX] -= fx
            F[G.CY] -= fy
            F[G.CZ] -= qx * fy - qy * fx
            down += fz
            Jn[G.CX], Jn[G.CY], Jn[G.CZ] = -mx, -my, -(qx * my - qy * mx)
            Jv[0, G.CZ] = qy
            Jv[1, G.CZ] = -qx
        kn = nj * kj * d ** (nj - 1.0) * (1.0 + chc * ddot)
        bc = kj * dn * chc - cf
        # the active's part of J_v: [I, -[r]x]
        Jv[0, G.AY], Jv[0, G.AZ] = rz, -ry
        Jv[1, G.AX], Jv[1, G.AZ] = -rz, rx
        Jv[2, G.AX], Jv[2, G.AY] = ry, -rx
        for a_ in range(nd):
            ja = Jn[a_]
            for b_ in range(a_, nd):
                jj = ja * Jn[b_]
                K[a_, b_] -= kn * jj
                D[a_, b_] -= bc * jj + cf * (
                    Jv[0, a_] * Jv[0, b_] + Jv[1, a_] * Jv[1, b_] + Jv[2, a_] * Jv[2, b_]
                )
    stats[STAT.MAX_DEPTH] = maxd
    stats[STAT.COUNT] = nact
    stats[STAT.MAX_FN] = maxf
    stats[STAT.DOWN] = down
    stats[STAT.POWER] = pdiss
    stats[STAT.ELASTIC] = eel


@njit(cache=True)
def _mount_terms(s, m, p, R, tau, F, Km, D, fk, mw, W, ev):
    """The mount spring-damper (mount pose moved along its twist by ``tau`` [s] into the
    step) and the applied wrench, on the active at its sensor point: adds the wrench to
    ``F[0:6]``, -J_s^T K_m J_s and -J_s^T D_m J_s to the 6 x 6 blocks of ``Km``/``D``
    (J_s = [I, -[r_s]x], K_m = R_m diag(k) R_m^T), the mount's motion within the substep
    h J_s^T K_t v_m and h K_r w_m to ``fk`` (taken implicitly), and the spring-damper
    wrench on the active (force and torque about the sensor point, W0) to ``mw``.
    ``W``, ``ev``: scratch (the 3 x 3 blocks :class:`WB`, 3)."""
    Rinc, Rm, Kt, Dt = W[WB.RINC], W[WB.RM], W[WB.KT], W[WB.DT]
    Kr, Dr, Sx = W[WB.KR], W[WB.DR], W[WB.SX]
    _rodrigues(m[M.W] * tau, m[M.W + 1] * tau, m[M.W + 2] * tau, Rinc)
    for i in range(3):
        for j in range(3):
            Rm[i, j] = (
                Rinc[i, 0] * m[M.R + j]
                + Rinc[i, 1] * m[M.R + 3 + j]
                + Rinc[i, 2] * m[M.R + 3 * 2 + j]
            )
    xm0 = m[M.X] + m[M.V] * tau
    xm1 = m[M.X + 1] + m[M.V + 1] * tau
    xm2 = m[M.X + 2] + m[M.V + 2] * tau
    sl0 = p[P.SENSOR] - p[P.COM]
    sl1 = p[P.SENSOR + 1] - p[P.COM + 1]
    sl2 = p[P.SENSOR + 2] - p[P.COM + 2]
    rs0 = R[0, 0] * sl0 + R[0, 1] * sl1 + R[0, 2] * sl2
    rs1 = R[1, 0] * sl0 + R[1, 1] * sl1 + R[1, 2] * sl2
    rs2 = R[2, 0] * sl0 + R[2, 1] * sl1 + R[2, 2] * sl2
    v0, v1, v2 = s[S.V], s[S.V + 1], s[S.V + 2]
    w0, w1, w2 = s[S.W], s[S.W + 1], s[S.W + 2]
    vs0 = v0 + w1 * rs2 - w2 * rs1
    vs1 = v1 + w2 * rs0 - w0 * rs2
    vs2 = v2 + w0 * rs1 - w1 * rs0
    e0 = xm0 - (s[S.COM] + rs0)
    e1 = xm1 - (s[S.COM + 1] + rs1)
    e2 = xm2 - (s[S.COM + 2] + rs2)
    de0, de1, de2 = m[M.V] - vs0, m[M.V + 1] - vs1, m[M.V + 2] - vs2
    kl, ka, kt, ky = p[P.K_LAT], p[P.K_AX], p[P.K_TILT], p[P.K_YAW]
    cl, ca, ct, cy = p[P.C_LAT], p[P.C_AX], p[P.C_TILT], p[P.C_YAW]
    for i in range(3):
        for j in range(3):
            lat = Rm[i, 0] * Rm[j, 0] + Rm[i, 1] * Rm[j, 1]
            ax = Rm[i, 2] * Rm[j, 2]
            Kt[i, j] = lat * kl + ax * ka
            Dt[i, j] = lat * cl + ax * ca
            Kr[i, j] = lat * kt + ax * ky
            Dr[i, j] = lat * ct + ax * cy
    fm0 = (
        Kt[0, 0] * e0
        + Kt[0, 1] * e1
        + Kt[0, 2] * e2
        + Dt[0, 0] * de0
        + Dt[0, 1] * de1
        + Dt[0, 2] * de2
    )
    fm1 = (
        Kt[1, 0] * e0
        + Kt[1, 1] * e1
        + Kt[1, 2] * e2
        + Dt[1, 0] * de0
        + Dt[1, 1] * de1
        + Dt[1, 2] * de2
    )
    fm2 = (
        Kt[2, 0] * e0
        + Kt[2, 1] * e1
        + Kt[2, 2] * e2
        + Dt[2, 0] * de0
        + Dt[2, 1] * de1
        + Dt[2, 2] * de2
    )
    # orientation error: Rm = exp([e]) R  ->  e = log(Rm R^T)
    tmp = Sx
    for i in range(3):
        for j in range(3):
            tmp[i, j] = Rm[i, 0] * R[j, 0] + Rm[i, 1] * R[j, 1] + Rm[i, 2] * R[j, 2]
    _log_so3(tmp, ev)
    dw0, dw1, dw2 = m[M.W] - w0, m[M.W + 1] - w1, m[M.W + 2] - w2
    tm0 = (
        Kr[0, 0] * ev[0]
        + Kr[0, 1] * ev[1]
        + Kr[0, 2] * ev[2]
        + Dr[0, 0] * dw0
        + Dr[0, 1] * dw1
        + Dr[0, 2] * dw2
    )
    tm1 = (
        Kr[1, 0] * ev[0]
        + Kr[1, 1] * ev[1]
        + Kr[1, 2] * ev[2]
        + Dr[1, 0] * dw0
        + Dr[1, 1] * dw1
        + Dr[1, 2] * dw2
    )
    tm2 = (
        Kr[2, 0] * ev[0]
        + Kr[2, 1] * ev[1]
        + Kr[2, 2] * ev[2]
        + Dr[2, 0] * dw0
        + Dr[2, 1] * dw1
        + Dr[2, 2] * dw2
    )
    mw[WR.FX], mw[WR.FY], mw[WR.FZ] = fm0, fm1, fm2
    mw[WR.TX], mw[WR.TY], mw[WR.TZ] = tm0, tm1, tm2
    mass = p[P.MASS]
    fa0, fa1, fa2 = m[M.WRENCH], m[M.WRENCH + 1], m[M.WRENCH + 2]
    F[G.LX] += fm0 + fa0 + mass * p[P.GRAVITY]
    F[G.LY] += fm1 + fa1 + mass * p[P.GRAVITY + 1]
    F[G.LZ] += fm2 + fa2 + mass * p[P.GRAVITY + 2]
    gx, gy, gz = fm0 + fa0, fm1 + fa1, fm2 + fa2
    F[G.AX] += tm0 + m[M.WRENCH + WR.TX] + rs1 * gz - rs2 * gy
    F[G.AY] += tm1 + m[M.WRENCH + WR.TY] + rs2 * gx - rs0 * gz
    F[G.AZ] += tm2 + m[M.WRENCH + WR.TZ] + rs0 * gy - rs1 * gx
    Sx[0, 0], Sx[0, 1], Sx[0, 2] = 0.0, -rs2, rs1
    Sx[1, 0], Sx[1, 1], Sx[1, 2] = rs2, 0.0, -rs0
    Sx[2, 0], Sx[2, 1], Sx[2, 2] = -rs1, rs0, 0.0
    _mount_block(Kt, Kr, Sx, Km, Rinc)
    _mount_block(Dt, Dr, Sx, D, Rinc)
    for i in range(3):
        fk[G.LX + i] = Kt[i, 0] * m[M.V] + Kt[i, 1] * m[M.V + 1] + Kt[i, 2] * m[M.V + 2]
    for i in range(3):
        fk[G.AX + i] = (
            Sx[i, 0] * fk[G.LX]
            + Sx[i, 1] * fk[G.LY]
            + Sx[i, 2] * fk[G.LZ]
            + Kr[i, 0] * m[M.W]
            + Kr[i, 1] * m[M.W + 1]
            + Kr[i, 2] * m[M.W + 2]
        )


@njit(cache=True)
def _inertia_terms(s, p, R, F, Iw):
    """The active's world inertia R diag(I) R^T into ``Iw`` and its gyroscopic torque
    -w x (I_w w) added to the torque of ``F`` (:class:`G`)."""
    I0, I1, I2 = p[P.INERTIA], p[P.INERTIA + 1], p[P.INERTIA + 2]
    for i in range(3):
        for j in range(3):
            Iw[i, j] = R[i, 0] * R[j, 0] * I0 + R[i, 1] * R[j, 1] * I1 + R[i, 2] * R[j, 2] * I2
    w0, w1, w2 = s[S.W], s[S.W + 1], s[S.W + 2]
    L0 = Iw[0, 0] * w0 + Iw[0, 1] * w1 + Iw[0, 2] * w2
    L1 = Iw[1, 0] * w0 + Iw[1, 1] * w1 + Iw[1, 2] * w2
    L2 = Iw[2, 0] * w0 + Iw[2, 1] * w1 + Iw[2, 2] * w2
    F[G.AX] -= w1 * L2 - w2 * L1
    F[G.AY] -= w2 * L0 - w0 * L2
    F[G.AZ] -= w0 * L1 - w1 * L0


@njit(cache=True)
def _implicit_step(nd, s, s_q, p, Iw, h, F, K, Km, D, fk, A, rhs, dnu, nu):
    """Linearly implicit step on the leading ``nd`` coordinates:
    (M - h D - h^2 (theta K + K_m)) dnu = h (F + h (theta K nu + K_m nu + f_k)),
    x_new = x + h nu_new: the contact forces at x + theta (x_new - x), the mount's at x_new,
    damping and friction at the new velocity. theta = 1 is linearly implicit Euler;
    theta = 1/2 (``P.THETA``) halves its numerical damping of a contact oscillation (per
    step |lambda|^2 = 1 / (1 + theta (omega h)^2)) and stays L-stable (|lambda| -> 0 as
    omega h -> infinity), so stiff contact modes still settle. The mount is a structural
    spring (the F/T sensor) coupled to the arm in another unit: it is kept fully implicit,
    whose damping of its stiff mode keeps that partitioned coupling stable.
    ``K``/``Km``/``D`` hold upper triangles (``Km`` the 6 x 6 block only).
    M: the active's mass and world inertia ``Iw``, then the chassis' diag(m_c, m_c, I_z).
    Leaves nu (the twist at the substep's start) and dnu; does not update the state."""
    nu[G.LX], nu[G.LY], nu[G.LZ] = s[S.V], s[S.V + 1], s[S.V + 2]
    nu[G.AX], nu[G.AY], nu[G.AZ] = s[S.W], s[S.W + 1], s[S.W + 2]
    nu[G.CX], nu[G.CY], nu[G.CZ] = s_q[Q.VX], s_q[Q.VY], s_q[Q.WZ]
    for a_ in range(nd):
        for b_ in range(a_):
            K[a_, b_] = K[b_, a_]
            D[a_, b_] = D[b_, a_]
    for a_ in range(N_ACTIVE):
        for b_ in range(a_):
            Km[a_, b_] = Km[b_, a_]
    th = p[P.THETA]
    for i in range(nd):
        acc = 0.0
        for j in range(nd):
            kk = th * K[i, j] + (Km[i, j] if (i < N_ACTIVE and j < N_ACTIVE) else 0.0)
            A[i, j] = -h * D[i, j] - h * h * kk
            acc += kk * nu[j]
        rhs[i] = h * (F[i] + h * (acc + fk[i]))
    mass = p[P.MASS]
    for i in range(3):
        A[G.LX + i, G.LX + i] += mass
        for j in range(3):
            A[G.AX + i, G.AX + j] += Iw[i, j]
    if nd > N_ACTIVE:
        A[G.CX, G.CX] += p[P.CH_MASS]
        A[G.CY, G.CY] += p[P.CH_MASS]
        A[G.CZ, G.CZ] += p[P.CH_IZ]
    Av = A[:nd, :nd]
    cholesky(Av)
    cholesky_solve(Av, rhs[:nd], dnu[:nd])


@njit(cache=True)
def _holding_wrench(h, nu, dnu, F, K, D, out):
    """Planar wrench the contacts apply to a stuck chassis at the end of the substep
    (W0 axes, chassis COM): F_c + h K_cA nu_A,new + D_cA dnu_A (the chassis rows of the
    linearised contact force, the active's motion over the substep)."""
    for r in range(3):
        acc = F[G.CX + r]
        for j in range(N_ACTIVE):
            # K, D hold upper triangles: the chassis rows are the columns G.CX..G.CZ
            acc += h * K[j, G.CX + r] * (nu[j] + dnu[j]) + D[j, G.CX + r] * dnu[j]
        out[r] = acc


# ------------------------------------------------------------------ the step


@njit(cache=True)
def _chassis_substep(
    s, s_q, p, Iw, h, F, K, Km, D, fk, A, rhs, dnu, nu, load, axs, axk, fr, hw, cp, sp
):
    """Stick or slip of the chassis over one substep (:mod:`.chassis`), and the implicit
    solve; ``cp``, ``sp``: cos and sin of the chassis yaw (those of :func:`_chassis_frame`).
    Stuck: solve with the chassis fixed (6 unknowns), then check the holding wrench
    against the static limit surface; inside, the floor supplies it and the chassis stays;
    outside, it breaks away: the kinetic friction opposing the break-away twist joins
    ``F`` and the 9 unknowns are solved. Sliding: the kinetic friction of the current
    twist, 9 unknowns; if the friction would reverse the twist within the substep
    (A^-1-weighted product of the old and new twists <= 0), the chassis stops and sticks.
    Returns the number of unknowns solved (6: the chassis did not move)."""
    limit_axes(p, load, True, axs)
    limit_axes(p, load, False, axk)
    a0, a1, a2 = axk[0] * axk[0], axk[1] * axk[1], axk[2] * axk[2]
    stuck = s_q[Q.STUCK] != 0.0
    t0x = t0y = t0z = 0.0
    if not stuck:
        t0x = cp * s_q[Q.VX] + sp * s_q[Q.VY]
        t0y = -sp * s_q[Q.VX] + cp * s_q[Q.VY]
        t0z = s_q[Q.WZ]
        stuck = not friction_wrench(axk, t0x, t0y, t0z, fr)
    if stuck:
        _implicit_step(N_ACTIVE, s, s_q, p, Iw, h, F, K, Km, D, fk, A, rhs, dnu, nu)
        _holding_wrench(h, nu, dnu, F, K, D, hw)
        hx, hy = cp * hw[0] + sp * hw[1], -sp * hw[0] + cp * hw[1]
        if inside(axs, hx, hy, hw[2]):
            s_q[Q.STUCK] = 1.0
            for i in range(3):
                s_q[Q.FRICTION + i] = -hw[i]
            return N_ACTIVE
        breakaway_wrench(axs, axk, hx, hy, hw[2], fr)
        # the break-away twist is the one the friction opposes: t0 ~ -A fr
        t0x = -fr[0] / a0 if axk[0] > 0.0 else 0.0
        t0y = -fr[1] / a1 if axk[1] > 0.0 else 0.0
        t0z = -fr[2] / a2 if axk[2] > 0.0 else 0.0
    s_q[Q.STUCK] = 0.0
    frx, fry = cp * fr[0] - sp * fr[1], sp * fr[0] + cp * fr[1]  # chassis -> W0 axes
    F[G.CX] += frx
    F[G.CY] += fry
    F[G.CZ] += fr[2]
    s_q[Q.FRICTION] = frx
    s_q[Q.FRICTION + 1] = fry
    s_q[Q.FRICTION + 2] = fr[2]
    _implicit_step(NDOF, s, s_q, p, Iw, h, F, K, Km, D, fk, A, rhs, dnu, nu)
    vx, vy = nu[G.CX] + dnu[G.CX], nu[G.CY] + dnu[G.CY]
    t1x, t1y, t1z = cp * vx + sp * vy, -sp * vx + cp * vy, nu[G.CZ] + dnu[G.CZ]
    if a0 * t0x * t1x + a1 * t0y * t1y + a2 * t0z * t1z <= 0.0:
        dnu[G.CX], dnu[G.CY], dnu[G.CZ] = -nu[G.CX], -nu[G.CY], -nu[G.CZ]
        s_q[Q.STUCK] = 1.0
    return NDOF


@njit(cache=True)
def _broad_phase(
    kind,
    s_q,
    p,
    Rrel,
    xr,
    vrel,
    wrel,
    hc,
    rest,
    pts_a,
    law_a,
    pts_c,
    law_c,
    ga,
    gc,
    XA,
    YA,
    ZA,
    FA,
    XC,
    YC,
    ZC,
    FC,
    dep,
    nrm,
    cpt,
    cm,
    claw,
    cd,
    cn,
    bn,
    clr,
):
    """Broad phase and detection of one substep, in C: A's origin ``xr`` [m] and
    rotation ``Rrel`` (A -> C), the relative twist ``vrel`` [m/s], ``wrel`` [rad/s];
    ``hc`` [s] the substep the controller may take, ``rest`` [s] the rest of the interval.
    Far apart: a lower bound of the clearance from the point clouds' bounding boxes
    (active in A, counterpart in C), by interval arithmetic on the rotation,
    lb = min(z_A,lo - top_C, z_C,lo - top_A); when it proves free flight for the rest of
    the interval (lb > 2 v_b rest, rest <= ``FREE_FLIGHT_MAX``), the point loops are
    skipped. v_b = |v| + r_max |w| + hc (|a| + r_max |alpha|) [m/s] bounds a point's speed
    over the substep (the last acceleration ``Q.ACC`` too). Otherwise :func:`_detect`
    (contacts in C into ``dep``, ``cm``, ``cpt``, ``claw``; the clearance into ``clr``),
    and free flight again when no point is in contact and the clearance exceeds
    2 v_b rest. Returns (the number of contacts, free flight: take the rest as one step)."""
    ztop_c, ztop_a = p[P.TOP_C], p[P.TOP_A]
    rmax = p[P.R_MAX]
    vb = (
        math.sqrt(vrel[0] ** 2 + vrel[1] ** 2 + vrel[2] ** 2)
        + rmax * math.sqrt(wrel[0] ** 2 + wrel[1] ** 2 + wrel[2] ** 2)
        + hc
        * (
            math.sqrt(s_q[Q.ACC + G.LX] ** 2 + s_q[Q.ACC + G.LY] ** 2 + s_q[Q.ACC + G.LZ] ** 2)
            + rmax
            * math.sqrt(s_q[Q.ACC + G.AX] ** 2 + s_q[Q.ACC + G.AY] ** 2 + s_q[Q.ACC + G.AZ] ** 2)
        )
    )
    za = xr[2]
    zc = -(Rrel[0, 2] * xr[0] + Rrel[1, 2] * xr[1] + Rrel[2, 2] * xr[2])
    for j in range(3):
        za += min(Rrel[2, j] * p[P.BOX_A_LO + j], Rrel[2, j] * p[P.BOX_A_HI + j])
        zc += min(Rrel[j, 2] * p[P.BOX_C_LO + j], Rrel[j, 2] * p[P.BOX_C_HI + j])
    lb = min(za - ztop_c, zc - ztop_a)
    if lb > 0.0 and 2.0 * vb * rest < lb and rest <= FREE_FLIGHT_MAX:
        return 0, True
    k = _detect(
        kind,
        Rrel,
        xr[0],
        xr[1],
        xr[2],
        pts_a,
        law_a,
        pts_c,
        law_c,
        ga,
        gc,
        ztop_c,
        ztop_a,
        XA,
        YA,
        ZA,
        FA,
        XC,
        YC,
        ZC,
        FC,
        dep,
        nrm,
        cpt,
        cm,
        claw,
        cd,
        cn,
        bn,
        clr,
        hc * vb,
    )
    # free flight: every point above the other side's top by more than it can
    # travel in the rest of the interval: take the rest as one step
    free = k == 0 and clr[0] > 0.0 and 2.0 * vb * rest < clr[0] and rest <= FREE_FLIGHT_MAX
    return k, free


@njit(cache=True)
def _contacts_to_w0(k, Rc, tc, cpt, cm):
    """The ``k`` contacts' points ``cpt`` [m] and normals ``cm`` from C to W0, in place:
    x_W0 = Rc x_C + tc, n_W0 = Rc n_C (``Rc``: C -> W0, ``tc``: C's origin in W0)."""
    for j in range(k):
        x0, x1, x2 = cpt[j, 0], cpt[j, 1], cpt[j, 2]
        n0, n1, n2 = cm[j, 0], cm[j, 1], cm[j, 2]
        for i in range(3):
            cpt[j, i] = Rc[i, 0] * x0 + Rc[i, 1] * x1 + Rc[i, 2] * x2 + tc[i]
            cm[j, i] = Rc[i, 0] * n0 + Rc[i, 1] * n1 + Rc[i, 2] * n2


@njit(cache=True)
def _integrate(s, s_q, h, nd, chassis, c0, c1, c2, dnu, R, Rinc):
    """Positions with the new velocities over the substep ``h`` [s], W0 frame:
    v_new = v + dnu, w_new = w + dnu (:class:`G`), c = c0 + h v_new (``c0``, ``c1``,
    ``c2``: the COM [m] at the substep's start), R_new = exp(h [w_new]) R (``R``: A -> W0
    at the start, ``Rinc`` 3 x 3 scratch), acceleration ``Q.ACC`` = dnu / h; the chassis
    (``nd`` = :data:`NDOF`: it moved; otherwise it stays, its twist 0): twist += dnu,
    pose += h twist."""
    v0 = s[S.V] + dnu[G.LX]
    v1 = s[S.V + 1] + dnu[G.LY]
    v2 = s[S.V + 2] + dnu[G.LZ]
    w0 = s[S.W] + dnu[G.AX]
    w1 = s[S.W + 1] + dnu[G.AY]
    w2 = s[S.W + 2] + dnu[G.AZ]
    s[S.COM] = c0 + h * v0
    s[S.COM + 1] = c1 + h * v1
    s[S.COM + 2] = c2 + h * v2
    s[S.V], s[S.V + 1], s[S.V + 2] = v0, v1, v2
    s[S.W], s[S.W + 1], s[S.W + 2] = w0, w1, w2
    for i in range(N_ACTIVE):
        s_q[Q.ACC + i] = dnu[i] / h
    _rodrigues(h * w0, h * w1, h * w2, Rinc)
    for i in range(3):
        for j in range(3):
            s[S.R + 3 * i + j] = Rinc[i, 0] * R[0, j] + Rinc[i, 1] * R[1, j] + Rinc[i, 2] * R[2, j]
    if chassis:
        if nd == NDOF:
            s_q[Q.VX] += dnu[G.CX]
            s_q[Q.VY] += dnu[G.CY]
            s_q[Q.WZ] += dnu[G.CZ]
        else:
            s_q[Q.VX] = s_q[Q.VY] = s_q[Q.WZ] = 0.0
        s_q[Q.X] += h * s_q[Q.VX]
        s_q[Q.Y] += h * s_q[Q.VY]
        s_q[Q.PSI] += h * s_q[Q.WZ]


@njit(cache=True)
def _substep_results(o, s_q, h, fc, mw, stats):
    """Results of one substep into ``o`` (:class:`O`): the contact wrench ``fc`` on the
    active (W0 axes, about A's origin), the wrench of the active on the mount (-``mw``),
    the contact statistics (:class:`STAT`); the work of the contacts' damping and friction
    over ``h`` [s], h P [J], added to ``Q.DISSIPATED``."""
    for i in range(SPATIAL):
        o[O.WRENCH + i] = fc[i]
        o[O.MOUNT_WRENCH + i] = -mw[i]
    o[O.MAX_DEPTH] = stats[STAT.MAX_DEPTH]
    o[O.COUNT] = stats[STAT.COUNT]
    o[O.MAX_FN] = stats[STAT.MAX_FN]
    o[O.ELASTIC] = stats[STAT.ELASTIC]
    s_q[Q.DISSIPATED] += h * stats[STAT.POWER]


@njit(cache=True)
def advance(
    s, s_q, m, p, ga, kind, gc, pts_a, law_a, pts_c, law_c, n_sub, h, o, dep, nrm, cpt, cm, claw
):
    """Advance the active body (and the chassis) over ``n_sub`` substeps of ``h`` [s]
    (each possibly shortened by the event control; the interval is always completed);
    results of the last substep in ``o`` (:class:`O`)."""
    na, nc_ = pts_a.shape[0], pts_c.shape[0]
    chassis = p[P.CHASSIS] != 0.0
    # scratch: one allocation, views into it
    ws = np.empty(N_POINT_ARRAYS * (na + nc_) + WS_FIXED)
    o_ = 0
    XA = ws[o_ : o_ + na]
    o_ += na
    YA = ws[o_ : o_ + na]
    o_ += na
    ZA = ws[o_ : o_ + na]
    o_ += na
    FA = ws[o_ : o_ + na]
    o_ += na
    XC = ws[o_ : o_ + nc_]
    o_ += nc_
    YC = ws[o_ : o_ + nc_]
    o_ += nc_
    ZC = ws[o_ : o_ + nc_]
    o_ += nc_
    FC = ws[o_ : o_ + nc_]
    o_ += nc_
    nn = NDOF * NDOF  # the N_SQ matrices, then the N_VEC vectors
    K = ws[o_ : o_ + nn].reshape(NDOF, NDOF)
    o_ += nn
    D = ws[o_ : o_ + nn].reshape(NDOF, NDOF)
    o_ += nn
    A = ws[o_ : o_ + nn].reshape(NDOF, NDOF)
    o_ += nn
    Km = ws[o_ : o_ + nn].reshape(NDOF, NDOF)
    o_ += nn
    F = ws[o_ : o_ + NDOF]
    o_ += NDOF
    fk = ws[o_ : o_ + NDOF]
    o_ += NDOF
    rhs = ws[o_ : o_ + NDOF]
    o_ += NDOF
    dnu = ws[o_ : o_ + NDOF]
    o_ += NDOF
    nu = ws[o_ : o_ + NDOF]
    o_ += NDOF
    Jn = ws[o_ : o_ + NDOF]
    o_ += NDOF
    Jv = ws[o_ : o_ + VEC3 * NDOF].reshape(3, NDOF)
    o_ += VEC3 * NDOF
    W = ws[o_ + MATS.W : o_ + MATS.R].reshape(N_W, 3, 3)
    R = ws[o_ + MATS.R : o_ + MATS.R + MAT3].reshape(3, 3)
    Rc = ws[o_ + MATS.RC : o_ + MATS.RC + MAT3].reshape(3, 3)
    Rrel = ws[o_ + MATS.RREL : o_ + MATS.RREL + MAT3].reshape(3, 3)
    Iw = ws[o_ + MATS.IW : o_ + MATS.IW + MAT3].reshape(3, 3)
    o_ += MATS.SIZE
    cd = ws[o_ + QS.CD : o_ + QS.CN]
    cn = ws[o_ + QS.CN : o_ + QS.SD].reshape(PIECE_MAX, 3)
    sd = ws[o_ + QS.SD : o_ + QS.SN]
    sn = ws[o_ + QS.SN : o_ + QS.BN].reshape(PIECE_MAX, 3)
    bn = ws[o_ + QS.BN : o_ + QS.SIZE]
    o_ += QS.SIZE
    tc = ws[o_ + WS.TC : o_ + WS.TC + VEC3]
    crel = ws[o_ + WS.CREL : o_ + WS.CREL + VEC3]
    vrel = ws[o_ + WS.VREL : o_ + WS.VREL + VEC3]
    wrel = ws[o_ + WS.WREL : o_ + WS.WREL + VEC3]
    xa = ws[o_ + WS.XA : o_ + WS.XA + VEC3]
    xr = ws[o_ + WS.XR : o_ + WS.XR + VEC3]
    fc = ws[o_ + WS.FC : o_ + WS.FC + SPATIAL]
    mw = ws[o_ + WS.MW : o_ + WS.MW + SPATIAL]
    stats = ws[o_ + WS.STATS : o_ + WS.STATS + STAT.SIZE]
    clr = ws[o_ + WS.CLR : o_ + WS.CLR + 1]
    axs = ws[o_ + WS.AXS : o_ + WS.AXS + VEC3]
    axk = ws[o_ + WS.AXK : o_ + WS.AXK + VEC3]
    fr = ws[o_ + WS.FR : o_ + WS.FR + VEC3]
    hw = ws[o_ + WS.HW : o_ + WS.HW + VEC3]
    ev = ws[o_ + WS.EV : o_ + WS.EV + VEC3]
    ve = ws[o_ + WS.VE : o_ + WS.VE + VEC3]
    we = ws[o_ + WS.WE : o_ + WS.WE + VEC3]
    vw = ws[o_ + WS.VW : o_ + WS.VW + VEC3]
    ww = ws[o_ + WS.WW : o_ + WS.WW + VEC3]
    vec = ws[o_ + WS.VEC : o_ + WS.VEC + VEC3]
    wec = ws[o_ + WS.WEC : o_ + WS.WEC + VEC3]
    if o_ + WS.SIZE != ws.shape[0] or WS.WEC + VEC3 != WS.SIZE:
        raise AssertionError("contact scratch layout")
    for i in range(SPATIAL):
        fc[i] = 0.0
        mw[i] = 0.0
    for i in range(STAT.SIZE):
        stats[i] = 0.0
    t_total = n_sub * h
    t_done = 0.0
    n_done = 0
    n_limited = 0
    h_nom = h
    h_min = p[P.MIN_SUBSTEP] * h_nom
    growth = p[P.GROWTH]
    while t_done < t_total - 1e-12 * t_total:
        rest = t_total - t_done
        # the substep the controller may take: nominal, at most GROWTH x the last one asked
        hc = h_nom
        if growth > 0.0 and s_q[Q.H_LAST] > 0.0:
            hc = min(hc, max(growth * s_q[Q.H_LAST], h_min))
        for i in range(3):
            for j in range(3):
                R[i, j] = s[S.R + 3 * i + j]
        c0, c1, c2_ = s[S.COM], s[S.COM + 1], s[S.COM + 2]
        for i in range(3):  # ring frame origin x_A = c - R r_com
            xa[i] = s[S.COM + i] - (
                R[i, 0] * p[P.COM] + R[i, 1] * p[P.COM + 1] + R[i, 2] * p[P.COM + 2]
            )
        _chassis_frame(s_q, p, Rc, tc)
        _relative(s, s_q, p, R, Rc, tc, Rrel, crel, vrel, wrel)
        for i in range(3):
            xr[i] = (
                Rc[0, i] * (xa[0] - tc[0]) + Rc[1, i] * (xa[1] - tc[1]) + Rc[2, i] * (xa[2] - tc[2])
            )
        # ---- broad phase and detection (contacts in C, then in W0 on a chassis)
        k, free = _broad_phase(
            kind,
            s_q,
            p,
            Rrel,
            xr,
            vrel,
            wrel,
            hc,
            rest,
            pts_a,
            law_a,
            pts_c,
            law_c,
            ga,
            gc,
            XA,
            YA,
            ZA,
            FA,
            XC,
            YC,
            ZC,
            FC,
            dep,
            nrm,
            cpt,
            cm,
            claw,
            cd,
            cn,
            bn,
            clr,
        )
        if free:
            h = rest
        if chassis and k > 0:
            _contacts_to_w0(k, Rc, tc, cpt, cm)
        # ---- forces and their derivatives (they do not depend on the substep)
        nd_all = NDOF if chassis else N_ACTIVE
        for i in range(NDOF):
            F[i] = 0.0
            fk[i] = 0.0
            for j in range(NDOF):
                K[i, j] = 0.0
                Km[i, j] = 0.0
                D[i, j] = 0.0
        for i in range(SPATIAL):
            fc[i] = 0.0
        _contact_terms(k, dep, cm, cpt, claw, s, s_q, p, xa, nd_all, F, K, D, fc, Jv, Jn, stats)
        _mount_terms(s, m, p, R, t_done, F, Km, D, fk, mw, W, ev)
        _inertia_terms(s, p, R, F, Iw)
        # ---- the substep (event control), from the current acceleration
        if free:
            s_q[Q.H_LAST] = 0.0
        else:
            _expected_twist(p, F, Iw, Rc, hc, vrel, wrel, vw, ww, ve, we, vec, wec)
            cw = s[S.COM : S.COM + 3]
            hl = min(
                _contact_limit(k, dep, cm, cpt, claw, cw, vw, ww, ve, we, R, p, hc),
                _touch_limit(
                    kind,
                    Rrel,
                    crel,
                    vec,
                    wec,
                    pts_c,
                    law_a,
                    law_c,
                    ga,
                    gc,
                    XA,
                    YA,
                    ZA,
                    FA,
                    XC,
                    YC,
                    ZC,
                    FC,
                    hc,
                    p,
                    sd,
                    sn,
                    cd,
                    cn,
                    bn,
                ),
            )
            hl = max(hl, min(hc, h_min))
            if hl < h_nom:
                n_limited += 1
            s_q[Q.H_LAST] = hl
            h = min(hl, rest)
        # ---- implicit step (with the chassis' stick or slip)
        nd = N_ACTIVE
        if chassis:
            load = p[P.CH_MASS] * p[P.CH_G] + stats[STAT.DOWN]
            s_q[Q.LOAD] = load
            # Rc from _chassis_frame at the same yaw: (cos, sin) = (Rc[0, 0], Rc[1, 0])
            nd = _chassis_substep(
                s,
                s_q,
                p,
                Iw,
                h,
                F,
                K,
                Km,
                D,
                fk,
                A,
                rhs,
                dnu,
                nu,
                load,
                axs,
                axk,
                fr,
                hw,
                Rc[0, 0],
                Rc[1, 0],
            )
        else:
            _implicit_step(N_ACTIVE, s, s_q, p, Iw, h, F, K, Km, D, fk, A, rhs, dnu, nu)
        # ---- integration (positions with the new velocities)
        _integrate(s, s_q, h, nd, chassis, c0, c1, c2_, dnu, R, W[WB.RINC])
        # ---- results of this substep (the last one is kept)
        _substep_results(o, s_q, h, fc, mw, stats)
        t_done += h
        n_done += 1
    o[O.SUBSTEPS] = n_done
    o[O.IMPACT_SUBSTEPS] = n_limited


@njit(cache=True)
def arrays_equal(a, b):
    """Element-wise equality of two 1-d arrays of the same length (NaN equals nothing)."""
    for i in range(a.shape[0]):
        if a[i] != b[i]:
            return False
    return True


@njit(cache=True)
def step_model(
    s,
    s_q,
    mvec,
    m_last,
    fl,
    p,
    ga,
    kind,
    gc,
    pts_a,
    law_a,
    pts_c,
    law_c,
    h,
    substep,
    sleep,
    o,
    dep,
    nrm,
    cpt,
    cm,
    claw,
):
    """Advance the model by ``h`` [s] in substeps no longer than ``substep`` [s].

    ``sleep`` = (sleep_time [s], sleep_v [m/s], sleep_w [rad/s]). A body at rest for
    ``sleep_time`` under a static, unchanged mount (and a stuck chassis), with a contact
    force that no longer changes (by less than 0.1 % + 1 mN per step: the stiff seat can
    still be relaxing by nanometres at rest speeds), is an equilibrium: the step is
    skipped (``fl[FL.SLEEPING] = 1``). ``fl``: :class:`FL` (time at rest [s], sleeping,
    the last contact force [N]). Returns 1 when asleep, 0 after a step, -1 when the state is not finite (the
    caller discards the step)."""
    static = True
    for i in range(SPATIAL):  # the mount twist (v, w)
        if mvec[M.V + i] != 0.0:
            static = False
    resting = p[P.CHASSIS] == 0.0 or s_q[Q.STUCK] != 0.0
    if (
        sleep[0] > 0.0
        and static
        and resting
        and fl[FL.REST_TIME] >= sleep[0]
        and arrays_equal(mvec, m_last)
    ):
        fl[FL.SLEEPING] = 1.0
        return 1
    fl[FL.SLEEPING] = 0.0
    for i in range(mvec.shape[0]):
        m_last[i] = mvec[i]
    n = max(1, int(math.ceil(h / substep - 1e-9)))
    advance(
        s,
        s_q,
        mvec,
        p,
        ga,
        kind,
        gc,
        pts_a,
        law_a,
        pts_c,
        law_c,
        n,
        h / n,
        o,
        dep,
        nrm,
        cpt,
        cm,
        claw,
    )
    for i in range(s.shape[0]):
        if not math.isfinite(s[i]):
            return -1
    for i in range(s_q.shape[0]):
        if not math.isfinite(s_q[i]):
            return -1
    vv = s[S.V] ** 2 + s[S.V + 1] ** 2 + s[S.V + 2] ** 2
    ww = s[S.W] ** 2 + s[S.W + 1] ** 2 + s[S.W + 2] ** 2
    resting = p[P.CHASSIS] == 0.0 or s_q[Q.STUCK] != 0.0
    df = 0.0
    fn = 0.0
    for i in range(3):
        df += (o[O.WRENCH + i] - fl[FL.FORCE + i]) ** 2
        fn += o[O.WRENCH + i] ** 2
        fl[FL.FORCE + i] = o[O.WRENCH + i]
    steady = math.sqrt(df) <= 1e-3 * math.sqrt(fn) + 1e-3
    if static and resting and steady and vv < sleep[1] * sleep[1] and ww < sleep[2] * sleep[2]:
        fl[FL.REST_TIME] += h
    else:
        fl[FL.REST_TIME] = 0.0
    # the mount moves on with its twist during the step
    for i in range(3):
        mvec[M.X + i] += h * mvec[M.V + i]
    if mvec[M.W] != 0.0 or mvec[M.W + 1] != 0.0 or mvec[M.W + 2] != 0.0:
        Ri = np.empty((3, 3))
        _rodrigues(h * mvec[M.W], h * mvec[M.W + 1], h * mvec[M.W + 2], Ri)
        Rn = np.empty(MAT3)
        for i in range(3):
            for j in range(3):
                Rn[3 * i + j] = (
                    Ri[i, 0] * mvec[M.R + j]
                    + Ri[i, 1] * mvec[M.R + 3 + j]
                    + Ri[i, 2] * mvec[M.R + 3 * 2 + j]
                )
        for k in range(MAT3):
            mvec[M.R + k] = Rn[k]
    return 0


@njit(cache=True)
def summarize(s, s_q, p, o, seat_R, seat_p, hall_local, mag, moment, res):
    """All derived outputs of the unit in one pass (layout :class:`RES`).

    The contact wrench is moved into A and to the sensor point; the pose of A relative to
    its seated pose, the yaw and tilt and the Hall reading are taken in the counterpart's
    current frame C (which moves with the chassis); A's own pose and velocity in W0."""
    R = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            R[i, j] = s[S.R + 3 * i + j]
            res[RES.R_A + 3 * i + j] = R[i, j]
    xa = np.empty(3)
    for i in range(3):
        xa[i] = s[S.COM + i] - (
            R[i, 0] * p[P.COM] + R[i, 1] * p[P.COM + 1] + R[i, 2] * p[P.COM + 2]
        )
        res[RES.X_A + i] = xa[i]
    for i in range(3):
        res[RES.WRENCH_A + i] = (
            R[0, i] * o[O.WRENCH] + R[1, i] * o[O.WRENCH + 1] + R[2, i] * o[O.WRENCH + 2]
        )
        res[RES.WRENCH_A + WR.TX + i] = (
            R[0, i] * o[O.WRENCH + WR.TX]
            + R[1, i] * o[O.WRENCH + WR.TY]
            + R[2, i] * o[O.WRENCH + WR.TZ]
        )
    # to the sensor point: M_s = M_A + (A origin - sensor) x F
    rx, ry, rz = -p[P.SENSOR], -p[P.SENSOR + 1], -p[P.SENSOR + 2]
    fx, fy, fz = res[RES.WRENCH_A], res[RES.WRENCH_A + 1], res[RES.WRENCH_A + 2]
    res[RES.WRENCH_S], res[RES.WRENCH_S + 1], res[RES.WRENCH_S + 2] = fx, fy, fz
    res[RES.WRENCH_S + WR.TX] = res[RES.WRENCH_A + WR.TX] + ry * fz - rz * fy
    res[RES.WRENCH_S + WR.TY] = res[RES.WRENCH_A + WR.TY] + rz * fx - rx * fz
    res[RES.WRENCH_S + WR.TZ] = res[RES.WRENCH_A + WR.TZ] + rx * fy - ry * fx
    # A in the counterpart's current frame C
    Rc = np.empty((3, 3))
    tc = np.empty(3)
    _chassis_frame(s_q, p, Rc, tc)
    res[RES.C_POS], res[RES.C_POS + 1], res[RES.C_POS + 2] = tc[0], tc[1], tc[2]
    res[RES.C_YAW] = s_q[Q.PSI] if p[P.CHASSIS] != 0.0 else 0.0
    Rr = np.empty((3, 3))
    xr = np.empty(3)
    for i in range(3):
        for j in range(3):
            Rr[i, j] = Rc[0, i] * R[0, j] + Rc[1, i] * R[1, j] + Rc[2, i] * R[2, j]
        xr[i] = Rc[0, i] * (xa[0] - tc[0]) + Rc[1, i] * (xa[1] - tc[1]) + Rc[2, i] * (xa[2] - tc[2])
        res[RES.REL_POS + i] = xr[i] - seat_p[i]
    # dR = Rr seat_R^T
    d00 = Rr[0, 0] * seat_R[0, 0] + Rr[0, 1] * seat_R[0, 1] + Rr[0, 2] * seat_R[0, 2]
    d01 = Rr[0, 0] * seat_R[1, 0] + Rr[0, 1] * seat_R[1, 1] + Rr[0, 2] * seat_R[1, 2]
    d10 = Rr[1, 0] * seat_R[0, 0] + Rr[1, 1] * seat_R[0, 1] + Rr[1, 2] * seat_R[0, 2]
    d11 = Rr[1, 0] * seat_R[1, 0] + Rr[1, 1] * seat_R[1, 1] + Rr[1, 2] * seat_R[1, 2]
    d22 = Rr[2, 0] * seat_R[2, 0] + Rr[2, 1] * seat_R[2, 1] + Rr[2, 2] * seat_R[2, 2]
    res[RES.REL_YAW] = math.atan2(d10 - d01, d00 + d11)
    res[RES.REL_TILT] = math.acos(max(-1.0, min(1.0, d22)))
    w0, w1, w2 = s[S.W], s[S.W + 1], s[S.W + 2]
    qx, qy, qz = xa[0] - s[S.COM], xa[1] - s[S.COM + 1], xa[2] - s[S.COM + 2]
    res[RES.V_A] = s[S.V] + w1 * qz - w2 * qy
    res[RES.V_A + 1] = s[S.V + 1] + w2 * qx - w0 * qz
    res[RES.V_A + 2] = s[S.V + 2] + w0 * qy - w1 * qx
    # Hall: the dipole field (magnet fixed in C) at the sensor, read along -z of A
    hl0, hl1, hl2 = hall_local[0], hall_local[1], hall_local[2]
    px = xr[0] + Rr[0, 0] * hl0 + Rr[0, 1] * hl1 + Rr[0, 2] * hl2 - mag[0]
    py = xr[1] + Rr[1, 0] * hl0 + Rr[1, 1] * hl1 + Rr[1, 2] * hl2 - mag[1]
    pz = xr[2] + Rr[2, 0] * hl0 + Rr[2, 1] * hl1 + Rr[2, 2] * hl2 - mag[2]
    d = math.sqrt(px * px + py * py + pz * pz)
    if d < 1e-6:
        d = 1e-6
    ux, uy, uz = px / d, py / d, pz / d
    mu_ = moment[0] * ux + moment[1] * uy + moment[2] * uz
    kk = 1.0e-7 / (d * d * d)
    bx = kk * (3.0 * ux * mu_ - moment[0])
    by = kk * (3.0 * uy * mu_ - moment[1])
    bz = kk * (3.0 * uz * mu_ - moment[2])
    res[RES.HALL] = -(bx * Rr[0, 2] + by * Rr[1, 2] + bz * Rr[2, 2])
