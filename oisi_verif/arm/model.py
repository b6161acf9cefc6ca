"""The Pinocchio model of the iiwa 14 with its tool stack, and small kinematic helpers.

:func:`load_arm` builds the model from the committed URDF (or from the XML of another
:class:`~oisi_verif.arm.iiwa14_data.ArmSpec`) and bundles it with the frame ids and the
limits that the units and controllers need. The Pinocchio ``Model`` is treated as
read-only after loading; every user creates its own ``Data``.

Frames: ``world`` is the base frame (z up, gravity along -z by default). ``tool`` is the
mating face of the active interface, ``ft_sensor`` the sensor's measuring plane,
``flange`` the robot flange. Velocities and wrenches "at the tool, world-aligned" are
expressed in a frame with the tool's origin and the world's axes (Pinocchio's
``LOCAL_WORLD_ALIGNED``).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from .iiwa14_data import DEFAULT_SPEC, TAU_MAX, ArmSpec
from .urdf import URDF_PATH, urdf_xml

__all__ = ["ArmModel", "load_arm", "quat_wxyz", "rotation_from_quat_wxyz", "orientation_error"]


@dataclass(frozen=True)
class ArmModel:
    """Pinocchio model plus what the units need (SI units).

    ``q_min``/``q_max`` [rad], ``dq_max`` [rad/s], ``tau_max`` [N m] per joint;
    ``payload_mass`` [kg] and ``payload_com`` [m, in the ``ft_sensor`` frame] describe
    what lies beyond the sensor's measuring plane (the active interface).
    """

    model: pin.Model
    spec: ArmSpec
    tool_id: int
    sensor_id: int
    flange_id: int
    q_min: np.ndarray
    q_max: np.ndarray
    dq_max: np.ndarray
    tau_max: np.ndarray

    @property
    def nq(self) -> int:
        return self.model.nq

    @property
    def payload_mass(self) -> float:
        return self.spec.tool.payload_mass

    @property
    def payload_com(self) -> np.ndarray:
        return np.array(self.spec.tool.payload_com)

    def tool_in_sensor(self) -> pin.SE3:
        """Pose of ``tool`` in ``ft_sensor`` (constant)."""
        return self.model.frames[self.sensor_id].placement.actInv(
            self.model.frames[self.tool_id].placement
        )

    def data(self) -> pin.Data:
        return self.model.createData()


def load_arm(spec: ArmSpec | None = None, *, urdf: str | Path | None = None) -> ArmModel:
    """Build the arm model.

    Without arguments: the committed ``data/iiwa14.urdf``. With ``spec``: the URDF XML of
    that spec (built in memory). With ``urdf``: that file, which must hold the frames
    ``tool``, ``ft_sensor`` and ``flange`` (``spec`` then describes its payload).
    """
    if urdf is not None:
        model = pin.buildModelFromUrdf(str(urdf))
        spec = spec or DEFAULT_SPEC
    elif spec is None or spec == DEFAULT_SPEC:
        model = pin.buildModelFromUrdf(str(URDF_PATH))
        spec = DEFAULT_SPEC
    else:
        model = pin.buildModelFromXML(urdf_xml(spec))
    ids = {}
    for name in ("tool", "ft_sensor", "flange"):
        if not model.existFrame(name):
            raise ValueError(f"URDF has no frame '{name}'")
        ids[name] = model.getFrameId(name)
    return ArmModel(
        model=model,
        spec=spec,
        tool_id=ids["tool"],
        sensor_id=ids["ft_sensor"],
        flange_id=ids["flange"],
        q_min=np.array(model.lowerPositionLimit),
        q_max=np.array(model.upperPositionLimit),
        dq_max=np.array(model.velocityLimit),
        tau_max=np.array(TAU_MAX, dtype=float),
    )


def quat_wxyz(R: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of a rotation matrix, w >= 0."""
    q = pin.Quaternion(R)
    out = np.array([q.w, q.x, q.y, q.z])
    return -out if out[0] < 0.0 else out


def rotation_from_quat_wxyz(q: np.ndarray) -> np.ndarray:
    """Rotation matrix of a quaternion (w, x, y, z); normalised first."""
    w, x, y, z = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def orientation_error(R_d: np.ndarray, R: np.ndarray) -> np.ndarray:
    """Rotation vector [rad] taking ``R`` to ``R_d``, in world axes: log(R_d R^T)."""
    return pin.log3(R_d @ R.T)
