"""Named layouts of the contact model's packed float64 arrays.

The compiled kernels of :mod:`.contact_dynamics` and :mod:`.contact_step` take their
state, parameters and results as flat float64 arrays (numba passes those without
conversion). Each array's layout is declared here once, as an ``IntEnum`` of offsets: a
kernel reads ``p[P.MASS]`` or ``s[S.V + i]``, never a bare position, and the Python side
fills the arrays through the same names. ``SIZE`` is the length of each array. Blocks
are addressed by their offset and the block sizes below (``s[S.R:S.R + MAT3]``); the
components of a 3-vector block are ``+ 0``, ``+ 1``, ``+ 2`` and a row-major 3 x 3 block's
element (i, j) is ``+ 3 * i + j``. Beside the model's arrays: the generalised coordinates
of the implicit step (:class:`G`), the components of a wrench (:class:`WR`), the contact
statistics (:class:`STAT`), the rest flags (:class:`FL`), the face scratch of the solid
queries (:class:`BB`) and the parts of :func:`~.contact_dynamics.advance`'s scratch
(:class:`WS`, :class:`MATS`, :class:`QS`).

Frames: ``W0`` is the rig frame -- the counterpart frame C at its initial pose (fixed).
With a fixed counterpart C = W0; on a moving chassis C moves in W0 by the chassis pose.
"""

from __future__ import annotations

from enum import IntEnum

__all__ = [
    "S",
    "M",
    "P",
    "Q",
    "O",
    "RES",
    "LAW",
    "G",
    "WR",
    "STAT",
    "FL",
    "BB",
    "WS",
    "MATS",
    "QS",
    "VEC3",
    "SPATIAL",
    "MAT3",
    "NDOF",
    "N_ACTIVE",
    "PIECE_MAX",
    "BB_STRIDE",
    "WB",
    "N_W",
]

#: length of a 3-vector block
VEC3 = 3
#: length of a wrench or twist block (force or velocity, then torque or angular velocity)
SPATIAL = 6
#: length of a row-major 3 x 3 block
MAT3 = 9


class S(IntEnum):
    """Active body state, W0 frame: COM position [m], rotation A -> W0 (row-major),
    COM velocity [m/s], angular velocity [rad/s]."""

    COM = 0
    R = 3
    V = 12
    W = 15
    SIZE = 18


class M(IntEnum):
    """Mount input in W0: target position of the sensor point [m], rotation (row-major),
    twist (v [m/s] at the mount point, omega [rad/s]), applied wrench (world axes, about
    the sensor point) [N, N m]."""

    X = 0
    R = 3
    V = 12
    W = 15
    WRENCH = 18
    SIZE = 24


class P(IntEnum):
    """Model parameters (SI).

    Body: mass, principal inertia (A axes), COM and sensor point (A frame). Contact law:
    Hunt-Crossley dissipation ``C_HC``, friction ``MU``, ``V_EPS`` (the stiffness and
    exponent are per sample point, :class:`LAW`). Mount: stiffness and damping diagonals
    in the mount frame (lateral, axial, tilt, yaw). Gravity on the active (W0 axes).
    Broad phase: top heights of the two point clouds, their bounding boxes, the largest
    distance of an active point from the COM. Event control: ``TOUCH_FORCE`` [N] (a new
    contact starts with at most this force; 0: fixed substeps), ``IMPACT_FRACTION``,
    ``MIN_SUBSTEP`` (fraction of the nominal substep), ``RESOLVE`` (largest omega h of a
    contact in an impact), ``V_IMPACT`` [m/s] (normal speed above which a contact is in an
    impact), ``GROWTH`` (largest ratio of consecutive substeps). Chassis (``CHASSIS`` = 1:
    the counterpart rides on a planar chassis, :mod:`.chassis`): mass, yaw inertia about
    its COM, static and kinetic friction, rolling resistance along its x axis (0: none),
    torsional friction lever, gravity for the normal load, ring-axis position in the
    chassis frame relative to the chassis COM. ``THETA``: where in the substep the
    stiffness forces are taken (:func:`~.contact_dynamics._implicit_step`).
    """

    MASS = 0
    INERTIA = 1
    COM = 4
    SENSOR = 7
    C_HC = 10
    MU = 11
    V_EPS = 12
    K_LAT = 13
    K_AX = 14
    K_TILT = 15
    K_YAW = 16
    C_LAT = 17
    C_AX = 18
    C_TILT = 19
    C_YAW = 20
    GRAVITY = 21
    TOP_C = 24
    TOP_A = 25
    BOX_A_LO = 26
    BOX_A_HI = 29
    BOX_C_LO = 32
    BOX_C_HI = 35
    R_MAX = 38
    TOUCH_FORCE = 39
    IMPACT_FRACTION = 40
    MIN_SUBSTEP = 41
    RESOLVE = 42
    V_IMPACT = 43
    GROWTH = 44
    CHASSIS = 45
    CH_MASS = 46
    CH_IZ = 47
    CH_MU_S = 48
    CH_MU_K = 49
    CH_RR = 50
    CH_LEVER = 51
    CH_G = 52
    CH_RING = 53
    THETA = 55
    SIZE = 56


