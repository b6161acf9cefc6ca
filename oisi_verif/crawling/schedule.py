"""Time law of a planned gait: where the body and each interface are at time t.

A gait (:mod:`.locomotion`) is a sequence of steps; here each branch swing lasts
``swing_time`` and each body move ``body_time`` [s], one after the other from t = 0. Within
a step the phase ``s = (1 - cos(pi tau)) / 2`` (``tau`` the normalised time) starts and ends
at rest. A swinging interface follows :func:`.locomotion.swing_point` (round the shoulder,
lifted by ``lift`` [m]) and turns its yaw from the yaw it docked with to the truss-aligned
yaw of its new support point; an attached interface keeps its support point and its docked
yaw while the body moves.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import numpy as np

from .locomotion import Gait, swing_point
from .robot import BRANCHES, CrawlerModel
from .spec import CrawlSpec

__all__ = ["BranchTarget", "GaitSchedule"]


@dataclass(frozen=True)
class BranchTarget:
    """Commanded interface position [m] (world) and yaw [rad]; ``stance``: attached."""

    xyz: np.ndarray
    yaw: float
    stance: bool


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def _smooth(tau: float) -> float:
    return 0.5 * (1.0 - math.cos(math.pi * min(max(tau, 0.0), 1.0)))


class GaitSchedule:
    """Evaluate the planned motion at any time ``t`` [s] (immutable after construction)."""

    def __init__(self, spec: CrawlSpec, gait: Gait | None, start, model: CrawlerModel):
        self.spec = spec
        self.model = model
        timing = spec.timing
        self._q = model.neutral()
        steps = gait.steps if gait is not None else ()
        # the centre before every step, to look ahead over each branch's stance
        centres, centre = [], tuple(start)
        for step in steps:
            centres.append(centre)
            if step.kind == "body":
                centre = step.end
        centres.append(centre)
        foot = dict(gait.initial) if gait is not None else {}
        yaw = {b: self._dock_yaw(b, foot[b], steps, centres, 0) for b in foot}
        self._starts: list[float] = []
        self._segs: list[tuple] = []
        t = 0.0
        for k, step in enumerate(steps):
            dur = timing.swing_time if step.kind == "branch" else timing.body_time
            new_yaw = (
                self._dock_yaw(step.branch, step.end, steps, centres, k + 1)
                if step.kind == "branch"
                else None
            )
            self._starts.append(t)
            self._segs.append((t, dur, step, centres[k], dict(foot), dict(yaw), new_yaw))
            if step.kind == "branch":
                foot[step.branch] = step.end
                yaw[step.branch] = new_yaw
            t += dur
        self.duration = t
        self._final = (centres[-1], dict(foot), dict(yaw))
        self.periods = sum(1 for s in self._segs if s[2].kind == "body")

    def _azimuth(self, centre, branch: str, node) -> float:
        c = self.spec.truss.xy(centre)
        q = self.model.set_body(self._q.copy(), c[0], c[1], 0.0)
        d = self.spec.truss.xy(node) - self.model.world_shoulder(q, branch)
        return math.atan2(d[1], d[0])

    def _dock_yaw(self, branch: str, node, steps, centres, k0: int) -> float:
        """Truss-aligned interface yaw [rad] for docking ``branch`` at ``node`` before step
        ``k0``: the one of the four (k * 90 deg) that keeps the roll joint nearest zero over
        the whole stance, until the branch swings again. The roll needed is
        ``yaw - azimuth - pi`` (the face's x axis points back to the shoulder at zero roll,
        see ``CrawlerModel.attach_yaw``) and changes with the azimuth of the support point
        seen from the moving shoulder."""
        k_end = next(
            (
                k
                for k in range(k0, len(steps))
                if steps[k].kind == "branch" and steps[k].branch == branch
            ),
            len(steps),
        )
        az0 = self._azimuth(centres[k0], branch, node)
        dev = [0.0]
        for k in range(k0, k_end + 1):
            d = self._azimuth(centres[min(k, len(centres) - 1)], branch, node) - az0
            dev.append(_wrap(d))
        lo, hi = min(dev), max(dev)
        best, best_cost = 0.0, math.inf
        for j in range(4):
            yaw = j * math.pi / 2
            roll0 = _wrap(yaw - az0 - math.pi)
            cost = max(abs(roll0 - lo), abs(roll0 - hi))
            if cost < best_cost - 1e-12:
                best, best_cost = yaw, cost
        return best

    def _segment(self, t: float):
        k = bisect.bisect_right(self._starts, t) - 1
        if k < 0 or not self._segs or t >= self.duration:
            return None
        return self._segs[k]

    def body_xy(self, t: float) -> np.ndarray:
        """Commanded body centre [m] at ``t``."""
        seg = self._segment(t)
        truss = self.spec.truss
        if seg is None:
            return truss.xy(self._final[0] if t >= self.duration else self._centre0())
        t0, dur, step, centre, _, _, _ = seg
        if step.kind != "body":
            return truss.xy(centre)
        s = _smooth((t - t0) / dur)
        return (1 - s) * truss.xy(step.start) + s * truss.xy(step.end)

    def _centre0(self):
        return self._segs[0][3] if self._segs else self._final[0]

    def period(self, t: float) -> int:
        """Index of the motion period under way at ``t`` (number of periods when done)."""
        seg = self._segment(t)
        return self.periods if seg is None else seg[2].period

    def _parked(self, centre, branch: str) -> BranchTarget:
        """No support point to hold (the start is not a valid stance): the interface stays
        where the mid stance puts it, not attached."""
        c = self.spec.truss.xy(centre)
        M = self.model.interface_pose(self.model.neutral(c[0], c[1]), branch)
        return BranchTarget(
            M.translation.copy(), math.atan2(M.rotation[1, 0], M.rotation[0, 0]), False
        )

    def targets(self, t: float) -> dict[str, BranchTarget]:
        """Commanded interface of every branch at ``t``."""
        seg = self._segment(t)
        truss = self.spec.truss
        if seg is None:
            centre, foot, yaw = self._final
            return {
                b: (
                    BranchTarget(np.append(truss.xy(foot[b]), 0.0), yaw[b], True)
                    if b in foot
                    else self._parked(centre, b)
                )
                for b in BRANCHES
            }
        t0, dur, step, centre, foot, yaw, y1 = seg
        out = {}
        for b in BRANCHES:
            if step.kind == "branch" and step.branch == b:
                s = _smooth((t - t0) / dur)
                c = truss.xy(centre)
                q = self.model.set_body(self._q.copy(), c[0], c[1], 0.0)
                sh = self.model.world_shoulder(q, b)
                xyz = swing_point(
                    sh, truss.xy(step.start), truss.xy(step.end), s, self.spec.timing.lift
                )
                # interpolate the roll the face needs (yaw - azimuth - pi), not the yaw,
                # so that the roll joint moves monotonically between two in-range values
                pa = math.atan2(*(truss.xy(step.start) - sh)[::-1])
                pb = math.atan2(*(truss.xy(step.end) - sh)[::-1])
                dphi = _wrap(pb - pa)
                roll_a, roll_b = _wrap(yaw[b] - pa - math.pi), _wrap(y1 - pb - math.pi)
                face_yaw = (1 - s) * roll_a + s * roll_b + pa + s * dphi + math.pi
                out[b] = BranchTarget(xyz, face_yaw, False)
            else:
                out[b] = BranchTarget(np.append(truss.xy(foot[b]), 0.0), yaw[b], True)
        return out
