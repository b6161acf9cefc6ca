"""Published data of the KUKA LBR iiwa 14 R820 and of the tool stack on its flange.

Everything the URDF (``data/iiwa14.urdf``) is written from lives here, each number with
its source (``../shared/docs/REFERENCES.md``, section "KUKA LBR iiwa 14 R820", and the
paper's Table II) or, where no trustworthy value is published, the assumption made.

Frames (all at the zero configuration, which is the arm stretched straight up):
``link_0`` is the base, on the floor, z up. Each link frame ``link_i`` sits on joint
``A_i`` with the world's orientation at q = 0, so every joint origin is a pure
translation along z. The axes follow the modified DH parameters (alpha = 0, -90, 90, 90,
-90, -90, 90 deg): A1, A3, A5, A7 turn about +z, A2 and A6 about +y, A4 about -y.

Mass set
--------
Three link-mass sets are published (REFERENCES.md). We take the **identified** set of
Stuerz, Affolter and Smith (2017) as the default because it is the only complete set
(links 1-7) that was measured on a real iiwa 14 (with physical-feasibility constraints);
the "tuned" set used by some simulators (iiwa_stack, Drake) is a hand-made guess, heavier
by 5 kg, and the KUKA CAD list gives six values for seven links (link 1 missing, and its
alignment with the link numbers is ambiguous: its first value equals the identified
link-1 mass). The tuned set stays available (``MASS_SETS``) for sensitivity studies.

Inertias and centres of mass (assumption)
-----------------------------------------
No trustworthy per-link inertia or centre of mass is published with these masses, so each
moving link is modelled as a **solid homogeneous cylinder** on the arm axis, spanning from
its own joint to the next one (the segment lengths of the URDF joint offsets), with the
radius of the link housing given in ``LINK_RADII``. Its centre of mass is the segment's
mid-point; I_zz = m r^2 / 2, I_xx = I_yy = m (3 r^2 + L^2) / 12 about the centre of mass.
Real iiwa links have their centres of mass a few centimetres off the axis; with the
controllers' own models equal to the plant, this changes little for docking.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Mapping

__all__ = [
    "JOINT_OFFSETS", "FLANGE_OFFSET", "JOINT_AXES", "Q_LIMIT_DEG", "TAU_MAX", "DQ_MAX_DEG",
    "MASS_SETS", "LINK_RADII", "Cylinder", "ToolStack", "ArmSpec", "DEFAULT_SPEC",
]

#: Joint origins along the arm axis [m]: base -> A1, A1 -> A2, ..., A6 -> A7 (REFERENCES.md,
#: "URDF joint offsets"). Cumulated they give the DH d values 0.36, 0.42, 0.40 (+ 0.126 with
#: the flange), which is the check that they are the iiwa 14 R820's.
JOINT_OFFSETS: tuple[float, ...] = (0.1575, 0.2025, 0.2045, 0.2155, 0.1845, 0.2155, 0.081)
#: A7 -> flange [m] (REFERENCES.md).
FLANGE_OFFSET: float = 0.045
#: Joint axes in the link frames (= world axes at q = 0), from the modified DH alphas.
JOINT_AXES: tuple[tuple[float, float, float], ...] = (
    (0.0, 0.0, 1.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (0.0, -1.0, 0.0),
    (0.0, 0.0, 1.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0),
)
#: Symmetric joint position limits [deg] (KUKA data sheet, REFERENCES.md).
Q_LIMIT_DEG: tuple[float, ...] = (170.0, 120.0, 170.0, 120.0, 170.0, 120.0, 175.0)
#: Joint torque limits [N m] (REFERENCES.md).
TAU_MAX: tuple[float, ...] = (320.0, 320.0, 176.0, 176.0, 110.0, 40.0, 40.0)
#: Joint velocity limits [deg/s] (REFERENCES.md).
DQ_MAX_DEG: tuple[float, ...] = (85.0, 85.0, 100.0, 75.0, 130.0, 135.0, 135.0)

#: Link masses [kg] for links 1..7 (REFERENCES.md). See the module docstring for the choice.
MASS_SETS: Mapping[str, tuple[float, ...]] = MappingProxyType({
    "identified": (3.948, 4.503, 2.455, 2.612, 3.410, 3.388, 0.354),  # Stuerz et al. 2017
    "tuned": (5.76, 6.35, 3.5, 3.5, 3.5, 1.8, 1.2),                    # iiwa_stack / Drake
})

#: Assumed link-housing radii [m] for the cylinder inertias (the iiwa's links are about
#: 0.12-0.14 m across; the wrist is slimmer and link 7 is the flange disc). Assumption.
LINK_RADII: tuple[float, ...] = (0.065, 0.065, 0.065, 0.065, 0.06, 0.06, 0.045)


@dataclass(frozen=True)
class Cylinder:
    """A solid homogeneous cylinder on the local z axis, base at z = 0.

    ``mass`` [kg], ``radius`` [m], ``height`` [m]; the centre of mass is at z = height / 2.
    """

    mass: float
    radius: float
    height: float

    @property
    def com_z(self) -> float:
        return 0.5 * self.height

    @property
    def inertia_com(self) -> tuple[float, float, float]:
        """(I_xx, I_yy, I_zz) about the centre of mass [kg m^2]."""
        m, r, L = self.mass, self.radius, self.height
        ixx = m * (3.0 * r * r + L * L) / 12.0
        return ixx, ixx, 0.5 * m * r * r


@dataclass(frozen=True)
class ToolStack:
    """What sits on the flange: the 6-axis F/T sensor, then the active interface.

    ``sensor`` is the sensor body (mounted on the flange; its measuring plane, the frame
    ``ft_sensor``, is its tool-side face, so all of the sensor's own mass is on the robot
    side and only the interface is payload). The paper does not name its sensor: a generic
    80-mm class 6-axis sensor of 0.3 kg, 80 mm across and 35 mm high is **assumed**.

    ``interface`` is the active interface, Table II of the paper: 1 kg, 95 mm diameter,
    86 mm high; modelled as a solid cylinder, so its centre of mass is 43 mm above its
    mounting face (assumption). The ``tool`` frame is at the interface's mating face
    (86 mm above the sensor's measuring plane), z pointing out of the face.
    """

    sensor: Cylinder = Cylinder(mass=0.3, radius=0.040, height=0.035)
    interface: Cylinder = Cylinder(mass=1.0, radius=0.0475, height=0.086)

    @property
    def payload_mass(self) -> float:
        """Mass beyond the sensor's measuring plane [kg] (the active interface)."""
        return self.interface.mass

    @property
    def payload_com(self) -> tuple[float, float, float]:
        """Payload centre of mass in the ``ft_sensor`` frame [m]."""
        return (0.0, 0.0, self.interface.com_z)

    @property
    def tool_offset(self) -> float:
        """``ft_sensor`` -> ``tool`` along z [m]."""
        return self.interface.height


@dataclass(frozen=True)
class ArmSpec:
    """Everything the URDF is written from (SI units)."""

    mass_set: str = "identified"
    link_radii: tuple[float, ...] = LINK_RADII
    tool: ToolStack = field(default_factory=ToolStack)

    def __post_init__(self):
        if self.mass_set not in MASS_SETS:
            raise ValueError(f"mass_set '{self.mass_set}': expected one of {sorted(MASS_SETS)}")

    @property
    def link_masses(self) -> tuple[float, ...]:
        return MASS_SETS[self.mass_set]

    def link_cylinders(self) -> tuple[Cylinder, ...]:
        """Link i spans A_i -> A_{i+1} (link 7: A7 -> flange)."""
        lengths = JOINT_OFFSETS[1:] + (FLANGE_OFFSET,)
        return tuple(Cylinder(m, r, L) for m, r, L in
                     zip(self.link_masses, self.link_radii, lengths))

    @property
    def q_min(self) -> tuple[float, ...]:
        return tuple(-math.radians(a) for a in Q_LIMIT_DEG)

    @property
    def q_max(self) -> tuple[float, ...]:
        return tuple(math.radians(a) for a in Q_LIMIT_DEG)

    @property
    def dq_max(self) -> tuple[float, ...]:
        return tuple(math.radians(a) for a in DQ_MAX_DEG)


DEFAULT_SPEC = ArmSpec()
