"""Control laws of the docking arm, as plain functions and small classes (no units here).

- :class:`CompliantDocking`: eqs 6-7 of the paper,
  Delta x = (F_r S - F_d) K_f + F_r (I - S) K_c,  x_d = x + Delta x.
- :class:`CartesianImpedance`: tau = J^T (K (x_d - x) + D (v_d - v)) + g(q) + tau_null,
  D_i = 2 zeta sqrt(K_i Lambda_ii), Lambda = (J M^-1 J^T)^-1 (REFERENCES.md).

Frames: the compliant law works in the **tool frame** (z along the approach axis, into
the target), with F_r the contact wrench on the tool at the tool origin in tool axes (the
F/T sensor unit's ``F_r``). The impedance law works in world axes at the tool origin.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..arm.model import ArmModel
from .kernels import impedance_torque

__all__ = ["CompliantGains", "CompliantDocking", "ImpedanceGains", "CartesianImpedance"]


@dataclass(frozen=True)
class CompliantGains:
    """Gains of eq 6, per control cycle T.

    ``K_f`` [m/N]: motion coefficient along the selected direction (S = diag(0,0,1,0,0,0),
    tool z). ``K_c`` [m/N] along tool x and y, ``K_c_rot`` [rad/(N m)] about the three tool
    axes. ``F_d`` [N]: desired pressing force along the approach axis (> 0 presses);
    in eq 6's own signs, where F_r is the force *on the tool*, the desired wrench is
    F_d,vec = (0, 0, -F_d, 0, 0, 0) because the target pushes the tool back along -z.

    With the position loop holding x ~ x_d, eq 6-7 integrate: along z this is integral
    force control (free-space speed K_f F_d / T, rest at F_r,z = -F_d), in the other five
    directions a pure damper of damping T / K_c (REFERENCES.md).
    """

    K_f: float = 1e-6
    K_c: float = 2e-6
    K_c_rot: float = 2e-4
    F_d: float = 10.0

    def __post_init__(self):
        if min(self.K_f, self.K_c, self.K_c_rot) < 0:
            raise ValueError("K_f, K_c and K_c_rot must be >= 0")

    @property
    def S(self) -> np.ndarray:
        """Selection matrix of eq 6: 1 for the tool z translation, 0 elsewhere."""
        return np.diag([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])

    def K_c_vec(self) -> np.ndarray:
        return np.array([self.K_c, self.K_c, 0.0, self.K_c_rot, self.K_c_rot, self.K_c_rot])


class CompliantDocking:
    """Eq 6 per cycle: ``delta(F_r, scale)`` -> Delta x in the tool frame
    (3 translations [m], 3 rotations [rad]).

    ``scale`` in [0, 1] multiplies F_d (the ramp that starts the approach smoothly)."""

    def __init__(self, gains: CompliantGains):
        self.g = gains
        self._S = np.diag(gains.S)
        self._Kc = gains.K_c_vec()
        self._Fd_vec = np.array([0.0, 0.0, -gains.F_d, 0.0, 0.0, 0.0])

    def delta(self, F_r: np.ndarray, scale: float = 1.0) -> np.ndarray:
        S = self._S
        return (F_r * S - scale * self._Fd_vec) * self.g.K_f + F_r * (1.0 - S) * self._Kc


@dataclass(frozen=True)
class ImpedanceGains:
    """KUKA-like Cartesian impedance: ``K_t`` [N/m] (x, y, z; ``K_lat`` overrides x and
    y), ``K_r`` [N m/rad],
    damping ratio ``zeta``; null-space stiffness ``k_null`` [N m/rad] and damping
    ``d_null`` [N m s/rad] towards the rest posture. Defaults: 2000 N/m, 200 N m/rad,
    0.7 (REFERENCES.md, KUKA's common default)."""

    K_t: float = 2000.0
    K_r: float = 200.0
    zeta: float = 0.7
    k_null: float = 10.0
    d_null: float = 2.0
    K_lat: float | None = None  # [N/m] along world x and y, if not K_t (KUKA sets per axis)

    def __post_init__(self):
        k_lat = self.K_t if self.K_lat is None else self.K_lat
        if not (0.0 <= self.K_t <= 5000.0 and 0.0 <= k_lat <= 5000.0 and 0.0 <= self.K_r <= 300.0):
            raise ValueError(
                f"KUKA's impedance ranges are K_t in [0, 5000] N/m and K_r in "
                f"[0, 300] N m/rad (got {self.K_t}, {self.K_r})"
            )
        if not 0.1 <= self.zeta <= 1.0:
            raise ValueError(f"KUKA's damping ratio range is [0.1, 1.0] (got {self.zeta})")

    @property
    def K(self) -> np.ndarray:
        """Stiffness per world axis: x, y (K_lat or K_t), z (K_t), rotations (K_r)."""
        k_lat = self.K_t if self.K_lat is None else self.K_lat
        return np.array([k_lat, k_lat, self.K_t] + [self.K_r] * 3)


class CartesianImpedance:
    """The impedance law for one arm model (own Pinocchio ``Data``)."""

    def __init__(
        self,
        arm: ArmModel,
        gains: ImpedanceGains,
        gravity=(0.0, 0.0, -9.81),
        q_rest: np.ndarray | None = None,
    ):
        self.arm = arm
        self.g = gains
        self.model = pin.Model(arm.model)
        self.model.gravity.linear = np.asarray(gravity, dtype=float)
        self.data = self.model.createData()
        self.K = gains.K
        self.q_rest = None if q_rest is None else np.asarray(q_rest, dtype=float)
        self.last_D = np.zeros(6)
        self._ref = np.zeros(18)

    def terms(self, q: np.ndarray):
        """What the law needs from Pinocchio at q: the tool Jacobian (LOCAL_WORLD_ALIGNED),
        the tool position and rotation, M^-1 (upper triangle filled) and g(q)."""
        model, data, tid = self.model, self.data, self.arm.tool_id
        J = pin.computeFrameJacobian(model, data, q, tid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        oMf = data.oMf[tid]  # placed by computeFrameJacobian
        Minv = pin.computeMinverse(model, data, q)
        g = pin.computeGeneralizedGravity(model, data, q)
        return J, oMf.translation, oMf.rotation, Minv, g

    def torque(
        self,
        q: np.ndarray,
        dq: np.ndarray,
        p_d: np.ndarray,
        R_d: np.ndarray,
        v_d: np.ndarray,
        w_d: np.ndarray,
    ) -> np.ndarray:
        """Joint torques [N m] at (q [rad], dq [rad/s]) for the desired pose (p_d [m], R_d)
        and twist (v_d [m/s], w_d [rad/s]), world axes at the tool origin.

        Pinocchio gives J, M^-1 and g(q); the arithmetic runs in
        :func:`oisi_verif.control.kernels.impedance_torque` (checked against
        :meth:`torque_reference`)."""
        J, p, R, Minv, g = self.terms(q)
        ref = self._ref
        ref[0:3] = p_d
        ref[3:12] = R_d.ravel()
        ref[12:15] = v_d
        ref[15:18] = w_d
        tau = np.empty(self.model.nv)
        use_null = self.q_rest is not None
        impedance_torque(
            J,
            Minv,
            p,
            R,
            ref,
            q,
            dq,
            self.q_rest if use_null else q,
            self.K,
            self.g.zeta,
            self.g.k_null if use_null else 0.0,
            self.g.d_null if use_null else 0.0,
            g,
            tau,
            self.last_D,
        )
        return tau

    def torque_reference(self, q, dq, p_d, R_d, v_d, w_d) -> np.ndarray:
        """The same law in plain numpy (the specification the kernel is tested against)."""
        model, data, tid = self.model, self.data, self.arm.tool_id
        pin.computeJointJacobians(model, data, q)
        oMf = pin.updateFramePlacement(model, data, tid)
        J = pin.getFrameJacobian(model, data, tid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        pin.computeMinverse(model, data, q)
        Minv = np.triu(data.Minv) + np.triu(data.Minv, 1).T
        Lam = np.linalg.inv(J @ Minv @ J.T)
        D = 2.0 * self.g.zeta * np.sqrt(self.K * np.diag(Lam))
        e = np.concatenate([p_d - oMf.translation, pin.log3(R_d @ oMf.rotation.T)])
        F = self.K * e + D * (np.concatenate([v_d, w_d]) - J @ dq)
        tau = J.T @ F + pin.computeGeneralizedGravity(model, data, q)
        if self.q_rest is not None and (self.g.k_null or self.g.d_null):
            Jbar = Minv @ J.T @ Lam
            N = np.eye(model.nv) - J.T @ Jbar.T
            tau = tau + N @ (self.g.k_null * (self.q_rest - q) - self.g.d_null * dq)
        return tau
