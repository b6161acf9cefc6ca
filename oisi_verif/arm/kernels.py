"""Small compiled (numba) kernels for the 1 kHz hot paths of the arm and its controllers.

Pinocchio does the dynamics and the Jacobians; these kernels only replace the numpy glue
between its calls, where a handful of 3- and 6-vector operations cost more in Python
call overhead (about 1 us each) than in arithmetic. Each kernel has a plain-numpy
reference it is tested against (``tests/arm/test_kernels.py``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..cosim.kernel import CODE_BITS, OK, REPORT
from ..linalg import cholesky, cholesky_solve

__all__ = ["quat_wxyz_of", "log3", "dls_step"]


@njit(cache=True)
def quat_wxyz_of(R, out):
    """Unit quaternion (w, x, y, z), w >= 0, of the rotation matrix R (Shepperd's method)."""
    tr = R[0, 0] + R[1, 1] + R[2, 2]
    if tr > 0.0:
        s = math.sqrt(tr + 1.0) * 2.0
        w = 0.25 * s
        x = (R[2, 1] - R[1, 2]) / s
        y = (R[0, 2] - R[2, 0]) / s
        z = (R[1, 0] - R[0, 1]) / s
    elif R[0, 0] > R[1, 1] and R[0, 0] > R[2, 2]:
        s = math.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2]) * 2.0
        w = (R[2, 1] - R[1, 2]) / s
        x = 0.25 * s
        y = (R[0, 1] + R[1, 0]) / s
        z = (R[0, 2] + R[2, 0]) / s
    elif R[1, 1] > R[2, 2]:
        s = math.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2]) * 2.0
        w = (R[0, 2] - R[2, 0]) / s
        x = (R[0, 1] + R[1, 0]) / s
        y = 0.25 * s
        z = (R[1, 2] + R[2, 1]) / s
    else:
        s = math.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1]) * 2.0
        w = (R[1, 0] - R[0, 1]) / s
        x = (R[0, 2] + R[2, 0]) / s
        y = (R[1, 2] + R[2, 1]) / s
        z = 0.25 * s
    n = math.sqrt(w * w + x * x + y * y + z * z)
    if w < 0.0:
        n = -n
    out[0] = w / n
    out[1] = x / n
    out[2] = y / n
    out[3] = z / n


@njit(cache=True)
def log3(R, out):
    """Rotation vector [rad] of the rotation matrix R (angle in [0, pi])."""
    c = 0.5 * (R[0, 0] + R[1, 1] + R[2, 2] - 1.0)
    c = min(1.0, max(-1.0, c))
    th = math.acos(c)
    vx = R[2, 1] - R[1, 2]
    vy = R[0, 2] - R[2, 0]
    vz = R[1, 0] - R[0, 1]
    if th < 1e-6:
        k = 0.5 + th * th / 12.0
    elif th < math.pi - 1e-4:
        k = th / (2.0 * math.sin(th))
    else:
        # near pi: the axis from the symmetric part B = (R + R^T)/2 - cos(th) I
        # = (1 - cos th) a a^T, its sign from the antisymmetric part (2 sin(th) a)
        kk = 0
        if R[1, 1] > R[kk, kk]:
            kk = 1
        if R[2, 2] > R[kk, kk]:
            kk = 2
        one_c = 1.0 - c
        bkk = R[kk, kk] - c
        s = math.sqrt(max(bkk * one_c, 1e-300))
        a0 = (0.5 * (R[0, kk] + R[kk, 0]) - (c if kk == 0 else 0.0)) / s
        a1 = (0.5 * (R[1, kk] + R[kk, 1]) - (c if kk == 1 else 0.0)) / s
        a2 = (0.5 * (R[2, kk] + R[kk, 2]) - (c if kk == 2 else 0.0)) / s
        if a0 * vx + a1 * vy + a2 * vz < 0.0:
            a0, a1, a2 = -a0, -a1, -a2
        n = math.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
        out[0] = th * a0 / n
        out[1] = th * a1 / n
        out[2] = th * a2 / n
        return
    out[0] = k * vx
    out[1] = k * vy
    out[2] = k * vz


