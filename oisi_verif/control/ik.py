"""Inverse kinematics of the tool frame by damped least squares (Pinocchio Jacobians).

One iteration (Wampler 1986; Nakamura & Hanafusa 1986)::

    e  = [ p_d - p ;  log(R_d R^T) ]                 (world axes at the tool origin)
    dq = J^T (J J^T + lambda^2 I)^-1 e + (I - J^+ J) k_n (q_rest - q)
    q  = clip(q + dq, q_min, q_max)

with J the 6 x 7 tool Jacobian in ``LOCAL_WORLD_ALIGNED`` axes. The optional null-space
term pulls the redundant degree of freedom of the 7-axis arm towards ``q_rest`` without
moving the tool (first order), so that the elbow does not drift over a long trajectory.

A solve that does not reach the tolerance within ``max_iter`` iterations (a target out of
reach, or past a joint limit) raises :class:`~oisi_verif.errors.SimulationError` naming the
target and the residual; it never returns a wrong joint vector silently.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..arm.kernels import dls_step
from ..arm.model import ArmModel
from ..errors import SimulationError

__all__ = ["IKParams", "DampedLeastSquaresIK"]


@dataclass(frozen=True)
class IKParams:
    """``damping`` lambda [m] (units of the error), tolerances [m] and [rad],
    ``nullspace_gain`` k_n [1/iteration]."""

    damping: float = 0.02
    tol_pos: float = 1e-6
    tol_rot: float = 1e-5
    max_iter: int = 200
    nullspace_gain: float = 0.0


class DampedLeastSquaresIK:
    """Tool-frame IK for one :class:`ArmModel`; owns its Pinocchio ``Data``."""

    def __init__(
        self, arm: ArmModel, params: IKParams = IKParams(), q_rest: np.ndarray | None = None
    ):
        self.arm = arm
        self.p = params
        self.model = arm.model
        self.data = arm.model.createData()
        self.q_rest = None if q_rest is None else np.asarray(q_rest, dtype=float)
        self._lam2s = params.damping**2
        self._e = np.zeros(6)

    def tool_pose(self, q: np.ndarray) -> pin.SE3:
        pin.framesForwardKinematics(self.model, self.data, q)
        return self.data.oMf[self.arm.tool_id]

    def error(self, q: np.ndarray, p_d: np.ndarray, R_d: np.ndarray) -> np.ndarray:
        """Pose error e = (p_d - p, log(R_d R^T)) [m, rad] at ``q`` (world axes)."""
        oMf = self.tool_pose(q)
        return np.concatenate([p_d - oMf.translation, pin.log3(R_d @ oMf.rotation.T)])

    def iterate(self, q: np.ndarray, p_d: np.ndarray, R_d: np.ndarray):
        """One DLS iteration from ``q``: returns (new q, error at the old q)."""
        q_new, _, _ = self.step(q, p_d, R_d)
        return q_new, self._e.copy()

    def step(self, q: np.ndarray, p_d: np.ndarray, R_d: np.ndarray):
        """One DLS iteration from ``q``: (new q, |e_pos| [m], |e_rot| [rad] at the old q).

        The hot path: one Pinocchio call (Jacobian and tool placement) and one compiled
        kernel (:func:`oisi_verif.arm.kernels.dls_step`)."""
        model, data, fid = self.model, self.data, self.arm.tool_id
        J = pin.computeFrameJacobian(model, data, q, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        oMf = data.oMf[fid]
        q_new = np.empty(model.nv)
        ep, er = dls_step(
            q,
            J,
            oMf.translation,
            oMf.rotation,
            p_d,
            R_d,
            self._lam2s,
            self.arm.q_min,
            self.arm.q_max,
            q_new,
            self._e,
        )
        if self.p.nullspace_gain and self.q_rest is not None:
            Jpinv = J.T @ np.linalg.inv(J @ J.T + 1e-9 * np.eye(6))
            dqn = (np.eye(model.nv) - Jpinv @ J) @ (self.p.nullspace_gain * (self.q_rest - q))
            q_new = np.clip(q_new + dqn, self.arm.q_min, self.arm.q_max)
        return q_new, ep, er

    def converged(self, e: np.ndarray) -> bool:
        return np.linalg.norm(e[:3]) <= self.p.tol_pos and np.linalg.norm(e[3:]) <= self.p.tol_rot

    def solve(
        self,
        q_init: np.ndarray,
        p_d: np.ndarray,
        R_d: np.ndarray,
        *,
        max_iter: int | None = None,
        where: str = "IK",
        time: float | None = None,
    ) -> np.ndarray:
        """Joint positions [rad] putting the tool at (p_d [m], R_d), starting from q_init.

        Raises ``SimulationError`` if the tolerance is not met within ``max_iter``.
        """
        q = np.asarray(q_init, dtype=float).copy()
        n = self.p.max_iter if max_iter is None else max_iter
        e = self.error(q, p_d, R_d)
        for _ in range(n):
            if self.converged(e):
                return q
            q, _ = self.iterate(q, p_d, R_d)
            e = self.error(q, p_d, R_d)
        if self.converged(e):
            return q
        reach = np.linalg.norm(p_d - self._shoulder())
        raise SimulationError(
            f"{where}: inverse kinematics failed for the tool target p = "
            f"{np.round(p_d, 4).tolist()} m (distance from the shoulder A2: {reach:.3f} m; "
            f"the wrist centre reaches 0.82 m) after {n} iterations: residual "
            f"{np.linalg.norm(e[:3]) * 1e3:.3f} mm, {np.degrees(np.linalg.norm(e[3:])):.3f} deg;"
            " the target is out of reach or beyond a joint limit",
            time=time,
        )

    def _shoulder(self) -> np.ndarray:
        pin.forwardKinematics(self.model, self.data, pin.neutral(self.model))
        return self.data.oMi[2].translation.copy()
