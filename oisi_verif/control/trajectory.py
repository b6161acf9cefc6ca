"""Approach trajectory of the docking tool: a transfer to a stand-off pose, then a feed
along the target's axis.

Frames: the **target** frame T is the face frame of the passive interface as the robot
believes it to be (origin on the face, z_T out of the face, towards the robot). The docked
tool pose is ``p_T`` with the tool's z axis against z_T: ``R_dock = R_T R_flip(yaw)``,
where ``R_flip = R_y(pi) R_z(yaw)`` turns the tool over (faces towards each other) and
``yaw`` [rad] fixes the turn about the axis (the interface is 90-degree symmetric).

Phases (all positions in world, SI):

0. **hold**, t < t_start: the start pose (time for the F/T sensor's tare at rest).
1. **transfer**, t_start <= t < t_start + T1: minimum jerk (Flash & Hogan 1985) in
   position and in the rotation angle, from the start pose to the stand-off pose
   ``p_T + d_s z_T``: s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5, tau = (t - t_start) / T1;
   zero velocity and acceleration at both ends.
2. **feed**, t >= t_feed = t_start + T1: along -z_T with a trapezoidal speed profile: ramp to ``v`` over
   ``t_acc``, constant ``v``, ramp down so as to stop exactly at depth ``d_s + d_over``
   below the stand-off pose (``d_over`` > 0: beyond the docked pose, the overtravel that an
   impedance controller needs to press). The orientation stays ``R_dock``.

:meth:`ApproachPlan.feed_speed` gives the feed-phase speed profile alone: the compliant
controller uses it to ramp its desired force so that its free-space motion is the same.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .kernels import feed_state

__all__ = ["min_jerk", "R_flip", "ApproachPlan", "PoseRef"]


def min_jerk(tau: float) -> tuple[float, float, float]:
    """(s, ds/dtau, d2s/dtau2) of the minimum-jerk profile at tau in [0, 1] (clamped)."""
    if tau <= 0.0:
        return 0.0, 0.0, 0.0
    if tau >= 1.0:
        return 1.0, 0.0, 0.0
    t2 = tau * tau
    t3 = t2 * tau
    return (
        10 * t3 - 15 * t3 * tau + 6 * t3 * t2,
        30 * t2 - 60 * t3 + 30 * t3 * tau,
        60 * tau - 180 * t2 + 120 * t3,
    )


def R_flip(yaw: float = 0.0) -> np.ndarray:
    """Tool orientation relative to the target frame when facing it: R_y(pi) R_z(yaw)."""
    c, s = math.cos(yaw), math.sin(yaw)
    Ry = np.array([[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]])
    Rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return Ry @ Rz


@dataclass(frozen=True)
class PoseRef:
    """A reference pose with its velocity: p [m], R, v [m/s], omega [rad/s] (world)."""

    p: np.ndarray
    R: np.ndarray
    v: np.ndarray
    omega: np.ndarray


@dataclass(frozen=True)
class ApproachPlan:
    """Transfer + feed (module docstring). ``p0``, ``R0``: start tool pose; ``p_T``,
    ``R_T``: believed target face frame; ``yaw`` [rad]; ``d_standoff`` [m] (> 0),
    ``T1`` [s] transfer time (0: start at the stand-off pose), ``t_start`` [s] hold before
    the transfer, ``v`` [m/s] feed speed,
    ``t_acc`` [s] feed speed ramp, ``d_over`` [m] overtravel beyond the docked pose."""

    p0: np.ndarray
    R0: np.ndarray
    p_T: np.ndarray
    R_T: np.ndarray
    yaw: float = 0.0
    d_standoff: float = 0.02
    T1: float = 1.0
    v: float = 0.01
    t_acc: float = 0.1
    d_over: float = 0.0
    t_start: float = 0.0

    def __post_init__(self):
        if self.d_standoff < 0 or self.v <= 0 or self.t_acc < 0 or self.T1 < 0 or self.t_start < 0:
            raise ValueError(
                "ApproachPlan: d_standoff >= 0, v > 0, t_acc >= 0, T1 >= 0 "
                f"expected (got {self.d_standoff}, {self.v}, {self.t_acc}, "
                f"{self.T1})"
            )
        if self.d_standoff + self.d_over < self.v * self.t_acc:
            raise ValueError(
                "ApproachPlan: the feed distance d_standoff + d_over is shorter "
                "than the speed ramps need (v t_acc)"
            )
        # derived poses, computed once (at() runs every control cycle)
        z_T = np.asarray(self.R_T, dtype=float)[:, 2].copy()
        object.__setattr__(self, "z_T", z_T)
        object.__setattr__(self, "R_dock", np.asarray(self.R_T, dtype=float) @ R_flip(self.yaw))
        object.__setattr__(
            self, "p_standoff", np.asarray(self.p_T, dtype=float) + self.d_standoff * z_T
        )
        object.__setattr__(self, "_zero3", np.zeros(3))
        object.__setattr__(self, "t_feed", self.t_start + self.T1)

    @property
    def feed_length(self) -> float:
        return self.d_standoff + self.d_over

    @property
    def feed_duration(self) -> float:
        """Time of the whole feed (ramp up, cruise, ramp down) [s]."""
        return self.feed_length / self.v + self.t_acc

    @property
    def t_contact_nominal(self) -> float:
        """Time at which the feed reaches the docked pose if nothing stops it [s]."""
        return self.t_feed + self._time_at_depth(self.d_standoff)

    def _time_at_depth(self, d: float) -> float:
        """Feed time [s] after t_feed at which the depth ``d`` is reached (bisection on the
        monotone ``feed_depth``)."""
        lo, hi = 0.0, self.feed_duration
        if d >= self.feed_length:
            return hi
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            if self.feed_depth(self.t_feed + mid) < d:
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi)

    def feed_speed(self, t: float) -> float:
        """Feed speed [m/s] (>= 0, along -z_T) at time t; 0 before t_feed and after the feed."""
        return feed_state(t, self.t_feed, self.v, self.t_acc, self.feed_duration)[1]

    def feed_depth(self, t: float) -> float:
        """Distance fed along -z_T since t_feed [m] (exact integral of ``feed_speed``;
        :func:`~oisi_verif.control.kernels.feed_state`)."""
        return feed_state(t, self.t_feed, self.v, self.t_acc, self.feed_duration)[0]

    def at(self, t: float) -> PoseRef:
        """Reference pose and velocity at time t [s]."""
        if t < self.t_start:
            return PoseRef(
                np.array(self.p0, dtype=float),
                np.array(self.R0, dtype=float),
                self._zero3,
                self._zero3,
            )
        if t < self.t_feed:
            s, ds, _ = min_jerk((t - self.t_start) / self.T1)
            sd = ds / self.T1
            dp = self.p_standoff - np.asarray(self.p0)
            rv = pin.log3(self.R_dock @ np.asarray(self.R0).T)  # world axes
            R = pin.exp3(s * rv) @ np.asarray(self.R0)
            return PoseRef(np.asarray(self.p0) + s * dp, R, sd * dp, sd * rv)
        depth = self.feed_depth(t)
        speed = self.feed_speed(t)
        return PoseRef(
            self.p_standoff - depth * self.z_T, self.R_dock, -speed * self.z_T, self._zero3
        )
