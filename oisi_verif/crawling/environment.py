"""Environment map of the truss (paper Sec. IV-C, Fig. 7).

The planar truss is a grid of support points (lightweight interfaces), node ``(i, j)`` at
``origin + (i, j) * pitch`` [m] in the world frame (the truss plane). Every node is also a
candidate position of the robot centre. Two kinds of nodes are removed from the grid map:

- **colliding**: the robot's envelope (a superellipse about the robot centre) overlaps an
  obstacle (the module warehouse, a superellipse): the node lies inside the configuration
  obstacle ``O (+) (-B)`` (closed-form Minkowski sum, :mod:`.superellipse`); the signed gap
  (eq. S5) is also the node's clearance [m];
- **suspending**: some branch has no available support point in its workspace; a support
  point is available when the truss has an interface there and the interface disc of radius
  ``interface_radius`` is clear of every obstacle, i.e. the node is outside the Minkowski sum
  ``O (+) disc`` (the paper's "similar method").

Colliding takes precedence: a node counted as colliding is not counted as suspending.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from .robot import BRANCHES
from .superellipse import MinkowskiSum, Superellipse, configuration_obstacle

__all__ = ["Truss", "CrawlMap", "build_map", "fit_envelope", "Node"]

Node = tuple[int, int]


@dataclass(frozen=True)
class Truss:
    """A planar truss of ``nx`` by ``ny`` nodes at ``pitch`` [m] from ``origin`` [m].

    ``missing``: nodes where the truss carries no lightweight interface.
    """

    nx: int
    ny: int
    pitch: float
    origin: tuple[float, float] = (0.0, 0.0)
    missing: frozenset[Node] = field(default_factory=frozenset)

    def __post_init__(self) -> None:
        if self.nx < 1 or self.ny < 1:
            raise ValueError("the truss needs at least one node in each direction")
        if not (math.isfinite(self.pitch) and self.pitch > 0.0):
            raise ValueError("truss pitch must be a positive length in m")
        for n in self.missing:
            if not self.contains(n):
                raise ValueError(f"missing node {n} is not on the {self.nx} x {self.ny} truss")

    @property
    def shape(self) -> tuple[int, int]:
        return (self.nx, self.ny)

    def contains(self, node: Node) -> bool:
        return 0 <= node[0] < self.nx and 0 <= node[1] < self.ny

    def xy(self, node: Sequence[float]) -> np.ndarray:
        """World position [m] of a node (integer or fractional indices)."""
        return np.asarray(self.origin) + np.asarray(node, dtype=float) * self.pitch

    def nodes_xy(self) -> np.ndarray:
        """Positions of every node, shape (nx, ny, 2) [m]."""
        i, j = np.meshgrid(np.arange(self.nx), np.arange(self.ny), indexing="ij")
        return np.stack((self.origin[0] + i * self.pitch, self.origin[1] + j * self.pitch), -1)

    def interfaces(self) -> np.ndarray:
        """True where the truss carries an interface, shape (nx, ny)."""
        present = np.ones(self.shape, dtype=bool)
        for i, j in self.missing:
            present[i, j] = False
        return present


@dataclass(frozen=True)
class CrawlMap:
    """The global environment map: node classification and clearances.

    Arrays have the truss shape (nx, ny). ``clearance`` [m] is the signed gap between the
    robot envelope centred on the node and the nearest obstacle (+inf without obstacles).
    ``workspaces`` are the branches' grid offsets (see ``CrawlerModel.workspace``). The
    clearance is exact within two pitches of the configuration obstacle and a lower bound
    beyond (``clearance_at`` gives the exact gap anywhere).
    """

    truss: Truss
    obstacles: tuple[Superellipse, ...]
    envelope: Superellipse
    workspaces: Mapping[str, tuple[Node, ...]]
    interface_radius: float
    support: np.ndarray  # available support points
    colliding: np.ndarray
    suspending: np.ndarray
    clearance: np.ndarray

    @property
    def free(self) -> np.ndarray:
        """Nodes that remain in the map (neither colliding nor suspending)."""
        return ~(self.colliding | self.suspending)

    def available(self, node: Node, branch: str) -> tuple[Node, ...]:
        """The branch's available support points with the robot centre at ``node``."""
        out = []
        for di, dj in self.workspaces[branch]:
            n = (node[0] + di, node[1] + dj)
            if self.truss.contains(n) and self.support[n]:
                out.append(n)
        return tuple(out)

    def clearance_at(self, xy: np.ndarray, **search) -> np.ndarray:
        """Signed gap [m] between the envelope centred at each ``xy`` and the obstacles
        (``search``: options of ``support_gap``)."""
        xy = np.atleast_2d(np.asarray(xy, dtype=float))
        if not self.obstacles:
            return np.full(len(xy), math.inf)
        return np.min(
            [
                configuration_obstacle(o, self.envelope).signed_distance(xy, **search)
                for o in self.obstacles
            ],
            axis=0,
        )

    def stats(self) -> dict[str, int]:
        return dict(
            nodes=int(self.support.size),
            colliding=int(self.colliding.sum()),
            suspending=int(self.suspending.sum()),
            free=int(self.free.sum()),
            support_points=int(self.support.sum()),
        )


