"""``oisi-verif vision-study``: the error study of the vision module (``study.py``).

    oisi-verif vision-study [--json] [--plot FILE.png] [--seed S] [--full]

Prints a table (or, with ``--json``, the summary of ``study.summarize``); ``--plot``
writes error against distance; ``--full`` runs the bigger grid (several minutes).
"""

from __future__ import annotations

import argparse
import json
import os
import sys

from ..errors import ConfigError

__all__ = ["add_commands", "cmd_vision_study"]


def add_commands(subparsers) -> None:
    p = subparsers.add_parser(
        "vision-study",
        help="pose-error study of the stereo D405 vision module",
        description="Render, detect and estimate the module pose over an envelope of "
        "distances (0.1-0.5 m), lateral offsets, tilts (up to 30 deg) and LED "
        "on/off in a dark scene; compare single camera with the fused estimate.",
    )
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.add_argument("--plot", metavar="FILE.png", help="write error against distance")
    p.add_argument("--seed", type=int, default=0, help="seed of the noise and poses (0)")
    p.add_argument(
        "--full",
        action="store_true",
        help="bigger grid: 17 distances, 5 offsets, 9 tilts, 0 and 5 lx ambient, "
        "3 repeats (several minutes)",
    )
    p.set_defaults(func=cmd_vision_study)


def _check_plot_path(path: str) -> None:
    if not path.lower().endswith(".png"):
        raise ConfigError(
            f"--plot expects a .png file name, got '{path}'", source="<cli>", field="--plot"
        )
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise ConfigError(f"folder '{folder}' does not exist", source="<cli>", field="--plot")


def _fmt(x, nd=3):
    return "-" if x is None else f"{x:.{nd}f}"


def _table(s: dict) -> str:
    lines = [
        f"vision study: {s['cases']} frames ({s['cases_led_on']} LED on, "
        f"{s['cases_led_off']} LED off), {s['frames_per_second']:.1f} stereo frames/s "
        f"({s['frames_per_second_cpu']:.1f} per CPU second), {s['wall_time_s']:.1f} s",
        f"detection rate: LED on {_fmt(s['detection_rate']['led_on'], 3)}, "
        f"LED off {_fmt(s['detection_rate']['led_off'], 3)}; by ambient [lx]: "
        + ", ".join(
            f"{a}: on {_fmt(v['led_on'], 2)} off {_fmt(v['led_off'], 2)}"
            for a, v in s["detection_rate_by_ambient_lux"].items()
        ),
        "",
        f"{'estimator':<22}{'n':>5}{'mean mm':>10}{'p95 mm':>10}{'max mm':>10}"
        f"{'mean deg':>10}{'p95 deg':>10}{'max deg':>10}",
    ]
    for name, key in (
        ("fused (joint + scale)", "fused"),
        ("fused, scale fixed", "fused_fixed_scale"),
        ("single camera", "single"),
    ):
        st = s[key]
        lines.append(
            f"{name:<22}{st['n']:>5}{_fmt(st['mean_mm']):>10}{_fmt(st['p95_mm']):>10}"
            f"{_fmt(st['max_mm']):>10}{_fmt(st['rot_mean_deg']):>10}"
            f"{_fmt(st['rot_p95_deg']):>10}{_fmt(st['rot_max_deg']):>10}"
        )
    lines += [
        "",
        f"{'d [m]':>6}{'det':>6}{'fused mean':>12}{'fused max':>11}{'single mean':>13}"
        f"{'single max':>12}{'sigma_z mm':>12}",
    ]
    for r in s["by_distance"]:
        lines.append(
            f"{r['distance_m']:>6.3f}{_fmt(r['detection_rate'], 2):>6}"
            f"{_fmt(r['fused']['mean_mm']):>12}{_fmt(r['fused']['max_mm']):>11}"
            f"{_fmt(r['single']['mean_mm']):>13}{_fmt(r['single']['max_mm']):>12}"
            f"{_fmt(r['fused_sigma_z_mm']):>12}"
        )
    env = s["envelope_below_2mm"]
    lines += ["", "envelope below 2 mm (" + env["criterion"] + "):"]
    for key in ("fused", "single", "single_C1", "single_C2"):
        e = env[key]
        lines.append(
            f"  {key:<10} distances {e['distances_m']}  max contiguous "
            f"{_fmt(e['max_distance_m'], 3)} m"
        )
    return "\n".join(lines)


def cmd_vision_study(args: argparse.Namespace) -> int:
    from .study import default_config, full_config, plot_study, run_study, summarize

    if args.plot:
        _check_plot_path(args.plot)
    cfg = full_config(args.seed) if args.full else default_config(args.seed)
    summary = summarize(run_study(cfg))
    if args.plot:
        plot_study(summary, args.plot)
    out = json.dumps(summary, indent=2) if args.json else _table(summary)
    sys.stdout.write(out + "\n")
    return 0
