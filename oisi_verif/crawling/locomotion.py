"""Locomotion by transition support points (paper Sec. IV-C, Figs. 8-9, Table IV).

For one motion period, the robot centre moves from node ``c`` to the adjacent node
``c' = c + s`` (one of the eight moves of :data:`.astar.MOVES`). For each branch:

- current available support points ``C = {c + w : w in W} ∩ S`` (``W`` the branch's
  workspace offsets, ``S`` the available support points);
- target available support points ``T = {c' + w : w in W} ∩ S``;
- transition support points ``X = C ∩ T``.

Gait of one period: each branch in turn (A, B, C, D) that does not already stand on a point
of ``X`` swings to one while the other three stay attached; then the body moves from ``c``
to ``c'`` with all four attached. A branch standing on a transition point is in the target
workspace after the body move, so the next period starts from a valid stance.

On an unobstructed truss ``X`` depends only on ``W`` and ``s``: ``X - c = W ∩ (W + s)``.
:func:`transition_table` computes it for the eight moves; :func:`point_labels` numbers each
branch's workspace points as the paper's Fig. 9(b) does (our reading: clockwise around the
shoulder, starting 90 deg counter-clockwise of the outward direction).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from .astar import MOVES
from .environment import CrawlMap, Node, support_count
from .robot import BRANCHES, RobotParameters

__all__ = [
    "transition_offsets",
    "transition_table",
    "point_labels",
    "format_transition_table",
    "PAPER_TABLE_IV",
    "compare_with_table_iv",
    "locomotion_mask",
    "Period",
    "GaitStep",
    "Gait",
    "plan_gait",
    "swing_point",
    "footprint_points",
]

#: The paper's Table IV, transcribed for comparison only (never used to plan):
#: direction -> branch -> point numbers.
PAPER_TABLE_IV: dict[int, dict[str, tuple[int, ...]]] = {
    1: {"A": (2, 4), "B": (1, 5), "C": (2, 3), "D": (3, 4)},
    2: {"A": (3,), "B": (1,), "C": (3,), "D": (5,)},
    3: {"A": (3, 4), "B": (2, 3), "C": (2, 4), "D": (1, 5)},
    4: {"A": (5,), "B": (3,), "C": (3,), "D": (1,)},
    5: {"A": (1, 5), "B": (2, 4), "C": (3, 4), "D": (2, 3)},
    6: {"A": (1,), "B": (3,), "C": (5,), "D": (3,)},
    7: {"A": (2, 3), "B": (3, 4), "C": (1, 5), "D": (2, 4)},
    8: {"A": (3,), "B": (5,), "C": (1,), "D": (3,)},
}


def transition_offsets(workspace: Iterable[Node], move: Node) -> tuple[Node, ...]:
    """``W ∩ (W + s)``: offsets (from the current centre) of the transition support points
    of a branch on an unobstructed truss, for the centre move ``s``; sorted."""
    w = set(map(tuple, workspace))
    return tuple(sorted(p for p in w if (p[0] - move[0], p[1] - move[1]) in w))


def transition_table(
    workspaces: Mapping[str, Iterable[Node]],
) -> dict[int, dict[str, tuple[Node, ...]]]:
    """Direction number (1-8) -> branch -> transition offsets, from the geometry only."""
    return {
        k + 1: {b: transition_offsets(workspaces[b], m) for b in BRANCHES}
        for k, m in enumerate(MOVES)
    }


def point_labels(
    params: RobotParameters, workspaces: Mapping[str, Iterable[Node]], pitch: float
) -> dict[str, dict[Node, int]]:
    """Number each branch's workspace points 1..n clockwise around its shoulder, starting
    90 deg counter-clockwise of the branch's outward direction (Fig. 9b reading)."""
    out = {}
    for b in BRANCHES:
        sh = params.shoulder_xy(b)
        start = params.azimuth[BRANCHES.index(b)] + math.pi / 2

        # key is used by sorted() in this iteration only
        def key(w: Node) -> tuple[float, float]:
            d = np.asarray(w, dtype=float) * pitch - sh  # noqa: B023
            phi = math.atan2(d[1], d[0])
            cw = (start - phi) % (2 * math.pi)  # noqa: B023 (clockwise angle from the start ray)
            return (round(cw, 9), float(np.hypot(*d)))

        out[b] = {w: n + 1 for n, w in enumerate(sorted(map(tuple, workspaces[b]), key=key))}
    return out


