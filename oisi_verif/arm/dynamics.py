"""Forward dynamics of the arm with internal substeps, joint stops and torque saturation.

Equation of motion (Featherstone's articulated-body algorithm, ``pinocchio.aba``)::

    M(q) ddq + C(q, dq) dq + g(q) = tau - b dq + J_tool(q)^T W_ext

with ``b`` the viscous joint damping [N m s/rad] and ``W_ext`` the external wrench at the
tool origin in world axes (``LOCAL_WORLD_ALIGNED``).

Integration, per substep of the co-simulation step (``n_substeps`` equal substeps):
classical Runge-Kutta 4 (default) or semi-implicit Euler (``dq += h ddq; q += h dq``).
RK4 evaluates ddq with ``pinocchio.aba``, the wrench handed over as a force on joint 7
(moved from the tool origin to the joint-7 origin, rotated into the joint-7 frame).
Semi-implicit Euler solves M ddq = tau - b dq - nle + J^T W_ext with ``pinocchio.crba``,
``nonLinearEffects`` and the tool Jacobian, which also admits the wrench's stiffness and
damping implicitly (interface-Jacobian coupling, :meth:`ArmDynamics.step_euler`).
RK4 costs four ``aba`` per substep but its energy error is O(h^4): one 1-ms substep
conserves the energy of the free arm to ~1e-6 over 2 s, where semi-implicit Euler (no
secular drift, bounded O(h) error) needs 0.125-ms substeps for 0.05 %. Both are stable for
the joint servo (omega h = 0.13 at 1 ms, inside RK4's |lambda h| < 2.8).

Elastic joints (``joint_model = "elastic"``, :mod:`oisi_verif.arm.joints`): the motor
angles theta and velocities dtheta are states beside (q, dq); only the linearly implicit
Euler step (:meth:`ArmDynamics.step_unit_block_elastic`,
:func:`~oisi_verif.arm.kernels.elastic_substep`) integrates them: the stiffest joint-spring
mode (A7) is at ~2000 rad/s with the nominal drive data (lambda h = 2.0 at 1 ms: inside
RK4's stability limit |lambda h| < 2.8 on the imaginary axis, with little margin) and at
~2800 rad/s at the stiff end of the stiffness ranges (lambda h = 2.8: at the limit); the
linearly implicit step is stable for the linear springs at any step.

Joint stops: a joint that crosses a position limit is put back on the limit and its
velocity towards the limit is cancelled (an inelastic stop). Torque saturation: commanded
torques are clipped to the data-sheet limits. Both are counted and reported by the unit
(a logged warning once per run, and outputs), never silently.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .joints import ElasticJoints
from .kernels import (
    arm_elastic_substep,
    arm_unit_substep,
    joint7_force,
    joint_stops,
    joint_torque,
    over_mask,
    rk4_combine,
    rk_stage,
)
from .model import ArmModel

__all__ = ["JointServo", "ArmDynamics", "StepReport", "cross", "SERVO_OMEGA"]

#: Default natural frequency of the rigid-joint servo (:class:`JointServo`), 2 pi 20 Hz
#: [rad/s], critically damped by default (servo_zeta = 1): chosen, not measured -- KUKA
#: publishes no servo gains (``docs/arm-and-control.md`` section 2; the elastic joints
#: derive the arm's stiffness from physical parts instead).
SERVO_OMEGA = 2 * np.pi * 20.0


@dataclass(frozen=True)
class JointServo:
    """Joint PD servo standing for KUKA's joint position control.

    tau = K_p (q_d - q) - K_d dq [+ g(q) when ``gravity_ff``]; ``kp`` [N m/rad] and ``kd``
    [N m s/rad] are 7 x 7 matrices. KUKA's controller compensates gravity with its model,
    which the feed-forward term stands for.
    """

    kp: np.ndarray
    kd: np.ndarray
    gravity_ff: bool = True

    @classmethod
    def from_bandwidth(
        cls, arm: ArmModel, q_ref: np.ndarray, omega: float, zeta: float, gravity_ff: bool = True
    ) -> JointServo:
        """K_p = omega^2 M(q_ref), K_d = 2 zeta omega M(q_ref): every joint-space mode at
        natural frequency ``omega`` [rad/s] with damping ratio ``zeta`` at ``q_ref``.

        Why the full inertia matrix and not per-joint gains K_p,i = omega^2 M_ii: the iiwa's
        A1 and A3 are strongly coupled through the inertia (M_13 / sqrt(M_11 M_33) = 0.96
        at the docking pose); per-joint gains then give an over-damped mode near
        9000 rad/s that no explicit integrator steps at 1 ms, and nothing like the well
        damped response of KUKA's servo. The matrix gains keep the servo linear and time
        invariant (constant M(q_ref)), which is also what the loop analysis assumes.
        """
        data = arm.model.createData()
        M = pin.crba(arm.model, data, np.asarray(q_ref, dtype=float))
        M = np.triu(M) + np.triu(M, 1).T
        return cls(kp=M * omega * omega, kd=2.0 * zeta * omega * M, gravity_ff=gravity_ff)


@dataclass
class StepReport:
    """What happened during one step: counts of substeps with a clipped torque or a joint on
    a stop, and the joints concerned (bit masks)."""

    saturated: int = 0
    at_stop: int = 0
    saturated_mask: int = 0
    stop_mask: int = 0
    overspeed_mask: int = 0

    def add(self, masks: int, n_substeps: int) -> None:
        """Account for a step from the masks of ``ArmDynamics.step_euler`` (the count of
        substeps is an upper bound: the masks are OR-ed over the substeps)."""
        sat, stop, over = masks & 0xFF, (masks >> 8) & 0xFF, (masks >> 16) & 0xFF
        if sat:
            self.saturated += n_substeps
            self.saturated_mask |= sat
        if stop:
            self.at_stop += n_substeps
            self.stop_mask |= stop
        self.overspeed_mask |= over


class ArmDynamics:
    """Stateless stepper over one :class:`ArmModel` (owns a Pinocchio ``Data``).

    ``gravity`` [m/s^2] is the gravity vector in world axes (``(0, 0, -9.81)`` on the
    ground, zeros on orbit). ``damping`` [N m s/rad] is the viscous joint damping.
    """

    def __init__(self, arm: ArmModel, gravity=(0.0, 0.0, -9.81), damping=0.0):
        self.arm = arm
        # our own copy: the gravity vector is a property of the model in Pinocchio
        self.model = pin.Model(arm.model)
        self.model.gravity.linear = np.asarray(gravity, dtype=float)
        self.data = self.model.createData()
        self.damping = np.broadcast_to(np.asarray(damping, dtype=float), (arm.nq,)).copy()
        self._fext = pin.StdVec_Force()
        for _ in range(self.model.njoints):
            self._fext.append(pin.Force.Zero())
        self._f7 = self._fext[self.model.njoints - 1]  # a reference into the vector
        self._j7 = self.model.njoints - 1
        self._tool = arm.tool_id
        # the tool frame is rigidly attached to joint 7: its placement in that joint
        tool_in_j7 = self.model.frames[arm.tool_id].placement
        if not np.allclose(tool_in_j7.rotation, np.eye(3)):
            raise ValueError("the tool frame must have the axes of joint 7")
        self._t_tool = tool_in_j7.translation.copy()
        self.tau_max = arm.tau_max
        self.q_min = arm.q_min
        self.q_max = arm.q_max
        self.dq_max = arm.dq_max
        self._damped = bool(np.any(self.damping))
        self._inv_tmax = 1.0 / self.tau_max
        self._q_mid = 0.5 * (self.q_min + self.q_max)
        self._inv_half = 2.0 / (self.q_max - self.q_min)
        self._inv_dqmax = 1.0 / self.dq_max
        n = arm.nq
        self._zeros = np.zeros(n)
        self._eye = np.eye(n)
        self._net = np.zeros(n)
        self._tau_s = np.zeros(n)
        self._tmp = tuple(np.zeros(n) for _ in range(4))
        self._f7buf = np.zeros(6)
        self._js = np.zeros((6, n))
        self._A = np.zeros((n, n))
        self._e, self._u = np.zeros(6), np.zeros(6)
        self.set_servo(None)
        self.elastic: ElasticJoints | None = None
        self._E = None

    def gravity_torque(self, q: np.ndarray) -> np.ndarray:
        """g(q) [N m] for this model's gravity."""
        return pin.computeGeneralizedGravity(self.model, self.data, q).copy()

    def _set_wrench(self, R_tool: np.ndarray, wrench: np.ndarray, t_s: float = 0.0) -> None:
        # tool and joint 7 share their axes (fixed joints without rotation): see
        # kernels.joint7_force
        joint7_force(R_tool, wrench, self._t_tool, t_s, self._f7buf)
        self._f7.vector[:] = self._f7buf

    def _accel(self, q, dq, tau_cmd, servo, q_d, report, tau):
        """ddq at (q, dq): servo law (position mode) or the held command, torque
        saturation, viscous damping, aba with the external force. Writes ``tau``."""
        model, data = self.model, self.data
        if servo is not None:
            g = pin.computeGeneralizedGravity(model, data, q) if servo.gravity_ff else self._zeros
            mask = joint_torque(
                True,
                servo.kp,
                servo.kd,
                q_d,
                q,
                dq,
                g,
                self._zeros,
                self.tau_max,
                self.damping,
                tau,
                self._net,
            )
        else:
            mask = joint_torque(
                False,
                self._eye,
                self._eye,
                q,
                q,
                dq,
                self._zeros,
                tau_cmd,
                self.tau_max,
                self.damping,
                tau,
                self._net,
            )
        if mask and report is not None:
            report.saturated += 1
            report.saturated_mask |= mask
        return pin.aba(model, data, q, dq, self._net, self._fext)

    def step(
        self,
        q: np.ndarray,
        dq: np.ndarray,
        h: float,
        n_substeps: int,
        wrench: np.ndarray,
        R_tool: np.ndarray,
        tau_cmd: np.ndarray | None = None,
        servo: JointServo | None = None,
        q_d: np.ndarray | None = None,
        report: StepReport | None = None,
        integrator: str = "rk4",
        wrench_offset: float = 0.0,
        coupling: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Advance (q, dq) by ``h`` [s]; returns (q, dq, ddq, tau applied), the last two at
        the start of the last substep.

        Torque mode: ``tau_cmd`` held over the step. Position mode: ``servo`` and ``q_d``
        (the servo law is evaluated at every integration stage, standing for KUKA's fast
        inner loop). ``wrench`` = (f, tau) [N, N m] at the tool origin, world axes, held
        over the step; ``R_tool`` the tool orientation at ``q`` (from
        :meth:`tool_kinematics`). ``wrench_offset`` [m]: the wrench's reduction point is
        that far along the tool z from the tool origin (0: the tool origin).
        ``integrator``: ``"rk4"`` (classical Runge-Kutta) or ``"euler"`` (semi-implicit
        Euler, through :meth:`step_euler`), per substep. The arithmetic between the
        Pinocchio calls runs in compiled kernels (:mod:`oisi_verif.arm.kernels`).

        ``coupling = (k, c)``: the wrench's stiffness [N/m, N m/rad] and damping
        [N s/m, N m s/rad] with respect to the motion of its reduction point, diagonal in
        the tool axes (fx, fy, fz, tx, ty, tz order). The wrench is then the value for the
        end of the step assuming the reduction point moves on at its step-start twist,
        corrected within the step for the arm's own departure from that motion, implicitly
        (:func:`~oisi_verif.arm.kernels.euler_substep`; semi-implicit Euler only).
        This is interface-Jacobian coupling: a stiff spring between the arm and a unit
        stepped beside it stays stable at steps where the held wrench would not.
        """
        if integrator == "euler":
            return self._step_euler_report(
                q,
                dq,
                h,
                n_substeps,
                wrench,
                R_tool,
                tau_cmd,
                servo,
                q_d,
                report,
                wrench_offset,
                coupling,
            )
        if coupling is not None:
            raise ValueError("wrench coupling needs the semi-implicit Euler integrator")
        hs = h / n_substeps
        # The wrench is set once per step in the joint-7 frame: over one step (1 ms) that
        # frame turns by omega h < 1e-3 rad, an error far below the wrench's own accuracy.
        self._set_wrench(R_tool, wrench, wrench_offset)
        acc = self._accel
        q = np.array(q, dtype=float)
        dq = np.array(dq, dtype=float)
        if tau_cmd is not None:
            tau_cmd = np.asarray(tau_cmd, dtype=float)
        tau = np.empty(q.shape[0])
        tmp = self._tmp
        ddq = None
        for _ in range(n_substeps):
            qs, v2, v3, v4 = tmp
            a1 = acc(q, dq, tau_cmd, servo, q_d, report, tau).copy()
            ddq = a1
            rk_stage(q, dq, dq, a1, 0.5 * hs, qs, v2)
            a2 = acc(qs, v2, tau_cmd, servo, q_d, report, self._tau_s).copy()
            rk_stage(q, dq, v2, a2, 0.5 * hs, qs, v3)
            a3 = acc(qs, v3, tau_cmd, servo, q_d, report, self._tau_s).copy()
            rk_stage(q, dq, v3, a3, hs, qs, v4)
            a4 = acc(qs, v4, tau_cmd, servo, q_d, report, self._tau_s)
            qn, dqn = np.empty_like(q), np.empty_like(q)
            rk4_combine(q, dq, v2, v3, v4, a1, a2, a3, a4, hs, qn, dqn)
            q, dq = qn, dqn
            mask = joint_stops(q, dq, self.q_min, self.q_max)
            if mask and report is not None:
                report.at_stop += 1
                report.stop_mask |= mask
        if report is not None:
            report.overspeed_mask |= over_mask(dq, self.dq_max)
        return q, dq, ddq, tau

    def step_euler(
        self, q, dq, h, n_substeps, wrench, R_tool, cmd, servo, k_d, c_d, t_s, tau, ddq, J_tool=None
    ) -> int:
        """Semi-implicit Euler over ``h`` [s] in ``n_substeps``, in place on ``q``, ``dq``
        (and ``tau``, ``ddq``: the applied torque and the acceleration of the last
        substep). ``cmd``: q_d [rad] for the ``servo`` (position mode) or the joint torques
        [N m] (``servo = None``). ``wrench`` about the point t_s [m] along the tool z,
        world axes, with stiffness ``k_d`` and damping ``c_d`` (tool-axes diagonals;
        zeros: held over the step). ``J_tool``: the tool Jacobian at ``q`` if the caller
        has it. Per substep: Pinocchio's crba, nonLinearEffects, the tool Jacobian and
        (servo with gravity feed-forward) the gravity torque, then one compiled kernel
        (:func:`~oisi_verif.arm.kernels.euler_substep`, which states the equations), through
        :meth:`step_unit_block` (the servo's gains as set by :meth:`set_servo`).

        Returns the OR of the kernel's masks: saturated | on a stop << 8 | over the
        velocity limit (last substep) << 16."""
        n = q.shape[0]
        position = servo is not None
        x = np.zeros(2 * n + 18)
        x[n if position else 0 : (2 * n) if position else n] = cmd
        x[2 * n : 2 * n + 6] = wrench
        x[2 * n + 6 : 2 * n + 12] = k_d
        x[2 * n + 12 : 2 * n + 18] = c_d
        return self.step_unit_block(
            x, position, q, dq, h, n_substeps, R_tool, t_s, tau, ddq, J_tool
        ) & ~(1 << 24)

    def _substep_terms(self, q, dq, gravity, J_tool):
        """Pinocchio's terms of one substep at (q [rad], dq [rad/s]): the gravity torque
        g(q) [N m] (zeros unless ``gravity``), the joint-space inertia M(q) (crba), the
        nonlinear effects C(q, dq) dq + g(q) and the tool Jacobian in LOCAL_WORLD_ALIGNED
        axes (``J_tool`` when given: the one kept from the previous step at this q)."""
        model, data = self.model, self.data
        g = pin.computeGeneralizedGravity(model, data, q) if gravity else self._zeros
        Mu = pin.crba(model, data, q)
        nle = pin.nonLinearEffects(model, data, q, dq)
        Jt = (
            J_tool
            if J_tool is not None
            else pin.computeFrameJacobian(
                model, data, q, self._tool, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
            )
        )
        return g, Mu, nle, Jt

    def step_unit_block(
        self, x, position, q, dq, h, n_substeps, R_tool, t_s, tau, ddq, J_tool
    ) -> int:
        """``step_euler`` for the arm unit: ``x`` its input block (tau, q_d, wrench_ext and
        the wrench's stiffness and damping, contiguous), everything else as there. Returns
        the masks (1 << 24: the state is not finite)."""
        hs = h / n_substeps
        gff = position and self._gravity_ff
        P = self._P_servo if position else self._P_torque
        e, u = self._e, self._u
        masks = 0
        for k in range(n_substeps):
            g, Mu, nle, Jt = self._substep_terms(q, dq, gff, J_tool if k == 0 else None)
            m = arm_unit_substep(
                x,
                position,
                k == 0,
                q,
                dq,
                Mu,
                nle,
                g,
                P,
                Jt,
                R_tool,
                t_s,
                hs,
                e,
                u,
                tau,
                ddq,
                self._js,
                self._A,
            )
            masks = (masks & 0x100FFFF) | m
        return masks

    def set_elastic(self, joints: ElasticJoints | None) -> None:
        """The elastic joints of :meth:`step_unit_block_elastic` (None: rigid joints)."""
        self.elastic = joints
        self._E = (
            None
            if joints is None
            else joints.parameter_matrix(
                self.tau_max, self.damping, self.q_min, self.q_max, self.dq_max
            )
        )

    def step_unit_block_elastic(
        self, x, position, q, dq, th, dth, h, n_substeps, R_tool, t_s, tau, tau_J, ddq, J_tool
    ) -> int:
        """``step_unit_block`` for elastic joints (:meth:`set_elastic`): linearly implicit
        Euler on (q, dq, theta, dtheta) in place, ``n_substeps`` over ``h`` [s]; ``tau``
        the motor torque [N m, link side] and ``tau_J`` the spring torque of the last
        substep. Per substep: Pinocchio's gravity (position mode with gravity
        compensation), crba, nonLinearEffects and the tool Jacobian, then
        :func:`~oisi_verif.arm.kernels.arm_elastic_substep`. Returns its masks."""
        hs = h / n_substeps
        gc = position and self.elastic.gravity_comp
        E, e, u = self._E, self._e, self._u
        masks = 0
        for k in range(n_substeps):
            g, Mu, nle, Jt = self._substep_terms(q, dq, gc, J_tool if k == 0 else None)
            m = arm_elastic_substep(
                x,
                position,
                k == 0,
                q,
                dq,
                th,
                dth,
                Mu,
                nle,
                g,
                E,
                Jt,
                R_tool,
                t_s,
                hs,
                e,
                u,
                tau,
                tau_J,
                ddq,
                self._js,
                self._A,
            )
            masks = (masks & 0x100FFFF) | m
        return masks

    def _step_euler_report(
        self, q, dq, h, n_substeps, wrench, R_tool, tau_cmd, servo, q_d, report, t_s, coupling
    ):
        """``step`` for the Euler integrator, through ``step_euler``."""
        if servo is not None and servo is not self._servo:
            self.set_servo(servo)
        q = np.array(q, dtype=float)
        dq = np.array(dq, dtype=float)
        n = q.shape[0]
        k_d, c_d = coupling if coupling is not None else (np.zeros(6), np.zeros(6))
        cmd = np.asarray(q_d if servo is not None else tau_cmd, dtype=float)
        tau, ddq = np.empty(n), np.empty(n)
        masks = self.step_euler(
            q,
            dq,
            h,
            n_substeps,
            np.asarray(wrench, dtype=float),
            R_tool,
            cmd,
            servo,
            np.asarray(k_d, dtype=float),
            np.asarray(c_d, dtype=float),
            t_s,
            tau,
            ddq,
        )
        if report is not None:
            report.add(masks, n_substeps)
        return q, dq, ddq, tau

    def set_servo(self, servo: JointServo | None) -> None:
        """Gains and limits of the compiled Euler step (see ``step_euler``)."""
        n = self.arm.nq
        lim = np.column_stack([self.tau_max, self.damping, self.q_min, self.q_max, self.dq_max])
        z = np.zeros((n, n))
        self._P_torque = np.ascontiguousarray(np.hstack([z, z, lim]))
        self._P_servo = (
            np.ascontiguousarray(np.hstack([servo.kp, servo.kd, lim]))
            if servo is not None
            else None
        )
        self._gravity_ff = servo is not None and servo.gravity_ff
        self._servo = servo

    def tool_kinematics(self, q: np.ndarray, dq: np.ndarray, ddq: np.ndarray):
        """Tool pose and motion, world-aligned at the tool origin.

        Returns (p [m], R, twist (v [m/s], omega [rad/s]), classical acceleration
        (a [m/s^2], alpha [rad/s^2])).
        """
        model, data, tool = self.model, self.data, self._tool
        pin.forwardKinematics(model, data, q, dq, ddq)
        oMf = pin.updateFramePlacement(model, data, tool)
        ref = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        twist = pin.getFrameVelocity(model, data, tool, ref).vector
        acc = pin.getFrameClassicalAcceleration(model, data, tool, ref).vector
        return oMf.translation, oMf.rotation, twist, acc

    def tool_placement_jacobian(self, q: np.ndarray):
        """(p [m], R, J) of the tool at q: J the 6 x n tool Jacobian, world-aligned at the
        tool origin (twist = J dq)."""
        model, data, tool = self.model, self.data, self._tool
        J = pin.computeFrameJacobian(model, data, q, tool, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        oMf = data.oMf[tool]  # placed by computeFrameJacobian
        return oMf.translation, oMf.rotation, J

    def tool_kinematics_pos_vel(self, q: np.ndarray, dq: np.ndarray):
        """(p, R, twist) only: no acceleration pass."""
        model, data, tool = self.model, self.data, self._tool
        pin.forwardKinematics(model, data, q, dq)
        oMf = pin.updateFramePlacement(model, data, tool)
        twist = pin.getFrameVelocity(
            model, data, tool, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        ).vector
        return oMf.translation, oMf.rotation, twist

    def energy(
        self,
        q: np.ndarray,
        dq: np.ndarray,
        theta: np.ndarray | None = None,
        dtheta: np.ndarray | None = None,
    ) -> tuple[float, float]:
        """(kinetic, potential) energy [J] for this model's gravity. With elastic joints
        (``theta``, ``dtheta`` given) the motors' kinetic energy 1/2 dtheta^T B dtheta and
        the springs' energy 1/2 (theta - q)^T K (theta - q) are included."""
        ke = float(pin.computeKineticEnergy(self.model, self.data, q, dq))
        pe = float(pin.computePotentialEnergy(self.model, self.data, q))
        if theta is not None:
            j = self.elastic
            d = theta - q
            ke += 0.5 * float(dtheta @ (j.B * dtheta))
            pe += 0.5 * float(d @ (j.K * d))
        return ke, pe


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """3-vector cross product (``np.cross`` costs ~40 us per call on small arrays)."""
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def _mask(flags: np.ndarray) -> int:
    return int(sum(1 << i for i, f in enumerate(flags) if f))
