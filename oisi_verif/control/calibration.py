"""Calibration of one unpublished parameter on one observable, by bisection.

The docking comparison's baseline (``oisi.control.impedance``) has a lateral stiffness
``K_lat`` that the paper does not give. The paper reports two observables of its Fig. 12
experiment: the peak contact forces along X are "comparable" for the two controllers,
and the compliant controller's peak F_z is about 20 % lower. The first one is used to
fix ``K_lat``; the second is then a *prediction* of the model at that value, never a
target (tuning against it would make the comparison say what the paper says by
construction).

:func:`calibrate` finds the parameter value ``x`` in ``[lo, hi]`` at which an observable
ratio ``r(x)`` (here peak |F_x| of the impedance run over the compliant run's) meets its
target (1: "comparable"), and the band of values around it whose ratio stays within the
acceptance tolerance (``|r / target - 1| <= tolerance``; 25 % for "comparable"):

1. a scan of the range on a halving grid, ``lo + (hi - lo) / 2^k`` for k = 0..``levels``
   and ``lo`` itself (a stiffness acts by its scale: the grid is even in log(x - lo));
2. bisection of ``r(x) - target`` in every grid interval where it changes sign (a
   *crossing*, with the direction in which ``r`` passes the target);
3. the calibrated value: the crossing on the preferred branch (``prefer``: where ``r``
   increases with ``x``, for a stiffness the branch on which the spring sets the force),
   the highest such one (the stiffest baseline that meets the observable); without one,
   the crossing nearest ``hi``; without any crossing (a ratio that dips towards the target
   between scan points, or only touches it), the scan point whose ratio is nearest the
   target, provided it is within the tolerance;
4. the band: from the calibrated value outwards over the evaluated points while the ratio
   stays within the tolerance, each edge bisected between the last point inside and the
   first outside. The band carries the calibration's uncertainty into the prediction:
   the second observable is reported at the calibrated value and at both band edges.

Every ``evaluate(x)`` is a simulation, so results are memoised per ``x``. Plain bisection
over ``[lo, hi]`` would need ``r`` to cross the target once; the scan finds every crossing
the grid resolves, and :attr:`Calibration.crossings` lists them, so a ratio that is not
monotonic (the docking's is not: docs/arm-and-control.md, section 6) is seen, not hidden.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from ..errors import OisiError

__all__ = ["CalibrationError", "Evaluation", "Calibration", "calibrate"]


class CalibrationError(OisiError):
    """The observable does not come within its tolerance anywhere in the searched range."""


@dataclass(frozen=True)
class Evaluation:
    """One evaluation: parameter value, observable ratio, and whatever else it computed
    (the other observables, for the prediction)."""

    x: float
    ratio: float
    data: Mapping[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Calibration:
    """Result of :func:`calibrate`.

    ``value``: the calibrated parameter value, an evaluated one (what a scenario file is
    given is what was simulated): the end of its bisection whose ratio is nearest the
    target, or without a crossing the scan point nearest it; ``ratio`` its ratio; ``crossings``: every (x, direction) where the ratio
    crosses the target (+1 rising with x, -1 falling); ``band``: the lowest and highest
    evaluated values of the tolerance band around ``value`` (``band_censored`` [low,
    high]: True where the band reaches the end of the range); ``evaluations``: every
    evaluation, in order."""

    parameter: str
    value: float
    ratio: float
    target: float
    tolerance: float
    lo: float
    hi: float
    x_tol: float
    crossings: tuple[tuple[float, int], ...]
    band: tuple[float, float]
    band_censored: tuple[bool, bool]
    evaluations: tuple[Evaluation, ...]

    @property
    def accepted(self) -> bool:
        """The calibrated value meets the acceptance tolerance."""
        return abs(self.ratio / self.target - 1.0) <= self.tolerance

    @property
    def monotonic(self) -> bool:
        """The evaluated ratios are monotonic in the parameter."""
        pts = sorted((e.x, e.ratio) for e in self.evaluations)
        d = [b[1] - a[1] for a, b in zip(pts, pts[1:])]
        return all(v >= 0 for v in d) or all(v <= 0 for v in d)

    def at(self, x: float) -> Evaluation:
        """The evaluation at parameter value ``x``."""
        for e in self.evaluations:
            if e.x == x:
                return e
        raise KeyError(x)


def _bisect(
    f: Callable[[float], float], a: float, fa: float, b: float, fb: float, x_tol: float
) -> tuple[float, float, float, float]:
    """Shrink the bracket [a, b] (f(a), f(b) of opposite signs or zero) to width x_tol;
    returns the final (a, f(a), b, f(b))."""
    while b - a > x_tol and fa != 0.0 and fb != 0.0:
        m = 0.5 * (a + b)
        fm = f(m)
        if (fm < 0.0) == (fa < 0.0):
            a, fa = m, fm
        else:
            b, fb = m, fm
    return a, fa, b, fb


def calibrate(
    evaluate: Callable[[float], tuple[float, Mapping[str, Any]]],
    lo: float,
    hi: float,
    *,
    parameter: str = "x",
    target: float = 1.0,
    tolerance: float = 0.25,
    x_tol: float | None = None,
    levels: int = 7,
    prefer: int = +1,
) -> Calibration:
    """Calibrate a parameter on a ratio observable (module docstring).

    ``evaluate(x) -> (ratio, data)``; ``[lo, hi]`` the admissible range; ``x_tol`` the
    bracket width at which a bisection stops (default (hi - lo) / 1024); ``levels`` the
    halvings of the scan; ``prefer`` the direction of the crossing to calibrate on (+1:
    the ratio rising with x). Raises :class:`CalibrationError` when the ratio neither
    crosses the target nor comes within the tolerance of it on the scan."""
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise ValueError(f"expected a range lo < hi, got [{lo}, {hi}]")
    if not (target > 0.0 and 0.0 <= tolerance < 1.0):
        raise ValueError(f"expected target > 0 and 0 <= tolerance < 1, got {target}, {tolerance}")
    x_tol = (hi - lo) / 1024.0 if x_tol is None else float(x_tol)
    seen: dict[float, Evaluation] = {}
    order: list[Evaluation] = []

    def ratio(x: float) -> float:
        if x not in seen:
            r, data = evaluate(x)
            e = Evaluation(float(x), float(r), dict(data))
            seen[x] = e
            order.append(e)
        return seen[x].ratio

    grid = [lo] + [lo + (hi - lo) / 2.0**k for k in range(levels, -1, -1)]
    rs = [ratio(x) for x in grid]
    crossings: list[tuple[float, int]] = []  # (x, direction)
    for (a, ra), (b, rb) in zip(zip(grid, rs), zip(grid[1:], rs[1:])):
        fa, fb = ra - target, rb - target
        if not (math.isfinite(fa) and math.isfinite(fb)) or fa * fb > 0.0 or fa == fb:
            continue
        a, fa, b, fb = _bisect(lambda x: ratio(x) - target, a, fa, b, fb, x_tol)
        x = a if abs(fa) <= abs(fb) else b
        if not any(c[0] == x for c in crossings):
            crossings.append((x, 1 if rb > ra else -1))
    preferred = [c for c in crossings if c[1] == prefer]
    if crossings:
        value = max(c[0] for c in (preferred or crossings))
    else:  # the scan never crosses the target: the scan point nearest it
        value = min(grid, key=lambda x: (abs(ratio(x) - target), -x))
        if abs(ratio(value) / target - 1.0) > tolerance:
            raise CalibrationError(
                f"{parameter}: the ratio ranges over {min(rs):.4g} .. {max(rs):.4g} on the scan "
                f"of [{lo:g}, {hi:g}]: it neither crosses the target {target:g} nor comes "
                f"within {100 * tolerance:g} % of it"
            )

    def inside(x: float) -> bool:
        return abs(ratio(x) / target - 1.0) <= tolerance

    def edge(step: int) -> tuple[float, bool]:
        """Walk from ``value`` over the evaluated points (step -1: down, +1: up) while
        inside the band; bisect the edge after the last inside point."""
        pts = sorted(seen)
        i = pts.index(value)
        while 0 <= i + step < len(pts) and inside(pts[i + step]):
            i += step
        if not 0 <= i + step < len(pts):
            return pts[i], True
        a, b = sorted((pts[i], pts[i + step]))
        level = target * (1.0 + tolerance if ratio(pts[i + step]) > target else 1.0 - tolerance)
        a, fa, b, fb = _bisect(
            lambda x: ratio(x) - level, a, ratio(a) - level, b, ratio(b) - level, x_tol
        )
        ins = [x for x in (a, b) if inside(x)]
        return (min(ins, key=lambda x: abs(x - pts[i + step])) if ins else pts[i]), False

    if inside(value):
        (b_lo, c_lo), (b_hi, c_hi) = edge(-1), edge(+1)
    else:
        (b_lo, c_lo), (b_hi, c_hi) = (value, False), (value, False)
    return Calibration(
        parameter,
        float(value),
        ratio(value),
        float(target),
        float(tolerance),
        float(lo),
        float(hi),
        x_tol,
        tuple((float(x), d) for x, d in sorted(crossings)),
        (float(b_lo), float(b_hi)),
        (bool(c_lo), bool(c_hi)),
        tuple(order),
    )
