"""Eqs (1)-(4) as CasADi expressions: sensitivities by automatic differentiation and a
design optimisation with IPOPT.

The expressions are built by the same function as the float values
(:func:`oisi_verif.interface.design.closed_form` with ``lib=casadi``), so the two
cannot drift apart. Parameter vector ``p = [R_o, R_i, H, h, beta]`` (m, m, m, m, rad);
output vector ``[alpha, phi_r, r_a, r_b]`` (rad, rad, m, m).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ..errors import ConfigError
from .design import TABLE_III, GuideRingDesign, closed_form

log = logging.getLogger(__name__)

__all__ = [
    "PARAMS",
    "OUTPUTS",
    "closed_form_function",
    "sensitivities",
    "DesignBounds",
    "OptimisationResult",
    "optimise_r_a",
]

PARAMS = ("R_o", "R_i", "H", "h", "beta")
OUTPUTS = ("alpha", "phi_r", "r_a", "r_b")


def _symbolic() -> tuple[ca.SX, ca.SX]:
    p = ca.SX.sym("p", len(PARAMS))
    cf = closed_form(p[0], p[1], p[2], p[3], p[4], lib=ca)
    y = ca.vertcat(*[cf[k] for k in OUTPUTS])
    return p, y


def closed_form_function() -> ca.Function:
    """``F(p) -> (y, J)``: eqs (1)-(4) and their Jacobian ``dy/dp`` by forward AD."""
    p, y = _symbolic()
    return ca.Function("oisi_closed_form", [p], [y, ca.jacobian(y, p)], ["p"], ["y", "J"])


def _p(design: GuideRingDesign) -> np.ndarray:
    return np.array([getattr(design, k) for k in PARAMS], dtype=float)


def sensitivities(design: GuideRingDesign = TABLE_III) -> dict[str, dict[str, float]]:
    """``{output: {parameter: d output / d parameter}}`` at ``design``, SI (e.g. m/m, m/rad).

    ``sensitivities()["r_a"]["R_o"]`` is d r_a / d R_o (dimensionless).
    """
    _, J = closed_form_function()(_p(design))
    J = np.array(J)
    return {o: {pn: float(J[i, j]) for j, pn in enumerate(PARAMS)} for i, o in enumerate(OUTPUTS)}


@dataclass(frozen=True)
class DesignBounds:
    """Constraints of the r_a optimisation, SI. Defaults and why:

    - ``R_o_max`` 47.5 mm: the active interface's 95 mm diameter (Table II);
    - ``H`` fixed at 30 mm: the current lobe height (Table III; the stroke of the
      locking module and the interface height of Table II are built around it);
    - ``h_min``/``h_max`` 4 mm: the anti-torsional face kept as today (torque capacity).
      Eq (2) depends on H, h and beta only through phi_r, so with phi_r at its bound
      h and beta trade one for the other; fixing h makes the optimum unique;
    - ``r_b_min`` 17.5 mm: the lightweight tolerance of eq (4) must not shrink;
    - ``R_i_min`` 25 mm: room for the locking module and Hall sensor inside the ring
      (assumption: the paper gives no figure);
    - ``phi_r_min`` 20 deg: a radial guide surface wide enough to seat radially
      (assumption; without it the optimum drives phi_r to 0 and beta to its eq (3) limit);
    - ``beta`` in [15, 60] deg and ``phi_r <= 45 deg - margin``: the ring of
      :mod:`.geometry` exists (see :mod:`.design`).
    """

    R_o_max: float = 47.5e-3
    H: float = 30.0e-3
    h_min: float = 4.0e-3
    h_max: float = 4.0e-3
    r_b_min: float = 17.5e-3
    R_i_min: float = 25.0e-3
    phi_r_min: float = math.radians(20.0)
    phi_r_max: float = math.radians(44.0)
    beta_min: float = math.radians(15.0)
    beta_max: float = math.radians(60.0)


@dataclass(frozen=True)
class Constraint:
    name: str
    lower: float
    value: float
    upper: float
    unit: str
    multiplier: float

    @property
    def active(self) -> bool:
        tol = 1e-5 * max(abs(self.value), 1.0)
        return (math.isfinite(self.lower) and self.value - self.lower < tol) or (
            math.isfinite(self.upper) and self.upper - self.value < tol
        )


@dataclass(frozen=True)
class OptimisationResult:
    """IPOPT result: the optimal design, its r_a [m] and every constraint at the optimum."""

    design: GuideRingDesign
    r_a: float
    r_a_start: float
    status: str
    constraints: tuple[Constraint, ...] = field(default_factory=tuple)

    def report(self) -> str:
        """Human-readable summary (mm/deg at the edge)."""
        d = self.design.to_mm()
        lines = [
            f"IPOPT: {self.status}",
            f"r_a: {self.r_a_start * 1e3:.3f} mm (Table III) -> {self.r_a * 1e3:.3f} mm",
            "design: " + ", ".join(f"{k} = {v:.3f}" for k, v in d.items()),
            f"{'constraint':<26}{'lower':>10}{'value':>10}{'upper':>10}  unit  active  multiplier",
        ]
        for c in self.constraints:
            lines.append(
                f"{c.name:<26}{c.lower:>10.3f}{c.value:>10.3f}{c.upper:>10.3f}  {c.unit:<5} "
                f"{'yes' if c.active else 'no':<7} {c.multiplier:.3g}"
            )
        return "\n".join(lines)


def optimise_r_a(
    bounds: DesignBounds = DesignBounds(), start: GuideRingDesign = TABLE_III
) -> OptimisationResult:
    """Largest eq (2) r_a over (R_o, R_i, h, beta) with H fixed, within ``bounds`` (IPOPT).

    Decision variables in mm and deg internally (scaling for IPOPT); result in SI.
    Multipliers are those of IPOPT for the objective ``-r_a [mm]`` (mm per unit of the
    constraint); a nonzero multiplier marks a constraint that limits r_a.
    """
    x = ca.SX.sym("x", 4)  # R_o_mm, R_i_mm, h_mm, beta_deg
    R_o, R_i, h, beta = x[0] * 1e-3, x[1] * 1e-3, x[2] * 1e-3, x[3] * math.pi / 180.0
    H = bounds.H
    cf = closed_form(R_o, R_i, H, h, beta, lib=ca)
    g = ca.vertcat(R_o - R_i, cf["phi_r"])
    nlp = {"x": x, "f": -cf["r_a"] * 1e3, "g": g}
    solver = ca.nlpsol(
        "oisi_r_a", "ipopt", nlp, {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes"}
    )
    lbx = [
        bounds.R_i_min * 1e3,
        bounds.R_i_min * 1e3,
        bounds.h_min * 1e3,
        math.degrees(bounds.beta_min),
    ]
    ubx = [
        bounds.R_o_max * 1e3,
        bounds.R_o_max * 1e3,
        bounds.h_max * 1e3,
        math.degrees(bounds.beta_max),
    ]
    lbg = [bounds.r_b_min, bounds.phi_r_min]
    ubg = [ca.inf, bounds.phi_r_max]
    x0 = [
        min(start.R_o, bounds.R_o_max) * 1e3,
        start.R_i * 1e3,
        max(start.h, bounds.h_min) * 1e3,
        math.degrees(start.beta),
    ]
    sol = solver(x0=x0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
    stats = solver.stats()
    status = str(stats.get("return_status", "unknown"))
    if not stats.get("success", False):
        raise ConfigError(
            f"IPOPT did not converge ({status}); check the bounds", field="DesignBounds"
        )
    xs = np.array(sol["x"]).ravel()
    lam_x = np.array(sol["lam_x"]).ravel()
    lam_g = np.array(sol["lam_g"]).ravel()
    gs = np.array(sol["g"]).ravel()
    design = GuideRingDesign(
        R_o=xs[0] * 1e-3, R_i=xs[1] * 1e-3, H=H, h=xs[2] * 1e-3, beta=math.radians(xs[3])
    )
    cons = (
        Constraint("R_o (95 mm diameter)", lbx[0], xs[0], ubx[0], "mm", float(lam_x[0])),
        Constraint("R_i (locking module)", lbx[1], xs[1], ubx[1], "mm", float(lam_x[1])),
        Constraint("h (anti-torsional)", lbx[2], xs[2], ubx[2], "mm", float(lam_x[2])),
        Constraint("beta", lbx[3], xs[3], ubx[3], "deg", float(lam_x[3])),
        Constraint(
            "r_b = R_o - R_i (eq 4)",
            bounds.r_b_min * 1e3,
            gs[0] * 1e3,
            math.inf,
            "mm",
            float(lam_g[0]),
        ),
        Constraint(
            "phi_r (eq 3)",
            math.degrees(bounds.phi_r_min),
            math.degrees(gs[1]),
            math.degrees(bounds.phi_r_max),
            "deg",
            float(lam_g[1]),
        ),
        Constraint("H (fixed, lobe height)", H * 1e3, H * 1e3, H * 1e3, "mm", 0.0),
    )
    log.info("r_a optimisation: %s, r_a = %.3f mm", status, design.r_a * 1e3)
    return OptimisationResult(design, design.r_a, start.r_a, status, cons)
