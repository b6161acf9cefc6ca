"""Studies of the docking rig for the docs: what the tolerances rest on.

    python -m oisi_verif.interface.rig_study [--out docs/figures] [--jobs N] [--quick]

- ``chassis``: the passive and lightweight boundaries along a lobe axis and a diagonal
  for several floor frictions and chassis masses (the chassis is the rig's compliance:
  how hard it is to push decides whether the guide can centre it);
- ``yaw``: the yaw capture along a lobe axis at several lateral offsets (the rotational
  tolerance is the capture at zero offset), and its dependence on the chassis' torsional
  friction;
- prints Markdown tables (the docs' tables are these) and draws
  ``interface-rig-chassis.png`` and ``interface-rig-yaw.png``.

Every figure is a boundary found by bisection of docking trials on the rig
(:func:`~oisi_verif.interface.tolerance.success_boundary`, 0.25 mm / 0.5 deg).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

from .commands import PAPER
from .design import TABLE_III
from .tolerance import TrialParams, success_boundary, yaw_tolerance_vs_offset

__all__ = ["chassis_study", "yaw_study", "main"]

#: floor friction (static; kinetic = 2/3 of it) and chassis mass of the study
FRICTIONS = (0.01, 0.03, 0.1, 0.2, 0.3)
MASSES = (5.0, 20.0, 50.0)


def _chassis(mu_s: float, mass: float) -> dict:
    return {"chassis.mu_s": mu_s, "chassis.mu_k": mu_s * 2.0 / 3.0, "chassis.mass": mass}


def chassis_study(frictions=FRICTIONS, masses=MASSES, n_jobs: int = 1) -> list[dict]:
    """Boundary [m] along a lobe axis (0 deg) and a diagonal (45 deg), both counterparts,
    per (friction, mass)."""
    rows = []
    for variant in ("passive", "lightweight"):
        for mass in masses:
            for mu in frictions:
                p = TrialParams(variant=variant, contact=_chassis(mu, mass))
                b = success_boundary(
                    TABLE_III, p, rays=8, only=(0, 1), n_jobs=n_jobs, start_fraction=0.7
                )
                rows.append(
                    {
                        "variant": variant,
                        "mass": mass,
                        "mu_s": mu,
                        "lobe_axis": float(b.radius[0]),
                        "diagonal": float(b.radius[1]),
                        "trials": b.trials,
                    }
                )
    return rows


def yaw_study(
    offsets=(0.0, 5e-3, 10e-3, 15e-3, 20e-3, 25e-3), frictions=(0.01, 0.03, 0.1), n_jobs: int = 1
) -> list[dict]:
    """Yaw capture [rad] along a lobe axis at ``offsets`` [m], per floor friction."""
    rows = []
    for mu in frictions:
        p = TrialParams(contact=_chassis(mu, 20.0))
        offs, yaws, n = yaw_tolerance_vs_offset(TABLE_III, p, offsets=offsets, n_jobs=n_jobs)
        rows.append({"mu_s": mu, "offsets": list(offs), "yaw": list(yaws), "trials": n})
    return rows


def _tables(ch: list[dict], yw: list[dict]) -> str:
    out = [
        "| counterpart | chassis mass [kg] | mu_s (mu_k = 2/3 mu_s) | lobe axis [mm] | "
        "diagonal [mm] |",
        "|---|---|---|---|---|",
    ]
    for r in ch:
        out.append(
            f"| {r['variant']} | {r['mass']:.0f} | {r['mu_s']:g} | "
            f"{r['lobe_axis'] * 1e3:.2f} | {r['diagonal'] * 1e3:.2f} |"
        )
    out += [
        "",
        "| mu_s | " + " | ".join(f"{o * 1e3:.0f} mm" for o in yw[0]["offsets"]) + " |",
        "|---|" + "---|" * len(yw[0]["offsets"]),
    ]
    for r in yw:
        out.append(
            f"| {r['mu_s']:g} | " + " | ".join(f"{math.degrees(y):.1f}" for y in r["yaw"]) + " |"
        )
    return "\n".join(out)


def _plots(ch: list[dict], yw: list[dict], out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=False)
    for ax, variant, closed in (
        (axes[0], "passive", TABLE_III.r_a),
        (axes[1], "lightweight", TABLE_III.r_b),
    ):
        for mass, ls in zip(sorted({r["mass"] for r in ch}), ("-", "--", ":")):
            rs = [r for r in ch if r["variant"] == variant and r["mass"] == mass]
            mu = [r["mu_s"] for r in rs]
            ax.semilogx(
                mu,
                [1e3 * min(r["lobe_axis"], r["diagonal"]) for r in rs],
                "C0" + ls,
                marker="o",
                label=f"{mass:.0f} kg",
            )
        ax.axhline(
            closed * 1e3,
            color="k",
            lw=0.8,
            ls="--",
            label="eq 2" if variant == "passive" else "eq 4",
        )
        ax.axhline(PAPER[f"{variant}_mm"], color="C3", lw=0.8, label="paper, measured")
        ax.set_xlabel("chassis floor friction mu_s (mu_k = 2/3 mu_s)")
        ax.set_ylabel("inscribed radius (lobe axis, diagonal) [mm]")
        ax.set_title(f"{variant} interface on the rig")
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "interface-rig-chassis.png", dpi=110)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for r in yw:
        ax.plot(
            np.array(r["offsets"]) * 1e3,
            np.degrees(r["yaw"]),
            marker="o",
            label=f"mu_s = {r['mu_s']:g}",
        )
    ax.axhline(
        PAPER["rotation_deg"], color="C3", lw=0.8, label=f"paper: {PAPER['rotation_deg']:g} deg"
    )
    ax.set_xlabel("lateral offset along a lobe axis [mm]")
    ax.set_ylabel("yaw capture [deg]")
    ax.set_title("rotational tolerance on the rig (passive, 20 kg chassis)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "interface-rig-yaw.png", dpi=110)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m oisi_verif.interface.rig_study")
    ap.add_argument("--out", default="docs/figures")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--quick", action="store_true", help="three frictions, one mass")
    a = ap.parse_args(argv)
    t0 = time.perf_counter()
    fr = (0.01, 0.1, 0.3) if a.quick else FRICTIONS
    ms = (20.0,) if a.quick else MASSES
    ch = chassis_study(fr, ms, n_jobs=a.jobs)
    yw = yaw_study(n_jobs=a.jobs)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    if not a.quick:
        _plots(ch, yw, out)
    sys.stdout.write(_tables(ch, yw) + "\n")
    n = sum(r["trials"] for r in ch) + sum(r["trials"] for r in yw)
    sys.stdout.write(f"\n{n} trials, {time.perf_counter() - t0:.0f} s\n")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
