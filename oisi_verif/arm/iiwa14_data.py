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
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

__all__ = [
    "JOINT_OFFSETS",
    "FLANGE_OFFSET",
    "JOINT_AXES",
    "Q_LIMIT_DEG",
    "TAU_MAX",
    "DQ_MAX_DEG",
    "MASS_SETS",
    "LINK_RADII",
    "Cylinder",
    "ToolStack",
    "ArmSpec",
    "DEFAULT_SPEC",
    "GEAR_RATIO",
    "ROTOR_INERTIA",
    "ROTOR_INERTIA_RANGE",
    "HD_SIZE",
    "HD_STIFFNESS",
    "GEAR_STIFFNESS",
    "GEAR_STIFFNESS_RANGE",
    "SENSOR_DEFLECTION",
    "SENSOR_DEFLECTION_RANGE",
    "SENSOR_STIFFNESS",
    "JOINT_ZETA",
    "JOINT_ZETA_RANGE",
    "MOTOR_OMEGA",
    "MOTOR_OMEGA_RANGE",
    "MOTOR_ZETA",
    "MOTOR_ZETA_RANGE",
    "JointDriveSpec",
    "DEFAULT_DRIVES",
]

#: Joint origins along the arm axis [m]: base -> A1, A1 -> A2, ..., A6 -> A7 (REFERENCES.md,
#: "URDF joint offsets"). Cumulated they give the DH d values 0.36, 0.42, 0.40 (+ 0.126 with
#: the flange), which is the check that they are the iiwa 14 R820's.
JOINT_OFFSETS: tuple[float, ...] = (0.1575, 0.2025, 0.2045, 0.2155, 0.1845, 0.2155, 0.081)
#: A7 -> flange [m] (REFERENCES.md).
FLANGE_OFFSET: float = 0.045
#: Joint axes in the link frames (= world axes at q = 0), from the modified DH alphas.
JOINT_AXES: tuple[tuple[float, float, float], ...] = (
    (0.0, 0.0, 1.0),
    (0.0, 1.0, 0.0),
    (0.0, 0.0, 1.0),
    (0.0, -1.0, 0.0),
    (0.0, 0.0, 1.0),
    (0.0, 1.0, 0.0),
    (0.0, 0.0, 1.0),
)
#: Symmetric joint position limits [deg] (KUKA data sheet, REFERENCES.md).
Q_LIMIT_DEG: tuple[float, ...] = (170.0, 120.0, 170.0, 120.0, 170.0, 120.0, 175.0)
#: Joint torque limits [N m] (REFERENCES.md).
TAU_MAX: tuple[float, ...] = (320.0, 320.0, 176.0, 176.0, 110.0, 40.0, 40.0)
#: Joint velocity limits [deg/s] (REFERENCES.md).
DQ_MAX_DEG: tuple[float, ...] = (85.0, 85.0, 100.0, 75.0, 130.0, 135.0, 135.0)

#: Link masses [kg] for links 1..7 (REFERENCES.md). See the module docstring for the choice.
MASS_SETS: Mapping[str, tuple[float, ...]] = MappingProxyType(
    {
        "identified": (3.948, 4.503, 2.455, 2.612, 3.410, 3.388, 0.354),  # Stuerz et al. 2017
        "tuned": (5.76, 6.35, 3.5, 3.5, 3.5, 1.8, 1.2),  # iiwa_stack / Drake
    }
)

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
        return tuple(
            Cylinder(m, r, L) for m, r, L in zip(self.link_masses, self.link_radii, lengths)
        )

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


# ------------------------------------------------------------------ joint drives
# The elastic-joint model (``joint_model = "elastic"``, :mod:`oisi_verif.arm.joints`):
# per joint a motor (rotor inertia J_m behind a gear of ratio N, seen from the link side as
# B = J_m N^2), a Harmonic Drive gear and a joint torque sensor in series between motor
# and link (stiffness K_j = (1/K_gear + 1/K_sensor)^-1), and KUKA's motor position loop.
# KUKA publishes none of these numbers. Each is sourced below or marked *assumed* with a
# range [a, b] and the reason; ``docs/arm-and-control.md`` section 2 has the same table.

#: Gear ratio N of every joint [1]. Source: Drake's iiwa 14 model, "estimated rotor
#: inertia and gear ratio", ``drake:gear_ratio 160`` on each joint (RobotLocomotion/drake
#: pull request 19344, 2023); an estimate, not a KUKA figure. Only B = J_m N^2 enters the
#: model, so the uncertainty is carried by ROTOR_INERTIA_RANGE.
GEAR_RATIO: tuple[float, ...] = (160.0,) * 7