def format_transition_table(
    table: Mapping[int, Mapping[str, Sequence[Node]]],
    labels: Mapping[str, Mapping[Node, int]] | None = None,
) -> str:
    """Text table in the form of the paper's Table IV (labels ``A_2``; offsets if no labels)."""

    def cell(b: str, pts: Sequence[Node]) -> str:
        if not pts:
            return "-"
        if labels is None:
            return ", ".join(f"({i},{j})" for i, j in pts)
        return ", ".join(f"{b}_{n}" for n in sorted(labels[b][p] for p in pts))

    rows = [[str(d)] + [cell(b, table[d][b]) for b in BRANCHES] for d in sorted(table)]
    head = ["Direction"] + [f"Branch {b}" for b in BRANCHES]
    widths = [max(len(r[c]) for r in rows + [head]) for c in range(len(head))]
    fmt = "  ".join(f"{{:<{w}}}" for w in widths)
    lines = [fmt.format(*head), fmt.format(*("-" * w for w in widths))]
    lines += [fmt.format(*r) for r in rows]
    return "\n".join(lines)


def compare_with_table_iv(
    table: Mapping[int, Mapping[str, Sequence[Node]]], labels: Mapping[str, Mapping[Node, int]]
) -> dict:
    """Compare a computed table with the paper's Table IV.

    Returns ``structure_match`` (same number of transition points per branch and direction:
    two for the axial moves, one for the diagonal ones in the paper), ``cell_matches``
    (cells with the same point numbers under our labelling) out of ``cells``, and the
    per-direction counts of both.
    """
    counts = {d: {b: len(table[d][b]) for b in BRANCHES} for d in table}
    paper_counts = {d: {b: len(PAPER_TABLE_IV[d][b]) for b in BRANCHES} for d in PAPER_TABLE_IV}
    same_cells = 0
    for d in PAPER_TABLE_IV:
        for b in BRANCHES:
            mine = tuple(sorted(labels[b][p] for p in table[d][b])) if d in table else ()
            same_cells += mine == PAPER_TABLE_IV[d][b]
    return dict(
        structure_match=counts == paper_counts,
        cell_matches=same_cells,
        cells=len(PAPER_TABLE_IV) * len(BRANCHES),
        counts=counts,
        paper_counts=paper_counts,
    )


# ---------------------------------------------------------------------- feasibility mask
def locomotion_mask(cmap: CrawlMap) -> np.ndarray:
    """(nx, ny, 8): the move can be made by the gait, i.e. every branch has a transition
    support point and the four can be on distinct nodes."""
    nx, ny = cmap.truss.shape
    out = np.ones((nx, ny, 8), dtype=bool)
    for k, m in enumerate(MOVES):
        offs = {b: transition_offsets(cmap.workspaces[b], m) for b in BRANCHES}
        for b in BRANCHES:
            out[:, :, k] &= support_count(cmap.support, offs[b]) > 0
        sets = [set(offs[b]) for b in BRANCHES]
        if all(not (p & q) for p, q in itertools.combinations(sets, 2)):
            continue  # disjoint offset sets: distinct nodes come for free
        for i, j in zip(*np.nonzero(out[:, :, k])):
            choices = [[o for o in offs[b] if _avail(cmap, (i + o[0], j + o[1]))] for b in BRANCHES]
            out[i, j, k] = any(len(set(c)) == len(c) for c in itertools.product(*choices))
    return out


def _avail(cmap: CrawlMap, n: Node) -> bool:
    return cmap.truss.contains(n) and bool(cmap.support[n])


