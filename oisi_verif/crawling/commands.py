"""``oisi-verif crawl``: plan (and execute) a crawl described by a scenario's ``crawl:``.

    oisi-verif crawl SCENARIO.yml [--json] [--plot FILE.png] [--mcap FILE.mcap] [--no-sim]

Prints the map statistics, the path, the gait and the transition table beside the paper's
Table IV; then runs the crawling co-simulation (kinematic units) unless ``--no-sim``,
logged to an MCAP file with ``--mcap`` (body and interface frames on ``/tf``, the map and the
branches on ``/scene``).
``--json`` prints ``{"reached", "reason", "path": [[x, y], ...] (m), "path_cost" (m),
"removed_nodes": {"colliding", "suspending"}, "min_clearance_m", "min_attached_branches",
"gait_steps", "planning_time_s", "transition_table"}``. Exit code 0 when the goal is
reached, 1 when it is not (the reason is printed), 2 for a malformed file.
"""

from __future__ import annotations

import json
import os
import sys
from typing import Any

from ..errors import ConfigError
from .locomotion import PAPER_TABLE_IV, compare_with_table_iv, format_transition_table
from .planner import CrawlPlan, plan_crawl
from .robot import BRANCHES
from .spec import CrawlSpec, parse_crawl

__all__ = ["add_commands", "cmd_crawl", "load_crawl_file", "summary"]


def add_commands(subparsers) -> None:
    p = subparsers.add_parser(
        "crawl",
        help="plan and execute the four-armed robot's crawl over a truss",
        description="Build the environment map (colliding and suspending nodes removed with "
        "closed-form Minkowski sums), plan the robot centre's path with A*, plan "
        "the transition-support-point gait and execute it with the kinematic "
        "units. The scenario file needs a top-level 'crawl:' section "
        "(docs/crawling.md).",
    )
    p.add_argument("scenario", help="scenario file with a 'crawl:' section")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--plot", metavar="FILE.png", help="write the map, regions and path")
    p.add_argument("--mcap", metavar="FILE.mcap", help="log the co-simulation run (Foxglove)")
    p.add_argument(
        "--no-sim", action="store_true", help="plan only; do not run the crawling co-simulation"
    )
    p.set_defaults(func=cmd_crawl)


def load_crawl_file(path: str) -> CrawlSpec:
    """Read ``path`` and parse its ``crawl:`` section (ConfigError naming file and field)."""
    from ..cosim.scenario import load_yaml

    data = load_yaml(path)
    if not isinstance(data, dict) or "crawl" not in data:
        raise ConfigError(
            "no top-level 'crawl:' section (truss, robot, obstacles, start, goal)",
            source=path,
            field="crawl",
        )
    try:
        return parse_crawl(data["crawl"], source=path)
    except ValueError as exc:  # a model's own check that the reader did not anticipate
        raise ConfigError(str(exc), source=path, field="crawl") from None


def _table_json(plan: CrawlPlan) -> dict[str, dict[str, list[str]]]:
    return {
        str(d): {
            b: [f"{b}_{n}" for n in sorted(plan.labels[b][p] for p in cell[b])] for b in BRANCHES
        }
        for d, cell in plan.table.items()
    }


def summary(plan: CrawlPlan, run=None) -> dict[str, Any]:
    """The JSON result of one crawl (``run``: the co-simulation's ``CrawlRun`` or None)."""
    spec = plan.spec
    gait = plan.gait if plan.reached else None
    min_att = (
        run.min_attached_branches
        if run is not None
        else (gait.min_attached if gait is not None else None)
    )
    clear = run.min_clearance_m if run is not None else plan.min_clearance
    return {
        "reached": bool(plan.reached and (run is None or run.reached)),
        "reason": plan.reason or None,
        "path": [[float(v) for v in spec.truss.xy(n)] for n in plan.path.path],
        "path_cost": plan.path_cost if plan.reached else None,
        "removed_nodes": {
            "colliding": int(plan.cmap.colliding.sum()),
            "suspending": int(plan.cmap.suspending.sum()),
        },
        "min_clearance_m": clear,
        "min_attached_branches": min_att,
        "gait_steps": len(gait.steps) if gait is not None else 0,
        "planning_time_s": plan.planning_time,
        "transition_table": _table_json(plan),
    }


def _paper_table_text() -> str:
    table = {
        d: {b: tuple((b, n) for n in PAPER_TABLE_IV[d][b]) for b in BRANCHES}
        for d in PAPER_TABLE_IV
    }
    labels = {b: {(b, n): n for n in range(1, 6)} for b in BRANCHES}
    return format_transition_table(table, labels)


