"""Static stiffness at the tool and joint-space natural frequencies of the position-
controlled arm.

Cartesian stiffness (the arm's static compliance mapped through the tool Jacobian)::

    K_x = (J C_q J^T)^-1,   C_q = K_j^-1 + K_pm^-1          (elastic joints)
                            C_q = K_p^-1                     (rigid joints, PD servo)

J the 6 x 7 tool Jacobian in the tool axes at the tool origin (Pinocchio ``LOCAL``), so
K_x maps a small twist of the tool (translation [m], rotation [rad], tool axes) to the
wrench that holds it (force [N], moment [N m] about the tool origin, tool axes). With the
on-line gravity compensation of both position controllers the gravity gradient drops out
of the static balance (:mod:`oisi_verif.arm.joints`), so these are exact for small loads.

Two readings of K_x per axis: ``k_force`` = 1 / C_x,ii, the stiffness along axis i under a
load along i with the tool free otherwise (the deflection a contact force causes), and
``k_held`` = K_x,ii, the stiffness along i with the five other tool coordinates held.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .dynamics import SERVO_OMEGA, JointServo
from .iiwa14_data import DEFAULT_DRIVES, JointDriveSpec
from .joints import ElasticJoints
from .model import ArmModel, load_arm

__all__ = [
    "ToolStiffness",
    "joint_compliance",
    "tool_stiffness",
    "natural_frequencies",
    "DOCKING_Q",
]

#: The docking pose of ``scenarios/dock_compliant.yml`` (its ``q0``) [rad].
DOCKING_Q = (0.0, 0.3979, 0.0, -1.426, 0.0, 1.3176, 0.785398163)


@dataclass(frozen=True)
class ToolStiffness:
    """Static stiffness at the tool (tool axes, tool origin), SI.

    ``K`` (6 x 6) [N/m, N/rad | N m/m, N m/rad], ``C`` = K^-1; ``k_force`` and ``k_held``
    (6,) as in the module docstring; ``C_q`` (7 x 7) the joint-space compliance [rad/(N m)];
    ``R`` the tool orientation in world (to map K to world axes: blockdiag(R, R) K ...^T).
    """

    K: np.ndarray
    C: np.ndarray
    C_q: np.ndarray
    R: np.ndarray

    @property
    def k_force(self) -> np.ndarray:
        return 1.0 / np.diag(self.C)

    @property
    def k_held(self) -> np.ndarray:
        return np.diag(self.K).copy()

    def compliance_world(self) -> np.ndarray:
        """C in world axes at the tool origin: deflection (dp [m], rotation vector [rad])
        of a wrench (f [N], m [N m]) given in world axes."""
        T = np.zeros((6, 6))
        T[:3, :3] = T[3:, 3:] = self.R
        return T @ self.C @ T.T


def joint_compliance(
    joint_model: str,
    arm: ArmModel,
    q_ref,
    *,
    drives: JointDriveSpec = DEFAULT_DRIVES,
    servo_omega: float = SERVO_OMEGA,
    servo_zeta: float = 1.0,
    motor_stiff: bool = False,
) -> np.ndarray:
    """C_q [rad/(N m)], 7 x 7: ``"elastic"`` diag(1/K_j + 1/K_pm) (``motor_stiff``: the
    motor loop with integral action, 1/K_pm -> 0); ``"rigid"`` K_p^-1 with the servo gains
    K_p = servo_omega^2 M(q_ref) of :class:`~oisi_verif.arm.dynamics.JointServo`."""
    if joint_model == "elastic":
        j = ElasticJoints.from_spec(arm, q_ref, drives)
        c = 1.0 / j.K + (0.0 if motor_stiff else 1.0 / j.K_pm)
        return np.diag(c)
    if joint_model == "rigid":
        servo = JointServo.from_bandwidth(arm, q_ref, servo_omega, servo_zeta)
        return np.linalg.inv(servo.kp)
    raise ValueError(f"joint_model '{joint_model}': expected 'rigid' or 'elastic'")


def tool_stiffness(
    q,
    joint_model: str = "elastic",
    *,
    arm: ArmModel | None = None,
    drives: JointDriveSpec = DEFAULT_DRIVES,
    servo_omega: float = SERVO_OMEGA,
    servo_zeta: float = 1.0,
    motor_stiff: bool = False,
) -> ToolStiffness:
    """K_x = (J C_q J^T)^-1 at joint positions ``q`` [rad] (the servo's reference pose
    too), tool axes at the tool origin; see :func:`joint_compliance` for C_q."""
    arm = arm or load_arm()
    q = np.asarray(q, dtype=float)
    C_q = joint_compliance(
        joint_model,
        arm,
        q,
        drives=drives,
        servo_omega=servo_omega,
        servo_zeta=servo_zeta,
        motor_stiff=motor_stiff,
    )
    data = arm.model.createData()
    J = pin.computeFrameJacobian(arm.model, data, q, arm.tool_id, pin.ReferenceFrame.LOCAL)
    # the LOCAL Jacobian does not place the frame: its orientation from the kinematics
    pin.framesForwardKinematics(arm.model, data, q)
    C = J @ C_q @ J.T
    C = 0.5 * (C + C.T)
    return ToolStiffness(K=np.linalg.inv(C), C=C, C_q=C_q, R=data.oMf[arm.tool_id].rotation.copy())


def natural_frequencies(
    q,
    joint_model: str = "elastic",
    *,
    arm: ArmModel | None = None,
    drives: JointDriveSpec = DEFAULT_DRIVES,
    servo_omega: float = SERVO_OMEGA,
    gravity=(0.0, 0.0, -9.81),
) -> np.ndarray:
    """Undamped natural frequencies [rad/s], ascending, of the position-controlled arm
    linearised at rest at ``q`` = q_d [rad].

    Rigid: M ddq + K_p dq = 0 (the servo's g(q) feed-forward cancels the gravity
    gradient). Elastic (14 degrees of freedom, G = dg/dq)::

        M ddq + (K_j + G) dq - K_j dtheta = 0
        B ddtheta - (K_j + G + K_pm K_j^-1 G) dq + (K_j + K_pm) dtheta = 0

    (the motor loop's compensation g(q) + K_pm K_j^-1 g(q) linearised)."""
    arm = arm or load_arm()
    q = np.asarray(q, dtype=float)
    model = pin.Model(arm.model)
    model.gravity.linear = np.asarray(gravity, dtype=float)
    data = model.createData()
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    if joint_model == "rigid":
        kp = JointServo.from_bandwidth(arm, q, servo_omega, 1.0).kp
        lam = np.linalg.eigvals(np.linalg.solve(M, kp))
    elif joint_model == "elastic":
        j = ElasticJoints.from_spec(arm, q, drives)
        G = pin.computeGeneralizedGravityDerivatives(model, data, q)
        K, Kpm = np.diag(j.K), np.diag(j.K_pm)
        S = np.block([[K + G, -K], [-K - G - Kpm @ np.diag(1.0 / j.K) @ G, K + Kpm]])
        Mt = np.block([[M, np.zeros((7, 7))], [np.zeros((7, 7)), np.diag(j.B)]])
        lam = np.linalg.eigvals(np.linalg.solve(Mt, S))
    else:
        raise ValueError(f"joint_model '{joint_model}': expected 'rigid' or 'elastic'")
    return np.sort(np.sqrt(np.abs(lam.real)))
