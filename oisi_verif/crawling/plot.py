"""Figure of a crawl plan in the manner of the paper's Figs. 7 and 13: the truss nodes, the
obstacles and their Minkowski regions with the robot envelope, the removed nodes (colliding
and suspending), the A* path and the robot envelope at the start and the goal."""

from __future__ import annotations

import numpy as np

from .planner import CrawlPlan
from .superellipse import configuration_obstacle

__all__ = ["plot_plan"]


def plot_plan(plan: CrawlPlan, path: str) -> None:
    """Write the figure of ``plan`` to the PNG file ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    spec, cmap = plan.spec, plan.cmap
    xy = spec.truss.nodes_xy()
    fig, ax = plt.subplots(figsize=(9, 9 * spec.truss.ny / max(spec.truss.nx, 1) + 0.8))
    free = cmap.free
    ax.plot(xy[free][:, 0], xy[free][:, 1], ".", color="0.55", ms=3, label="free node")
    ax.plot(
        xy[cmap.colliding][:, 0],
        xy[cmap.colliding][:, 1],
        "x",
        color="tab:red",
        ms=4,
        label="colliding node",
    )
    ax.plot(
        xy[cmap.suspending][:, 0],
        xy[cmap.suspending][:, 1],
        "s",
        mfc="none",
        color="tab:orange",
        ms=4,
        label="suspending node",
    )
    no_support = ~cmap.support
    ax.plot(
        xy[no_support][:, 0],
        xy[no_support][:, 1],
        "o",
        mfc="none",
        color="k",
        ms=6,
        label="no support point",
    )
    for k, (o, name) in enumerate(zip(spec.obstacles, spec.obstacle_names)):
        b = o.boundary(200)
        ax.fill(b[:, 0], b[:, 1], color="tab:blue", alpha=0.5, label="obstacle" if k == 0 else None)
        ax.text(o.cx, o.cy, name, ha="center", va="center", fontsize=8)
        m = configuration_obstacle(o, plan.envelope).boundary(400)
        ax.plot(
            np.append(m[:, 0], m[0, 0]),
            np.append(m[:, 1], m[0, 1]),
            "--",
            color="tab:red",
            lw=1,
            label="Minkowski sum with envelope" if k == 0 else None,
        )
    if plan.path.path:
        p = np.array([spec.truss.xy(n) for n in plan.path.path])
        ax.plot(p[:, 0], p[:, 1], "-", color="tab:green", lw=2, label="A* path")
    for node, style in ((spec.start, "-"), (spec.goal, ":")):
        e = plan.envelope.moved(*spec.truss.xy(node)).boundary(200)
        ax.plot(
            np.append(e[:, 0], e[0, 0]), np.append(e[:, 1], e[0, 1]), style, color="tab:green", lw=1
        )
    ax.plot(*spec.truss.xy(spec.start), "^", color="tab:green", ms=9, label="start")
    ax.plot(*spec.truss.xy(spec.goal), "*", color="tab:green", ms=12, label="goal")
    title = "reached" if plan.reached else f"not reached: {plan.reason}"
    ax.set_title(f"{spec.source}: {title}", fontsize=9, wrap=True)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