@njit(cache=True)
def dls_step(q, J, p, R, p_d, R_d, lam2, q_min, q_max, q_out, e):
    """One damped-least-squares IK step.

    e = (p_d - p, log(R_d R^T)); q_out = clip(q + J^T (J J^T + lam2 I)^-1 e). Writes the
    error at q into ``e`` and returns (|e_pos| [m], |e_rot| [rad]). Explicit loops and a
    6 x 6 Cholesky solve (no BLAS/LAPACK calls: this runs every control cycle).
    """
    n = q.shape[0]
    Rerr = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            Rerr[i, j] = R_d[i, 0] * R[j, 0] + R_d[i, 1] * R[j, 1] + R_d[i, 2] * R[j, 2]
    w = np.empty(3)
    log3(Rerr, w)
    for i in range(3):
        e[i] = p_d[i] - p[i]
        e[3 + i] = w[i]
    A = np.empty((6, 6))
    for a in range(6):
        for b in range(a + 1):
            s = 0.0
            for k in range(n):
                s += J[a, k] * J[b, k]
            A[a, b] = s
        A[a, a] += lam2
    # A = L L^T, then y = A^-1 e
    cholesky(A)
    y = np.empty(6)
    cholesky_solve(A, e, y)
    for i in range(n):
        s = q[i]
        for a in range(6):
            s += J[a, i] * y[a]
        q_out[i] = min(q_max[i], max(q_min[i], s))
    return (
        math.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]),
        math.sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5]),
    )


# ------------------------------------------------------------- arm integration glue
@njit(cache=True)
def joint_torque(servo, kp, kd, q_d, q, dq, g, tau_cmd, tmax, damping, tau, net):
    """Applied torque ``tau`` and net torque ``net`` = tau - damping dq [N m].

    ``servo``: tau = kp (q_d - q) - kd dq + g (kp, kd matrices; g the gravity feed-forward,
    zeros when off), else tau = tau_cmd; then clipped to +/- tmax. Returns the bit mask of
    the joints that were clipped."""
    n = q.shape[0]
    mask = 0
    for i in range(n):
        if servo:
            s = g[i]
            for j in range(n):
                s += kp[i, j] * (q_d[j] - q[j]) - kd[i, j] * dq[j]
        else:
            s = tau_cmd[i]
        if s > tmax[i]:
            s = tmax[i]
            mask |= 1 << i
        elif s < -tmax[i]:
            s = -tmax[i]
            mask |= 1 << i
        tau[i] = s
        net[i] = s - damping[i] * dq[i]
    return mask


@njit(cache=True)
def rk_stage(q, dq, v, a, c, q_s, v_s):
    """q_s = q + c v, v_s = dq + c a (one Runge-Kutta stage point)."""
    for i in range(q.shape[0]):
        q_s[i] = q[i] + c * v[i]
        v_s[i] = dq[i] + c * a[i]


@njit(cache=True)
def rk4_combine(q, dq, v2, v3, v4, a1, a2, a3, a4, h, q_out, dq_out):
    """Classical RK4 update of (q, dq) from the four stages."""
    k = h / 6.0
    for i in range(q.shape[0]):
        q_out[i] = q[i] + k * (dq[i] + 2.0 * (v2[i] + v3[i]) + v4[i])
        dq_out[i] = dq[i] + k * (a1[i] + 2.0 * (a2[i] + a3[i]) + a4[i])


@njit(cache=True)
def euler_update(q, dq, a, h):
    """Semi-implicit Euler in place: dq += h a; q += h dq."""
    for i in range(q.shape[0]):
        dq[i] += h * a[i]
        q[i] += h * dq[i]


@njit(cache=True)
def joint_stops(q, dq, q_min, q_max):
    """Inelastic joint stops in place: q back on the limit, velocity into it cancelled.
    Returns the bit mask of the joints on a stop."""
    mask = 0
    for i in range(q.shape[0]):
        if q[i] < q_min[i]:
            q[i] = q_min[i]
            if dq[i] < 0.0:
                dq[i] = 0.0
            mask |= 1 << i
        elif q[i] > q_max[i]:
            q[i] = q_max[i]
            if dq[i] > 0.0:
                dq[i] = 0.0
            mask |= 1 << i
    return mask


@njit(cache=True)
def over_mask(x, limit):
    """Bit mask of |x_i| > limit_i."""
    mask = 0
    for i in range(x.shape[0]):
        if abs(x[i]) > limit[i]:
            mask |= 1 << i
    return mask


