"""``oisi-verif arm-stiffness``: the position-controlled iiwa's static stiffness at the tool.

    oisi-verif arm-stiffness [--q A1 ... A7] [--joint-model elastic|rigid] [--json]

``--q`` in degrees (default: the docking pose of ``scenarios/dock_compliant.yml``).
Prints the translational (x, y, z, tool axes) and rotational stiffness at the tool under
a load along each axis (``k_force`` = 1 / C_ii) and with the other five coordinates held
(``k_held`` = K_ii), the joint-space compliances and the lowest natural frequency of the
joint-space modes (:mod:`oisi_verif.arm.stiffness`). For ``elastic`` it adds the bound of
a motor loop with integral action (the motors' static stiffness infinite).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import ConfigError

__all__ = ["add_commands", "cmd_arm_stiffness", "stiffness_report"]

AXES = ("x", "y", "z", "rx", "ry", "rz")


def add_commands(subparsers) -> None:
    p = subparsers.add_parser(
        "arm-stiffness",
        help="static stiffness at the tool of the position-controlled iiwa",
        description="Cartesian stiffness K_x = (J C_q J^T)^-1 at the tool (tool axes) of the "
        "position-controlled KUKA LBR iiwa 14 with elastic joints (gear and "
        "torque sensor in series with the motor position loop) or the rigid "
        "joint servo, and the lowest joint-space natural frequency.",
    )
    p.add_argument(
        "--q",
        nargs=7,
        type=float,
        metavar=("A1", "A2", "A3", "A4", "A5", "A6", "A7"),
        help="joint positions [deg] (default: the docking pose of scenarios/dock_compliant.yml)",
    )
    p.add_argument(
        "--joint-model",
        choices=("elastic", "rigid"),
        default="elastic",
        help="joint model (default elastic)",
    )
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.set_defaults(func=cmd_arm_stiffness)


def stiffness_report(q_deg=None, joint_model: str = "elastic") -> dict[str, Any]:
    """The ``--json`` document: pose, per-axis stiffness, 6 x 6 K_x, joint compliance,
    natural frequencies (SI; angles in the pose also in degrees)."""
    from .model import load_arm
    from .stiffness import DOCKING_Q, natural_frequencies, tool_stiffness

    arm = load_arm()
    if q_deg is None:
        q = np.array(DOCKING_Q, dtype=float)
    else:
        if len(q_deg) != 7 or not all(math.isfinite(a) for a in q_deg):
            raise ConfigError(
                f"expected 7 finite joint angles in degrees, got {q_deg}",
                source="<cli>",
                field="--q",
            )
        q = np.radians(np.asarray(q_deg, dtype=float))
        bad = [f"A{i + 1}" for i in range(7) if not arm.q_min[i] <= q[i] <= arm.q_max[i]]
        if bad:
            raise ConfigError(
                f"{', '.join(bad)} outside the joint limits +/-"
                f"{np.round(np.degrees(arm.q_max), 1).tolist()} deg",
                source="<cli>",
                field="--q",
            )
    ts = tool_stiffness(q, joint_model, arm=arm)
    w = natural_frequencies(q, joint_model, arm=arm)
    out: dict[str, Any] = {
        "joint_model": joint_model,
        "q_rad": q.tolist(),
        "q_deg": np.degrees(q).tolist(),
        "frame": "tool axes at the tool origin (mating face)",
        "k_force": dict(zip(AXES, ts.k_force.tolist())),
        "k_held": dict(zip(AXES, ts.k_held.tolist())),
        "units": {
            "x": "N/m",
            "y": "N/m",
            "z": "N/m",
            "rx": "N.m/rad",
            "ry": "N.m/rad",
            "rz": "N.m/rad",
        },
        "K_x": ts.K.tolist(),
        "joint_stiffness": (1.0 / np.diag(ts.C_q)).tolist()
        if joint_model == "elastic"
        else np.diag(np.linalg.inv(ts.C_q)).tolist(),
        "lowest_natural_frequency_hz": float(w[0] / (2.0 * math.pi)),
        "natural_frequencies_hz": (w / (2.0 * math.pi)).tolist(),
    }
    if joint_model == "elastic":
        stiff = tool_stiffness(q, joint_model, arm=arm, motor_stiff=True)
        out["k_force_integral_motor_loop"] = dict(zip(AXES, stiff.k_force.tolist()))
    return out


def _text(rep: dict[str, Any]) -> str:
    kf, kh = rep["k_force"], rep["k_held"]
    lines = [
        f"KUKA LBR iiwa 14, position control, {rep['joint_model']} joints",
        "q = " + ", ".join(f"{a:.2f}" for a in rep["q_deg"]) + " deg",
        f"stiffness at the tool ({rep['frame']}):",
        f"  {'':24s}" + "".join(f"{a:>11s}" for a in AXES),
        f"  {'':24s}" + f"{'[N/m]':>11s}" * 3 + f"{'[N m/rad]':>11s}" * 3,
    ]

    def row(label, k):
        return f"  {label:24s}" + "".join(f"{k[a]:11.4g}" for a in AXES)

    lines.append(row("load along one axis", kf))
    lines.append(row("other axes held", kh))
    if "k_force_integral_motor_loop" in rep:
        lines.append(row("(integral motor loop)", rep["k_force_integral_motor_loop"]))
    label = (
        "joint stiffness K_j+K_pm in series"
        if rep["joint_model"] == "elastic"
        else "servo diag(K_p)"
    )
    lines.append(f"{label} [N m/rad]: " + ", ".join(f"{k:.3g}" for k in rep["joint_stiffness"]))
    lines.append(
        f"lowest joint-space natural frequency: {rep['lowest_natural_frequency_hz']:.2f} Hz"
    )
    return "\n".join(lines)


def cmd_arm_stiffness(args) -> int:
    from ..cosim.commands import print_json

    rep = stiffness_report(args.q, args.joint_model)
    if args.json:
        print_json(rep)
    else:
        print(_text(rep))
    return 0
