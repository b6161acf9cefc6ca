"""The crawl description: the ``crawl:`` section of a scenario file, as one frozen value.

Schema (edge units in the key names: ``_m``, ``_deg``, ``_s``; SI inside)::

    crawl:
      truss:    {nx: 20, ny: 16, pitch_m: 0.5, origin_m: [0, 0], missing: [[3, 4], ...]}
      robot:                                  # all optional: the paper-like robot
        l1_m: 0.45, l2_m: 0.45, l3_m: 0.15
        shoulder_offset_m: 0.5, body_height_m: 0.25, body_half_width_m: 0.4
        placement: sides                      # sides (A -x, B +x, C +y, D -y) or corners
        yaw_limit_deg: 110
        shoulder_deg: [-91.7, 45.8], elbow_deg: [8.6, 149.0], wrist_deg: [-34.4, 126.1]
      envelope: {eps: 0.6}                    # or {a_m: 1.3, b_m: 1.3, eps: 0.6}
      interface_radius_m: 0.0475
      clearance_margin_m: 0.0
      obstacles:
        - {name: warehouse, a_m: 1.5, b_m: 1.0, eps: 0.4, x_m: 5.0, y_m: 4.0, yaw_deg: 20}
      start: [2, 3]                           # node indices (i along x, j along y)
      goal: [17, 12]
      gait: {swing_time_s: 1.5, body_time_s: 2.0, lift_m: 0.08, step_s: 0.05}

Every error names the file and the dotted field (``crawl.obstacles[0].a_m``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from ..errors import ConfigError
from .environment import Truss
from .robot import BranchParameters, RobotParameters
from .superellipse import Superellipse

__all__ = ["GaitTiming", "CrawlSpec", "parse_crawl", "PLACEMENTS"]

#: outward azimuths [rad] of branches A-D for each placement name
PLACEMENTS: dict[str, tuple[float, ...]] = {
    "sides": (math.pi, 0.0, math.pi / 2, -math.pi / 2),
    "corners": (3 * math.pi / 4, -math.pi / 4, math.pi / 4, -3 * math.pi / 4),
}


@dataclass(frozen=True)
class GaitTiming:
    """Durations [s] of one branch swing and one body move, swing lift height [m], and the
    base step [s] of the crawling co-simulation."""

    swing_time: float = 1.5
    body_time: float = 2.0
    lift: float = 0.08
    step: float = 0.05


@dataclass(frozen=True)
class CrawlSpec:
    """Everything the crawl planner needs, in SI units."""

    truss: Truss
    robot: RobotParameters
    obstacles: tuple[Superellipse, ...]
    obstacle_names: tuple[str, ...]
    start: tuple[int, int]
    goal: tuple[int, int]
    envelope_eps: float = 0.6
    envelope_ab: tuple[float, float] | None = None
    interface_radius: float = 0.0475
    clearance_margin: float = 0.0
    timing: GaitTiming = field(default_factory=GaitTiming)
    placement: str = "sides"
    source: str = "<crawl>"


class _Reader:
    """Typed access to one mapping of the file, errors naming ``file`` and ``field``."""

    def __init__(self, data: Any, source: str, path: str):
        if not isinstance(data, Mapping):
            raise ConfigError(
                f"expected a mapping, got {type(data).__name__}", source=source, field=path
            )
        self.data, self.source, self.path = data, source, path
        self.used: set[str] = set()

    def field(self, key: str) -> str:
        return f"{self.path}.{key}"

    def has(self, key: str) -> bool:
        return key in self.data

    def raw(self, key: str, default: Any = ...) -> Any:
        self.used.add(key)
        if key not in self.data:
            if default is ...:
                raise ConfigError(
                    "required field is missing", source=self.source, field=self.field(key)
                )
            return default
        return self.data[key]

    def number(
        self,
        key: str,
        default: Any = ...,
        *,
        positive: bool = False,
        lo: float | None = None,
        hi: float | None = None,
    ) -> float:
        v = self.raw(key, default)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ConfigError(
                f"expected a finite number, got {v!r}", source=self.source, field=self.field(key)
            )
        if positive and not v > 0:
            raise ConfigError(
                f"expected a positive number, got {v!r}", source=self.source, field=self.field(key)
            )
        if (lo is not None and v <= lo) or (hi is not None and v >= hi):
            raise ConfigError(
                f"expected a number in ({lo}, {hi}), got {v!r}",
                source=self.source,
                field=self.field(key),
            )
        return float(v)

    def integer(self, key: str, default: Any = ..., *, minimum: int = 0) -> int:
        v = self.raw(key, default)
        if isinstance(v, bool) or not isinstance(v, int) or v < minimum:
            raise ConfigError(
                f"expected an integer >= {minimum}, got {v!r}",
                source=self.source,
                field=self.field(key),
            )
        return v

    def pair(self, key: str, default: Any = ..., *, integer: bool = False) -> tuple:
        v = self.raw(key, default)
        kind = int if integer else (int, float)
        if (
            not isinstance(v, (list, tuple))
            or len(v) != 2
            or any(isinstance(x, bool) or not isinstance(x, kind) for x in v)
        ):
            what = "two integers [i, j]" if integer else "two numbers [a, b]"
            raise ConfigError(
                f"expected {what}, got {v!r}", source=self.source, field=self.field(key)
            )
        return tuple(int(x) if integer else float(x) for x in v)

    def sub(self, key: str, default: Any = ...) -> _Reader:
        return _Reader(self.raw(key, default), self.source, self.field(key))

    def done(self) -> None:
        extra = set(self.data) - self.used
        if extra:
            raise ConfigError(
                f"unknown key(s) {', '.join(sorted(map(str, extra)))}",
                source=self.source,
                field=self.path,
            )


def parse_crawl(data: Any, source: str = "<crawl>") -> CrawlSpec:
    """The ``crawl:`` mapping -> ``CrawlSpec`` (ConfigError naming file and field)."""
    top = _Reader(data, source, "crawl")
    tr = top.sub("truss")
    nx, ny = tr.integer("nx", minimum=1), tr.integer("ny", minimum=1)
    pitch = tr.number("pitch_m", positive=True)
    origin = tr.pair("origin_m", [0.0, 0.0])
    missing_raw = tr.raw("missing", [])
    if not isinstance(missing_raw, list):
        raise ConfigError(
            "expected a list of [i, j] nodes", source=source, field="crawl.truss.missing"
        )
    missing = set()
    for k, n in enumerate(missing_raw):
        if (
            not isinstance(n, (list, tuple))
            or len(n) != 2
            or any(isinstance(x, bool) or not isinstance(x, int) for x in n)
        ):
            raise ConfigError(
                f"expected [i, j] with integers, got {n!r}",
                source=source,
                field=f"crawl.truss.missing[{k}]",
            )
        if not (0 <= n[0] < nx and 0 <= n[1] < ny):
            raise ConfigError(
                f"node {list(n)} is off the {nx} x {ny} truss",
                source=source,
                field=f"crawl.truss.missing[{k}]",
            )
        missing.add((int(n[0]), int(n[1])))
    tr.done()
    truss = Truss(nx, ny, pitch, origin, frozenset(missing))

    robot, placement = _robot(top.sub("robot", {}), source)

    env = top.sub("envelope", {})
    eps = env.number("eps", 0.6, lo=0.0, hi=2.0)
    ab = None
    if env.has("a_m") or env.has("b_m"):
        ab = (env.number("a_m", positive=True), env.number("b_m", positive=True))
    env.done()

    obstacles, names = [], []
    obs_raw = top.raw("obstacles", [])
    if not isinstance(obs_raw, list):
        raise ConfigError("expected a list of obstacles", source=source, field="crawl.obstacles")
    for k, o in enumerate(obs_raw):
        r = _Reader(o, source, f"crawl.obstacles[{k}]")
        name = r.raw("name", f"obstacle{k}")
        if not isinstance(name, str):
            raise ConfigError("expected a string", source=source, field=r.field("name"))
        obstacles.append(
            Superellipse(
                r.number("a_m", positive=True),
                r.number("b_m", positive=True),
                r.number("eps", 1.0, lo=0.0, hi=2.0),
                math.radians(r.number("yaw_deg", 0.0)),
                r.number("x_m"),
                r.number("y_m"),
            )
        )
        names.append(name)
        r.done()

    start, goal = top.pair("start", integer=True), top.pair("goal", integer=True)
    for key, node in (("start", start), ("goal", goal)):
        if not truss.contains(node):
            raise ConfigError(
                f"node {list(node)} is off the {nx} x {ny} truss",
                source=source,
                field=f"crawl.{key}",
            )
    g = top.sub("gait", {})
    timing = GaitTiming(
        g.number("swing_time_s", 1.5, positive=True),
        g.number("body_time_s", 2.0, positive=True),
        g.number("lift_m", 0.08, lo=-1e-12, hi=1.0),
        g.number("step_s", 0.05, positive=True),
    )
    g.done()
    iface = top.number("interface_radius_m", 0.0475, lo=-1e-12, hi=1.0)
    margin = top.number("clearance_margin_m", 0.0, lo=-1e-12, hi=100.0)
    top.done()
    return CrawlSpec(
        truss,
        robot,
        tuple(obstacles),
        tuple(names),
        start,
        goal,
        eps,
        ab,
        iface,
        margin,
        timing,
        placement,
        source,
    )


def _robot(r: _Reader, source: str) -> tuple[RobotParameters, str]:
    d = RobotParameters()
    b = d.branch
    placement = r.raw("placement", "sides")
    if placement not in PLACEMENTS:
        raise ConfigError(
            f"expected one of {', '.join(PLACEMENTS)}, got {placement!r}",
            source=source,
            field=r.field("placement"),
        )

    def limits(key: str, k: int) -> tuple[float, float]:
        lo, hi = r.pair(key, [math.degrees(b.q_min[k]), math.degrees(b.q_max[k])])
        if not lo < hi:
            raise ConfigError(
                f"expected [min, max] with min < max, got {[lo, hi]}",
                source=source,
                field=r.field(key),
            )
        return math.radians(lo), math.radians(hi)

    yaw = math.radians(r.number("yaw_limit_deg", math.degrees(b.q_max[0]), positive=True))
    sh, el, wr = limits("shoulder_deg", 1), limits("elbow_deg", 2), limits("wrist_deg", 3)
    branch = BranchParameters(
        l1=r.number("l1_m", b.l1, positive=True),
        l2=r.number("l2_m", b.l2, positive=True),
        l3=r.number("l3_m", b.l3, positive=True),
        q_min=(-yaw, sh[0], el[0], wr[0], b.q_min[4]),
        q_max=(yaw, sh[1], el[1], wr[1], b.q_max[4]),
    )
    robot = RobotParameters(
        branch=branch,
        shoulder_offset=r.number("shoulder_offset_m", d.shoulder_offset, positive=True),
        body_height=r.number("body_height_m", d.body_height, positive=True),
        body_half_width=r.number("body_half_width_m", d.body_half_width, positive=True),
        azimuth=PLACEMENTS[placement],
    )
    r.done()
    return robot, placement
