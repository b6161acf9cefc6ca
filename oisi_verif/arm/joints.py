"""Elastic joints of the iiwa: Spong's reduced model with KUKA-like motor position control.

Each joint i is a motor (rotor inertia J_m,i behind a gear of ratio N_i), a Harmonic
Drive gear and a joint torque sensor in series, then the link. Everything is reduced to
the link side (theta = motor angle / N, torques times N). Spong's reduced model (M. W.
Spong, "Modeling and control of elastic joint robots", ASME J. Dyn. Syst. Meas. Control
109, 1987; the motors' gyroscopic coupling with the links neglected)::

    M(q) ddq + nle(q, dq) = tau_J + J^T W_ext - b dq            (link side)
    B ddtheta + tau_J = tau_m                                    (motor side)
    tau_J = K_j (theta - q) + D_j (dtheta - dq)                  (gear + sensor springs)

with B = diag(J_m N^2) [kg m^2], K_j [N m/rad] the gear and the sensor in series, D_j
[N m s/rad] their structural damping, b the link-side viscous damping of the unit's
``damping`` parameter. ``tau_J`` is what the iiwa's joint torque sensors measure.

Motor position control (position mode)::

    tau_m = K_pm (theta_d - theta) - K_dm dtheta + g(q),   theta_d = q_d + K_j^-1 g(q)

a PD on the motor position with gravity compensation at the link position q (which the
iiwa measures: motor encoder and joint torque sensor give q = theta - K_j^-1 tau_J).
This is the on-line gravity compensation variant (A. De Luca, B. Siciliano, L. Zollo,
"PD control with on-line gravity compensation for robots with elastic joints",
Automatica 41, 2005, who use an estimate of q from theta alone); the constant variant
(P. Tomei, "A simple PD controller for robots with elastic joints", IEEE TAC 36, 1991)
evaluates g at the set-point q_d instead. Chosen here because (1) the free arm settles at
q = q_d exactly for any q_d (at rest theta = theta_d and K_j (theta - q) = g(q) give
q = q_d); (2) the static stiffness is exactly K_j and K_pm in series, with no
gravity-gradient term (perturbing the equilibrium, the dg/dq of the link and of the
compensation cancel), as for the rigid servo with its g(q) feed-forward; (3) it needs
g at the step-start q only, the gravity call the rigid servo already makes, so the
compiled execution has the same Pinocchio calls. The gains come from an assumed motor
loop bandwidth (``oisi_verif.arm.iiwa14_data``): K_pm = w_m^2 B, K_dm = 2 zeta_m w_m B.
KUKA's drives most likely have integral action (a P-PI cascade), which makes the motor's
static stiffness infinite: :func:`oisi_verif.arm.stiffness.tool_stiffness` reports that
bound too. In torque mode tau_m is the commanded torque (no joint-torque loop).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .iiwa14_data import DEFAULT_DRIVES, JointDriveSpec
from .model import ArmModel

__all__ = ["ElasticJoints", "JointParameterError", "check_drive_spec"]


class JointParameterError(ValueError):
    """A non-physical drive parameter; ``field`` names it (``rotor_inertia.a3``)."""

    def __init__(self, field: str, message: str):
        super().__init__(message)
        self.field = field


def _check_vector(name: str, values, *, allow_zero: bool = False) -> None:
    for i, v in enumerate(values):
        ok = math.isfinite(v) and (v >= 0.0 if allow_zero else v > 0.0)
        if not ok:
            want = ">= 0" if allow_zero else "> 0"
            raise JointParameterError(
                f"{name}.a{i + 1}", f"{name}.a{i + 1} = {v!r}: expected a finite value {want}"
            )


def check_drive_spec(spec: JointDriveSpec) -> None:
    """Raise :class:`JointParameterError` for a non-physical value: a gear ratio, rotor
    inertia or stiffness that is not finite and positive, a negative or non-finite
    damping ratio, a motor-loop frequency that is not finite and positive."""
    _check_vector("gear_ratio", spec.gear_ratio)
    _check_vector("rotor_inertia", spec.rotor_inertia)
    _check_vector("gear_stiffness", spec.gear_stiffness)
    _check_vector("sensor_stiffness", spec.sensor_stiffness)
    for name, v, zero in (
        ("joint_zeta", spec.joint_zeta, True),
        ("motor_omega", spec.motor_omega, False),
        ("motor_zeta", spec.motor_zeta, True),
    ):
        if not (math.isfinite(v) and (v >= 0.0 if zero else v > 0.0)):
            raise JointParameterError(
                name, f"{name} = {v!r}: expected a finite value " + (">= 0" if zero else "> 0")
            )


@dataclass(frozen=True)
class ElasticJoints:
    """Link-side joint parameters of the elastic model (7-vectors, SI).

    ``K`` joint stiffness [N m/rad], ``D`` joint damping [N m s/rad], ``B`` reflected rotor
    inertia [kg m^2], ``K_pm`` [N m/rad] and ``K_dm`` [N m s/rad] the motor loop's gains,
    ``gravity_comp``: the position loop compensates gravity (``servo_gravity_ff``).
    """

    K: np.ndarray
    D: np.ndarray
    B: np.ndarray
    K_pm: np.ndarray
    K_dm: np.ndarray
    gravity_comp: bool = True

    @classmethod
    def from_spec(
        cls, arm: ArmModel, q_ref, spec: JointDriveSpec = DEFAULT_DRIVES, gravity_comp: bool = True
    ) -> ElasticJoints:
        """The arrays of ``spec`` (validated by :func:`check_drive_spec`).

        D_j,i = 2 zeta_j sqrt(K_j,i m_i), m_i = B_i M_ii / (B_i + M_ii) the reduced inertia
        of joint i's two-inertia mode at ``q_ref`` [rad] (M the link inertia matrix);
        K_pm = w_m^2 B, K_dm = 2 zeta_m w_m B."""
        check_drive_spec(spec)
        B = np.array(spec.reflected_inertia, dtype=float)
        K = np.array(spec.joint_stiffness, dtype=float)
        data = arm.model.createData()
        Mii = np.diag(pin.crba(arm.model, data, np.asarray(q_ref, dtype=float))).copy()
        m = B * Mii / (B + Mii)
        D = 2.0 * spec.joint_zeta * np.sqrt(K * m)
        w = spec.motor_omega
        return cls(
            K=K,
            D=D,
            B=B,
            K_pm=w * w * B,
            K_dm=2.0 * spec.motor_zeta * w * B,
            gravity_comp=gravity_comp,
        )

    def parameter_matrix(self, tau_max, damping, q_min, q_max, dq_max) -> np.ndarray:
        """The compiled step's parameters (:func:`.kernels.elastic_substep`): one row per
        joint, columns K, D, B, K_pm, K_dm, tau_max, b, q_min, q_max, dq_max."""
        return np.ascontiguousarray(
            np.column_stack(
                [
                    self.K,
                    self.D,
                    self.B,
                    self.K_pm,
                    self.K_dm,
                    tau_max,
                    damping,
                    q_min,
                    q_max,
                    dq_max,
                ]
            ),
            dtype=float,
        )

    def natural_frequency_free(self, M_ii) -> np.ndarray:
        """sqrt(K_j (1/B + 1/M_ii)) [rad/s]: joint i's two-inertia mode with the motor
        free and every other joint held (M_ii [kg m^2] the link inertia about joint i)."""
        return np.sqrt(self.K * (1.0 / self.B + 1.0 / np.asarray(M_ii, dtype=float)))
