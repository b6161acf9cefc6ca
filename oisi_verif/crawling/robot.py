"""The four-armed crawling robot as a Pinocchio multi-branch kinematic tree.

World frame: the truss plane is ``z = 0`` (the faces of the lightweight interfaces), x and
y along the truss axes, z up. The body is a planar joint (x, y, yaw) whose frame sits at
the height of the shoulder pitch axes; it carries four identical branches A-D, each a
serial arm of five revolute joints ending in an active standard interface (paper Sec. IV-C,
Fig. 1):

    yaw (about z) -> shoulder pitch -> elbow pitch -> wrist pitch (about y) -> roll (about
    the wrist link) -> interface frame (z along the wrist link, out of the interface face)

Pitch joints rotate about the branch's horizontal y axis; a positive angle turns the link
downwards (``R_y(q) e_x = (cos q, 0, -sin q)``). Attached to the truss, the interface z
axis points down (-z world) and its x axis is aligned with a truss axis, because the
lightweight interface is four-fold symmetric.

Branches are placed at azimuth ``psi`` (outward direction) at ``shoulder_offset`` from the
body centre. The default placement, A on the -x side, B on +x, C on +y, D on -y, is the
reading of the paper's Table IV explained in docs/crawling.md.

Inverse kinematics per branch is damped least squares on the SE(3) error (Pinocchio
``log6``/``Jlog6``, frame Jacobian in the interface frame), restricted to that branch's
joints with the body held, projected onto the joint limits after every step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

__all__ = [
    "BRANCHES",
    "BranchParameters",
    "RobotParameters",
    "IKResult",
    "CrawlerModel",
    "attach_rotation",
]

#: branch names, in the paper's order (Table IV, Fig. 9)
BRANCHES: tuple[str, ...] = ("A", "B", "C", "D")
JOINTS: tuple[str, ...] = ("yaw", "shoulder", "elbow", "wrist", "roll")


@dataclass(frozen=True)
class BranchParameters:
    """Geometry and limits of one branch (all four are identical).

    Lengths in m, angles in rad. ``l1`` shoulder->elbow, ``l2`` elbow->wrist pitch axis,
    ``l3`` wrist pitch axis -> interface face (wrist plus the 86 mm active interface of
    Table II). ``q_min``/``q_max`` per joint in the order yaw, shoulder, elbow, wrist, roll.
    ``link_mass`` [kg] per link (uniform rods; only for a complete inertial model).
    """

    l1: float = 0.45
    l2: float = 0.45
    l3: float = 0.15
    q_min: tuple[float, ...] = (-math.radians(110), -1.6, 0.15, -0.6, -math.pi)
    q_max: tuple[float, ...] = (math.radians(110), 0.8, 2.6, 2.2, math.pi)
    link_mass: tuple[float, ...] = (1.0, 2.0, 1.5, 1.0, 1.0)

    def __post_init__(self) -> None:
        for name in ("l1", "l2", "l3"):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"branch length {name} must be positive (m)")
        if len(self.q_min) != len(JOINTS) or len(self.q_max) != len(JOINTS):
            raise ValueError(f"joint limits need {len(JOINTS)} values ({', '.join(JOINTS)})")
        for j, lo, hi in zip(JOINTS, self.q_min, self.q_max):
            if not lo < hi:
                raise ValueError(f"joint limit of {j}: q_min {lo} must be below q_max {hi}")
        if len(self.link_mass) != len(JOINTS) or min(self.link_mass) <= 0:
            raise ValueError("link_mass needs five positive masses (kg)")


@dataclass(frozen=True)
class RobotParameters:
    """The whole robot: body and the placement of the four branches.

    ``shoulder_offset`` [m]: horizontal distance from the body centre to each yaw axis;
    ``body_height`` [m]: height of the shoulder pitch axes above the truss plane while
    crawling; ``azimuth`` [rad]: outward direction of each branch (A, B, C, D);
    ``body_half_width`` [m] and ``body_mass`` [kg] describe the body box.
    """

    branch: BranchParameters = field(default_factory=BranchParameters)
    shoulder_offset: float = 0.5
    body_height: float = 0.25
    body_half_width: float = 0.4
    body_mass: float = 20.0
    azimuth: tuple[float, ...] = (math.pi, 0.0, math.pi / 2, -math.pi / 2)

    def __post_init__(self) -> None:
        if len(self.azimuth) != len(BRANCHES):
            raise ValueError("azimuth needs one angle per branch A-D (rad)")
        if not self.shoulder_offset > 0.0:
            raise ValueError("shoulder_offset must be positive (m)")
        if not self.body_height > 0.0:
            raise ValueError("body_height must be positive (m)")

    def shoulder_xy(self, branch: str) -> np.ndarray:
        """Shoulder yaw axis position in the body frame [m]."""
        psi = self.azimuth[BRANCHES.index(branch)]
        return self.shoulder_offset * np.array([math.cos(psi), math.sin(psi)])


@dataclass(frozen=True)
class IKResult:
    """Outcome of one branch IK solve: the full configuration and the residuals."""

    q: np.ndarray
    success: bool
    position_error: float  # m
    rotation_error: float  # rad
    iterations: int


def attach_rotation(yaw: float) -> np.ndarray:
    """Interface orientation when attached: z down, x at ``yaw`` [rad] in the truss plane."""
    c, s = math.cos(yaw), math.sin(yaw)
    # Rz(yaw) @ Rx(pi)
    return np.array([[c, s, 0.0], [s, -c, 0.0], [0.0, 0.0, -1.0]])


def _rod_inertia(mass: float, length: float, axis: np.ndarray) -> pin.Inertia:
    """Uniform thin rod of ``length`` [m] along ``axis`` from the joint (documented assumption)."""
    com = 0.5 * length * axis
    i_t = mass * length**2 / 12.0
    I = i_t * (np.eye(3) - np.outer(axis, axis)) + 1e-6 * np.eye(3)
    return pin.Inertia(mass, com, I)


class CrawlerModel:
    """Pinocchio model, data and per-branch IK of the four-armed robot.

    The configuration vector is ``[x, y, cos(yaw), sin(yaw)]`` (planar body joint) followed
    by five joint angles per branch in the order A, B, C, D.
    """

    def __init__(self, params: RobotParameters | None = None):
        self.params = params or RobotParameters()
        self.model = self._build()
        self.data = self.model.createData()
        self.frame_id = {b: self.model.getFrameId(f"{b}_interface") for b in BRANCHES}
        self.q_index: dict[str, np.ndarray] = {}
        self.v_index: dict[str, np.ndarray] = {}
        for b in BRANCHES:
            jids = [self.model.getJointId(f"{b}_{j}") for j in JOINTS]
            self.q_index[b] = np.array([self.model.joints[j].idx_q for j in jids])
            self.v_index[b] = np.array([self.model.joints[j].idx_v for j in jids])
        self.q_min = np.array(self.params.branch.q_min)
        self.q_max = np.array(self.params.branch.q_max)

    # ------------------------------------------------------------------ build
    def _build(self) -> pin.Model:
        p, br = self.params, self.params.branch
        model = pin.Model()
        model.name = "oisi_crawler"
        body = model.addJoint(
            0,
            pin.JointModelPlanar(),
            pin.SE3(np.eye(3), np.array([0.0, 0.0, p.body_height])),
            "body",
        )
        hw = p.body_half_width
        model.appendBodyToJoint(
            body, pin.Inertia.FromBox(p.body_mass, 2 * hw, 2 * hw, 0.1), pin.SE3.Identity()
        )
        ex = np.array([1.0, 0.0, 0.0])
        offset = (0.0, 0.0, br.l1, br.l2, 0.0)  # of each joint from the previous one
        carried = (0.0, br.l1, br.l2, 0.0, br.l3)  # rod carried by each joint
        axes = (
            pin.JointModelRZ,
            pin.JointModelRY,
            pin.JointModelRY,
            pin.JointModelRY,
            pin.JointModelRX,
        )
        for b, psi in zip(BRANCHES, p.azimuth):
            sx, sy = p.shoulder_xy(b)
            parent = body
            for k, (jname, jtype) in enumerate(zip(JOINTS, axes)):
                placement = (
                    pin.SE3(pin.utils.rpyToMatrix(0.0, 0.0, psi), np.array([sx, sy, 0.0]))
                    if k == 0
                    else pin.SE3(np.eye(3), offset[k] * ex)
                )
                jid = model.addJoint(
                    parent,
                    jtype(),
                    placement,
                    f"{b}_{jname}",
                    max_effort=np.array([100.0]),
                    max_velocity=np.array([2.0]),
                    min_config=np.array([br.q_min[k]]),
                    max_config=np.array([br.q_max[k]]),
                )
                model.appendBodyToJoint(
                    jid,
                    _rod_inertia(br.link_mass[k], max(carried[k], 0.02), ex),
                    pin.SE3.Identity(),
                )
                parent = jid
            # interface frame: z along the wrist link (out of the face), at the face
            face = pin.SE3(pin.utils.rpyToMatrix(0.0, math.pi / 2, 0.0), br.l3 * ex)
            model.addFrame(pin.Frame(f"{b}_interface", parent, face, pin.FrameType.OP_FRAME))
        return model

    # -------------------------------------------------------------- configure
    def neutral(self, x: float = 0.0, y: float = 0.0, yaw: float = 0.0) -> np.ndarray:
        """A configuration with the body at (x, y, yaw) and every branch at a mid stance."""
        q = pin.neutral(self.model)
        self.set_body(q, x, y, yaw)
        stance = np.array([0.0, -0.6, 1.6, 0.57, 0.0])  # elbow up, interface pointing down
        for b in BRANCHES:
            q[self.q_index[b]] = np.clip(stance, self.q_min, self.q_max)
        return q

    @staticmethod
    def set_body(q: np.ndarray, x: float, y: float, yaw: float = 0.0) -> np.ndarray:
        """Write the body pose (m, m, rad) into ``q`` in place and return it."""
        q[0:4] = (x, y, math.cos(yaw), math.sin(yaw))
        return q

    def branch_angles(self, q: np.ndarray, branch: str) -> np.ndarray:
        return np.asarray(q)[self.q_index[branch]]

    def interface_pose(self, q: np.ndarray, branch: str) -> pin.SE3:
        """World pose of the branch's active interface frame."""
        pin.forwardKinematics(self.model, self.data, q)
        return pin.updateFramePlacement(self.model, self.data, self.frame_id[branch]).copy()

    def limit_margin(self, q: np.ndarray, branch: str) -> float:
        """Smallest distance [rad] of the branch's joints to a limit (negative: violated)."""
        a = self.branch_angles(q, branch)
        return float(min((a - self.q_min).min(), (self.q_max - a).min()))

    def attach_yaw(self, q: np.ndarray, branch: str, target_xy: np.ndarray) -> float:
        """Interface yaw [rad] to dock at ``target_xy``: the truss-aligned (k * 90 deg) yaw
        closest to the one reached with zero roll, so the roll joint moves least."""
        sh = self.world_shoulder(q, branch)
        phi = math.atan2(target_xy[1] - sh[1], target_xy[0] - sh[0])
        zero_roll = phi + math.pi  # interface x points back to the shoulder at zero roll
        return round(zero_roll / (math.pi / 2)) * (math.pi / 2)

    def world_shoulder(self, q: np.ndarray, branch: str) -> np.ndarray:
        """World xy [m] of the branch's yaw axis for the body pose in ``q``."""
        c, s = q[2], q[3]
        local = self.params.shoulder_xy(branch)
        return np.array([q[0] + c * local[0] - s * local[1], q[1] + s * local[0] + c * local[1]])

    # -------------------------------------------------------------------- IK
    def solve_ik(
        self,
        q0: np.ndarray,
        branch: str,
        target: np.ndarray,
        rotation: np.ndarray | None = None,
        *,
        tol_pos: float = 1e-5,
        tol_rot: float = 1e-4,
        max_iter: int = 80,
        damping: float = 1e-4,
        max_step: float = 0.4,
    ) -> IKResult:
        """Damped least squares IK of one branch (body and other branches held).

        ``target`` [m] is the world position of the interface face, ``rotation`` its world
        orientation (default: attached, truss-aligned, see ``attach_yaw``). Iterates
        ``dq = -J^T (J J^T + damping I)^-1 e`` with ``e = log6(oMf^-1 oMdes)`` and the
        frame Jacobian mapped by ``Jlog6``, each step limited to ``max_step`` rad and
        projected onto the joint limits.
        """
        q = np.array(q0, dtype=float)
        target = np.asarray(target, dtype=float)
        if rotation is None:
            rotation = attach_rotation(self.attach_yaw(q, branch, target[:2]))
        oMdes = pin.SE3(rotation, target)
        fid = self.frame_id[branch]
        iq, iv = self.q_index[branch], self.v_index[branch]
        model, data = self.model, self.data
        eye6 = np.eye(6)
        best_err = math.inf
        stall = 0
        for it in range(1, max_iter + 1):
            pin.forwardKinematics(model, data, q)
            oMf = pin.updateFramePlacement(model, data, fid)
            iMd = oMf.actInv(oMdes)
            err = pin.log6(iMd).vector
            e_pos = float(np.linalg.norm(oMdes.translation - oMf.translation))
            e_rot = float(np.linalg.norm(err[3:]))
            if e_pos < tol_pos and e_rot < tol_rot:
                return IKResult(q, True, e_pos, e_rot, it - 1)
            J = pin.computeFrameJacobian(model, data, q, fid, pin.ReferenceFrame.LOCAL)[:, iv]
            J = -pin.Jlog6(iMd.inverse()) @ J
            dq = -J.T @ np.linalg.solve(J @ J.T + damping * eye6, err)
            n = float(np.abs(dq).max())
            if n > max_step:
                dq *= max_step / n
            q[iq] = np.clip(q[iq] + dq, self.q_min, self.q_max)
            total = e_pos + 0.1 * e_rot
            if total < best_err - 1e-7:
                best_err, stall = total, 0
            else:
                stall += 1
                if stall >= 8:  # stuck on a limit or out of reach: stop early
                    break
        pin.forwardKinematics(model, data, q)
        oMf = pin.updateFramePlacement(model, data, fid)
        e_pos = float(np.linalg.norm(oMdes.translation - oMf.translation))
        e_rot = float(np.linalg.norm(pin.log3(oMf.rotation.T @ oMdes.rotation)))
        return IKResult(q, e_pos < tol_pos and e_rot < tol_rot, e_pos, e_rot, it)

    def seed(self, q: np.ndarray, branch: str, target_xy: np.ndarray) -> np.ndarray:
        """A start for IK: the mid stance turned towards the target (yaw clipped)."""
        q = np.array(q, dtype=float)
        sh = self.world_shoulder(q, branch)
        psi = self.params.azimuth[BRANCHES.index(branch)] + math.atan2(q[3], q[2])
        ang = math.atan2(target_xy[1] - sh[1], target_xy[0] - sh[0]) - psi
        ang = (ang + math.pi) % (2 * math.pi) - math.pi
        stance = np.array([ang, -0.6, 1.6, 0.57, 0.0])
        q[self.q_index[branch]] = np.clip(stance, self.q_min, self.q_max)
        return q

    def reachable(self, branch: str, offset_xy: np.ndarray, **kw) -> IKResult:
        """IK for docking at body-frame offset ``offset_xy`` [m] (body at the origin)."""
        q = self.seed(self.neutral(), branch, np.asarray(offset_xy, dtype=float))
        return self.solve_ik(q, branch, np.array([offset_xy[0], offset_xy[1], 0.0]), **kw)

    def workspace(self, branch: str, pitch: float) -> tuple[tuple[int, int], ...]:
        """Grid offsets (i, j) (body on a node, truss ``pitch`` [m]) at which the branch can
        dock within its joint limits, found by IK; sorted."""
        br = self.params.branch
        reach = self.params.shoulder_offset + br.l1 + br.l2 + br.l3
        n = int(math.ceil(reach / pitch))
        sh = self.params.shoulder_xy(branch)
        out = []
        for i in range(-n, n + 1):
            for j in range(-n, n + 1):
                xy = np.array([i * pitch, j * pitch])
                # beyond the stretched arm no IK can succeed: skip (a necessary condition)
                if math.hypot(*(xy - sh)) > br.l1 + br.l2 + br.l3:
                    continue
                if self.reachable(branch, xy).success:
                    out.append((i, j))
        return tuple(out)
