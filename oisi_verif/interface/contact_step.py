"""Compiled step of the contact model and of its co-simulation unit, one call each.

:func:`unit_step` is the whole ``do_step`` of :class:`~oisi_verif.interface.units.ContactUnit`:
the mount input (world or seated-relative) into the rig frame W0, the placement of the
body at the mount on the first step, the model's step (:func:`.contact_dynamics.step_model`:
rest detection, substeps, finite check, mount motion), and every output of the unit in its
declared order (:func:`pack_outputs`).

Why a compiled unit step: profiling the docking co-simulation showed the numpy glue
around the kernels (small matrix products, quaternion conversions, list slicing) at
about 75 of the 86 us a contact step took at 0.5 ms; a single compiled call leaves the
physics and one copy of the outputs.

Frames and units as in :mod:`.contact` (SI; the model's world is the rig frame W0, the
counterpart frame at its nominal placement ``counterpart.pos/quat``; C moves in it with
the chassis).

Unit constants ``cu`` (float64): layout :class:`CU`, filled by :func:`unit_constants`.
The unit's input ``inp``: :class:`IN`. Unit state ``us``: :class:`US`; ``last_in``
(``IN.SIZE``) the last mount input seen. Model flags ``fl``: :class:`~.contact_layout.FL`.
Model arrays (``s``, ``s_q``, ``p``, ``o``, ``res``): :mod:`.contact_layout`; the
outputs: :class:`OUT`.
"""

from __future__ import annotations

import math
from enum import IntEnum

import numpy as np
from numba import njit

from ..rotations import quat_of, quat_rot
from .contact_dynamics import arrays_equal, step_model, summarize
from .contact_layout import FL, MAT3, RES, SPATIAL, VEC3, WR, M, O, P, Q, S

__all__ = ["unit_step", "unit_init", "unit_constants", "N_IN", "N_OUT", "OUT", "IN", "CU", "US"]


class IN(IntEnum):
    """The contact unit's inputs, in their declared order: mount.pos (world or seated-
    relative) [m], mount.quat (w, x, y, z), mount.twist (v [m/s], omega [rad/s]),
    applied.wrench (force [N], torque [N m])."""

    POS = 0
    QUAT = 3
    V = 7
    W = 10
    WRENCH = 13
    SIZE = 19


#: mount.pos (3), mount.quat (4), mount.twist (6), applied.wrench (6)
N_IN = int(IN.SIZE)


class CU(IntEnum):
    """Unit constants: ``WORLD`` (1: inputs in world, 0: relative to the seated pose),
    ``START_AT_MOUNT``, ``R_W`` (W0 -> world, row-major), ``P_W`` (W0 origin in world),
    ``R_SEAT`` (sensor frame seated, W0, row-major), ``X_SEAT`` (sensor point seated,
    W0), ``COM``, ``SENSOR`` (A frame), ``HALL`` (Hall sensor, A frame), ``MAGNET`` (C),
    ``MOMENT`` (magnet moment), ``B_DOCKED`` (docked threshold [T]), ``K6``, ``C6``
    (mount stiffness and damping, mount-frame diagonals), ``R_REF`` and ``P_REF``
    (rotation and origin of the ring frame A when seated: the reference of rel.*)."""

    WORLD = 0
    START_AT_MOUNT = 1
    R_W = 2
    P_W = 11
    R_SEAT = 14
    X_SEAT = 23
    COM = 26
    SENSOR = 29
    HALL = 32
    MAGNET = 35
    MOMENT = 38
    B_DOCKED = 41
    K6 = 42
    C6 = 48
    R_REF = 54
    P_REF = 63
    SIZE = 66


class US(IntEnum):
    """Unit state: the first step is pending, the last input is valid (1.0 each)."""

    FIRST = 0
    INPUT_VALID = 1
    SIZE = 2