@njit(cache=True)
def joint7_force(R, wrench, t_tool, t_s, out):
    """External wrench -> the spatial force on joint 7 in its own frame (Pinocchio's fext).

    ``wrench`` = (f, tau) acting on the tool, world axes, about the point t_s z_tool from
    the tool origin (t_s = 0: the tool origin; t_s = -0.086: the sensor origin). Joint 7
    and the tool share their axes R; t_tool is the tool origin in joint 7.
    f_7 = R^T f; tau_7 = R^T (tau + (t_s z) x f) + t_tool x f_7."""
    f = wrench[0:3]
    rz0, rz1, rz2 = t_s * R[0, 2], t_s * R[1, 2], t_s * R[2, 2]
    tx = wrench[3] + rz1 * f[2] - rz2 * f[1]
    ty = wrench[4] + rz2 * f[0] - rz0 * f[2]
    tz = wrench[5] + rz0 * f[1] - rz1 * f[0]
    f7 = np.empty(3)
    for i in range(3):
        f7[i] = R[0, i] * f[0] + R[1, i] * f[1] + R[2, i] * f[2]
        out[i] = f7[i]
    for i in range(3):
        out[3 + i] = R[0, i] * tx + R[1, i] * ty + R[2, i] * tz
    out[3] += t_tool[1] * f7[2] - t_tool[2] * f7[1]
    out[4] += t_tool[2] * f7[0] - t_tool[0] * f7[2]
    out[5] += t_tool[0] * f7[1] - t_tool[1] * f7[0]


@njit(cache=True)
def pack_arm_outputs_jac(q, dq, tau, p, R, J, t_s, out):
    """``pack_arm_outputs`` with the twist J dq from the tool Jacobian (no acceleration)."""
    twist = np.zeros(6)
    acc = np.zeros(6)
    for a in range(6):
        s = 0.0
        for j in range(q.shape[0]):
            s += J[a, j] * dq[j]
        twist[a] = s
    pack_arm_outputs(q, dq, tau, p, R, twist, acc, t_s, out)


@njit(cache=True)
def arm_unit_substep(
    x, position, first, q, dq, Mu, nle, g, P, Jt, R, t_s, hs, e, u, tau, ddq, Js, A
):
    """:func:`euler_substep` on the arm unit's input block ``x`` = tau (n), q_d (n),
    wrench_ext (6), its stiffness (6) and damping (6); ``first``: the first substep of a
    step (the departures e, u start from zero). Returns the masks of ``euler_substep``,
    plus 1 << 24 when the new state is not finite."""
    n = q.shape[0]
    if first:
        for a in range(6):
            e[a] = 0.0
            u[a] = 0.0
    cmd = x[n : 2 * n] if position else x[0:n]
    m = euler_substep(
        q,
        dq,
        Mu,
        nle,
        g,
        cmd,
        position,
        P,
        Jt,
        R,
        t_s,
        x[2 * n : 2 * n + 6],
        x[2 * n + 6 : 2 * n + 12],
        x[2 * n + 12 : 2 * n + 18],
        hs,
        e,
        u,
        tau,
        ddq,
        Js,
        A,
    )
    for i in range(n):
        if not (math.isfinite(q[i]) and math.isfinite(dq[i])):
            m |= 1 << 24
    return m


@njit(cache=True)
def pack_arm_outputs(q, dq, tau, p, R, twist, acc, t_s, out):
    """The arm unit's 53 contiguous outputs: q, dq, tau (7 each), tool position (3),
    quaternion w,x,y,z (4), twist (6), acceleration (6), sensor position (3), quaternion
    (4), twist (6); the sensor origin is t_s along the tool z from the tool origin."""
    n = q.shape[0]
    for i in range(n):
        out[i] = q[i]
        out[n + i] = dq[i]
        out[2 * n + i] = tau[i]
    k = 3 * n
    qt = np.empty(4)
    quat_wxyz_of(R, qt)
    r = np.empty(3)
    for i in range(3):
        out[k + i] = p[i]
        r[i] = t_s * R[i, 2]
    for i in range(4):
        out[k + 3 + i] = qt[i]
        out[k + 22 + i] = qt[i]
    for i in range(6):
        out[k + 7 + i] = twist[i]
        out[k + 13 + i] = acc[i]
    for i in range(3):
        out[k + 19 + i] = p[i] + r[i]
    w0, w1, w2 = twist[3], twist[4], twist[5]
    out[k + 26] = twist[0] + w1 * r[2] - w2 * r[1]
    out[k + 27] = twist[1] + w2 * r[0] - w0 * r[2]
    out[k + 28] = twist[2] + w0 * r[1] - w1 * r[0]
    out[k + 29] = w0
    out[k + 30] = w1
    out[k + 31] = w2


