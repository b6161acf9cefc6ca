"""Report figures (matplotlib, Agg backend, no pyplot state): each returns PNG bytes or
``None`` when the results hold no data for it.

- ``margin_figure``: the margins of a batch (histogram) and each margin against every
  varied parameter (scatter): where the requirement gets tight;
- ``extent_figure``: the tolerance boundary found along rays in polar form (the
  paper's Fig. 10), with the required radius and any closed-form value as circles;
- ``paired_figure``: signals of the two scenarios of a paired case against time
  (forces when there are any: the paper's Fig. 12);
- ``signals_figure``: signals of one logged run against time;
- ``bars_figure``: a details entry mapping names to numbers (sensitivities, changes).
"""

from __future__ import annotations

import io
import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..quantities import factor

PASS_C, FAIL_C, REF_C, ALT_C = "#2e7d32", "#c62828", "#1565c0", "#ef6c00"


def _png(fig: Figure, tight: bool = False) -> bytes:
    # one draw per figure: tight_layout and bbox_inches="tight" each draw the figure
    # again, which made them most of the report's build time; layouts are fixed instead
    FigureCanvasAgg(fig)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90, bbox_inches="tight" if tight else None)
    return buf.getvalue()


def _num(x: Any) -> float | None:
    if isinstance(x, bool) or x is None:
        return None
    if isinstance(x, str):
        try:
            x = float(x)  # "inf", "nan" as results.json writes them
        except ValueError:
            return None
    try:
        f = float(x)
    except (TypeError, ValueError):
        return None
    return f


