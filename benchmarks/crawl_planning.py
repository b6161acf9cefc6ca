"""Planning time of the crawl planner on a 50 x 50 truss (issue #9: target < 0.5 s).

    python benchmarks/crawl_planning.py [--repeats N] [--json]

The truss is 50 x 50 lightweight interfaces at 0.5 m (24.5 m square) with three module
warehouses; the robot crawls corner to corner. Planning = robot workspace by IK (the four
branches) + environment map (colliding and suspending nodes, Minkowski sums) + motion mask
(transition support points, clearance along each move) + A* + the gait. Reported: median
and minimum over the repeats of each stage and of the whole chain, wall-clock on this host.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from oisi_verif.crawling.planner import plan_crawl  # noqa: E402
from oisi_verif.crawling.spec import parse_crawl  # noqa: E402

CRAWL = {
    "truss": {"nx": 50, "ny": 50, "pitch_m": 0.5},
    "obstacles": [
        {
            "name": "warehouse-1",
            "a_m": 3.0,
            "b_m": 2.0,
            "eps": 0.4,
            "x_m": 8.0,
            "y_m": 8.0,
            "yaw_deg": 20,
        },
        {
            "name": "warehouse-2",
            "a_m": 2.0,
            "b_m": 4.0,
            "eps": 1.0,
            "x_m": 16.0,
            "y_m": 15.0,
            "yaw_deg": -30,
        },
        {"name": "warehouse-3", "a_m": 1.5, "b_m": 1.5, "eps": 0.2, "x_m": 6.0, "y_m": 18.0},
    ],
    "start": [2, 2],
    "goal": [47, 47],
}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    spec = parse_crawl(CRAWL, "benchmarks/crawl_planning.py")
    plan_crawl(spec)  # warm-up: imports, first Pinocchio calls
    totals, stages = [], {}
    plan = None
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        plan = plan_crawl(spec)
        totals.append(time.perf_counter() - t0)
        for k, v in plan.timings.items():
            stages.setdefault(k, []).append(v)
    st = plan.cmap.stats()
    out = {
        "truss": "50 x 50",
        "nodes": st["nodes"],
        "colliding": st["colliding"],
        "suspending": st["suspending"],
        "free": st["free"],
        "reached": plan.reached,
        "path_nodes": len(plan.path.path),
        "path_cost_m": plan.path_cost,
        "expanded": plan.path.expanded,
        "gait_steps": len(plan.gait.steps),
        "planning_time_s": {"median": statistics.median(totals), "min": min(totals)},
        "stages_s": {k: {"median": statistics.median(v), "min": min(v)} for k, v in stages.items()},
        "repeats": args.repeats,
        "target_s": 0.5,
        "host": f"{platform.machine()} {platform.python_implementation()} "
        f"{platform.python_version()}, {os.cpu_count()} cores",
    }
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
    print(
        f"crawl planning, 50 x 50 truss ({st['nodes']} nodes: {st['colliding']} colliding, "
        f"{st['suspending']} suspending, {st['free']} free), 3 warehouses, corner to corner"
    )
    print(
        f"path {out['path_nodes']} nodes, {out['path_cost_m']:.3f} m, A* expanded "
        f"{out['expanded']}, gait {out['gait_steps']} steps"
    )
    print(f"{'stage':<18}{'median s':>10}{'min s':>10}")
    for k, v in out["stages_s"].items():
        print(f"{k:<18}{v['median']:>10.4f}{v['min']:>10.4f}")
    tot = out["planning_time_s"]
    print(
        f"{'total':<18}{tot['median']:>10.4f}{tot['min']:>10.4f}   target < 0.5 s: "
        f"{'met' if tot['median'] < 0.5 else 'NOT met'} ({args.repeats} repeats, "
        f"{out['host']})"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
