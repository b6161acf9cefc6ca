"""Compiled (numba) kernels of the control laws: the arithmetic between Pinocchio calls.

The laws are stated (and unit-tested against these kernels) in :mod:`.laws`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..arm.kernels import log3

__all__ = ["impedance_torque", "compliant_update", "exp3"]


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
def impedance_torque(J, Minv, p, R, ref, q, dq, q_rest, K, zeta, k_null, d_null, g, tau,
                     D):
    """tau = J^T (K e + D (v_d - J dq)) + g + N (k_null (q_rest - q) - d_null dq).

    ``ref`` = p_d (3), R_d row-major (9), v_d (3), w_d (3); ``Minv`` the inverse inertia
    (only its upper triangle is read, as Pinocchio fills it); D_i = 2 zeta sqrt(K_i Lambda_ii), Lambda = (J M^-1 J^T)^-1;
    N = I - J^T Jbar^T, Jbar = M^-1 J^T Lambda. Writes ``tau`` and ``D``.
    """
    n = q.shape[0]
    Mi = np.empty((n, n))
    for i in range(n):
        for j in range(i, n):
            Mi[i, j] = Minv[i, j]
            Mi[j, i] = Minv[i, j]
    Minv = Mi
    JMinv = J @ Minv
    Lam = np.linalg.inv(JMinv @ J.T)
    Rd = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            Rd[i, j] = ref[3 + 3 * i + j]
    w = np.empty(3)
    log3(Rd @ R.T, w)
    twist = J @ dq
    F = np.empty(6)
    for i in range(6):
        D[i] = 2.0 * zeta * math.sqrt(K[i] * Lam[i, i])
    for i in range(3):
        F[i] = K[i] * (ref[i] - p[i]) + D[i] * (ref[12 + i] - twist[i])
        F[3 + i] = K[3 + i] * w[i] + D[3 + i] * (ref[15 + i] - twist[3 + i])
    t = J.T @ F
    for i in range(n):
        tau[i] = t[i] + g[i]
    if k_null != 0.0 or d_null != 0.0:
        Jbar = Minv @ J.T @ Lam          # n x 6
        u = np.empty(n)
        for i in range(n):
            u[i] = k_null * (q_rest[i] - q[i]) - d_null * dq[i]
        # N u = u - J^T (Jbar^T u)
        y = Jbar.T @ u
        t2 = J.T @ y
        for i in range(n):
            tau[i] += u[i] - t2[i]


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
