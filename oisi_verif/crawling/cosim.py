"""The crawling co-simulation: the planner's gait executed by the kinematic units.

``crawl_system(spec)`` writes the scenario mapping (the engine's YAML contract) that wires
``gait -> body -> A, B, C, D -> monitor``; ``run_crawl(spec)`` runs it with the engine's
``simulate`` and reduces the recorded signals to the figures the issue asks for.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .robot import BRANCHES
from .spec import CrawlSpec
from .units import unit_parameters

__all__ = ["crawl_system", "CrawlRun", "run_crawl", "RECORD"]

RECORD = [
    "gait.reached",
    "gait.done",
    "gait.period",
    "gait.clearance",
    "body.pos.x",
    "body.pos.y",
    "monitor.n_attached",
    "monitor.limit_margin",
    "monitor.ik_error",
]


def crawl_system(spec: CrawlSpec, *, stop_time: float = 3600.0, name: str = "crawl") -> dict:
    """Scenario mapping of the crawling co-simulation for ``spec`` (stops when the gait is
    done; ``stop_time`` [s] is only an upper bound)."""
    gait_p, robot_p = unit_parameters(spec)
    units: dict[str, Any] = {
        "gait": {"type": "oisi.crawling.gait", "parameters": gait_p},
        "body": {"type": "oisi.crawling.body", "parameters": {"height": spec.robot.body_height}},
        "monitor": {"type": "oisi.crawling.monitor"},
    }
    conns = [{"from": f"gait.body.cmd.{c}", "to": f"body.cmd.{c}"} for c in ("x", "y", "yaw")]
    for b in BRANCHES:
        units[b] = {"type": "oisi.crawling.branch", "parameters": {**robot_p, "branch": b}}
        conns += [{"from": f"body.pos.{c}", "to": f"{b}.body.{c}"} for c in ("x", "y")]
        conns.append({"from": "body.yaw", "to": f"{b}.body.yaw"})
        conns += [
            {"from": f"gait.{b}.target.{c}", "to": f"{b}.target.{c}"}
            for c in ("x", "y", "z", "yaw")
        ]
        conns.append({"from": f"gait.{b}.stance", "to": f"{b}.stance"})
        conns += [
            {"from": f"{b}.{v}", "to": f"monitor.{b}.{v}"}
            for v in ("attached", "limit_margin", "ik_error")
        ]
    record = RECORD + [f"{b}.attached" for b in BRANCHES]
    return {
        "name": name,
        "system": {
            "step": spec.timing.step,
            "stop_time": stop_time,
            "algorithm": "gauss-seidel",
            "units": units,
            "connections": conns,
            "record": record,
            "stop_when": {"signal": "gait.done", "above": 0.5},
        },
    }


@dataclass(frozen=True)
class CrawlRun:
    """Figures of one crawling co-simulation run."""

    reached: bool
    sim_time_s: float
    min_attached_branches: int
    min_clearance_m: float | None
    min_limit_margin_rad: float
    max_ik_error_m: float
    steps: int
    wall_time_s: float


def run_crawl(spec: CrawlSpec, *, stop_time: float = 3600.0, observers=None) -> CrawlRun:
    """Run the co-simulation of ``spec`` and reduce its signals."""
    from ..cosim.simulate import simulate

    res = simulate(crawl_system(spec, stop_time=stop_time), observers=observers)
    s = res.signals
    clear = s["gait.clearance"]
    return CrawlRun(
        reached=bool(s["gait.reached"][-1] > 0.5),
        sim_time_s=float(res.time[-1]),
        min_attached_branches=int(np.min(s["monitor.n_attached"])),
        min_clearance_m=float(np.min(clear)) if spec.obstacles else None,
        min_limit_margin_rad=float(np.min(s["monitor.limit_margin"])),
        max_ik_error_m=float(np.max(s["monitor.ik_error"])),
        steps=int(res.steps),
        wall_time_s=float(res.wall_time_s),
    )