#: Rotor inertia J_m of each motor, motor side [kg m^2]. *Assumed* from the two public
#: estimates for the iiwa family: 4.54e-5 kg m^2 (Drake's iiwa 14 model, pull request
#: 19344, 2023) and 1.737e-4 kg m^2 (Drake's iiwa 7 model, pull request 20420, 2023,
#: "160 * 160 * 0.0001737109 = 4.447" reflected). The larger value is taken for the
#: 320 N m shoulder joints A1-A2, the smaller for the wrist A5-A7, and 1.0e-4 kg m^2 in
#: between for A3-A4 (a motor size between the two), because the motors' torques scale
#: with the joints' torque limits. Reflected B = J_m N^2: 4.45, 4.45, 2.56, 2.56, 1.16,
#: 1.16, 1.16 kg m^2.
ROTOR_INERTIA: tuple[float, ...] = (1.737e-4, 1.737e-4, 1.0e-4, 1.0e-4, 4.54e-5, 4.54e-5, 4.54e-5)
#: Range of ROTOR_INERTIA [kg m^2] per joint (*assumed*; e_s = 4.54e-5, e_l = 1.737e-4 the
#: two estimates above, each a single value for all seven joints). A3-A4: [e_s, e_l]
#: (rounded to 0.45e-4, 1.74e-4), the nominal 1.0e-4 between. A1-A2: [e_s, 1.44 e_l],
#: widened above the larger estimate since these joints carry 320 N m, the largest torque
#: of the iiwa family, and their motors may be larger than either estimate. A5-A7:
#: [0.22 e_s, 1.32 e_s], widened below the smaller estimate (a factor 4.5) since their
#: 110 N m and 40 N m are 1/3 and 1/8 of the shoulders' torque, and not reaching e_l.
ROTOR_INERTIA_RANGE: tuple[tuple[float, float], ...] = (
    (0.45e-4, 2.5e-4),
    (0.45e-4, 2.5e-4),
    (0.45e-4, 1.74e-4),
    (0.45e-4, 1.74e-4),
    (0.1e-4, 0.6e-4),
    (0.1e-4, 0.6e-4),
    (0.1e-4, 0.6e-4),
)

#: Harmonic Drive size of each joint (*assumed*: KUKA does not publish its gears). The
#: smallest CSG size whose repeated-peak torque rating reaches the joint's data-sheet
#: torque limit TAU_MAX (e.g. CSG-25-100: repeated peak 204 N m against A3/A4's 176 N m).
HD_SIZE: tuple[int, ...] = (32, 32, 25, 25, 20, 17, 17)

#: Torsional stiffness of Harmonic Drive CSF/CSG cup-type gears, reduction ratio 80 and
#: more, by size: (T1 [N m], T2 [N m], K1, K2, K3 [N m/rad]). Source: Harmonic Drive
#: "CSF & CSG Series component sets and housed units" catalogue, engineering data,
#: torsional stiffness table (K1 for 0-T1, K2 for T1-T2, K3 above T2). K1 agrees with a
#: second transcription of the same table in kgf m/arcmin (0.3, 0.47, 0.92, 2.0 kgf m/arcmin
#: for sizes 17, 20, 25, 32 = 1.0e4, 1.6e4, 3.1e4, 6.7e4 N m/rad); K2 and K3 were not
#: cross-checked against a second copy.
HD_STIFFNESS: dict[int, tuple[float, float, float, float, float]] = {
    17: (3.9, 12.0, 1.0e4, 1.4e4, 1.6e4),
    20: (7.0, 25.0, 1.6e4, 2.5e4, 2.9e4),
    25: (14.0, 48.0, 3.1e4, 5.0e4, 5.7e4),
    32: (29.0, 108.0, 6.7e4, 11.0e4, 12.0e4),
}


def _gear_stiffness() -> tuple[tuple[float, ...], tuple[tuple[float, float], ...]]:
    """Nominal gear stiffness: the catalogue segment (K1 or K2) holding the joint's gravity
    torque at the docking pose (A2: 53 N m on size 32, A4: 31 N m on size 25, in T1..T2;
    the other joints carry less than T1 there), i.e. the tangent stiffness about the
    static load. Range: [K1, K3] of the size (the whole torque-torsion curve)."""
    docking_torque = (0.0, 53.2, 0.0, 30.9, 0.0, 0.0, 0.0)  # |g(q)| [N m], docking pose
    nominal, ranges = [], []
    for size, t in zip(HD_SIZE, docking_torque):
        t1, t2, k1, k2, k3 = HD_STIFFNESS[size]
        nominal.append(k1 if t < t1 else (k2 if t < t2 else k3))
        ranges.append((k1, k3))
    return tuple(nominal), tuple(ranges)