class OUT(IntEnum):
    """The contact unit's outputs, in their declared order (``units.ContactUnit``)."""

    CONTACT_WRENCH = 0
    SENSOR_WRENCH = 6
    MOUNT_WRENCH = 12
    MOUNT_STIFFNESS = 18
    MOUNT_DAMPING = 24
    PENETRATION = 30
    COUNT = 31
    REL_POS = 32
    REL_YAW = 35
    REL_TILT = 36
    LATERAL_ERROR = 37
    SEAT_DEPTH = 38
    ACTIVE_POS = 39
    ACTIVE_QUAT = 42
    ACTIVE_TWIST = 46
    HALL = 52
    DOCKED = 53
    CHASSIS_POS = 54
    CHASSIS_QUAT = 57
    CHASSIS_OFFSET = 61
    CHASSIS_TWIST = 64
    CHASSIS_STUCK = 67
    SUBSTEPS = 68
    LIMITED = 69
    SLEEPING = 70
    SIZE = 71


N_OUT = int(OUT.SIZE)


def unit_constants(
    world,
    start_at_mount,
    R_w,
    p_w,
    R_seat,
    x_seat,
    com,
    sensor,
    hall,
    magnet,
    moment,
    b_docked,
    k6,
    c6,
    R_ref,
    p_ref,
) -> np.ndarray:
    """The ``cu`` vector of :func:`unit_step` (layout :class:`CU`)."""
    cu = np.zeros(CU.SIZE)
    cu[CU.WORLD] = 1.0 if world else 0.0
    cu[CU.START_AT_MOUNT] = 1.0 if start_at_mount else 0.0
    cu[CU.R_W : CU.R_W + MAT3] = np.asarray(R_w, dtype=float).ravel()
    cu[CU.P_W : CU.P_W + VEC3] = p_w
    cu[CU.R_SEAT : CU.R_SEAT + MAT3] = np.asarray(R_seat, dtype=float).ravel()
    cu[CU.X_SEAT : CU.X_SEAT + VEC3] = x_seat
    cu[CU.COM : CU.COM + VEC3] = com
    cu[CU.SENSOR : CU.SENSOR + VEC3] = sensor
    cu[CU.HALL : CU.HALL + VEC3] = hall
    cu[CU.MAGNET : CU.MAGNET + VEC3] = magnet
    cu[CU.MOMENT : CU.MOMENT + VEC3] = moment
    cu[CU.B_DOCKED] = b_docked
    cu[CU.K6 : CU.K6 + SPATIAL] = k6
    cu[CU.C6 : CU.C6 + SPATIAL] = c6
    cu[CU.R_REF : CU.R_REF + MAT3] = np.asarray(R_ref, dtype=float).ravel()
    cu[CU.P_REF : CU.P_REF + VEC3] = p_ref
    return cu


@njit(cache=True)
def _mount_in_w0(inp, cu, Rm, xm, vm, wm):
    """Mount pose and twist in the rig frame W0 (the model's world) from the unit's input
    (world, or relative to the seated pose in W0)."""
    Rq = np.empty((3, 3))
    if not quat_rot(inp[IN.QUAT], inp[IN.QUAT + 1], inp[IN.QUAT + 2], inp[IN.QUAT + 3], Rq):
        return False
    if cu[CU.WORLD] == 0.0:  # seated: Rm = Rq R_seat
        for i in range(3):
            for j in range(3):
                Rm[i, j] = (
                    Rq[i, 0] * cu[CU.R_SEAT + j]
                    + Rq[i, 1] * cu[CU.R_SEAT + 3 + j]
                    + Rq[i, 2] * cu[CU.R_SEAT + 3 * 2 + j]
                )
            xm[i] = cu[CU.X_SEAT + i] + inp[IN.POS + i]
            vm[i] = inp[IN.V + i]
            wm[i] = inp[IN.W + i]
        return True
    # world: Rm = R_w^T Rq, xm = R_w^T (pos - p_w), twist rotated; column i of R_w is
    # (cu[r0 + i], cu[r1 + i], cu[r2 + i]) with r0, r1, r2 its rows' offsets
    r0, r1, r2 = CU.R_W, CU.R_W + 3, CU.R_W + 3 * 2
    for i in range(3):
        for j in range(3):
            Rm[i, j] = cu[r0 + i] * Rq[0, j] + cu[r1 + i] * Rq[1, j] + cu[r2 + i] * Rq[2, j]
        d0 = inp[IN.POS] - cu[CU.P_W]
        d1 = inp[IN.POS + 1] - cu[CU.P_W + 1]
        d2 = inp[IN.POS + 2] - cu[CU.P_W + 2]
        xm[i] = cu[r0 + i] * d0 + cu[r1 + i] * d1 + cu[r2 + i] * d2
        vm[i] = cu[r0 + i] * inp[IN.V] + cu[r1 + i] * inp[IN.V + 1] + cu[r2 + i] * inp[IN.V + 2]
        wm[i] = cu[r0 + i] * inp[IN.W] + cu[r1 + i] * inp[IN.W + 1] + cu[r2 + i] * inp[IN.W + 2]
    return True