class Q(IntEnum):
    """The model's second state array. Chassis: pose of its COM in W0 (x, y [m], yaw
    [rad]), its twist (vx, vy [m/s], wz [rad/s]), the stick flag (1: stuck), the last
    normal load on the floor [N] and the last friction wrench of the floor on the chassis
    (fx, fy [N], tz [N m], W0 axes, at its COM). Integrator: the substep the event control
    last asked for (``H_LAST`` [s], 0: none; the growth limit's memory) and the active's
    acceleration over the last substep (``ACC``: linear at the COM [m/s^2], angular
    [rad/s^2], W0 axes; the event control's predictions use it). ``DISSIPATED`` [J]: the
    work done by the contacts' Hunt-Crossley damping and friction so far (for energy
    balances)."""

    X = 0
    Y = 1
    PSI = 2
    VX = 3
    VY = 4
    WZ = 5
    STUCK = 6
    LOAD = 7
    FRICTION = 8
    H_LAST = 11
    ACC = 12
    DISSIPATED = 18
    SIZE = 19


class O(IntEnum):  # noqa: E742 (one-letter block names like S, M, P, Q)
    """Results of a step: contact wrench on the active (W0 axes, about A's origin), the
    deepest penetration [m], contacts carrying force, the wrench of the active on the
    mount (W0 axes, about the mount point), substeps done, the largest normal force of
    one contact [N], the number of substeps the event control shortened, the elastic
    energy stored in the contacts [J] (sum of K d^(n+1) / (n + 1))."""

    WRENCH = 0
    MAX_DEPTH = 6
    COUNT = 7
    MOUNT_WRENCH = 8
    SUBSTEPS = 14
    MAX_FN = 15
    IMPACT_SUBSTEPS = 16
    ELASTIC = 17
    SIZE = 18


class RES(IntEnum):
    """Derived outputs of :func:`~.contact_dynamics.summarize`: contact wrench on the
    active in A (about A's origin) and at the sensor point (A axes); A from its seated
    pose (C axes), yaw about the axis and tilt of the axis from seated [rad]; A's origin
    and rotation in W0; the velocity of A's origin (W0); the Hall reading [T] along -z
    of A; the pose of C in W0 (origin, yaw)."""

    WRENCH_A = 0
    WRENCH_S = 6
    REL_POS = 12
    REL_YAW = 15
    REL_TILT = 16
    X_A = 17
    R_A = 20
    V_A = 29
    HALL = 32
    C_POS = 33
    C_YAW = 36
    SIZE = 37


class LAW(IntEnum):
    """Contact law of one sample point, ``F_n = K d^N (1 + c_hc d')``: its coefficient
    ``K`` (a point: the Hertz constant [N/m^1.5]; a sample of a crest edge: the line
    stiffness times the edge length it stands for [N/m^N]), exponent ``N``, and the depth
    ``D_TOUCH`` [m] at which its force is the event control's touch force."""

    K = 0
    N = 1
    D_TOUCH = 2
    SIZE = 3


class G(IntEnum):
    """Generalised coordinates of the implicit step (velocities ``nu``, ``dnu``; forces
    ``F``, ``fk``; columns of ``K``, ``D``, ``Jv``, ``Jn``), W0 axes: the active's COM
    velocity (``LX``..``LZ``) and angular velocity (``AX``..``AZ``), then the chassis'
    planar twist at its COM (``CX``, ``CY``: velocity, ``CZ``: yaw rate). The forces are
    the active's force and torque about its COM, then the chassis' planar force and yaw
    torque about its COM."""

    LX = 0
    LY = 1
    LZ = 2
    AX = 3
    AY = 4
    AZ = 5
    CX = 6
    CY = 7
    CZ = 8
    SIZE = 9


#: all generalised coordinates (the active's twist, the chassis' planar twist)
NDOF = int(G.SIZE)
#: the active body's coordinates (the leading block; a fixed or stuck chassis has no more)
N_ACTIVE = int(G.CX)


class WR(IntEnum):
    """Components of a wrench (force, then torque) or a twist block of length
    :data:`SPATIAL`, relative to the block's offset (``O.WRENCH + WR.TY``)."""

    FX = 0
    FY = 1
    FZ = 2
    TX = 3
    TY = 4
    TZ = 5
    SIZE = 6


