"""The hierarchical crawl planner (paper Sec. IV-C): map -> A* -> transition-point gait.

``plan_crawl(spec)`` runs the whole chain for one crawl description and returns every
intermediate result, with the reason when the goal is not reached.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .astar import MOVES, PathResult, astar
from .environment import CrawlMap, Node, build_map, fit_envelope
from .locomotion import (
    Gait,
    footprint_points,
    locomotion_mask,
    plan_gait,
    point_labels,
    transition_table,
)
from .robot import BRANCHES, CrawlerModel
from .spec import CrawlSpec
from .superellipse import Superellipse, configuration_obstacle

__all__ = ["CrawlPlan", "plan_crawl", "robot_workspaces", "robot_envelope", "segment_mask"]


@dataclass(frozen=True)
class CrawlPlan:
    """Result of planning one crawl. ``path_cost`` in m; ``min_clearance`` [m] between the
    robot envelope and the obstacles along the whole body trajectory (None without
    obstacles); ``timings`` [s] per stage; ``planning_time`` [s] their sum."""

    spec: CrawlSpec
    workspaces: Mapping[str, tuple[Node, ...]]
    envelope: Superellipse
    cmap: CrawlMap
    mask: np.ndarray
    path: PathResult
    gait: Gait | None
    table: Mapping[int, Mapping[str, tuple[Node, ...]]]
    labels: Mapping[str, Mapping[Node, int]]
    reached: bool
    reason: str
    min_clearance: float | None
    timings: Mapping[str, float]

    @property
    def path_cost(self) -> float:
        return self.path.cost * self.spec.truss.pitch if self.reached else math.inf

    @property
    def planning_time(self) -> float:
        return float(sum(self.timings.values()))


def robot_workspaces(model: CrawlerModel, pitch: float) -> dict[str, tuple[Node, ...]]:
    """Each branch's grid workspace from IK (see ``CrawlerModel.workspace``)."""
    return {b: model.workspace(b, pitch) for b in BRANCHES}


def robot_envelope(spec: CrawlSpec, workspaces: Mapping[str, tuple[Node, ...]]) -> Superellipse:
    """The body envelope: given in the spec, or the smallest ``a = b`` superellipse of shape
    ``envelope_eps`` around the robot's plan-view footprint."""
    if spec.envelope_ab is not None:
        return Superellipse(*spec.envelope_ab, spec.envelope_eps)
    pts = footprint_points(spec.robot, workspaces, spec.truss.pitch, spec.interface_radius)
    return fit_envelope(pts, spec.envelope_eps)


def segment_mask(cmap: CrawlMap, margin: float = 0.0, samples: int = 7) -> np.ndarray:
    """(nx, ny, 8): the straight body move keeps the envelope's clearance above ``margin``
    [m] all the way between the two nodes, not only at them.

    The gap is 1-Lipschitz, so a move between nodes whose gaps (less the margin) add up to
    more than its length is clear; only the others are sampled at ``samples`` interior
    points."""
    truss = cmap.truss
    nx, ny = truss.shape
    out = np.ones((nx, ny, 8), dtype=bool)
    if not cmap.obstacles:
        return out
    g = cmap.clearance - margin
    s = np.linspace(0.0, 1.0, samples + 2)[1:-1]
    moves, pts = [], []
    for k, (di, dj) in enumerate(MOVES):
        length = truss.pitch * math.hypot(di, dj)
        i0, i1 = max(0, -di), min(nx, nx - di)
        j0, j1 = max(0, -dj), min(ny, ny - dj)
        ga = g[i0:i1, j0:j1]
        gb = g[i0 + di : i1 + di, j0 + dj : j1 + dj]
        doubt = (ga > 0) & (gb > 0) & (ga + gb <= length)
        for i, j in zip(*np.nonzero(doubt)):
            a = (int(i) + i0, int(j) + j0)
            pa, pb = truss.xy(a), truss.xy((a[0] + di, a[1] + dj))
            moves.append((a[0], a[1], k))
            pts.append(pa + s[:, None] * (pb - pa))
    if moves:
        gap = (
            cmap.clearance_at(np.concatenate(pts), refine=1, iterations=16)
            .reshape(len(moves), samples)
            .min(axis=1)
        )
        for (i, j, k), gm in zip(moves, gap):
            if gm <= margin:
                out[i, j, k] = False
    return out


def _why_removed(cmap: CrawlMap, spec: CrawlSpec, node: Node, what: str) -> str:
    if cmap.colliding[node]:
        gaps = [
            float(
                configuration_obstacle(o, cmap.envelope).signed_distance(spec.truss.xy(node)[None])[
                    0
                ]
            )
            for o in cmap.obstacles
        ]
        k = int(np.argmin(gaps))
        return (
            f"{what} node {node} is colliding: the robot envelope there overlaps "
            f"'{spec.obstacle_names[k]}' (clearance {gaps[k]:.3f} m)"
        )
    lacking = [b for b in BRANCHES if not cmap.available(node, b)]
    return (
        f"{what} node {node} is suspending: branch {', '.join(lacking)} has no available "
        "support point in its workspace"
    )


def plan_crawl(spec: CrawlSpec, model: CrawlerModel | None = None) -> CrawlPlan:
    """Plan the crawl from ``spec.start`` to ``spec.goal``."""
    t = {}
    t0 = time.perf_counter()
    model = model or CrawlerModel(spec.robot)
    ws = robot_workspaces(model, spec.truss.pitch)
    envelope = robot_envelope(spec, ws)
    t["robot_workspace"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    cmap = build_map(
        spec.truss,
        spec.obstacles,
        envelope,
        ws,
        interface_radius=spec.interface_radius,
        clearance_margin=spec.clearance_margin,
    )
    mask = locomotion_mask(cmap) & segment_mask(cmap, spec.clearance_margin)
    t["map"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    res = astar(cmap.free, spec.start, spec.goal, edge_ok=mask)
    t["astar"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    gait = plan_gait(cmap, res.path) if res.reached else None
    t["gait"] = time.perf_counter() - t0

    table = transition_table(ws)
    labels = point_labels(spec.robot, ws, spec.truss.pitch)
    reason = ""
    if not res.reached:
        if not cmap.free[spec.start]:
            reason = _why_removed(cmap, spec, spec.start, "start")
        elif not cmap.free[spec.goal]:
            reason = _why_removed(cmap, spec, spec.goal, "goal")
        else:
            reason = (
                f"no path: {res.reason} (removed nodes and moves without transition "
                "support points wall the goal off)"
            )
    elif not gait.feasible:
        reason = gait.reason
    reached = res.reached and gait is not None and gait.feasible
    min_clear = None
    if spec.obstacles and res.reached:
        # sample the straight body moves between nodes, not only the nodes
        s = np.linspace(0.0, 1.0, 9)
        pts = [
            spec.truss.xy(a) + s[:, None] * (spec.truss.xy(b) - spec.truss.xy(a))
            for a, b in zip(res.path, res.path[1:])
        ] or [spec.truss.xy(res.path[0])[None]]
        min_clear = float(cmap.clearance_at(np.concatenate(pts)).min())
    return CrawlPlan(
        spec, ws, envelope, cmap, mask, res, gait, table, labels, reached, reason, min_clear, t
    )