# ----------------------------------------------------------------------------- the gait
@dataclass(frozen=True)
class Period:
    """One motion period: the centre moves ``start -> goal`` in ``direction`` (1-8)."""

    index: int
    start: Node
    goal: Node
    direction: int
    current: Mapping[str, tuple[Node, ...]]
    target: Mapping[str, tuple[Node, ...]]
    transition: Mapping[str, tuple[Node, ...]]


@dataclass(frozen=True)
class GaitStep:
    """One step of the gait: a branch swings between support points (``kind="branch"``),
    or the body moves between centre nodes (``kind="body"``); ``attached`` is the number of
    branches holding the truss during the step."""

    period: int
    kind: str
    branch: str | None
    start: Node
    end: Node
    attached: int


@dataclass(frozen=True)
class Gait:
    """The planned gait: initial footholds, periods and steps; ``feasible`` is False (with a
    ``reason``) when some period has no admissible transition."""

    initial: Mapping[str, Node]
    periods: tuple[Period, ...]
    steps: tuple[GaitStep, ...]
    feasible: bool = True
    reason: str = ""
    final: Mapping[str, Node] = field(default_factory=dict)

    @property
    def min_attached(self) -> int:
        return min((s.attached for s in self.steps), default=len(BRANCHES))

    @property
    def swings(self) -> int:
        return sum(s.kind == "branch" for s in self.steps)


def _direction(a: Node, b: Node) -> int:
    m = (b[0] - a[0], b[1] - a[1])
    if m not in MOVES:
        raise ValueError(f"path nodes {a} and {b} are not 8-neighbours")
    return MOVES.index(m) + 1


def _period(cmap: CrawlMap, k: int, a: Node, b: Node) -> Period:
    cur = {br: cmap.available(a, br) for br in BRANCHES}
    tgt = {br: cmap.available(b, br) for br in BRANCHES}
    trn = {br: tuple(n for n in cur[br] if n in set(tgt[br])) for br in BRANCHES}
    return Period(k, a, b, _direction(a, b), cur, tgt, trn)


def _dist(a: Node, b: Node) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])


def plan_gait(cmap: CrawlMap, path: Sequence[Node]) -> Gait:
    """Footholds and steps that carry the robot along ``path`` (paper's gait, Fig. 8).

    Choice among several transition points: prefer one that is also a transition point of
    the next period (no swing then), then the shortest swing. A branch whose chosen point is
    held by a branch that still has to swing waits for it; two branches that block each
    other are resolved by moving one of them to another free point of its current set.
    """
    path = [tuple(map(int, n)) for n in path]
    periods = tuple(_period(cmap, k, a, b) for k, (a, b) in enumerate(zip(path, path[1:])))
    start = path[0]
    foot: dict[str, Node] = {}
    first = periods[0].transition if periods else None
    for b in BRANCHES:
        avail = [n for n in cmap.available(start, b) if n not in foot.values()]
        if not avail:
            return Gait(
                {},
                periods,
                (),
                False,
                f"branch {b} has no available support point at the start node {start}",
            )
        pref = [n for n in avail if first and n in first[b]]
        foot[b] = min(pref or avail, key=lambda n: _dist(n, start))
    initial = dict(foot)
    steps: list[GaitStep] = []
    for per in periods:
        nxt = periods[per.index + 1].transition if per.index + 1 < len(periods) else None
        for b in BRANCHES:
            if not per.transition[b]:
                return Gait(
                    initial,
                    periods,
                    tuple(steps),
                    False,
                    f"period {per.index} ({per.start} -> {per.goal}, direction "
                    f"{per.direction}): branch {b} has no transition support point",
                )
        pending = [b for b in BRANCHES if foot[b] not in per.transition[b]]
        guard = 0
        while pending:
            guard += 1
            if guard > 4 * len(BRANCHES):
                return Gait(
                    initial,
                    periods,
                    tuple(steps),
                    False,
                    f"period {per.index} ({per.start} -> {per.goal}): the branches "
                    f"{', '.join(pending)} block each other's transition points",
                )
            progressed = False
            for b in list(pending):
                held = {foot[o] for o in BRANCHES if o != b}
                # not a point another pending branch is standing on, nor one already taken
                cand = [n for n in per.transition[b] if n not in held]
                if not cand:
                    continue
                pref = [n for n in cand if nxt and n in nxt[b]]
                target = min(pref or cand, key=lambda n: _dist(n, foot[b]))
                steps.append(GaitStep(per.index, "branch", b, foot[b], target, len(BRANCHES) - 1))
                foot[b] = target
                pending.remove(b)
                progressed = True
            if progressed:
                continue
            # deadlock: move the first blocker to any other free point it can stand on
            b = pending[0]
            blockers = [o for o in pending if o != b and foot[o] in per.transition[b]]
            moved = False
            for o in blockers:
                held = {foot[x] for x in BRANCHES}
                spare = [n for n in per.current[o] if n not in held]
                if spare:
                    target = min(spare, key=lambda n: _dist(n, foot[o]))
                    steps.append(
                        GaitStep(per.index, "branch", o, foot[o], target, len(BRANCHES) - 1)
                    )
                    foot[o] = target
                    moved = True
                    break
            if not moved:
                return Gait(
                    initial,
                    periods,
                    tuple(steps),
                    False,
                    f"period {per.index} ({per.start} -> {per.goal}): branches "
                    f"{', '.join(pending)} have no free transition support point",
                )
        steps.append(GaitStep(per.index, "body", None, per.start, per.goal, len(BRANCHES)))
    return Gait(initial, periods, tuple(steps), True, "", dict(foot))


