"""``oisi-verif tolerance``: closed form, landing map and docking simulation side by side.

    oisi-verif tolerance --variant passive|lightweight [--set NAME=VALUE ...] [--rays N]
                         [--json] [--plot FILE.png] [--jobs N]

``--set`` takes the design overrides ``R_o_mm, R_i_mm, H_mm, h_mm, beta_deg`` and any
parameter of the contact unit (``mu=0.3``, ``substep=0.00025``, ``k_lat=500``, SI).
``--json`` prints ``{"variant", "design", "analytic", "landing_map", "simulated"}``;
``--plot`` writes the polar plot of the simulated boundary with the closed-form circle
(the paper's Fig. 10).
"""

from __future__ import annotations

import math
import os
import sys
import time
from typing import Any

import numpy as np

from ..errors import ConfigError
from .design import MM_NAMES, TABLE_III

__all__ = ["add_commands", "cmd_tolerance", "tolerance_report", "PAPER"]

#: The paper's measured figures (section V-A).
PAPER = {"passive_mm": 27.0, "lightweight_mm": 17.0, "rotation_deg": 12.0}


def add_commands(subparsers) -> None:
    p = subparsers.add_parser(
        "tolerance", help="misalignment tolerance: closed form, landing map, simulation",
        description="Closed-form tolerance (eqs 1-4), the landing map of the paper's vertex "
                    "rule and docking-trial simulations (radial bisection along rays, yaw "
                    "bisection), side by side with the paper's 27 mm / 17 mm / 12 deg.")
    p.add_argument("--variant", choices=("passive", "lightweight"), default="passive")
    p.add_argument("--set", action="append", metavar="NAME=VALUE", default=[],
                   help="design override (R_o_mm, R_i_mm, H_mm, h_mm, beta_deg) or contact "
                        "unit parameter (SI); repeatable")
    p.add_argument("--rays", type=int, default=72, help="number of rays (>= 4, default 72)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--plot", metavar="FILE.png", help="polar plot of the boundary")
    p.add_argument("--jobs", type=int, default=1, help="worker processes (default 1)")
    p.set_defaults(func=cmd_tolerance)


def _split_sets(items) -> tuple[dict[str, float], dict[str, Any]]:
    from ..cli import parse_sets
    from .units import ContactUnit

    sets = parse_sets(items)
    design, contact = {}, {}
    known = {v.name for v in ContactUnit.variables if v.causality.value == "parameter"}
    reserved = {"R_o", "R_i", "H", "h", "beta", "counterpart"}
    for k, v in sets.items():
        if k in MM_NAMES:
            design[k] = v
        elif k in known and k not in reserved:
            contact[k] = v
        else:
            raise ConfigError(f"unknown name '{k}' (design: {', '.join(MM_NAMES)}; or a "
                              f"contact-unit parameter)", source="<cli>", field="--set")
    return design, contact


def _check_plot_path(path: str) -> None:
    if not path.lower().endswith(".png"):
        raise ConfigError(f"--plot expects a .png file name, got '{path}'", source="<cli>",
                          field="--plot")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise ConfigError(f"folder '{folder}' does not exist", source="<cli>", field="--plot")


def tolerance_report(variant: str = "passive", design_mm: dict[str, float] | None = None,
                     contact: dict[str, Any] | None = None, rays: int = 72,
                     n_jobs: int = 1) -> dict[str, Any]:
    """The ``--json`` document (plus ``"_extra"`` with details for the text report)."""
    from .geometry import GuideRing, LightweightPlate
    from .landing_map import inscribed_radius
    from .tolerance import TrialParams, success_boundary, yaw_tolerance

    design = TABLE_III.with_overrides_mm(design_mm or {}, source="<cli>")
    if rays < 4:
        raise ConfigError(f"needs at least 4 rays, got {rays}", source="<cli>", field="--rays")
    if n_jobs < 1:
        raise ConfigError(f"needs at least 1 job, got {n_jobs}", source="<cli>", field="--jobs")
    # validate contact parameters once, with a clear message
    from .units import ContactUnit
    try:
        ContactUnit("check").setup({"counterpart": variant, **(contact or {})})
    except (TypeError, ValueError) as exc:
        raise ConfigError(str(exc), source="<cli>", field="--set") from None
    except ConfigError as exc:
        raise ConfigError(exc.detail, source="<cli>", field=f"--set {exc.field}") from None
    ring = GuideRing(design)
    t0 = time.perf_counter()
    lm = inscribed_radius(ring, variant=variant, rays=720,
                          plate=LightweightPlate(design) if variant == "lightweight" else None)
    p = TrialParams(variant=variant, contact=dict(contact or {}))
    b = success_boundary(design, p, rays=rays, n_jobs=n_jobs)
    yaw, n_yaw = yaw_tolerance(design, p)
    wall = time.perf_counter() - t0
    return {
        "variant": variant,
        "design": design.to_mm(),
        "analytic": design.analytic_mm(),
        "landing_map": {"inscribed_radius_mm": lm.radius * 1e3},
        "simulated": {
            "inscribed_radius_mm": b.inscribed_radius * 1e3,
            "rotation_tolerance_deg": math.degrees(yaw),
            "rays": rays,
            "trials": b.trials + n_yaw,
            "boundary_mm": [[math.degrees(a), r * 1e3] for a, r in zip(b.angles, b.radius)],
        },
        "_extra": {"outcomes": b.outcomes, "angle_of_min_deg": math.degrees(b.angle_of_min),
                   "landing_angle_of_min_deg": math.degrees(lm.angle_of_min),
                   "wall_time_s": wall, "contact": dict(contact or {}),
                   "yaw_search_limit_deg": 45.0},
    }