def build_map(
    truss: Truss,
    obstacles: Iterable[Superellipse],
    envelope: Superellipse,
    workspaces: Mapping[str, Iterable[Node]],
    *,
    interface_radius: float = 0.0475,
    clearance_margin: float = 0.0,
) -> CrawlMap:
    """Classify every node of ``truss`` (paper Fig. 7).

    ``envelope`` is posed relative to the robot centre; ``interface_radius`` [m] (47.5 mm,
    the active interface of Table II) is the disc that must be clear of obstacles at a
    support point; ``clearance_margin`` [m]: a node is colliding when its clearance is not
    above it.
    """
    obstacles = tuple(obstacles)
    workspaces = {b: tuple(tuple(w) for w in workspaces[b]) for b in BRANCHES}
    xy = truss.nodes_xy().reshape(-1, 2)
    support = truss.interfaces().ravel()
    clearance = np.full(len(xy), math.inf)
    disc = Superellipse(interface_radius, interface_radius, 1.0) if interface_radius > 0 else None
    # Far from an obstacle the exact gap is not needed: |p - c| - R (R bounding the sum)
    # is a lower bound of it (the gap is 1-Lipschitz), and a node whose bound exceeds
    # ``far`` can neither collide nor have its interface covered.
    far = 2.0 * truss.pitch + max(clearance_margin, 0.0)
    for o in obstacles:
        for body, kind in (
            (configuration_obstacle(o, envelope), "clear"),
            (MinkowskiSum((o, disc)) if disc else MinkowskiSum((o,)), "cover"),
        ):
            bound = np.linalg.norm(xy - body.center, axis=1) - body.bounding_radius
            near = bound <= far
            gap = bound.copy()
            if near.any():
                gap[near] = body.signed_distance(xy[near])
            if kind == "clear":
                clearance = np.minimum(clearance, gap)
            else:
                support &= gap > 0.0
    shape = truss.shape
    support = support.reshape(shape)
    clearance = clearance.reshape(shape)
    colliding = clearance <= clearance_margin
    unsupported = np.zeros(shape, dtype=bool)
    for b in BRANCHES:
        unsupported |= support_count(support, workspaces[b]) == 0
    suspending = unsupported & ~colliding
    return CrawlMap(
        truss,
        obstacles,
        envelope,
        workspaces,
        interface_radius,
        support,
        colliding,
        suspending,
        clearance,
    )


def support_count(support: np.ndarray, offsets: Iterable[Node]) -> np.ndarray:
    """For each centre node, how many of ``centre + offset`` are available support points."""
    nx, ny = support.shape
    count = np.zeros((nx, ny), dtype=np.int32)
    for di, dj in offsets:
        # count[i, j] += support[i + di, j + dj] where that node exists
        i0, i1 = max(0, -di), min(nx, nx - di)
        j0, j1 = max(0, -dj), min(ny, ny - dj)
        if i0 < i1 and j0 < j1:
            count[i0:i1, j0:j1] += support[i0 + di : i1 + di, j0 + dj : j1 + dj]
    return count


def fit_envelope(points: np.ndarray, eps: float) -> Superellipse:
    """The smallest centred, axis-aligned superellipse with ``a = b`` and shape ``eps`` that
    contains ``points`` [m] (robot-frame footprint samples)."""
    p = np.abs(np.asarray(points, dtype=float))
    gauge = (p[:, 0] ** (2 / eps) + p[:, 1] ** (2 / eps)) ** (eps / 2)
    a = float(gauge.max())
    return Superellipse(a, a, eps)