# ------------------------------------------------------------------- swing geometry
def swing_point(
    shoulder: np.ndarray, a: np.ndarray, b: np.ndarray, s: float, lift: float
) -> np.ndarray:
    """Interface position [m] at phase ``s`` in [0, 1] of a swing from ``a`` to ``b``
    (truss-plane points): radius and angle about the shoulder axis interpolated (the arm
    never passes under its own shoulder, where it cannot reach), height
    ``lift * sin(pi s)``."""
    ra, rb = np.asarray(a, float)[:2] - shoulder, np.asarray(b, float)[:2] - shoulder
    pa, pb = math.atan2(ra[1], ra[0]), math.atan2(rb[1], rb[0])
    dphi = (pb - pa + math.pi) % (2 * math.pi) - math.pi
    r = (1 - s) * math.hypot(*ra) + s * math.hypot(*rb)
    phi = pa + s * dphi
    return np.array(
        [
            shoulder[0] + r * math.cos(phi),
            shoulder[1] + r * math.sin(phi),
            lift * math.sin(math.pi * s),
        ]
    )


def footprint_points(
    params: RobotParameters,
    workspaces: Mapping[str, Iterable[Node]],
    pitch: float,
    interface_radius: float,
    samples: int = 33,
) -> np.ndarray:
    """Points [m] (robot frame, centre at the origin) the robot covers in plan view: the body
    square, every support point of every branch inflated by the interface radius, every swing
    arc between two of a branch's points and every foothold path during a body move (the
    straight segment between two of its points). The interface disc is a circumscribed
    16-gon, so the footprint errs on the large side."""
    hw = params.body_half_width
    pts = [np.array([[hw, hw], [hw, -hw], [-hw, hw], [-hw, -hw]])]
    t = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    ring = interface_radius / math.cos(math.pi / 16) * np.column_stack((np.cos(t), np.sin(t)))
    s = np.linspace(0.0, 1.0, samples)
    for b in BRANCHES:
        sh = params.shoulder_xy(b)
        w = [np.asarray(o, float) * pitch for o in workspaces[b]]
        for p in w:
            pts.append(p + ring)
        for p, q in itertools.combinations(w, 2):
            arc = np.array([swing_point(sh, p, q, t, 0.0)[:2] for t in s])
            line = p[None, :] + s[:, None] * (q - p)[None, :]
            for curve in (arc, line):
                pts.append((curve[:, None, :] + ring[None, :, :]).reshape(-1, 2))
    return np.concatenate(pts)