@njit(cache=True)
def _sensor_jacobian(Jt, R, t_s, Js):
    """J_s = [[I, -[r]x], [0, I]] J_t, r = t_s z_tool: the Jacobian of the point s at t_s
    along the tool z from the tool origin (world axes)."""
    n = Jt.shape[1]
    r0, r1, r2 = t_s * R[0, 2], t_s * R[1, 2], t_s * R[2, 2]
    for j in range(n):
        wx, wy, wz = Jt[3, j], Jt[4, j], Jt[5, j]
        Js[0, j] = Jt[0, j] + wy * r2 - wz * r1  # v_s = v + w x r
        Js[1, j] = Jt[1, j] + wz * r0 - wx * r2
        Js[2, j] = Jt[2, j] + wx * r1 - wy * r0
        Js[3, j] = wx
        Js[4, j] = wy
        Js[5, j] = wz


@njit(cache=True)
def _coupled_wrench(R, W, k_d, c_d, hs, e, u, Gw, Wc):
    """The wrench of the interface-Jacobian coupling (:func:`euler_substep`): Wc = W -
    K_w e - G_w u and G_w = C_w + hs K_w (world axes) into ``Gw``; Wc = W and Gw left at
    zero when k_d = c_d = 0. Returns whether the wrench is coupled."""
    coupled = False
    for a in range(6):
        if k_d[a] != 0.0 or c_d[a] != 0.0:
            coupled = True
    for a in range(6):
        Wc[a] = W[a]
    if coupled:
        Kw = np.zeros((6, 6))
        for b in range(2):
            o = 3 * b
            for i in range(3):
                for j in range(3):
                    kk = 0.0
                    gg = 0.0
                    for a in range(3):
                        ra = R[i, a] * R[j, a]
                        kk += ra * k_d[o + a]
                        gg += ra * (c_d[o + a] + hs * k_d[o + a])
                    Kw[o + i, o + j] = kk
                    Gw[o + i, o + j] = gg
        for i in range(6):
            for j in range(6):
                Wc[i] -= Kw[i, j] * e[j] + Gw[i, j] * u[j]
    return coupled


@njit(cache=True)
def _coupling_advance(Js, ddq, hs, e, u):
    """The departures after the substep: u += J_s hs ddq, e += hs u."""
    n = Js.shape[1]
    for a in range(6):
        s = 0.0
        for j in range(n):
            s += Js[a, j] * hs * ddq[j]
        u[a] += s
        e[a] += hs * u[a]


@njit(cache=True)
def _assemble(Mu, Js, Gw, coupled, hs, A):
    """A = M + hs J_s^T G_w J_s (both triangles; M from the upper triangle of ``Mu``)."""
    n = Mu.shape[0]
    for i in range(n):
        for j in range(i, n):
            acc = 0.0
            if coupled:
                for a in range(6):
                    ga = 0.0
                    for b in range(6):
                        ga += Gw[a, b] * Js[b, j]
                    acc += Js[a, i] * ga
            A[i, j] = Mu[i, j] + hs * acc
            A[j, i] = A[i, j]


@njit(cache=True)
def _wrench_terms(Mu, Jt, R, t_s, W, k_d, c_d, hs, e, u, rhs, Js, A):
    """The wrench terms of :func:`euler_substep` and :func:`elastic_substep`: J_s into
    ``Js``, rhs += J_s^T (W - K_w e - G_w u) and A = M + hs J_s^T G_w J_s
    (:func:`_coupled_wrench`, :func:`_assemble`). Returns whether the wrench is coupled."""
    n = rhs.shape[0]
    _sensor_jacobian(Jt, R, t_s, Js)
    Wc = np.empty(6)
    Gw = np.zeros((6, 6))
    coupled = _coupled_wrench(R, W, k_d, c_d, hs, e, u, Gw, Wc)
    for i in range(n):
        s = rhs[i]
        for a in range(6):
            s += Js[a, i] * Wc[a]
        rhs[i] = s
    _assemble(Mu, Js, Gw, coupled, hs, A)
    return coupled