class STAT(IntEnum):
    """Contact statistics of one substep (:func:`~.contact_dynamics._contact_terms`):
    deepest penetration [m], contacts carrying force, largest normal force [N], downward
    force of the contacts on the chassis [N], power dissipated by the normal damping and
    the friction [W], elastic energy of the contacts [J]."""

    MAX_DEPTH = 0
    COUNT = 1
    MAX_FN = 2
    DOWN = 3
    POWER = 4
    ELASTIC = 5
    SIZE = 6


class FL(IntEnum):
    """Rest flags of :func:`~.contact_dynamics.step_model`: time at rest [s], sleeping
    (1: the last step was skipped), the last contact force (W0) [N]."""

    REST_TIME = 0
    SLEEPING = 1
    FORCE = 2
    SIZE = 5


#: length of the piece-contact scratch (``cd``, rows of ``cn``) of one solid query
PIECE_MAX = 8
#: values per face in :class:`BB`: the depth, then the outward normal (3)
BB_STRIDE = 4


class BB(IntEnum):
    """Face scratch of the solid queries (:func:`~.contact_queries._bb_add`): the three
    faces of a convex piece the point is least deep behind, each its depth ``D*`` [m] and
    outward unit normal ``N*`` (3), ``D1 <= D2 <= D3``; face i (0, 1, 2) starts at
    ``BB_STRIDE * i``."""

    D1 = 0
    N1 = 1
    D2 = 4
    N2 = 5
    D3 = 8
    N3 = 9
    SIZE = 12


class MATS(IntEnum):
    """The 3 x 3 blocks of :func:`~.contact_dynamics.advance`'s scratch, row-major:
    ``W`` the :data:`N_W` work blocks of :func:`~.contact_dynamics._mount_terms`, then
    R (A -> W0), Rc (C -> W0), Rrel (A -> C), Iw (world inertia)."""

    W = 0
    R = 63
    RC = 72
    RREL = 81
    IW = 90
    SIZE = 99


class WB(IntEnum):
    """The work blocks ``W`` of :func:`~.contact_dynamics._mount_terms` (each 3 x 3):
    the mount's rotation increment, its rotation, the translational and rotational
    stiffness and damping in W0, the skew matrix of the sensor lever."""

    RINC = 0
    RM = 1
    KT = 2
    DT = 3
    KR = 4
    DR = 5
    SX = 6
    SIZE = 7


class QS(IntEnum):
    """The solid-query scratch of :func:`~.contact_dynamics.advance`: depths and normals
    of one query's pieces (``CD``, ``CN``: :data:`PIECE_MAX` entries), those of the event
    control's predicted queries (``SD``, ``SN``), the face scratch (``BN``, :class:`BB`)."""

    CD = 0
    CN = 8
    SD = 32
    SN = 40
    BN = 64
    SIZE = 76


class WS(IntEnum):
    """The vectors of :func:`~.contact_dynamics.advance`'s scratch (offsets in its last
    block): C's origin (``TC``), the relative COM position and twist in C, A's origin in
    W0 and in C, the contact and mount wrenches, the contact statistics (:class:`STAT`),
    the clearance, the chassis' static and kinetic limit axes, its friction and holding
    wrenches, the mount's orientation error, the expected mean twist in W0 (``VE``,
    ``WE``), the relative twist in W0 (``VW``, ``WW``) and the expected twist in C
    (``VEC``, ``WEC``)."""

    TC = 0
    CREL = 3
    VREL = 6
    WREL = 9
    XA = 12
    XR = 15
    FC = 18
    MW = 24
    STATS = 30
    CLR = 36
    AXS = 37
    AXK = 40
    FR = 43
    HW = 46
    EV = 49
    VE = 52
    WE = 55
    VW = 58
    WW = 61
    VEC = 64
    WEC = 67
    SIZE = 70


#: number of work blocks of :class:`WB`
N_W = int(WB.SIZE)

# the declarations above are checked against their sizes where they are used (import time)
assert MATS.R == N_W * MAT3 and MATS.SIZE == MATS.IW + MAT3
assert QS.CN == PIECE_MAX and QS.SD == QS.CN + PIECE_MAX * VEC3
assert QS.SN == QS.SD + PIECE_MAX and QS.BN == QS.SN + PIECE_MAX * VEC3
assert QS.SIZE == QS.BN + BB.SIZE and BB.D2 == BB_STRIDE and BB.D3 == 2 * BB_STRIDE
assert WS.STATS + STAT.SIZE == WS.CLR and WS.FC + WR.SIZE == WS.MW