#: Gear torsional stiffness per joint [N m/rad] and its range (from HD_SIZE, HD_STIFFNESS:
#: 6.7e4, 11e4, 3.1e4, 5.0e4, 1.6e4, 1.0e4, 1.0e4 N m/rad).
GEAR_STIFFNESS, GEAR_STIFFNESS_RANGE = _gear_stiffness()

#: Joint torque sensor: twist at the joint's data-sheet torque limit [rad] (*assumed*:
#: KUKA does not publish its sensors). 0.1 deg at full scale, range [0.03, 0.3] deg: a
#: strain-gauge torsion element is sized for ~1e-3 strain at full scale, which over a
#: compact spoke element of a few centimetres gives a twist of that order. The sensor
#: stiffness is then TAU_MAX / SENSOR_DEFLECTION.
SENSOR_DEFLECTION: float = math.radians(0.1)
SENSOR_DEFLECTION_RANGE: tuple[float, float] = (math.radians(0.03), math.radians(0.3))
#: Joint torque sensor stiffness [N m/rad] (1.8e5, 1.8e5, 1.0e5, 1.0e5, 6.3e4, 2.3e4,
#: 2.3e4 N m/rad).
SENSOR_STIFFNESS: tuple[float, ...] = tuple(t / SENSOR_DEFLECTION for t in TAU_MAX)

#: Damping ratio of each joint spring about its two-inertia mode [1] (*assumed*): the
#: structural damping of a Harmonic Drive and a metal torque sensor is light; 0.05, range
#: [0.02, 0.2]. D_j = 2 zeta_j sqrt(K_j B M_ii / (B + M_ii)) at the start pose.
JOINT_ZETA: float = 0.05
JOINT_ZETA_RANGE: tuple[float, float] = (0.02, 0.2)

#: Motor position-loop natural frequency [rad/s] (*assumed*; KUKA does not publish its
#: loop gains): 2 pi 30 Hz, range 2 pi [10, 60] Hz. A cascaded drive loop (velocity loop
#: of bandwidth w_v ~ 2 pi 100 Hz, position-loop gain k_v ~ 60 1/s, common for servo
#: drives with Harmonic Drive gears) acts on the motor like a PD of natural frequency
#: sqrt(w_v k_v) = 2 pi 31 Hz. Gains K_pm = w_m^2 B, K_dm = 2 zeta_m w_m B (the loop tuned
#: on the motor's own inertia, link side).
MOTOR_OMEGA: float = 2.0 * math.pi * 30.0
MOTOR_OMEGA_RANGE: tuple[float, float] = (2.0 * math.pi * 10.0, 2.0 * math.pi * 60.0)
#: Motor position-loop damping ratio [1] (*assumed*): 1, range [0.7, 1.6] (the cascade
#: above gives w_v / (2 sqrt(w_v k_v)) = 1.6).
MOTOR_ZETA: float = 1.0
MOTOR_ZETA_RANGE: tuple[float, float] = (0.7, 1.6)


@dataclass(frozen=True)
class JointDriveSpec:
    """The drive data of the seven joints (SI units, link side where it matters).

    ``gear_ratio`` N [1], ``rotor_inertia`` J_m [kg m^2] (motor side),
    ``gear_stiffness`` and ``sensor_stiffness`` [N m/rad], ``joint_zeta`` [1],
    ``motor_omega`` [rad/s], ``motor_zeta`` [1]. Defaults: the values above.
    """

    gear_ratio: tuple[float, ...] = GEAR_RATIO
    rotor_inertia: tuple[float, ...] = ROTOR_INERTIA
    gear_stiffness: tuple[float, ...] = GEAR_STIFFNESS
    sensor_stiffness: tuple[float, ...] = SENSOR_STIFFNESS
    joint_zeta: float = JOINT_ZETA
    motor_omega: float = MOTOR_OMEGA
    motor_zeta: float = MOTOR_ZETA

    @property
    def reflected_inertia(self) -> tuple[float, ...]:
        """B_i = J_m,i N_i^2 [kg m^2], the rotor inertia seen from the link."""
        return tuple(j * n * n for j, n in zip(self.rotor_inertia, self.gear_ratio))

    @property
    def joint_stiffness(self) -> tuple[float, ...]:
        """K_j,i = (1/K_gear,i + 1/K_sensor,i)^-1 [N m/rad]: gear and sensor in series."""
        return tuple(
            1.0 / (1.0 / kg + 1.0 / ks)
            for kg, ks in zip(self.gear_stiffness, self.sensor_stiffness)
        )


DEFAULT_DRIVES = JointDriveSpec()