@njit(cache=True)
def _substep_end(coupled, Js, ddq, hs, e, u, q, dq, q_min, q_max, dq_max):
    """The end of :func:`euler_substep` and :func:`elastic_substep` after the state
    update: the coupling's departures advanced, inelastic joint stops on q, the joints
    above dq_max. Returns stop << 8 | overspeed << 16."""
    if coupled:
        _coupling_advance(Js, ddq, hs, e, u)
    stop = joint_stops(q, dq, q_min, q_max)
    over = over_mask(dq, dq_max)
    return (stop << 8) | (over << 16)


@njit(cache=True)
def euler_substep(
    q, dq, Mu, nle, g, cmd, servo, P, Jt, R, t_s, W, k_d, c_d, hs, e, u, tau, ddq, Js, A
):
    """One semi-implicit Euler substep of the arm, in place on q, dq, e, u, tau, ddq.

    Joint torque: ``servo`` -> tau = K_p (q_d - q) - K_d dq + g with q_d = ``cmd``, else
    tau = ``cmd``; clipped to +/- tau_max; net = tau - b dq (b viscous damping).
    ``P`` = [K_p | K_d | tau_max, b, q_min, q_max, dq_max] (n x (2n + 5)).

    External wrench W (force [N], moment [N m] about the point s = tool origin + t_s z_tool,
    world axes) with interface-Jacobian coupling: W is a coupled unit's value for the end
    of the step with s moving on at its step-start twist, corrected within the step for
    the arm's departure from that motion with the wrench's stiffness K and damping C
    (diagonals in the tool axes ``k_d``, ``c_d``; world: blockdiag(R diag R^T))::

        W_{k+1} = W - K_w e_{k+1} - C_w u_{k+1},  u = J_s dq - nu_hat,  e_{k+1} = e_k + hs u_{k+1}

    (u: twist departure, e: pose departure at s, world axes). Implicit in
    dq_{k+1} = dq_k + hs ddq with G = C_w + hs K_w::

        (M + hs J_s^T G J_s) ddq = net - nle + J_s^T (W - K_w e_k - G u_k)

    M from ``Mu`` (upper triangle as ``pinocchio.crba`` leaves it), nle = C dq + g(q)
    (``pinocchio.nonLinearEffects``), J_t the tool Jacobian (LOCAL_WORLD_ALIGNED), J_s =
    [[I, -[r]x], [0, I]] J_t with r = t_s z_tool. With k_d = c_d = 0 this is the explicit
    step M ddq = net - nle + J_s^T W. Then dq += hs ddq, q += hs dq, inelastic joint
    stops. ``Js`` (6 x n), ``A`` (n x n): work buffers.

    Returns the bit masks sat | stop << 8 | overspeed << 16 (clipped torques, joints on a
    stop, joints above dq_max after the substep)."""
    n = q.shape[0]
    net = np.empty(n)
    sat = joint_torque(
        servo,
        P[:, 0:n],
        P[:, n : 2 * n],
        cmd,
        q,
        dq,
        g,
        cmd,
        P[:, 2 * n],
        P[:, 2 * n + 1],
        tau,
        net,
    )
    rhs = np.empty(n)
    for i in range(n):
        rhs[i] = net[i] - nle[i]
    coupled = _wrench_terms(Mu, Jt, R, t_s, W, k_d, c_d, hs, e, u, rhs, Js, A)
    # Cholesky solve (M plus a positive semi-definite term)
    cholesky(A)
    cholesky_solve(A, rhs, rhs)
    for i in range(n):
        ddq[i] = rhs[i]
        dq[i] += hs * rhs[i]
        q[i] += hs * dq[i]
    return sat | _substep_end(
        coupled, Js, rhs, hs, e, u, q, dq, P[:, 2 * n + 2], P[:, 2 * n + 3], P[:, 2 * n + 4]
    )