@njit(cache=True)
def _place_at_mount(inp, cu, s, fl):
    """Body at the mount, spring relaxed, moving with the mount's twist."""
    Rm = np.empty((3, 3))
    xm, vm, wm = np.empty(3), np.empty(3), np.empty(3)
    if not _mount_in_w0(inp, cu, Rm, xm, vm, wm):
        return False
    for i in range(3):
        # ring origin x_A = x_m - R r_sensor; COM = x_A + R r_com
        xa = xm[i] - (
            Rm[i, 0] * cu[CU.SENSOR] + Rm[i, 1] * cu[CU.SENSOR + 1] + Rm[i, 2] * cu[CU.SENSOR + 2]
        )
        s[S.COM + i] = (
            xa + Rm[i, 0] * cu[CU.COM] + Rm[i, 1] * cu[CU.COM + 1] + Rm[i, 2] * cu[CU.COM + 2]
        )
        for j in range(3):
            s[S.R + 3 * i + j] = Rm[i, j]
    r = np.empty(3)
    for i in range(3):
        r[i] = (
            Rm[i, 0] * (cu[CU.COM] - cu[CU.SENSOR])
            + Rm[i, 1] * (cu[CU.COM + 1] - cu[CU.SENSOR + 1])
            + Rm[i, 2] * (cu[CU.COM + 2] - cu[CU.SENSOR + 2])
        )
    s[S.V] = vm[0] + wm[1] * r[2] - wm[2] * r[1]
    s[S.V + 1] = vm[1] + wm[2] * r[0] - wm[0] * r[2]
    s[S.V + 2] = vm[2] + wm[0] * r[1] - wm[1] * r[0]
    s[S.W], s[S.W + 1], s[S.W + 2] = wm[0], wm[1], wm[2]
    fl[FL.REST_TIME] = 0.0
    return True


@njit(cache=True)
def _apply_inputs(inp, cu, us, last_in, mvec):
    """Mount target and applied wrench from the input; an unchanged input (a slower
    source) leaves the model moving the mount on along its twist."""
    if us[US.INPUT_VALID] != 0.0 and arrays_equal(inp, last_in):
        return True
    for i in range(inp.shape[0]):
        last_in[i] = inp[i]
    us[US.INPUT_VALID] = 1.0
    Rm = np.empty((3, 3))
    xm, vm, wm = np.empty(3), np.empty(3), np.empty(3)
    if not _mount_in_w0(inp, cu, Rm, xm, vm, wm):
        return False
    for i in range(3):
        mvec[M.X + i] = xm[i]
        for j in range(3):
            mvec[M.R + 3 * i + j] = Rm[i, j]
        mvec[M.V + i] = vm[i]
        mvec[M.W + i] = wm[i]
    r0, r1, r2 = CU.R_W, CU.R_W + 3, CU.R_W + 3 * 2  # rows of R_w
    for b in range(2):  # force, torque
        f = IN.WRENCH + 3 * b
        for i in range(3):
            if cu[CU.WORLD] != 0.0:
                mvec[M.WRENCH + 3 * b + i] = (
                    cu[r0 + i] * inp[f] + cu[r1 + i] * inp[f + 1] + cu[r2 + i] * inp[f + 2]
                )
            else:
                mvec[M.WRENCH + 3 * b + i] = inp[f + i]
    return True


@njit(cache=True)
def _to_world(cu, v, out, k):
    """out[k:k+3] = R_w v (W0 axes -> world axes)."""
    for i in range(3):
        ri = CU.R_W + 3 * i
        out[k + i] = cu[ri] * v[0] + cu[ri + 1] * v[1] + cu[ri + 2] * v[2]


