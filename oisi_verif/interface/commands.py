"""``oisi-verif tolerance``: closed form, landing map and docking simulation side by side.

    oisi-verif tolerance --variant passive|lightweight [--model rig|mount] [--scenario F]
                         [--set NAME=VALUE ...] [--rays N] [--json] [--plot FILE.png]
                         [--jobs N]

The trials run the docking rig of the paper's tests by default (``--model rig``:
``scenarios/rig_docking_trial.yml``, the KUKA in position control and the counterpart on
the moving chassis; ``--scenario`` another rig file); ``--model mount`` runs the
simplified lumped-mount model instead. ``--set`` takes the design overrides ``R_o_mm,
R_i_mm, H_mm, h_mm, beta_deg``, any parameter of the contact unit (``mu=0.3``,
``chassis.mu_s=0.1``, SI) and, for the rig, ``unit.param`` of its other units
(``ctrl.v_feed=0.01``). ``--json`` prints ``{"variant", "design", "analytic",
"landing_map", "simulated", "rig"}``: ``simulated`` holds the inscribed radius, the
boundary along every ray, the rotational tolerance at zero offset, the yaw capture at
0, 10 and 20 mm of offset (``yaw_capture_deg: [[offset_mm, yaw_deg], ...]``) and
``geometric_convergence_mm`` (the change of the inscribed radius, on the three rays
nearest the minimum, when every crest sample spacing is halved); ``rig`` the rig's
parameters. ``--plot`` writes the polar plot of the simulated boundary with the
closed-form circle (the paper's Fig. 10).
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
        "tolerance",
        help="misalignment tolerance: closed form, landing map, simulation",
        description="Closed-form tolerance (eqs 1-4), the landing map of the paper's vertex "
        "rule and docking-trial simulations (radial bisection along rays, yaw "
        "bisection), side by side with the paper's 27 mm / 17 mm / 12 deg.",
    )
    p.add_argument("--variant", choices=("passive", "lightweight"), default="passive")
    p.add_argument(
        "--model",
        choices=("rig", "mount"),
        default="rig",
        help="rig: the paper's test set-up (default); mount: the simplified lumped-mount model",
    )
    p.add_argument(
        "--scenario",
        metavar="FILE.yml",
        help="rig scenario (default: scenarios/rig_docking_trial.yml)",
    )
    p.add_argument(
        "--set",
        action="append",
        metavar="NAME=VALUE",
        default=[],
        help="design override (R_o_mm, R_i_mm, H_mm, h_mm, beta_deg) or contact "
        "unit parameter (SI); repeatable",
    )
    p.add_argument("--rays", type=int, default=72, help="number of rays (>= 4, default 72)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--plot", metavar="FILE.png", help="polar plot of the boundary")
    p.add_argument("--jobs", type=int, default=1, help="worker processes (default 1)")
    p.set_defaults(func=cmd_tolerance)


def _split_sets(
    items, rig_units: set[str] | None = None
) -> tuple[dict[str, float], dict[str, Any], dict[str, Any]]:
    """--set items -> (design mm overrides, contact-unit parameters, rig ``unit.param``)."""
    from ..cosim.commands import parse_sets
    from .units import ContactUnit

    sets = parse_sets(items)
    design, contact, rig = {}, {}, {}
    known = {v.name for v in ContactUnit.variables if v.causality.value == "parameter"}
    reserved = {
        "R_o",
        "R_i",
        "H",
        "h",
        "beta",
        "counterpart",
        "chassis.start.x",
        "chassis.start.y",
        "chassis.start.yaw",
    }
    for k, v in sets.items():
        if k in MM_NAMES:
            design[k] = v
        elif k in known and k not in reserved:
            contact[k] = v
        elif rig_units and k.split(".", 1)[0] in rig_units and k.split(".", 1)[0] != "contact":
            rig[k] = v
        else:
            raise ConfigError(
                f"unknown name '{k}' (design: {', '.join(MM_NAMES)}; a "
                f"contact-unit parameter; or, for the rig, unit.param of "
                f"{', '.join(sorted(rig_units or ()))})",
                source="<cli>",
                field="--set",
            )
    return design, contact, rig


def _check_plot_path(path: str) -> None:
    if not path.lower().endswith(".png"):
        raise ConfigError(
            f"--plot expects a .png file name, got '{path}'", source="<cli>", field="--plot"
        )
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise ConfigError(f"folder '{folder}' does not exist", source="<cli>", field="--plot")


def rig_description(p) -> dict[str, Any]:
    """The rig's parameters a tolerance result rests on: the scenario file, the arm's joint
    model, the approach, the mount (F/T sensor) and the chassis (values after overrides)."""
    from .tolerance import rig_scenario, rig_scenario_path

    path = rig_scenario_path(p)
    units = rig_scenario(p).raw["system"]["units"]
    par = {n: dict(u.get("parameters") or {}) for n, u in units.items()}
    for k, v in p.rig.items():
        u, _, name = k.partition(".")
        par.setdefault(u, {})[name] = v
    for k, v in p.contact.items():
        par.setdefault("contact", {})[k] = v
    from .units import ContactUnit

    cu = ContactUnit("contact")
    cu.setup({"counterpart": p.variant, **par.get("contact", {})})
    ch = cu.model.chassis or cu.chassis_params()
    arm, ctrl = par.get("arm", {}), par.get("ctrl", {})
    return {
        "scenario": str(path),
        "arm": {
            "mode": arm.get("mode", "position"),
            "joint_model": arm.get("joint_model", "rigid"),
        },
        "approach": {k: ctrl[k] for k in ("v_feed", "d_standoff", "d_over", "t_acc") if k in ctrl},
        "mount": {
            k: getattr(cu, k)
            for k in ("k_lat", "k_ax", "k_tilt", "k_yaw", "c_lat", "c_ax", "c_tilt", "c_yaw")
        },
        "contact": {
            k: getattr(cu, k)
            for k in (
                "mu",
                "K",
                "K_line",
                "c_hc",
                "edge_spacing",
                "rim_spacing",
                "bridge_spacing",
                "substep",
            )
        },
        "chassis": {
            "mounted": cu.counterpart_mount == "chassis",
            "mass": ch.mass,
            "yaw_inertia": ch.yaw_inertia,
            "size": ch.size,
            "torsion_lever": ch.torsion_lever,
            "mu_s": ch.mu_s,
            "mu_k": ch.mu_k,
            "rolling_resistance": ch.rolling_resistance,
        },
    }


def tolerance_report(
    variant: str = "passive",
    design_mm: dict[str, float] | None = None,
    contact: dict[str, Any] | None = None,
    rays: int = 72,
    n_jobs: int = 1,
    model: str = "rig",
    rig: dict[str, Any] | None = None,
    scenario: str | None = None,
    yaw_offsets_mm: tuple[float, ...] = (0.0, 10.0, 20.0),
    convergence: bool = True,
) -> dict[str, Any]:
    """The ``--json`` document (plus ``"_extra"`` with details for the text report)."""
    from .geometry import GuideRing, LightweightPlate
    from .landing_map import inscribed_radius
    from .tolerance import TrialParams, success_boundary, trial_params_with, yaw_tolerance_vs_offset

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
    lm = inscribed_radius(
        ring,
        variant=variant,
        rays=720,
        plate=LightweightPlate(design) if variant == "lightweight" else None,
    )
    p = TrialParams(
        variant=variant,
        model=model,
        contact=dict(contact or {}),
        rig=dict(rig or {}),
        rig_scenario=scenario,
    )
    b = success_boundary(design, p, rays=rays, n_jobs=n_jobs)
    offs, yaws, n_yaw = yaw_tolerance_vs_offset(
        design, p, offsets=tuple(o * 1e-3 for o in yaw_offsets_mm), n_jobs=n_jobs
    )
    sim: dict[str, Any] = {
        "model": model,
        "inscribed_radius_mm": b.inscribed_radius * 1e3,
        "rotation_tolerance_deg": math.degrees(float(yaws[0])) if offs[0] == 0.0 else None,
        "yaw_capture_deg": [[o * 1e3, math.degrees(y)] for o, y in zip(offs, yaws)],
        "rays": rays,
        "trials": b.trials + n_yaw,
        "boundary_mm": [[math.degrees(a), r * 1e3] for a, r in zip(b.angles, b.radius)],
    }
    if convergence:
        # every crest sample spacing halved, on the three rays nearest the minimum
        cp = ContactUnit("defaults")
        es = float((contact or {}).get("edge_spacing", cp.edge_spacing))
        rs = float((contact or {}).get("rim_spacing", cp.rim_spacing))
        bs = float((contact or {}).get("bridge_spacing", cp.bridge_spacing))
        ph = trial_params_with(
            p, edge_spacing=0.5 * es, rim_spacing=0.5 * rs, bridge_spacing=0.5 * bs
        )
        worst = np.argsort(b.radius)[:3]
        bh = success_boundary(design, ph, rays=rays, n_jobs=n_jobs, only=worst)
        sim["geometric_convergence_mm"] = (
            abs(float(np.min(bh.radius)) - float(np.min(b.radius[worst]))) * 1e3
        )
        sim["geometric_convergence_rays_deg"] = [math.degrees(float(a)) for a in bh.angles]
        sim["trials"] += bh.trials
    wall = time.perf_counter() - t0
    rep = {
        "variant": variant,
        "design": design.to_mm(),
        "analytic": design.analytic_mm(),
        "landing_map": {"inscribed_radius_mm": lm.radius * 1e3},
        "simulated": sim,
        "_extra": {
            "outcomes": b.outcomes,
            "angle_of_min_deg": math.degrees(b.angle_of_min),
            "landing_angle_of_min_deg": math.degrees(lm.angle_of_min),
            "wall_time_s": wall,
            "contact": dict(contact or {}),
            "yaw_search_limit_deg": 45.0,
        },
    }
    if model == "rig":
        rep["rig"] = rig_description(p)
    return rep


def _text(rep: dict[str, Any]) -> str:
    a, s, x = rep["analytic"], rep["simulated"], rep["_extra"]
    v = rep["variant"]
    closed = a["r_a_mm"] if v == "passive" else a["r_b_mm"]
    eq = "eq 2" if v == "passive" else "eq 4"
    paper = PAPER["passive_mm"] if v == "passive" else PAPER["lightweight_mm"]
    d = rep["design"]
    rot = s["rotation_tolerance_deg"]
    rot = float("nan") if rot is None else rot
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
        *(
            [
                f"rotation: no failure up to the {rot:.0f} deg search limit (the plate does not "
                "constrain yaw)"
            ]
            if limit
            else []
        ),
        "yaw capture: " + ", ".join(f"{y:.1f} deg at {o:.0f} mm" for o, y in s["yaw_capture_deg"]),
        *(
            [
                f"halving every crest sample spacing moves the inscribed radius by "
                f"{s['geometric_convergence_mm']:.2f} mm"
            ]
            if "geometric_convergence_mm" in s
            else []
        ),
        f"trial model: {s['model']}" + (f" ({rep['rig']['scenario']})" if "rig" in rep else ""),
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
    ax.plot(
        ang, rad, "C0.-", label=f"simulated boundary (inscribed {s['inscribed_radius_mm']:.2f} mm)"
    )
    ax.plot(
        c,
        np.full_like(c, closed),
        "k--",
        label=f"closed form {'eq 2' if v == 'passive' else 'eq 4'}: {closed:.2f} mm",
    )
    ax.plot(
        c,
        np.full_like(c, rep["landing_map"]["inscribed_radius_mm"]),
        "C2:",
        label=f"landing map: {rep['landing_map']['inscribed_radius_mm']:.2f} mm",
    )
    ax.plot(c, np.full_like(c, paper), "C3-", lw=0.8, label=f"paper, measured: {paper:.0f} mm")
    ax.plot(c, np.full_like(c, s["inscribed_radius_mm"]), "C0-", lw=0.6)
    ax.set_rmax(max(rad.max(), closed) * 1.1)
    ax.set_title(f"misalignment tolerance, {v} interface [mm]")
    ax.legend(loc="lower center", bbox_to_anchor=(0.5, -0.22), fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def cmd_tolerance(args) -> int:
    from ..cosim.commands import print_json

    rig_units = None
    if args.model == "rig":
        from .tolerance import TrialParams, rig_scenario

        rig_units = set(
            rig_scenario(TrialParams(rig_scenario=args.scenario)).raw["system"]["units"]
        )
    design_mm, contact, rig = _split_sets(args.set, rig_units)
    if args.plot:
        _check_plot_path(args.plot)
    rep = tolerance_report(
        args.variant,
        design_mm,
        contact,
        rays=args.rays,
        n_jobs=args.jobs,
        model=args.model,
        rig=rig,
        scenario=args.scenario,
    )
    if args.plot:
        plot_boundary(rep, args.plot)
    if args.json:
        print_json({k: v for k, v in rep.items() if not k.startswith("_")})
    else:
        sys.stdout.write(_text(rep) + "\n")
    return 0