@njit(cache=True)
def elastic_substep(
    q,
    dq,
    th,
    dth,
    Mu,
    nle,
    g,
    cmd,
    position,
    E,
    Jt,
    R,
    t_s,
    W,
    k_d,
    c_d,
    hs,
    e,
    u,
    tau,
    tau_J,
    ddq,
    Js,
    A,
):
    """One linearly implicit Euler substep of the arm with elastic joints (Spong's reduced
    model, :mod:`oisi_verif.arm.joints`), in place on q, dq, theta ``th``, dtheta ``dth``,
    e, u, tau (motor torque), tau_J (spring torque at the substep's end), ddq.

    ``E`` = [K, D, B, K_pm, K_dm, tau_max, b, q_min, q_max, dq_max] (n x 10, link side).
    Motor torque: ``position`` -> tau_m = K_pm (q_d + g/K - theta) - K_dm dtheta + g with
    q_d = ``cmd`` and g = g(q) at the substep's start (zeros: no compensation), else
    tau_m = ``cmd``. The springs and the motor loop are taken at the substep's end
    (dq+ = dq + hs ddq, q+ = q + hs dq+, the same for theta), which is exact for the
    linear parts: with C = hs^2 K + hs D, P = hs^2 K_pm + hs K_dm (diagonal),
    tau_J0 = K (theta - q + hs (dtheta - dq)) + D (dtheta - dq) and
    r_m = tau_m0 - tau_J0 (tau_m0 the motor torque at theta + hs dtheta, dtheta)::

        B ddtheta = tau_m0 - P ddtheta - tau_J0 - C (ddtheta - ddq)
          =>  ddtheta = (r_m + C ddq) / S,  S = B + P + C
        (M + C (B + P) / S + hs J_s^T G J_s) ddq
          = -b dq - nle + tau_J0 + C r_m / S + J_s^T (W - K_w e - G u)

    the motor degrees of freedom eliminated joint by joint (a diagonal Schur complement),
    one 7 x 7 Cholesky; the wrench coupling as in :func:`euler_substep`. A joint whose
    step-start motor torque exceeds tau_max gets the clipped torque, held (P_i = 0). Then
    semi-implicit Euler updates, tau_J = K (theta - q) + D (dtheta - dq) at the new state,
    inelastic joint stops on q. Returns the masks of :func:`euler_substep`."""
    n = q.shape[0]
    S = np.empty(n)
    C = np.empty(n)
    P = np.empty(n)
    rm = np.empty(n)
    tm0 = np.empty(n)
    rhs = np.empty(n)
    sat = 0
    for i in range(n):
        K, D, B = E[i, 0], E[i, 1], E[i, 2]
        if position:
            kp, kd = E[i, 3], E[i, 4]
            thd = cmd[i] + g[i] / K
            ts = kp * (thd - th[i]) - kd * dth[i] + g[i]
            if ts > E[i, 5] or ts < -E[i, 5]:
                tm0[i] = E[i, 5] if ts > 0.0 else -E[i, 5]
                P[i] = 0.0
                sat |= 1 << i
            else:
                tm0[i] = kp * (thd - th[i] - hs * dth[i]) - kd * dth[i] + g[i]
                P[i] = hs * hs * kp + hs * kd
        else:
            ts = cmd[i]
            if ts > E[i, 5]:
                ts = E[i, 5]
                sat |= 1 << i
            elif ts < -E[i, 5]:
                ts = -E[i, 5]
                sat |= 1 << i
            tm0[i] = ts
            P[i] = 0.0
        C[i] = hs * hs * K + hs * D
        de = dth[i] - dq[i]
        tj0 = K * (th[i] - q[i] + hs * de) + D * de
        rm[i] = tm0[i] - tj0
        S[i] = B + P[i] + C[i]
        rhs[i] = -E[i, 6] * dq[i] - nle[i] + tj0 + C[i] * rm[i] / S[i]
    coupled = _wrench_terms(Mu, Jt, R, t_s, W, k_d, c_d, hs, e, u, rhs, Js, A)
    for i in range(n):
        A[i, i] += C[i] * (E[i, 2] + P[i]) / S[i]
    cholesky(A)
    cholesky_solve(A, rhs, rhs)
    for i in range(n):
        ddq[i] = rhs[i]
        ddth = (rm[i] + C[i] * rhs[i]) / S[i]
        tau[i] = tm0[i] - P[i] * ddth
        dq[i] += hs * rhs[i]
        q[i] += hs * dq[i]
        dth[i] += hs * ddth
        th[i] += hs * dth[i]
    m = sat | _substep_end(coupled, Js, rhs, hs, e, u, q, dq, E[:, 7], E[:, 8], E[:, 9])
    for i in range(n):
        tau_J[i] = E[i, 0] * (th[i] - q[i]) + E[i, 1] * (dth[i] - dq[i])
    return m


