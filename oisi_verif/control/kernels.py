"""Compiled (numba) kernels of the control laws: the arithmetic between Pinocchio calls.

The laws are stated (and unit-tested against these kernels) in :mod:`.laws`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..arm.kernels import dls_step, log3, quat_wxyz_of
from ..cosim.kernel import CONTINUE, OK
from ..linalg import cholesky, cholesky_solve

__all__ = [
    "impedance_torque",
    "impedance_feed",
    "compliant_cycle",
    "compliant_update",
    "exp3",
    "feed_state",
    "ik_cycle",
    "compliant_unit_kernel",
    "impedance_unit_kernel",
]


@njit(cache=True)
def exp3(w, out):
    """Rotation matrix of the rotation vector w (Rodrigues)."""
    th = math.sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2])
    if th < 1e-9:
        a, b = 1.0 - th * th / 6.0, 0.5
    else:
        a, b = math.sin(th) / th, (1.0 - math.cos(th)) / (th * th)
    x, y, z = w[0], w[1], w[2]
    out[0, 0] = 1.0 - b * (y * y + z * z)
    out[0, 1] = -a * z + b * x * y
    out[0, 2] = a * y + b * x * z
    out[1, 0] = a * z + b * x * y
    out[1, 1] = 1.0 - b * (x * x + z * z)
    out[1, 2] = -a * x + b * y * z
    out[2, 0] = -a * y + b * x * z
    out[2, 1] = a * x + b * y * z
    out[2, 2] = 1.0 - b * (x * x + y * y)


@njit(cache=True)
def _spd_inverse(A, out):
    """Inverse of the symmetric positive definite matrix A (Cholesky; A is overwritten)."""
    n = A.shape[0]
    cholesky(A)
    col = np.empty(n)
    y = np.empty(n)
    for c in range(n):
        for i in range(n):
            col[i] = 1.0 if i == c else 0.0
        cholesky_solve(A, col, y)
        for i in range(n):
            out[i, c] = y[i]


@njit(cache=True)
def impedance_torque(J, Minv, p, R, ref, q, dq, q_rest, K, zeta, k_null, d_null, g, tau, D):
    """tau = J^T (K e + D (v_d - J dq)) + g + N (k_null (q_rest - q) - d_null dq).

    ``ref`` = p_d (3), R_d row-major (9), v_d (3), w_d (3); ``Minv`` the inverse inertia
    (only its upper triangle is read, as Pinocchio fills it); e = (p_d - p,
    log(R_d R^T)); D_i = 2 zeta sqrt(K_i Lambda_ii), Lambda = (J M^-1 J^T)^-1;
    N = I - J^T Jbar^T, Jbar = M^-1 J^T Lambda. Writes ``tau`` and ``D``. Explicit loops
    (no temporaries from ``@``): this runs at every 1 ms control cycle.
    """
    n = q.shape[0]
    JM = np.empty((6, n))  # J M^-1
    for a in range(6):
        for j in range(n):
            s = 0.0
            for k in range(n):
                mkj = Minv[k, j] if k <= j else Minv[j, k]
                s += J[a, k] * mkj
            JM[a, j] = s
    A = np.empty((6, 6))
    for a in range(6):
        for b in range(a, 6):
            s = 0.0
            for k in range(n):
                s += JM[a, k] * J[b, k]
            A[a, b] = s
            A[b, a] = s
    Lam = np.empty((6, 6))
    _spd_inverse(A, Lam)
    Rd = np.empty((3, 3))
    Rerr = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            Rd[i, j] = ref[3 + 3 * i + j]
    for i in range(3):
        for j in range(3):
            Rerr[i, j] = Rd[i, 0] * R[j, 0] + Rd[i, 1] * R[j, 1] + Rd[i, 2] * R[j, 2]
    w = np.empty(3)
    log3(Rerr, w)
    F = np.empty(6)
    for a in range(6):
        tw = 0.0
        for k in range(n):
            tw += J[a, k] * dq[k]
        D[a] = 2.0 * zeta * math.sqrt(K[a] * Lam[a, a])
        if a < 3:
            F[a] = K[a] * (ref[a] - p[a]) + D[a] * (ref[12 + a] - tw)
        else:
            F[a] = K[a] * w[a - 3] + D[a] * (ref[12 + a] - tw)
    for i in range(n):
        s = g[i]
        for a in range(6):
            s += J[a, i] * F[a]
        tau[i] = s
    if k_null != 0.0 or d_null != 0.0:
        u = np.empty(n)
        for i in range(n):
            u[i] = k_null * (q_rest[i] - q[i]) - d_null * dq[i]
        # N u = u - J^T (Jbar^T u), Jbar^T u = Lambda (J M^-1 u)
        z = np.empty(6)
        for a in range(6):
            s = 0.0
            for k in range(n):
                s += JM[a, k] * u[k]
            z[a] = s
        for i in range(n):
            s = 0.0
            for a in range(6):
                ya = 0.0
                for b in range(6):
                    ya += Lam[a, b] * z[b]
                s += J[a, i] * ya
            tau[i] += u[i] - s


@njit(cache=True)
def feed_state(t, t_feed, v, ta, tend):
    """(depth [m], speed [m/s]) of the trapezoidal feed at time t: 0 before t_feed,
    ramp over ``ta``, cruise at ``v``, ramp down to rest at t_feed + ``tend`` (the exact
    integral of the speed; :meth:`~.trajectory.ApproachPlan.feed_depth`)."""
    tf = t - t_feed
    if tf <= 0.0:
        return 0.0, 0.0
    if tf >= tend:
        speed = 0.0
    elif ta > 0.0 and tf < ta:
        speed = v * tf / ta
    elif ta > 0.0 and tf > tend - ta:
        speed = v * (tend - tf) / ta
    else:
        speed = v
    tf = min(tf, tend)
    if ta == 0.0:
        return v * tf, speed
    d = 0.5 * v * min(tf, ta) ** 2 / ta
    if tf > ta:
        d += v * (min(tf, tend - ta) - ta)
    if tf > tend - ta:
        r = tend - tf
        d += 0.5 * v * ta - 0.5 * v * r * r / ta
    return d, speed


@njit(cache=True)
def pose_out(p, R, out):
    """out[0:3] = p [m], out[3:7] = the quaternion (w, x, y, z) of R: a pose output."""
    for i in range(3):
        out[i] = p[i]
    qt = np.empty(4)
    quat_wxyz_of(R, qt)
    for i in range(4):
        out[3 + i] = qt[i]


@njit(cache=True)
def impedance_feed(
    J, Minv, p, R, x, i_dq, t, plan, q_rest, K, zeta, k_null, d_null, g, tau, D, out
):
    """One impedance cycle in the feed phase of the approach plan.

    ``x``: the controller's input block, q at 0 and dq at ``i_dq``; ``plan`` = t_feed,
    v_feed, t_acc, feed duration, p_standoff (3), z_T (3), R_dock (9, row-major). The
    reference is p_d = p_standoff - depth(t) z_T, R_d = R_dock, v_d = -speed(t) z_T,
    w_d = 0 (:func:`feed_state`); then :func:`impedance_torque`. ``out`` = p_d (3), the
    quaternion (w, x, y, z) of R_d (4)."""
    n = tau.shape[0]
    depth, speed = feed_state(t, plan[0], plan[1], plan[2], plan[3])
    ref = np.zeros(18)
    for i in range(3):
        ref[i] = plan[4 + i] - depth * plan[7 + i]
        ref[12 + i] = -speed * plan[7 + i]
    for k in range(9):
        ref[3 + k] = plan[10 + k]
    impedance_torque(
        J, Minv, p, R, ref, x[0:n], x[i_dq : i_dq + n], q_rest, K, zeta, k_null, d_null, g, tau, D
    )
    Rd = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            Rd[i, j] = plan[10 + 3 * i + j]
    pose_out(ref, Rd, out)


@njit(cache=True)
def compliant_cycle(
    F_r,
    scale,
    K_f,
    K_c,
    K_c_rot,
    F_d,
    p_d,
    R_d,
    q,
    J,
    p,
    R,
    lam2,
    q_min,
    q_max,
    tol_pos,
    tol_rot,
    q_new,
    e,
    out,
):
    """One cycle of the compliant controller in the docking phase: eqs 6-7
    (:func:`compliant_update`) on the set-point (p_d, R_d), then :func:`ik_cycle` with
    phase 1. Returns 0 (``out`` filled) or 1 (more IK iterations needed from ``q_new``)."""
    compliant_update(p_d, R_d, F_r, scale, K_f, K_c, K_c_rot, F_d)
    return ik_cycle(p_d, R_d, q, J, p, R, lam2, q_min, q_max, tol_pos, tol_rot, q_new, e, 1.0, out)


@njit(cache=True)
def ik_cycle(p_d, R_d, q, J, p, R, lam2, q_min, q_max, tol_pos, tol_rot, q_new, e, phase, out):
    """One damped-least-squares IK step towards (p_d, R_d) from the previous joint
    set-point ``q`` (J, p, R: the tool Jacobian and pose at q;
    :func:`~oisi_verif.arm.kernels.dls_step`), accepted as in
    ``_JointSetpointController._solve``: an error at q within the tolerances keeps q; one
    below 0.1 mm / 1 mrad takes the step (q <- q_new). Then ``out`` = p_d (3), quaternion
    of R_d (4), ``phase``, q (n) and 0 is returned; otherwise 1 (more iterations needed
    from ``q_new``)."""
    ep, er = dls_step(q, J, p, R, p_d, R_d, lam2, q_min, q_max, q_new, e)
    if not (ep <= tol_pos and er <= tol_rot):
        if ep < 1e-4 and er < 1e-3:
            for i in range(q.shape[0]):
                q[i] = q_new[i]
        else:
            return 1
    pose_out(p_d, R_d, out)
    out[7] = phase
    for i in range(q.shape[0]):
        out[8 + i] = q[i]
    return 0


@njit(cache=True)
def compliant_update(p_d, R_d, F_r, scale, K_f, K_c, K_c_rot, F_d):
    """Eqs 6-7 in place: Delta x = (F_r S - F_d) K_f + F_r (I - S) K_c in the tool frame
    (S selects tool z, F_d,vec = (0, 0, -scale F_d, 0, 0, 0)), then p_d += R_d Delta p and
    R_d <- R_d exp(Delta theta)."""
    dp = np.empty(3)
    dp[0] = K_c * F_r[0]
    dp[1] = K_c * F_r[1]
    dp[2] = K_f * (F_r[2] + scale * F_d)
    dth = np.empty(3)
    for i in range(3):
        dth[i] = K_c_rot * F_r[3 + i]
    for i in range(3):
        p_d[i] += R_d[i, 0] * dp[0] + R_d[i, 1] * dp[1] + R_d[i, 2] * dp[2]
    E = np.empty((3, 3))
    exp3(dth, E)
    Rn = R_d @ E
    for i in range(3):
        for j in range(3):
            R_d[i, j] = Rn[i, j]


@njit(cache=True)
def compliant_unit_kernel(
    t,
    h,
    x,
    i_F,
    i_xd,
    flag,
    scale,
    K_f,
    K_c,
    K_c_rot,
    F_d,
    p_d,
    R_d,
    q,
    J,
    p,
    R,
    lam2,
    q_min,
    q_max,
    tol_pos,
    tol_rot,
    q_new,
    e,
    out,
):
    """A cycle of the compliant controller over its value array ``x`` (both executions,
    :mod:`oisi_verif.cosim.kernel`), by ``flag[0]``: 1 docking phase,
    :func:`compliant_cycle` on F_r = ``x[i_F:i_F + 6]``; 2 transfer, :func:`ik_cycle`
    towards the plan's (p_d, R_d) set beforehand. Outputs x_d, phase and q_d into
    ``x[i_xd:i_xd + 15]``. Returns CONTINUE when the IK step needs more iterations (they
    run in Python), else OK."""
    if flag[0] == 1:
        c = compliant_cycle(
            x[i_F : i_F + 6],
            scale[0],
            K_f,
            K_c,
            K_c_rot,
            F_d,
            p_d,
            R_d,
            q,
            J,
            p,
            R,
            lam2,
            q_min,
            q_max,
            tol_pos,
            tol_rot,
            q_new,
            e,
            out,
        )
    else:
        c = ik_cycle(p_d, R_d, q, J, p, R, lam2, q_min, q_max, tol_pos, tol_rot, q_new, e, 0.0, out)
    if c:
        return CONTINUE
    x[i_xd : i_xd + 15] = out
    return OK


@njit(cache=True)
def position_unit_kernel(
    t, h, x, i_xd, phase, p_d, R_d, q, J, p, R, lam2, q_min, q_max, tol_pos, tol_rot, q_new, e, out
):
    """A cycle of the position controller over its value array ``x`` (both executions):
    one :func:`ik_cycle` towards the plan's (p_d, R_d) set beforehand, ``phase[0]`` the
    phase. Outputs x_d, phase and q_d into ``x[i_xd:i_xd + 15]``. Returns CONTINUE when
    the IK step needs more iterations (they run in Python), else OK."""
    if ik_cycle(
        p_d, R_d, q, J, p, R, lam2, q_min, q_max, tol_pos, tol_rot, q_new, e, float(phase[0]), out
    ):
        return CONTINUE
    x[i_xd : i_xd + 15] = out
    return OK


@njit(cache=True)
def impedance_unit_kernel(
    t,
    h,
    x,
    i_xd,
    i_tau,
    i_phase,
    flag,
    xq,
    i_dq,
    J,
    Minv,
    p,
    R,
    plan,
    ref,
    R_ref,
    q_rest,
    K,
    zeta,
    k_null,
    d_null,
    g,
    tau,
    last_D,
    xd,
):
    """A cycle of the impedance controller over its value array ``x`` (both executions,
    :mod:`oisi_verif.cosim.kernel`), from the measured (q, dq) ``xq`` and Pinocchio's
    terms at q computed beforehand, by ``flag[0]``: 1 feed phase, :func:`impedance_feed`;
    2 transfer, :func:`impedance_torque` towards the plan's reference ``ref`` (p_d, R_d
    row-major, v_d, w_d; R_d also as ``R_ref``). Outputs x_d, phase and tau into ``x``;
    returns OK."""
    n = tau.shape[0]
    if flag[0] == 1:
        impedance_feed(
            J,
            Minv,
            p,
            R,
            xq,
            i_dq,
            t + h,
            plan,
            q_rest,
            K,
            zeta,
            k_null,
            d_null,
            g,
            tau,
            last_D,
            xd,
        )
        x[i_phase] = 1.0
    else:
        impedance_torque(
            J,
            Minv,
            p,
            R,
            ref,
            xq[0:n],
            xq[i_dq : i_dq + n],
            q_rest,
            K,
            zeta,
            k_null,
            d_null,
            g,
            tau,
            last_D,
        )
        pose_out(ref, R_ref, xd)
        x[i_phase] = 0.0
    x[i_xd : i_xd + 7] = xd
    x[i_tau : i_tau + 7] = tau
    return OK