def _text(plan: CrawlPlan, run) -> str:
    spec, cmap = plan.spec, plan.cmap
    st = cmap.stats()
    from .astar import allowed_moves

    blocked = int((allowed_moves(cmap.free) & ~plan.mask).sum())
    env = plan.envelope
    how = "given" if spec.envelope_ab else "fitted to the robot footprint"
    lines = [
        f"crawl: {spec.source}",
        f"map: {spec.truss.nx} x {spec.truss.ny} nodes, pitch {spec.truss.pitch:.3f} m; "
        f"support points {st['support_points']}/{st['nodes']}; removed {st['colliding']} "
        f"colliding + {st['suspending']} suspending; {st['free']} free; "
        f"{blocked} moves between free nodes removed for lack of transition support points",
        f"robot envelope: superellipse a {env.a:.3f} m, b {env.b:.3f} m, eps {env.eps:.2f} "
        f"({how}); workspace {len(plan.workspaces['A'])} support points per branch",
        f"planning time {plan.planning_time:.3f} s ("
        + ", ".join(f"{k} {v:.3f}" for k, v in plan.timings.items())
        + ")",
    ]
    if not plan.reached:
        lines.append(f"reached: no -- {plan.reason}")
    else:
        g = plan.gait
        clear = "-" if plan.min_clearance is None else f"{plan.min_clearance:.3f} m"
        lines += [
            f"reached: yes; path {len(plan.path.path)} nodes, cost {plan.path_cost:.3f} m, "
            f"min clearance {clear}",
            "path (i, j): " + " ".join(f"({i},{j})" for i, j in plan.path.path),
            f"gait: {len(g.steps)} steps ({g.swings} branch swings, {len(g.periods)} body "
            f"moves), at least {g.min_attached} branches attached",
            "initial footholds: " + ", ".join(f"{b} ({n[0]},{n[1]})" for b, n in g.initial.items()),
        ]
        by_period: dict[int, list[str]] = {}
        for s in g.steps:
            if s.kind == "branch":
                by_period.setdefault(s.period, []).append(f"{s.branch}->({s.end[0]},{s.end[1]})")
        for per in g.periods:
            moves = " ".join(by_period.get(per.index, [])) or "(no swing)"
            lines.append(
                f"  period {per.index:>3}: {per.start} -> {per.goal} direction "
                f"{per.direction}: {moves}, body"
            )
    if run is not None:
        clear = "-" if run.min_clearance_m is None else f"{run.min_clearance_m:.3f} m"
        lines.append(
            f"co-simulation: {run.sim_time_s:.1f} s simulated in {run.wall_time_s:.2f} s "
            f"({run.steps} steps); reached {'yes' if run.reached else 'no'}; at least "
            f"{run.min_attached_branches} branches attached; joint-limit margin "
            f"{run.min_limit_margin_rad:.3f} rad; IK error <= {run.max_ik_error_m:.1e} m; "
            f"clearance >= {clear}"
        )
    cmp = compare_with_table_iv(plan.table, plan.labels)
    lines += [
        "",
        "transition support points, computed from the workspaces:",
        format_transition_table(plan.table, plan.labels),
        "",
        "Table IV of the paper:",
        _paper_table_text(),
        "",
        f"structure (points per branch and direction) as in Table IV: "
        f"{'yes' if cmp['structure_match'] else 'no'}; identical cells "
        f"{cmp['cell_matches']}/{cmp['cells']} (labels clockwise from 90 deg left of "
        "each branch's outward direction)",
    ]
    return "\n".join(lines)


def cmd_crawl(args) -> int:
    spec = load_crawl_file(args.scenario)
    if args.plot:
        if not args.plot.lower().endswith(".png"):
            raise ConfigError(
                f"--plot expects a .png file name, got '{args.plot}'",
                source="<cli>",
                field="--plot",
            )
        folder = os.path.dirname(os.path.abspath(args.plot))
        if not os.path.isdir(folder):
            raise ConfigError(f"folder '{folder}' does not exist", source="<cli>", field="--plot")
    if args.mcap and args.no_sim:
        raise ConfigError(
            "--mcap logs the co-simulation, which --no-sim skips", source="<cli>", field="--mcap"
        )
    plan = plan_crawl(spec)
    run = None
    if plan.reached and not args.no_sim:
        from .cosim import run_crawl

        observers = []
        if args.mcap:
            from ..evidence.mcap_observer import McapObserver

            observers.append(
                McapObserver(
                    args.mcap,
                    metadata={"scenario": args.scenario},
                    attachments=[args.scenario],
                    scene_period=1.0,
                )
            )
        run = run_crawl(spec, observers=observers)
    if args.plot:
        from .plot import plot_plan

        plot_plan(plan, args.plot)
    result = summary(plan, run)
    if args.json:
        sys.stdout.write(json.dumps(result, indent=2, allow_nan=False) + "\n")
    else:
        sys.stdout.write(_text(plan, run) + "\n")
    return 0 if result["reached"] else 1