@njit(cache=True)
def arm_elastic_substep(
    x, position, first, q, dq, th, dth, Mu, nle, g, E, Jt, R, t_s, hs, e, u, tau, tau_J, ddq, Js, A
):
    """:func:`elastic_substep` on the arm unit's input block ``x`` (as
    :func:`arm_unit_substep`). Returns its masks, plus 1 << 24 when the new state is not
    finite."""
    n = q.shape[0]
    if first:
        for a in range(6):
            e[a] = 0.0
            u[a] = 0.0
    cmd = x[n : 2 * n] if position else x[0:n]
    m = elastic_substep(
        q,
        dq,
        th,
        dth,
        Mu,
        nle,
        g,
        cmd,
        position,
        E,
        Jt,
        R,
        t_s,
        x[2 * n : 2 * n + 6],
        x[2 * n + 6 : 2 * n + 12],
        x[2 * n + 12 : 2 * n + 18],
        hs,
        e,
        u,
        tau,
        tau_J,
        ddq,
        Js,
        A,
    )
    for i in range(n):
        if not (
            math.isfinite(q[i])
            and math.isfinite(dq[i])
            and math.isfinite(th[i])
            and math.isfinite(dth[i])
        ):
            m |= 1 << 24
    return m


@njit(cache=True)
def report_masks(m):
    """A step's limit masks as a return code (:mod:`oisi_verif.cosim.kernel`): OK when
    there is nothing to report, else REPORT with the masks as payload."""
    if m == 0:
        return OK
    return REPORT | (m << CODE_BITS)


@njit(cache=True)
def arm_unit_kernel(
    t, h, x, i_in, position, q, dq, Mu, nle, g, P, Jt, R, t_s, e, u, tau, ddq, Js, A
):
    """One step of the arm unit over its value array ``x`` (the compiled execution,
    :mod:`oisi_verif.cosim.compiled`): :func:`arm_unit_substep` on the input block
    ``x[i_in:i_in + 32]``, with M (upper triangle), nle and g at the step's start computed
    by Pinocchio beforehand. Returns OK, or REPORT with the substep's masks as payload
    (:func:`report_masks`)."""
    return report_masks(
        arm_unit_substep(
            x[i_in : i_in + 32],
            position,
            True,
            q,
            dq,
            Mu,
            nle,
            g,
            P,
            Jt,
            R,
            t_s,
            h,
            e,
            u,
            tau,
            ddq,
            Js,
            A,
        )
    )


@njit(cache=True)
def arm_unit_outputs(
    t, h, x, i_q, i_sat, i_stop, i_th, q, dq, tau, p, R, J, t_s, out, counts, th, tau_J
):
    """The arm unit's outputs into its value array ``x`` after a step (the compiled
    execution): :func:`pack_arm_outputs_jac` at the new state (tool placement p, R and
    Jacobian J from Pinocchio), the saturation and joint-stop counters, then the motor
    positions ``th`` and joint torques ``tau_J`` (the rigid model passes q and tau)."""
    pack_arm_outputs_jac(q, dq, tau, p, R, J, t_s, out)
    x[i_q : i_q + 53] = out
    x[i_sat] = counts[0]
    x[i_stop] = counts[1]
    n = q.shape[0]
    for i in range(n):
        x[i_th + i] = th[i]
        x[i_th + n + i] = tau_J[i]
    return 0


@njit(cache=True)
def arm_elastic_kernel(
    t, h, x, i_in, position, q, dq, th, dth, Mu, nle, g, E, Jt, R, t_s, e, u, tau, tau_J, ddq, Js, A
):
    """:func:`arm_unit_kernel` for the elastic joints: :func:`arm_elastic_substep` on the
    input block ``x[i_in:i_in + 32]``. Returns OK, or REPORT with its masks."""
    return report_masks(
        arm_elastic_substep(
            x[i_in : i_in + 32],
            position,
            True,
            q,
            dq,
            th,
            dth,
            Mu,
            nle,
            g,
            E,
            Jt,
            R,
            t_s,
            h,
            e,
            u,
            tau,
            tau_J,
            ddq,
            Js,
            A,
        )
    )