@njit(cache=True)
def pack_outputs(s, s_q, p, o, fl, cu, res, out):
    """Every output of the contact unit, in its declared order (:class:`OUT`)."""
    summarize(
        s,
        s_q,
        p,
        o,
        cu[CU.R_REF : CU.R_REF + MAT3].reshape(3, 3),
        cu[CU.P_REF : CU.P_REF + VEC3],
        cu[CU.HALL : CU.HALL + VEC3],
        cu[CU.MAGNET : CU.MAGNET + VEC3],
        cu[CU.MOMENT : CU.MOMENT + VEC3],
        res,
    )
    world = cu[CU.WORLD] != 0.0
    for i in range(SPATIAL):
        out[OUT.CONTACT_WRENCH + i] = res[RES.WRENCH_A + i]
        out[OUT.SENSOR_WRENCH + i] = res[RES.WRENCH_S + i]
    for b in range(2):
        if world:
            _to_world(
                cu,
                o[O.MOUNT_WRENCH + 3 * b : O.MOUNT_WRENCH + 3 * b + 3],
                out,
                OUT.MOUNT_WRENCH + 3 * b,
            )
        else:
            for i in range(3):
                out[OUT.MOUNT_WRENCH + 3 * b + i] = o[O.MOUNT_WRENCH + 3 * b + i]
    for i in range(SPATIAL):
        out[OUT.MOUNT_STIFFNESS + i] = cu[CU.K6 + i]
        out[OUT.MOUNT_DAMPING + i] = cu[CU.C6 + i]
    out[OUT.PENETRATION] = o[O.MAX_DEPTH]
    out[OUT.COUNT] = o[O.COUNT]
    for i in range(3):
        out[OUT.REL_POS + i] = res[RES.REL_POS + i]
    # 90-degree symmetry (numba's float % follows Python's sign convention)
    out[OUT.REL_YAW] = (res[RES.REL_YAW] + math.pi / 4.0) % (math.pi / 2.0) - math.pi / 4.0
    out[OUT.REL_TILT] = res[RES.REL_TILT]
    out[OUT.LATERAL_ERROR] = math.hypot(res[RES.REL_POS], res[RES.REL_POS + 1])
    out[OUT.SEAT_DEPTH] = res[RES.REL_POS + 2]
    Rw = np.empty((3, 3))
    q = np.empty(4)
    cpsi, spsi = math.cos(res[RES.C_YAW]), math.sin(res[RES.C_YAW])
    Rc = np.empty((3, 3))
    Rc[0, 0], Rc[0, 1], Rc[0, 2] = cpsi, -spsi, 0.0
    Rc[1, 0], Rc[1, 1], Rc[1, 2] = spsi, cpsi, 0.0
    Rc[2, 0], Rc[2, 1], Rc[2, 2] = 0.0, 0.0, 1.0
    if world:
        for i in range(3):
            for j in range(3):
                ri = CU.R_W + 3 * i
                Rw[i, j] = (
                    cu[ri] * res[RES.R_A + j]
                    + cu[ri + 1] * res[RES.R_A + 3 + j]
                    + cu[ri + 2] * res[RES.R_A + 3 * 2 + j]
                )
        _to_world(cu, res[RES.X_A : RES.X_A + 3], out, OUT.ACTIVE_POS)
        _to_world(cu, res[RES.C_POS : RES.C_POS + 3], out, OUT.CHASSIS_POS)
        for i in range(3):
            out[OUT.ACTIVE_POS + i] += cu[CU.P_W + i]
            out[OUT.CHASSIS_POS + i] += cu[CU.P_W + i]
        _to_world(cu, res[RES.V_A : RES.V_A + 3], out, OUT.ACTIVE_TWIST)
        _to_world(cu, s[S.W : S.W + 3], out, OUT.ACTIVE_TWIST + WR.TX)
    else:
        for i in range(3):
            for j in range(3):
                Rw[i, j] = res[RES.R_A + 3 * i + j]
            out[OUT.ACTIVE_POS + i] = res[RES.X_A + i]
            out[OUT.CHASSIS_POS + i] = res[RES.C_POS + i]
            out[OUT.ACTIVE_TWIST + i] = res[RES.V_A + i]
            out[OUT.ACTIVE_TWIST + WR.TX + i] = s[S.W + i]
    quat_of(Rw, q)
    for i in range(4):
        out[OUT.ACTIVE_QUAT + i] = q[i]
    # chassis (C) orientation in world: R_w Rc
    if world:
        for i in range(3):
            for j in range(3):
                ri = CU.R_W + 3 * i
                Rw[i, j] = cu[ri] * Rc[0, j] + cu[ri + 1] * Rc[1, j] + cu[ri + 2] * Rc[2, j]
    else:
        for i in range(3):
            for j in range(3):
                Rw[i, j] = Rc[i, j]
    quat_of(Rw, q)
    for i in range(4):
        out[OUT.CHASSIS_QUAT + i] = q[i]
    out[OUT.CHASSIS_OFFSET] = res[RES.C_POS]
    out[OUT.CHASSIS_OFFSET + 1] = res[RES.C_POS + 1]
    out[OUT.CHASSIS_OFFSET + 2] = res[RES.C_YAW]
    if p[P.CHASSIS] != 0.0:
        out[OUT.CHASSIS_TWIST] = s_q[Q.VX]
        out[OUT.CHASSIS_TWIST + 1] = s_q[Q.VY]
        out[OUT.CHASSIS_TWIST + 2] = s_q[Q.WZ]
        out[OUT.CHASSIS_STUCK] = s_q[Q.STUCK]
    else:
        out[OUT.CHASSIS_TWIST] = out[OUT.CHASSIS_TWIST + 1] = out[OUT.CHASSIS_TWIST + 2] = 0.0
        out[OUT.CHASSIS_STUCK] = 1.0
    out[OUT.SUBSTEPS] = o[O.SUBSTEPS]
    out[OUT.LIMITED] = o[O.IMPACT_SUBSTEPS]
    out[OUT.HALL] = res[RES.HALL]
    out[OUT.DOCKED] = 1.0 if res[RES.HALL] >= cu[CU.B_DOCKED] else 0.0
    out[OUT.SLEEPING] = fl[FL.SLEEPING]