def _text(rep: dict[str, Any]) -> str:
    a, s, x = rep["analytic"], rep["simulated"], rep["_extra"]
    v = rep["variant"]
    closed = a["r_a_mm"] if v == "passive" else a["r_b_mm"]
    eq = "eq 2" if v == "passive" else "eq 4"
    paper = PAPER["passive_mm"] if v == "passive" else PAPER["lightweight_mm"]
    d = rep["design"]
    rot = s["rotation_tolerance_deg"]
    limit = rot >= x["yaw_search_limit_deg"] - 1e-6
    rot_txt = f">= {rot:.1f}" if limit else f"{rot:.2f}"
    lines = [
        f"standard interface tolerance, {v} interface",
        "design: " + ", ".join(f"{k} = {val:.3f}" for k, val in d.items()),
        f"closed form: alpha = {a['alpha_deg']:.2f} deg, phi_r = {a['phi_r_deg']:.2f} deg, "
        f"r_a = {a['r_a_mm']:.2f} mm (eq 2), r_b = {a['r_b_mm']:.2f} mm (eq 4)",
        "",
        f"{'':<28}{'closed form':>13}{'landing map':>13}{'simulated':>11}{'paper':>8}",
        f"{'inscribed radius [mm]':<28}{closed:>13.2f}{rep['landing_map']['inscribed_radius_mm']:>13.2f}"
        f"{s['inscribed_radius_mm']:>11.2f}{paper:>8.1f}",
        f"{'rotation tolerance [deg]':<28}{'-':>13}{'-':>13}{rot_txt:>11}"
        f"{PAPER['rotation_deg']:>8.1f}",
        "",
        *([f"rotation: no failure up to the {rot:.0f} deg search limit (the plate does not "
            "constrain yaw)"] if limit else []),
        f"simulated minimum along {x['angle_of_min_deg']:.1f} deg; landing-map minimum along "
        f"{x['landing_angle_of_min_deg']:.1f} deg; closed form is {eq}",
        f"{s['rays']} rays, {s['trials']} docking trials "
        f"({', '.join(f'{k} {n}' for k, n in sorted(x['outcomes'].items()))}), "
        f"{x['wall_time_s']:.1f} s",
    ]
    return "\n".join(lines)


def plot_boundary(rep: dict[str, Any], path: str) -> None:
    """Polar plot: simulated boundary, closed-form circle, landing-map circle, paper."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = rep["simulated"]
    b = np.array(s["boundary_mm"])
    ang = np.radians(np.append(b[:, 0], b[0, 0]))
    rad = np.append(b[:, 1], b[0, 1])
    v = rep["variant"]
    closed = rep["analytic"]["r_a_mm" if v == "passive" else "r_b_mm"]
    paper = PAPER["passive_mm" if v == "passive" else "lightweight_mm"]
    c = np.linspace(0, 2 * np.pi, 361)
    fig = plt.figure(figsize=(6.2, 6.2))
    ax = fig.add_subplot(111, projection="polar")
    ax.plot(ang, rad, "C0.-", label=f"simulated boundary (inscribed {s['inscribed_radius_mm']:.2f} mm)")
    ax.plot(c, np.full_like(c, closed), "k--",
            label=f"closed form {'eq 2' if v == 'passive' else 'eq 4'}: {closed:.2f} mm")
    ax.plot(c, np.full_like(c, rep["landing_map"]["inscribed_radius_mm"]), "C2:",
            label=f"landing map: {rep['landing_map']['inscribed_radius_mm']:.2f} mm")
    ax.plot(c, np.full_like(c, paper), "C3-", lw=0.8, label=f"paper, measured: {paper:.0f} mm")
    ax.plot(c, np.full_like(c, s["inscribed_radius_mm"]), "C0-", lw=0.6)
    ax.set_rmax(max(rad.max(), closed) * 1.1)
    ax.set_title(f"misalignment tolerance, {v} interface [mm]")
    ax.legend(loc="lower center", bbox_to_anchor=(0.5, -0.22), fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def cmd_tolerance(args) -> int:
    from ..cli import print_json

    design_mm, contact = _split_sets(args.set)
    if args.plot:
        _check_plot_path(args.plot)
    rep = tolerance_report(args.variant, design_mm, contact, rays=args.rays, n_jobs=args.jobs)
    if args.plot:
        plot_boundary(rep, args.plot)
    if args.json:
        print_json({k: v for k, v in rep.items() if not k.startswith("_")})
    else:
        sys.stdout.write(_text(rep) + "\n")
    return 0