def margin_figure(req: Mapping[str, Any], max_params: int = 3) -> bytes | None:
    """Histogram of ``details.margins`` and margin against each numeric parameter."""
    det = req.get("details") or {}
    margins = [_num(m) for m in det.get("margins") or []]
    points = det.get("points") or []
    if not margins or any(m is None for m in margins):
        pairs = det.get("pairs")
        if not pairs:
            return None
        thr = _num(req.get("threshold"))
        sign = 1.0 if req.get("comparator") in (">=", ">") else -1.0
        vals = [_num(p.get("value")) for p in pairs]
        if thr is None or any(v is None for v in vals):
            return None
        margins = [sign * (v - thr) for v in vals]
        points = [p.get("point") or {} for p in pairs]
    m = np.asarray(margins, float)
    finite = m[np.isfinite(m)]
    if finite.size == 0:
        return None
    unit = req.get("unit") or ""
    names = []
    if points and len(points) == len(m):
        for k in points[0]:
            xs = [_num(p.get(k)) for p in points]
            if all(x is not None for x in xs) and len(set(xs)) > 1:
                names.append(k)
    names = names[:max_params]
    fig = Figure(figsize=(3.2 * (1 + len(names)), 2.8))
    ax = fig.add_subplot(1, 1 + len(names), 1)
    ax.hist(finite, bins=min(20, max(5, finite.size // 2)), color=REF_C, alpha=0.8)
    ax.axvline(0.0, color=FAIL_C, lw=1.5, label="criterion")
    ax.set_xlabel(f"margin [{unit}]")
    ax.set_ylabel("runs")
    ax.set_title(f"{req['uid']}: {finite.size} margins", fontsize=9)
    ax.legend(fontsize=7)
    for j, k in enumerate(names):
        axj = fig.add_subplot(1, 1 + len(names), 2 + j)
        xs = np.array([_num(p.get(k)) for p in points], float)
        colors = [PASS_C if v >= 0 else FAIL_C for v in m]
        axj.scatter(xs, m, c=colors, s=14)
        axj.axhline(0.0, color=FAIL_C, lw=1)
        axj.set_xlabel(k)
        axj.set_ylabel(f"margin [{unit}]")
    fig.subplots_adjust(left=0.08 if names else 0.2, right=0.98, bottom=0.2, top=0.88, wspace=0.35)
    return _png(fig)


def extent_figure(
    req: Mapping[str, Any], circles: Sequence[tuple[str, float]] = ()
) -> bytes | None:
    """Polar plot of ``details.boundary`` ([angle, radius] rows, radius in the
    requirement's unit) with circles ``(label, radius)`` (threshold, closed form)."""
    det = req.get("details") or {}
    rows = det.get("boundary")
    if not rows:
        return None
    unit = det.get("radius_unit") or req.get("unit") or ""
    a_unit = det.get("angle_unit")
    if a_unit is None:  # no angle: a one-dimensional extent, shown as signed radii
        fig = Figure(figsize=(5, 1.8))
        ax = fig.add_subplot(1, 1, 1)
        rs = [_num(r[1]) for r in rows]
        ax.barh([0] * len(rs), rs, color=REF_C, alpha=0.7)
        for label, r in circles:
            ax.axvline(
                r, color=FAIL_C if label.startswith("required") else ALT_C, ls="--", label=label
            )
            ax.axvline(-r, color=FAIL_C if label.startswith("required") else ALT_C, ls="--")
        ax.set_yticks([])
        ax.set_xlabel(f"extent [{unit}]")
        ax.legend(fontsize=7)
        fig.subplots_adjust(bottom=0.3)
        return _png(fig)
    k = factor(a_unit, "rad")
    th = np.array([_num(r[0]) * k for r in rows], float)
    rr = np.array([_num(r[1]) for r in rows], float)
    order = np.argsort(th)
    th, rr = th[order], rr[order]
    full = th.size > 2 and (th[-1] - th[0]) > 1.5 * math.pi
    fig = Figure(figsize=(4.6, 4.6))
    ax = fig.add_subplot(1, 1, 1, projection="polar")
    tt, rp = (np.append(th, th[0] + 2 * math.pi), np.append(rr, rr[0])) if full else (th, rr)
    ax.plot(tt, rp, "o-", color=REF_C, ms=3, label="simulated boundary")
    ax.fill(tt, rp, color=REF_C, alpha=0.12)
    circ = np.linspace(0, 2 * math.pi, 361)
    styles = {"required": (FAIL_C, "--")}
    for label, r in circles:
        c, ls = styles.get(label.split(" ")[0], (ALT_C, ":"))
        ax.plot(circ, np.full_like(circ, r), color=c, ls=ls, lw=1.5, label=label)
    kmin = int(np.argmin(rr))
    ax.plot(
        [th[kmin]],
        [rr[kmin]],
        "x",
        color=FAIL_C,
        ms=9,
        mew=2,
        label=f"worst ray: {rr[kmin]:.3g} {unit}",
    )
    top = max([float(np.nanmax(rr))] + [r for _, r in circles])
    ax.set_rmax(1.12 * top if top > 0 else 1.0)  # circles on the rim would hide under it
    ax.set_title(f"{req['uid']}: tolerance boundary [{unit}]", fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(0.85, 1.12))
    return _png(fig, tight=True)  # the legend sits outside the polar axes


def _pick(names: Sequence[str], units: Mapping[str, str], runs, limit: int):
    """Signals to show: forces (N) that are not zero throughout, else other reals."""

    def nonzero(n):
        for run in runs:
            if n in run.signal_names:
                v = run.series(n)[1]
                if np.any(np.abs(v[np.isfinite(v)]) > 0):
                    return True
        return False

    forces = [n for n in names if units.get(n) in ("N", "kN") and nonzero(n)]
    if forces:
        return forces[:limit], True
    other = [n for n in names if units.get(n) not in ("1", "", "bool") and nonzero(n)]
    return (other or [n for n in names if nonzero(n)])[:limit], False


def paired_figure(
    req: Mapping[str, Any], run, base, labels=("scenario", "baseline"), limit: int = 4
) -> bytes | None:
    """Common signals of the two runs of a paired case, overlaid, against time."""
    names = [n for n in run.signal_names if n in set(base.signal_names)]
    if not names:
        return None
    chosen, forces = _pick(names, run.units, (run, base), limit)
    if not chosen:
        return None
    fig = Figure(figsize=(6.4, 1.9 * len(chosen) + 0.6))
    for j, n in enumerate(chosen):
        ax = fig.add_subplot(len(chosen), 1, j + 1)
        for r, lab, c in ((run, labels[0], REF_C), (base, labels[1], ALT_C)):
            t, v = r.series(n)
            ax.plot(t, v, color=c, lw=1.2, label=f"{lab}: peak |.| {np.nanmax(np.abs(v)):.3g}")
        ax.set_ylabel(f"{n} [{run.units.get(n, '')}]", fontsize=8)
        ax.legend(fontsize=7)
        if j == len(chosen) - 1:
            ax.set_xlabel("t [s]")
    what = "forces" if forces else "signals"
    fig.suptitle(f"{req['uid']}: {what} against time", fontsize=9)
    fig.subplots_adjust(
        left=0.16,
        right=0.98,
        top=1 - 0.35 / fig.get_figheight(),
        bottom=0.45 / fig.get_figheight(),
        hspace=0.3,
    )
    return _png(fig)


def signals_figure(title: str, run, limit: int = 4) -> bytes | None:
    """Signals of one logged run against time (forces first)."""
    chosen, _ = _pick(run.signal_names, run.units, (run,), limit)
    # a run of a single instant (an analysis or inspection record) has no time history
    chosen = [n for n in chosen if len(run.series(n)[0]) > 1]
    if not chosen:
        return None
    fig = Figure(figsize=(6.4, 1.7 * len(chosen) + 0.6))
    for j, n in enumerate(chosen):
        ax = fig.add_subplot(len(chosen), 1, j + 1)
        t, v = run.series(n)
        ax.plot(t, v, color=REF_C, lw=1.2)
        ax.set_ylabel(f"{n} [{run.units.get(n, '')}]", fontsize=8)
        if j == len(chosen) - 1:
            ax.set_xlabel("t [s]")
    fig.suptitle(title, fontsize=9)
    fig.subplots_adjust(
        left=0.16,
        right=0.98,
        top=1 - 0.35 / fig.get_figheight(),
        bottom=0.45 / fig.get_figheight(),
        hspace=0.3,
    )
    return _png(fig)


def bars_figure(
    title: str, values: Mapping[str, Any], unit: str = "", threshold: float | None = None
) -> bytes | None:
    """Horizontal bars of a name -> number mapping (e.g. ``changes_percent``)."""
    items = [(str(k), _num(v)) for k, v in values.items()]
    items = [(k, v) for k, v in items if v is not None and math.isfinite(v)]
    if not items:
        return None
    fig = Figure(figsize=(6.0, 0.4 * len(items) + 1.2))
    ax = fig.add_subplot(1, 1, 1)
    ax.barh([k for k, _ in items], [v for _, v in items], color=REF_C, alpha=0.8)
    if threshold is not None:
        ax.axvline(threshold, color=FAIL_C, ls="--", label=f"threshold {threshold:g} {unit}")
        ax.legend(fontsize=7)
    ax.set_xlabel(unit)
    ax.tick_params(axis="y", labelsize=7)
    ax.set_title(title, fontsize=9)
    return _png(fig, tight=True)  # the name labels have any length
