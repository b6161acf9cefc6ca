"""Contact mechanics of a rigid active interface against the passive ring or the lightweight plate.

Physics (all SI):

- **bodies**: the active interface is one rigid body (6 DoF; mass, inertia and centre of
  mass from :class:`BodyParams`); the counterpart (passive ring or lightweight plate) is
  either fixed, its frame C then being the model's world W0 (the rig frame), or rides on
  a planar chassis (:mod:`.chassis`: 3 DoF, floor friction, stick or slip) and C moves
  in W0. The active ring frame ``A`` is the ring frame of :mod:`.geometry` (origin at the
  ring base centre, z out of the face).
- **contacts from the geometry, both directions**: sample points on the convex features of
  each side (guide-surface vertices, lobe ridges, anti-torsional top edges, rims;
  :meth:`GuideRing.crest_edges`) are tested against the *solid* of the other side. A solid
  is a union of pieces (lobe, groove floor, groove flanks, housing, central flat); a point
  inside a lobe piece leaves through its nearest face (intersection semantics at
  ridges), a point inside several pieces gets one contact per piece (union semantics in
  grooves and concave corners), pieces the point is deeper than ``d_cut`` inside are
  ignored when a shallow one exists (those faces are interior). Convex edges of a piece
  are rounded (``edge_radius``): a point near an edge gets the normal of the rounded
  edge, between the two faces, instead of either face's (edge-on-edge contacts).
  The anti-torsional faces are set back by ``at_clearance`` (running-fit play).
- **normal law** (Hunt-Crossley): ``F_n = K d^n (1 + c_hc d')``, ``F_n >= 0``
  (REFERENCES.md: Hertz K for Al-Al, R = 2 mm: 2.3e9 N/m^1.5, n = 1.5).
- **friction**: regularised Coulomb ``F_t = -mu F_n v_t / sqrt(|v_t|^2 + v_eps^2)``.
- **mount**: a 6-DoF spring-damper between the mount pose (the arm flange) and the
  sensor frame of the active interface, stiffness/damping diagonal in the mount frame
  (lateral, axial, tilt, yaw), plus an optional applied wrench.
- **integration**: a linearly implicit theta-method on the Newton-Euler equations with the
  contact stiffness (taken at ``theta`` of the substep), contact damping, friction (as a
  velocity-dependent damper with lagged coefficient) and the mount stiffness (fully
  implicit) in the implicit matrix (:func:`~.contact_dynamics._implicit_step`);
  ``substep`` [s] is the longest internal step, which the event control shortens;
  rotation by the exponential map. The mount pose moves within a step with its twist.
  A cheap envelope test (no atan2) skips points that cannot touch; in free flight the
  rest of a step is taken at once; a body at rest under a static mount sleeps.

Profiling (``benchmarks/docking_trial.py``) showed the contact queries and the implicit
matrix assembly (6 x 6; 9 x 9 with the chassis) dominate (some 4000 substeps x 380
sample points per 2 s trial), so the kernels are compiled with numba (``cache=True``, compiled once per machine into ``__pycache__``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..rotations import quat_of, quat_rot
from . import contact_queries as cq
from .chassis import ChassisParams
from .contact_dynamics import step_model
from .contact_layout import FL, LAW, MAT3, SPATIAL, VEC3, M, O, P, Q, S
from .design import ACTIVE, TABLE_III, GuideRingDesign
from .geometry import E_ALUMINIUM, GuideRing, LightweightPlate, rot_z

__all__ = [
    "ContactParams",
    "BodyParams",
    "MountParams",
    "ContactModel",
    "quat_to_rot",
    "rot_to_quat",
]


def quat_to_rot(qw, qx, qy, qz) -> np.ndarray:
    """Rotation matrix of the (normalised) quaternion (w, x, y, z) (:func:`quat_rot`)."""
    R = np.empty((3, 3))
    if not quat_rot(float(qw), float(qx), float(qy), float(qz), R):
        raise ValueError("zero quaternion")
    return R


def rot_to_quat(R: np.ndarray) -> np.ndarray:
    """Quaternion (w, x, y, z), w >= 0, of the rotation matrix R (:func:`quat_of`)."""
    q = np.empty(4)
    quat_of(np.ascontiguousarray(R, dtype=float), q)
    return q


#: overlap [m] of the guide ring's neighbouring convex pieces beyond their boundaries
#: (``contact_queries.RG_EXT``), so that no point falls between two pieces
RING_PIECE_OVERLAP = 1.0e-3

#: Effective modulus [Pa] of an aluminium-aluminium contact, E* = E / (2 (1 - nu^2)) with
#: E = 70 GPa, nu = 0.33 (REFERENCES.md, contact mechanics): 39.3 GPa.
E_STAR_AL_AL = E_ALUMINIUM / (2.0 * (1.0 - 0.33**2))


def hertz_line_stiffness(E_star: float, rho: float, load_per_length: float) -> float:
    """Secant stiffness per unit length [N/m^2] of a cylinder of radius ``rho`` [m] pressed
    on a flat with ``load_per_length`` P' [N/m] (Johnson, Contact Mechanics, 1985,
    sec. 5.6): the approach d = P' / (pi E*) (2 ln(4 rho / a) - 1), with the contact
    half-width a = sqrt(4 P' rho / (pi E*)), gives K_line = P' / d =
    pi E* / (2 ln(4 rho / a) - 1). ``E_star`` [Pa] is the effective modulus."""
    a = math.sqrt(4.0 * load_per_length * rho / (math.pi * E_star))
    return math.pi * E_star / (2.0 * math.log(4.0 * rho / a) - 1.0)


@dataclass(frozen=True)
class ContactParams:
    """Contact laws and detection parameters (SI).

    **Laws.** Every sample point carries its own Hunt-Crossley law F_n = K d^n (1 + c_hc d').
    The guide-surface vertices are points: K [N/m^1.5], n = 1.5, Hertz for Al-Al with a
    2 mm corner radius (REFERENCES.md). A sample of a crest edge (ridge, anti-torsional
    top edge, rim) stands for the length of edge l_i around it (trapezoidal rule,
    :meth:`GuideRing.crest_lengths`) and gets the line law K = K_line l_i, n = n_line: the
    edge force is then a line integral that converges as the sampling is refined (with a
    point law per sample, the force of a line contact grows with the number of samples).
    K_line [N/m^2], n_line: Hertz line contact of a cylinder of the fillet radius rho on a
    flat (Johnson, Contact Mechanics, 1985, sec. 5.6: d = P' / (pi E*) (2 ln(4 rho / a) - 1)
    for P' per unit length, a = sqrt(4 P' rho / (pi E*)) the half-width), linear in d to
    within its logarithm; with E* = 39.3 GPa (Al-Al), rho = 0.5 mm and P' = 1e4 N/m:
    K_line = pi E* / (2 ln(4 rho / a) - 1) = 1.35e10 N/m^2 (1.08e10..1.81e10 for
    P' = 1e3..1e5; :func:`hertz_line_stiffness`). P' = 1e4 N/m is a seated edge's load
    (some 100 N over the order of 10 mm of edge in contact).
    c_hc [s/m]: dissipation, 1.5 (1 - e) / v_ref with restitution e = 0.8 at
    v_ref = 0.03 m/s (REFERENCES.md: e ~ 0.6-0.9). mu [-]: Coulomb coefficient
    (REFERENCES.md: 0.1-0.3 for anodised or lubricated Al). v_eps [m/s]: friction
    regularisation.

    **Geometry.** edge_spacing [m]: largest distance between samples on the ridges and
    anti-torsional edges, rim_spacing [m] on the rims, bridge_spacing [m] on the
    lightweight plate's bridge ends (:class:`~.geometry.LightweightPlate`; the smaller of it
    and edge_spacing is used). d_cut [m]: depth beyond which a
    piece's faces count as interior. at_clearance [m]: set-back of each anti-torsional
    face (GuideRing.at_clearance), a running-fit play without which the vertical faces jam
    (assumption: 0.2 mm). edge_radius [m]: fillet radius of the convex edges of the solids
    (assumption: 0.5 mm); it gives edge contacts a normal between the two faces.

    **Time.** substep [s]: longest internal step. sleep_v [m/s], sleep_w [rad/s],
    sleep_time [s]: rest detection (0 disables sleeping). Event control
    (:func:`~.contact_dynamics._touch_limit`, :func:`~.contact_dynamics._contact_limit`);
    its parameters are assumed (numerical-method parameters), each with a range and the
    reason for its value:

    touch_force [N] -- a new contact starts with at most this force (0 turns the
    first-touch and compression control off). 0.3 N, range 0.1-1 N: small against the
    forces the trials resolve (first-touch impact peaks of 7-12 N, docs/arm-and-control.md;
    seat forces of hundreds of N), about 4 % of the smallest; a lower one cuts more
    substeps (the whole control costs some 45 % of a 2 s trial's time,
    benchmarks/RESULTS.md). The touch depth is then 0.26 um for a vertex, 13 nm for a
    3 mm edge sample. A contact that starts deep gains energy: a flat drop at a 1 ms step whose contacts started 15 um deep (points the
    prediction missed) rebounded with e = 1.47 (docs/interface-geometry.md).

    impact_fraction [-] -- a contact deepens by at most this fraction of max(depth, touch
    depth) per substep. 0.5, range 0.25-1: the force K d^n then grows by at most
    1.5^1.5 = 1.8 (vertex) or 1.5 (line law) per substep, so an impact's force rise spans
    several substeps; lower costs substeps on every contact that closes.

    resolve [-] -- omega h of every contact in an impact stays below this (0 turns it off).
    0.05: the step keeps about exp(-pi theta omega h / 2) of an impact's rebound speed,
    3.9 % low at the default theta = 1/2 (7.5 % of the rebound energy), 7.6 % low at
    theta = 1 (14.5 % of the energy).

    v_impact [m/s] -- normal speed above which a contact is in an impact (rule of
    ``resolve``). 1e-3 m/s, range 1e-4 - 1e-2: 1/30 of the 30 mm/s approach, so the trials'
    impacts are resolved; below it the Hunt-Crossley damping c_hc d' is under 1 % of the
    force, so the integrator's damping barely matters, and resting or slowly sliding
    contacts (one edge sample of the line law on the 1 kg body: omega of about 5e3 rad/s)
    do not hold the substep near 10 us.

    growth [-] -- a substep is at most this many times the last one the control asked for
    (0: no limit). 2, range 1.5-5 (the usual growth cap of step-size controllers): the
    predictions use the current twist and acceleration, valid over a step of about the
    last one's length; doubling brings the substep back from its floor to nominal in 6
    substeps.

    min_substep_fraction [-] -- no substep is shorter than this fraction of ``substep``.
    1/64, range 1/128-1/16: 7.8 us at the default 0.5 ms, below the ~10 us one edge
    sample's impact asks for, and a floor on the cost (at most 64 substeps per nominal
    one) where several stiff contacts would ask for less.

    theta [-]: the stiffness forces of the implicit step are taken at x + theta
    (x_new - x) (1: linearly implicit Euler; 1/2 halves its numerical damping and stays
    L-stable, :func:`~.contact_dynamics._implicit_step`).
    """

    K: float = 2.3e9
    n: float = 1.5
    K_line: float = float(f"{hertz_line_stiffness(E_STAR_AL_AL, 0.5e-3, 1.0e4):.3g}")
    n_line: float = 1.0
    c_hc: float = 10.0
    mu: float = 0.2
    v_eps: float = 1.0e-4
    substep: float = 5.0e-4
    edge_spacing: float = 3.0e-3
    rim_spacing: float = 6.0e-3
    bridge_spacing: float = LightweightPlate.bridge_spacing
    d_cut: float = 1.0e-3
    at_clearance: float = 0.2e-3
    edge_radius: float = 0.5e-3
    sleep_v: float = 2.0e-5
    sleep_w: float = 1.0e-3
    sleep_time: float = 0.02
    touch_force: float = 0.3
    impact_fraction: float = 0.5
    resolve: float = 0.05
    v_impact: float = 1.0e-3
    growth: float = 2.0
    theta: float = 0.5
    min_substep_fraction: float = 1.0 / 64.0


@dataclass(frozen=True)
class BodyParams:
    """The active interface as a rigid body, in its ring frame A.

    Defaults: Table II (1 kg, 95 mm diameter, 86 mm height); a uniform cylinder from the
    lobe tips (z = H) back to z = H - 86 mm, so the centre of mass is at z = H - 43 mm
    and the sensor (flange) frame at the back face z = H - 86 mm (assumption).
    """

    mass: float = ACTIVE.mass
    radius: float = 0.5 * ACTIVE.diameter
    length: float = ACTIVE.height
    front_z: float = TABLE_III.H

    @property
    def com(self) -> np.ndarray:
        return np.array([0.0, 0.0, self.front_z - 0.5 * self.length])

    @property
    def sensor(self) -> np.ndarray:
        return np.array([0.0, 0.0, self.front_z - self.length])

    @property
    def inertia(self) -> np.ndarray:
        m, r, L = self.mass, self.radius, self.length
        ixx = m * (3 * r * r + L * L) / 12.0
        return np.array([ixx, ixx, 0.5 * m * r * r])


@dataclass(frozen=True)
class MountParams:
    """6-DoF spring-damper between the mount (flange) pose and the sensor frame.

    Stiffness in the mount frame: lateral (x, y) [N/m], axial (z) [N/m], tilt (about
    x, y) [N m/rad], yaw (about z) [N m/rad]; damping [N s/m], [N m s/rad]. Defaults stand
    for an arm in position control with a compliant wrist/sensor stage (assumption, see
    the doc): laterally soft enough that the axial push can move it over the guide
    surfaces, damping ratio about 0.7 with the 1 kg body.
    """

    k_lat: float = 300.0
    k_ax: float = 4000.0
    k_tilt: float = 20.0
    k_yaw: float = 2.0
    c_lat: float = 24.0
    c_ax: float = 88.0
    c_tilt: float = 0.34
    c_yaw: float = 0.067


@dataclass
class ContactModel:
    """State and parameters of one active interface against one counterpart.

    ``counterpart`` is ``"passive"`` (guide ring) or ``"lightweight"`` (plate). The model's
    world is the rig frame W0: the counterpart frame at its nominal placement (chassis pose
    (0, 0, 0), :meth:`set_chassis_pose`). ``chassis``: the
    counterpart rides on a moving chassis (:mod:`.chassis`), C then moves in W0; None: it
    is fixed (C = W0). Poses are of the active *ring frame* A unless named ``sensor``;
    the seated pose and ``relative_pose`` are in C.
    """

    design: GuideRingDesign = TABLE_III
    counterpart: str = "passive"
    contact: ContactParams = field(default_factory=ContactParams)
    body: BodyParams = field(default_factory=BodyParams)
    mount: MountParams = field(default_factory=MountParams)
    gravity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    chassis: ChassisParams | None = None

    def __post_init__(self) -> None:
        if self.counterpart not in ("passive", "lightweight"):
            raise ValueError(
                f"counterpart must be 'passive' or 'lightweight', got {self.counterpart!r}"
            )
        cp = self.contact
        self.ring = GuideRing(self.design, at_clearance=cp.at_clearance)
        d = self.design
        # the active ring's solid: no housing outside R_o (its body is 2 R_o = 95 mm wide,
        # Table II); the passive's housing face (the payload module) is unbounded
        self.ga = cq.ring_vector(
            d,
            self.ring.z_centre,
            self.ring.z_out,
            cp.d_cut,
            cp.at_clearance,
            cp.edge_radius,
            ext=RING_PIECE_OVERLAP,
            r_housing=d.R_o,
        )
        self.pts_a = np.ascontiguousarray(self.ring.contact_points(cp.edge_spacing, cp.rim_spacing))
        self.len_a = self.ring.crest_lengths(cp.edge_spacing, cp.rim_spacing)
        if self.counterpart == "passive":
            self.kind = 0
            self.gc = self.ga.copy()
            self.gc[cq.RG_R_HOUSING] = math.inf
            self.pts_c = self.pts_a.copy()
            self.len_c = self.len_a.copy()
            self.seat_R, self.seat_p = self.ring.seated_transform()
            top_c = d.H
        else:
            self.kind = 1
            self.plate = LightweightPlate(d, bridge_spacing=cp.bridge_spacing)
            self.gc = cq.plate_vector(self.plate, cp.d_cut, cp.edge_radius)
            self.pts_c = np.ascontiguousarray(
                self.plate.contact_points(cp.edge_spacing, cp.rim_spacing)
            )
            self.len_c = np.asarray(
                self.plate.crest_lengths(cp.edge_spacing, cp.rim_spacing), dtype=float
            )
            self.seat_R, self.seat_p = self.plate.seated_transform()
            top_c = 0.0
        self.law_a = self._laws(self.len_a)
        self.law_c = self._laws(self.len_c)
        b, mp = self.body, self.mount
        p = np.zeros(P.SIZE)
        p[P.MASS] = b.mass
        p[P.INERTIA : P.INERTIA + VEC3] = b.inertia
        p[P.COM : P.COM + VEC3] = b.com
        p[P.SENSOR : P.SENSOR + VEC3] = b.sensor
        p[P.C_HC], p[P.MU], p[P.V_EPS] = cp.c_hc, cp.mu, cp.v_eps
        p[P.K_LAT], p[P.K_AX], p[P.K_TILT], p[P.K_YAW] = mp.k_lat, mp.k_ax, mp.k_tilt, mp.k_yaw
        p[P.C_LAT], p[P.C_AX], p[P.C_TILT], p[P.C_YAW] = mp.c_lat, mp.c_ax, mp.c_tilt, mp.c_yaw
        p[P.GRAVITY : P.GRAVITY + VEC3] = self.gravity
        p[P.TOP_C] = top_c
        p[P.TOP_A] = d.H
        # bounding boxes of the point clouds (far-apart test), speed bound radius
        p[P.BOX_A_LO : P.BOX_A_LO + VEC3] = self.pts_a.min(axis=0)
        p[P.BOX_A_HI : P.BOX_A_HI + VEC3] = self.pts_a.max(axis=0)
        p[P.BOX_C_LO : P.BOX_C_LO + VEC3] = self.pts_c.min(axis=0)
        p[P.BOX_C_HI : P.BOX_C_HI + VEC3] = self.pts_c.max(axis=0)
        p[P.R_MAX] = float(np.max(np.linalg.norm(self.pts_a - b.com, axis=1)))
        p[P.TOUCH_FORCE] = cp.touch_force
        p[P.IMPACT_FRACTION] = cp.impact_fraction
        p[P.MIN_SUBSTEP] = cp.min_substep_fraction
        p[P.RESOLVE] = cp.resolve
        p[P.V_IMPACT] = cp.v_impact
        p[P.GROWTH] = cp.growth
        p[P.THETA] = cp.theta
        if self.chassis is not None:
            self.chassis.fill(p)
        self.p = p
        n_max = 4 * (self.pts_a.shape[0] + self.pts_c.shape[0])
        self._dep = np.zeros(n_max)
        self._nrm = np.zeros((n_max, 3))
        self._cpt = np.zeros((n_max, 3))
        self._cm = np.zeros((n_max, 3))
        self._claw = np.zeros((n_max, LAW.SIZE))
        self.s = np.zeros(S.SIZE)
        self.q = np.zeros(Q.SIZE)
        self.q[Q.STUCK] = 1.0
        self.mvec = np.zeros(M.SIZE)
        self._m_last = np.full(M.SIZE, np.nan)
        self._fl = np.zeros(FL.SIZE)  # time at rest [s], sleeping, last force
        self._sleep = np.array([cp.sleep_time, cp.sleep_v, cp.sleep_w])
        self.out = np.zeros(O.SIZE)
        self.set_chassis_pose(0.0, 0.0, 0.0)
        self.set_pose(*self.seated_pose())

    def _laws(self, lengths: np.ndarray) -> np.ndarray:
        """Per-point contact laws (:class:`LAW`): a point law where the length is 0 (a
        vertex), the line law times the sample's edge length elsewhere; the touch depth
        where the force reaches ``contact.touch_force`` (0 when the control is off)."""
        cp = self.contact
        law = np.zeros((len(lengths), LAW.SIZE))
        line = lengths > 0.0
        law[:, LAW.K] = np.where(line, cp.K_line * lengths, cp.K)
        law[:, LAW.N] = np.where(line, cp.n_line, cp.n)
        if cp.touch_force > 0.0:
            law[:, LAW.D_TOUCH] = (cp.touch_force / law[:, LAW.K]) ** (1.0 / law[:, LAW.N])
        return np.ascontiguousarray(law)

    def set_chassis_pose(self, x: float, y: float, yaw: float) -> None:
        """Place the counterpart's frame C at (x, y, yaw) in the rig frame W0 (the chassis
        at rest, stuck); without a chassis only (0, 0, 0) is possible."""
        if self.chassis is None:
            if x or y or yaw:
                raise ValueError("a fixed counterpart cannot be displaced; give a chassis")
            return
        ch = self.chassis
        c, s = math.cos(yaw), math.sin(yaw)
        q = self.q
        q[Q.X] = x - (c * ch.ring_x - s * ch.ring_y)
        q[Q.Y] = y - (s * ch.ring_x + c * ch.ring_y)
        q[Q.PSI] = yaw
        q[Q.VX] = q[Q.VY] = q[Q.WZ] = 0.0
        q[Q.STUCK] = 1.0
        q[Q.H_LAST] = 0.0

    def counterpart_pose(self) -> tuple[np.ndarray, float]:
        """Origin of C in W0 [m] and its yaw [rad] (the chassis pose)."""
        if self.chassis is None:
            return np.zeros(3), 0.0
        ch, q = self.chassis, self.q
        c, s = math.cos(q[Q.PSI]), math.sin(q[Q.PSI])
        return (
            np.array(
                [
                    q[Q.X] + c * ch.ring_x - s * ch.ring_y,
                    q[Q.Y] + s * ch.ring_x + c * ch.ring_y,
                    0.0,
                ]
            ),
            float(q[Q.PSI]),
        )

    # ------------------------------------------------------------------ poses
    def seated_pose(self, dx=0.0, dy=0.0, dz=0.0, yaw=0.0) -> tuple[np.ndarray, np.ndarray]:
        """Ring-frame pose (R, x_A) of the active displaced from seated (world frame)."""
        if self.counterpart == "passive":
            return self.ring.mate_transform(dx, dy, dz, yaw)
        return self.plate.mate_transform(dx, dy, dz, yaw)

    def sensor_pose_of(self, R: np.ndarray, x_A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Sensor-frame pose for a ring-frame pose (same axes, point offset)."""
        return R, x_A + R @ self.body.sensor

    def set_pose(
        self, R: np.ndarray, x_A: np.ndarray, v=(0.0, 0.0, 0.0), w=(0.0, 0.0, 0.0)
    ) -> None:
        """Place the active ring frame at (R, x_A) with COM velocity v and angular velocity w."""
        self.s[S.COM : S.COM + VEC3] = x_A + R @ self.body.com
        self.s[S.R : S.R + MAT3] = np.asarray(R, dtype=float).ravel()
        self.s[S.V : S.V + VEC3] = v
        self.s[S.W : S.W + VEC3] = w
        self._fl[FL.REST_TIME] = 0.0

    @property
    def sleeping(self) -> bool:
        """The last step was skipped: the body is at rest under a static mount."""
        return bool(self._fl[FL.SLEEPING])

    @sleeping.setter
    def sleeping(self, value: bool) -> None:
        self._fl[FL.SLEEPING] = 1.0 if value else 0.0

    @property
    def R(self) -> np.ndarray:
        """Rotation of A in W0."""
        return self.s[S.R : S.R + MAT3].reshape(3, 3).copy()

    @property
    def x_A(self) -> np.ndarray:
        """Origin of A in W0 [m]."""
        return self.s[S.COM : S.COM + VEC3] - self.R @ self.body.com

    def relative_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """(dp, dR): ring-frame displacement from the seated pose and rotation
        ``dR = R R_seat^T``, both in the counterpart's current frame C."""
        tc, yaw = self.counterpart_pose()
        Rc = rot_z(yaw)
        R = Rc.T @ self.R
        return Rc.T @ (self.x_A - tc) - self.seat_p, R @ self.seat_R.T

    def relative_yaw_tilt(self) -> tuple[float, float]:
        """Yaw about the interface axis [rad] and tilt of the axis [rad] from seated."""
        _, dR = self.relative_pose()
        yaw = math.atan2(dR[1, 0] - dR[0, 1], dR[0, 0] + dR[1, 1])
        tilt = math.acos(max(-1.0, min(1.0, dR[2, 2])))
        return yaw, tilt

    # --------------------------------------------------------------- stepping
    def set_mount(
        self,
        R_m: np.ndarray,
        x_m: np.ndarray,
        v_m=(0.0, 0.0, 0.0),
        w_m=(0.0, 0.0, 0.0),
        wrench=(0.0,) * 6,
    ) -> None:
        """Mount (flange) pose = target pose of the sensor frame, its twist, applied wrench."""
        self.mvec[M.X : M.X + VEC3] = x_m
        self.mvec[M.R : M.R + MAT3] = np.asarray(R_m, dtype=float).ravel()
        self.mvec[M.V : M.V + VEC3] = v_m
        self.mvec[M.W : M.W + VEC3] = w_m
        self.mvec[M.WRENCH : M.WRENCH + SPATIAL] = wrench

    def advance(self, h: float) -> None:
        """Advance by ``h`` [s] in substeps no longer than ``contact.substep``
        (:func:`step_model`).

        Sleeping (as in rigid-body engines): once the body has been at rest
        (|v| < ``contact.sleep_v``, |w| < ``contact.sleep_w``) for ``contact.sleep_time``
        with a static, unchanged mount and applied wrench, the state is an equilibrium
        and the step is skipped; any change of the mount input wakes it.
        """
        code = step_model(
            self.s,
            self.q,
            self.mvec,
            self._m_last,
            self._fl,
            self.p,
            self.ga,
            self.kind,
            self.gc,
            self.pts_a,
            self.law_a,
            self.pts_c,
            self.law_c,
            h,
            self.contact.substep,
            self._sleep,
            self.out,
            self._dep,
            self._nrm,
            self._cpt,
            self._cm,
            self._claw,
        )
        if code < 0:
            raise FloatingPointError("contact model diverged (non-finite state)")

    # ----------------------------------------------------------------- output
    @property
    def contact_wrench_world(self) -> np.ndarray:
        """Contact wrench on the active [N, N m], world axes, about the ring-frame origin."""
        return self.out[O.WRENCH : O.WRENCH + SPATIAL].copy()

    def contact_wrench_interface(self) -> np.ndarray:
        """Contact wrench in the active ring frame A (axes and origin)."""
        R = self.R
        w = self.out[O.WRENCH : O.WRENCH + SPATIAL]
        return np.concatenate([R.T @ w[:3], R.T @ w[3:]])

    def contact_wrench_sensor(self) -> np.ndarray:
        """Contact wrench moved to the sensor frame (origin at the sensor point, A axes)."""
        wi = self.contact_wrench_interface()
        r = -self.body.sensor  # from the sensor point to the ring origin, A frame
        return np.concatenate([wi[:3], wi[3:] + np.cross(r, wi[:3])])

    @property
    def max_depth(self) -> float:
        return float(self.out[O.MAX_DEPTH])

    @property
    def n_contacts(self) -> int:
        return int(self.out[O.COUNT])

    @property
    def mount_wrench(self) -> np.ndarray:
        """Wrench of the active interface on the mount (world axes, about the mount point)."""
        return self.out[O.MOUNT_WRENCH : O.MOUNT_WRENCH + SPATIAL].copy()
