"""The moving chassis of the paper's test set-up (Sec. V-A): floor friction of a planar carriage.

"The manipulator is controlled by a position control method, and the payload module is
fixed on a moving chassis": the passive (or lightweight) interface rides on a carriage that
moves in the floor plane (x, y, yaw) when the guide surfaces push it hard enough. Its
dynamics are integrated with the active interface's inside the contact model's implicit
substeps (:mod:`.contact_dynamics`), because the two bodies interact through the stiff
guide-ring contact, which no co-simulation step could split.

Floor friction (all in the chassis frame, at the chassis centre of mass, SI):

- **limit surface**: the set of planar friction wrenches (f_x, f_y, t_z) the floor can
  supply is taken as the ellipsoid (f_x / f_x,max)^2 + (f_y / f_y,max)^2 + (t_z / t_max)^2
  <= 1 with f_x,max = mu N (or c_rr N along x on fixed wheels), f_y,max = mu N,
  t_max = mu N c, N the normal load and c the torsional lever of the support layout (for
  supports at distance c from the centre, c exactly; the ellipsoid is the standard
  approximation of the limit surface of a planar slider: Goyal, Ruina & Papadopoulos,
  Wear 143 (1991); Howe & Cutkosky, IJRR 15 (1996)).
- **stick**: a stuck chassis does not move at all (no creep); it stays stuck while the
  wrench the contacts apply lies inside the *static* surface (mu = mu_s).
- **slip**: the friction wrench lies on the *kinetic* surface (mu = mu_k), opposite to
  the sliding twist by the normality rule: w = -A^-1 t / sqrt(t^T A^-1 t) with
  A^-1 = diag(f_x,max^2, f_y,max^2, t_max^2); at break-away (t = 0) the chassis starts
  sliding along A w_applied, the twist normal to the surface where the applied wrench
  leaves it (quasi-static pushing, Lynch & Mason 1996). A slip ends (stick) when the
  friction would reverse the twist within a substep.
- **normal load**: N = m g + F_down, F_down the downward contact force on the chassis
  (the arm's push adds to the weight); tilting moments are taken by the floor (the
  chassis does not tip).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit

from ..errors import ConfigError
from .contact_layout import P

__all__ = ["ChassisParams", "limit_axes", "inside", "friction_wrench", "breakaway_wrench"]


@dataclass(frozen=True)
class ChassisParams:
    """Parameters of the moving chassis (SI). Sources: the paper gives none (it says only
    "a moving chassis"); every value is an assumption with a range, the docs
    (docs/interface-geometry.md, "The docking rig") give the reasons.

    mass [kg]: chassis plus payload module (assumed 20, range 5-50: a module mock-up on a
    small lab cart). inertia [kg m^2]: yaw inertia about the centre of mass; nan = a
    uniform square plate of side ``size`` (m size^2 / 6). size [m]: side of the square
    support footprint (assumed 0.5, range 0.3-0.8). lever [m]: torsional friction lever;
    nan = supports at the footprint's corners (size / sqrt 2). mu_s, mu_k [-]: static and
    kinetic floor friction (assumed 0.03 and 0.02 for a cart on swivel casters, range
    0.005-0.3: the upper end is a carriage sliding on pads). rolling_resistance [-]: when
    > 0, the chassis runs on fixed wheels along its x axis with this resistance
    coefficient there (y and yaw keep mu). g [m/s^2]: gravity for the normal load.
    ring_x, ring_y [m]: the interface axis relative to the chassis centre of mass, chassis
    axes (assumed 0: the module centred on the chassis).
    """

    mass: float = 20.0
    inertia: float = float("nan")
    size: float = 0.5
    lever: float = float("nan")
    mu_s: float = 0.03
    mu_k: float = 0.02
    rolling_resistance: float = 0.0
    g: float = 9.81
    ring_x: float = 0.0
    ring_y: float = 0.0

    def __post_init__(self) -> None:
        for name in ("mass", "size", "g"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0.0):
                raise ConfigError(f"must be a positive number, got {v!r}", field=f"chassis.{name}")
        for name in ("inertia", "lever"):
            v = getattr(self, name)
            if not math.isnan(v) and not (math.isfinite(v) and v > 0.0):
                raise ConfigError(
                    f"must be a positive number (or nan: derived from chassis.size), got {v!r}",
                    field=f"chassis.{name}",
                )
        for name in ("mu_k", "rolling_resistance"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0.0):
                raise ConfigError(f"must be >= 0, got {v!r}", field=f"chassis.{name}")
        if not (math.isfinite(self.mu_s) and self.mu_s >= self.mu_k):
            raise ConfigError(
                f"static friction must be >= the kinetic one "
                f"(chassis.mu_k = {self.mu_k!r}), got {self.mu_s!r}",
                field="chassis.mu_s",
            )
        if self.mu_s == 0.0 and self.rolling_resistance == 0.0:
            raise ConfigError(
                "a frictionless chassis never stops: give chassis.mu_s > 0", field="chassis.mu_s"
            )

    @property
    def yaw_inertia(self) -> float:
        """[kg m^2]: ``inertia``, or the uniform square plate m a^2 / 6."""
        return self.inertia if not math.isnan(self.inertia) else self.mass * self.size**2 / 6.0

    @property
    def torsion_lever(self) -> float:
        """[m]: ``lever``, or supports at the corners of the footprint (a / sqrt 2)."""
        return self.lever if not math.isnan(self.lever) else self.size / math.sqrt(2.0)

    def fill(self, p) -> None:
        """Write the chassis entries of the model parameter vector (:class:`P`)."""
        p[P.CHASSIS] = 1.0
        p[P.CH_MASS] = self.mass
        p[P.CH_IZ] = self.yaw_inertia
        p[P.CH_MU_S] = self.mu_s
        p[P.CH_MU_K] = self.mu_k
        p[P.CH_RR] = self.rolling_resistance
        p[P.CH_LEVER] = self.torsion_lever
        p[P.CH_G] = self.g
        p[P.CH_RING] = self.ring_x
        p[P.CH_RING + 1] = self.ring_y


@njit(cache=True)
def limit_axes(p, N, static, ax):
    """Semi-axes of the limit surface for the normal load ``N`` [N] into ``ax``:
    f_x,max, f_y,max [N], t_max [N m] (chassis axes); ``static`` selects mu_s or mu_k."""
    mu = p[P.CH_MU_S] if static else p[P.CH_MU_K]
    n = max(N, 0.0)
    rr = p[P.CH_RR]
    ax[0] = (rr if rr > 0.0 else mu) * n
    ax[1] = mu * n
    ax[2] = mu * n * p[P.CH_LEVER]


@njit(cache=True)
def inside(ax, fx, fy, tz):
    """True when the wrench (chassis axes) lies inside the ellipsoid of semi-axes ``ax``."""
    s = 0.0
    for a, w in ((ax[0], fx), (ax[1], fy), (ax[2], tz)):
        if a <= 0.0:
            if w != 0.0:
                return False
        else:
            s += (w / a) * (w / a)
    return s <= 1.0


@njit(cache=True)
def friction_wrench(ax, vx, vy, wz, out):
    """Kinetic friction wrench on the sliding chassis (chassis axes) for its twist
    (vx, vy, wz): ``-A^-1 t / sqrt(t^T A^-1 t)`` (normality on the ellipsoid ``ax``).
    Returns False (and zero) for a zero twist."""
    a0, a1, a2 = ax[0] * ax[0], ax[1] * ax[1], ax[2] * ax[2]
    q = a0 * vx * vx + a1 * vy * vy + a2 * wz * wz
    if q <= 0.0:
        out[0] = out[1] = out[2] = 0.0
        return False
    inv = 1.0 / math.sqrt(q)
    out[0] = -a0 * vx * inv
    out[1] = -a1 * vy * inv
    out[2] = -a2 * wz * inv
    return True


@njit(cache=True)
def breakaway_wrench(ax_s, ax_k, fx, fy, tz, out):
    """Friction wrench at break-away under the applied wrench (fx, fy, tz) (chassis axes):
    the twist starts along A_s w (normal to the static surface where w leaves it), and the
    friction is the kinetic surface's wrench opposing that twist."""
    tx = fx / (ax_s[0] * ax_s[0]) if ax_s[0] > 0.0 else fx * 1e30
    ty = fy / (ax_s[1] * ax_s[1]) if ax_s[1] > 0.0 else fy * 1e30
    tw = tz / (ax_s[2] * ax_s[2]) if ax_s[2] > 0.0 else tz * 1e30
    return friction_wrench(ax_k, tx, ty, tw, out)