@njit(cache=True)
def unit_init(inp, cu, us, last_in, s, s_q, mvec, fl, p, o, res, out):
    """The unit's ``initialize``: body at the mount, mount set, outputs. False for a
    zero quaternion."""
    if not _place_at_mount(inp, cu, s, fl):
        return False
    if not _apply_inputs(inp, cu, us, last_in, mvec):
        return False
    pack_outputs(s, s_q, p, o, fl, cu, res, out)
    return True


@njit(cache=True)
def unit_step(
    inp,
    cu,
    us,
    last_in,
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
    res,
    out,
):
    """The unit's ``do_step``. Returns 0 (outputs in ``out``), 1 (asleep: outputs
    unchanged), -1 (non-finite state: discard), -2 (zero mount quaternion)."""
    if us[US.FIRST] != 0.0 and cu[CU.START_AT_MOUNT] != 0.0:
        if not _place_at_mount(inp, cu, s, fl):
            return -2
        us[US.INPUT_VALID] = 0.0
    us[US.FIRST] = 0.0
    if not _apply_inputs(inp, cu, us, last_in, mvec):
        return -2
    code = step_model(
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
    )
    if code < 0:
        return code
    if code == 0:
        pack_outputs(s, s_q, p, o, fl, cu, res, out)
    return code


@njit(cache=True)
def unit_kernel(
    t,
    h,
    x,
    i_in,
    i_out,
    cu,
    us,
    last_in,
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
    substep,
    sleep,
    o,
    dep,
    nrm,
    cpt,
    cm,
    claw,
    res,
    out,
):
    """:func:`unit_step` over the unit's value array ``x`` (the compiled execution,
    :mod:`oisi_verif.cosim.compiled`): inputs from ``x[i_in:]``, outputs into
    ``x[i_out:]``. Returns 0 (stepped, or asleep), 2 (non-finite state: discard) or 3
    (zero mount quaternion)."""
    code = unit_step(
        x[i_in : i_in + N_IN],
        cu,
        us,
        last_in,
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
        res,
        out,
    )
    if code == 0:
        x[i_out : i_out + N_OUT] = out
    elif code == -1:
        return 2
    elif code == -2:
        return 3
    return 0
