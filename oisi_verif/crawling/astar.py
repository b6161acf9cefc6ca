"""Global path of the robot centre: A* on the 8-connected node grid (paper Sec. IV-C).

Moves are numbered as in the paper's Fig. 9(a), read from its Table IV and text (direction 1
is "left"; the numbering runs clockwise, see docs/crawling.md): 1 left (-1, 0), 2 up-left,
3 up (0, +1), 4 up-right, 5 right, 6 down-right, 7 down, 8 down-left, in grid steps
(i along x, j along y). A step costs 1 (axial) or sqrt(2) (diagonal) pitches. A diagonal
step is forbidden when either orthogonal neighbour it cuts past is removed. An optional
``edge_ok`` array (nx, ny, 8) removes further moves (locomotion-infeasible ones).

The octile heuristic ``(dx + dy) + (sqrt(2) - 2) min(dx, dy)`` is admissible and
consistent for these costs, so A* with a closed set returns a least-cost path.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import numpy as np

__all__ = ["MOVES", "move_cost", "octile", "allowed_moves", "PathResult", "astar"]

Node = tuple[int, int]

#: grid step of each move, index k = direction number - 1 (Fig. 9a reading)
MOVES: tuple[Node, ...] = ((-1, 0), (-1, 1), (0, 1), (1, 1), (1, 0), (1, -1), (0, -1), (-1, -1))
SQRT2 = math.sqrt(2.0)


def move_cost(move: Node) -> float:
    """Cost of one step in pitches: 1 axial, sqrt(2) diagonal."""
    return SQRT2 if move[0] and move[1] else 1.0


def octile(a: Node, b: Node) -> float:
    """Octile distance between nodes, in pitches."""
    dx, dy = abs(a[0] - b[0]), abs(a[1] - b[1])
    return (dx + dy) + (SQRT2 - 2.0) * min(dx, dy)


def allowed_moves(free: np.ndarray, edge_ok: np.ndarray | None = None) -> np.ndarray:
    """Boolean (nx, ny, 8): move k from node (i, j) is allowed."""
    free = np.asarray(free, dtype=bool)
    nx, ny = free.shape
    pad = np.zeros((nx + 2, ny + 2), dtype=bool)
    pad[1:-1, 1:-1] = free

    def shifted(di: int, dj: int) -> np.ndarray:
        return pad[1 + di : 1 + di + nx, 1 + dj : 1 + dj + ny]

    out = np.zeros((nx, ny, 8), dtype=bool)
    for k, (di, dj) in enumerate(MOVES):
        ok = free & shifted(di, dj)
        if di and dj:
            ok &= shifted(di, 0) & shifted(0, dj)  # no corner cutting past a removed node
        out[:, :, k] = ok
    if edge_ok is not None:
        out &= np.asarray(edge_ok, dtype=bool)
    return out


@dataclass(frozen=True)
class PathResult:
    """``path`` from start to goal (nodes), ``cost`` in pitches (inf when not reached),
    ``expanded`` nodes taken from the open list, and why not reached."""

    reached: bool
    path: tuple[Node, ...]
    cost: float
    expanded: int
    reason: str = ""


def astar(
    free: np.ndarray,
    start: Node,
    goal: Node,
    *,
    edge_ok: np.ndarray | None = None,
    allowed: np.ndarray | None = None,
) -> PathResult:
    """Least-cost 8-connected path over ``free`` nodes from ``start`` to ``goal``."""
    free = np.asarray(free, dtype=bool)
    nx, ny = free.shape
    start, goal = (int(start[0]), int(start[1])), (int(goal[0]), int(goal[1]))
    for name, n in (("start", start), ("goal", goal)):
        if not (0 <= n[0] < nx and 0 <= n[1] < ny):
            return PathResult(False, (), math.inf, 0, f"{name} node {n} is off the truss")
        if not free[n]:
            return PathResult(False, (), math.inf, 0, f"{name} node {n} is removed from the map")
    if allowed is None:
        allowed = allowed_moves(free, edge_ok)
    g = np.full((nx, ny), math.inf)
    parent = -np.ones((nx, ny), dtype=np.int64)
    closed = np.zeros((nx, ny), dtype=bool)
    g[start] = 0.0
    heap = [(octile(start, goal), 0.0, start)]
    expanded = 0
    costs = [move_cost(m) for m in MOVES]
    while heap:
        _, gn, node = heapq.heappop(heap)
        if closed[node]:
            continue
        closed[node] = True
        expanded += 1
        if node == goal:
            path = [goal]
            while path[-1] != start:
                p = int(parent[path[-1]])
                path.append((p // ny, p % ny))
            return PathResult(True, tuple(reversed(path)), float(gn), expanded)
        i, j = node
        row = allowed[i, j]
        for k in range(8):
            if not row[k]:
                continue
            nb = (i + MOVES[k][0], j + MOVES[k][1])
            if closed[nb]:
                continue
            ng = gn + costs[k]
            if ng < g[nb]:
                g[nb] = ng
                parent[nb] = i * ny + j
                heapq.heappush(heap, (ng + octile(nb, goal), ng, nb))
    return PathResult(
        False,
        (),
        math.inf,
        expanded,
        f"goal {goal} is not connected to start {start}: {expanded} nodes "
        "reachable in the free map",
    )
