"""Design parameters of the guide ring (Table III) and the interface variants (Tables I, II).

Everything inside is SI (m, rad, kg). The closed-form misalignment tolerance of the
paper's section III-B is implemented once, in :func:`closed_form`, over a math
"backend" (``math`` for floats, ``casadi`` for symbolic expressions, see
:mod:`oisi_verif.interface.casadi_model`), so that the numbers and their
derivatives come from the same text:

- eq (1)  alpha   = arctan(4 (H - h) / (pi R_o))                circumferential guide angle
- eq (3)  phi_r   = pi/4 - (H - 2 tan(beta) (R_o - R_i) - h) / (tan(alpha) R_i)
                                                                central angle of the radial guide surface
- eq (2)  r_a     = R_o cos(pi/4) - R_i sin(phi_r/2) (R_o - R_o sin(pi/4)) / (R_o - R_i cos(phi_r/2))
                                                                passive interface tolerance radius
- eq (4)  r_b     = R_o - R_i                                   lightweight interface tolerance radius

Validity (checked in :class:`GuideRingDesign`): 0 < R_i < R_o, 0 < h < H,
0 < beta < 90 deg, 0 < phi_r < pi/4 and r_a > 0. ``phi_r > 0`` is equivalent to
``tan(beta) > (H - h) / (2 R_o)``; ``phi_r < pi/4`` to
``tan(beta) < (H - h) / (2 (R_o - R_i))`` (otherwise the radial guide surface
covers the whole lobe at R_i and the anti-torsional surfaces lose their height h
there, so the ring of :mod:`.geometry` does not exist).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields, replace
from typing import Any

from ..errors import ConfigError

__all__ = [
    "GuideRingDesign",
    "InterfaceVariant",
    "ACTIVE",
    "PASSIVE",
    "LIGHTWEIGHT",
    "VARIANTS",
    "TABLE_III",
    "closed_form",
    "MM_NAMES",
]

#: Names of the design overrides at the edges (CLI, files): millimetres and degrees.
MM_NAMES = {"R_o_mm": "R_o", "R_i_mm": "R_i", "H_mm": "H", "h_mm": "h", "beta_deg": "beta"}


def closed_form(R_o, R_i, H, h, beta, lib: Any = math, *, alpha=None) -> dict[str, Any]:
    """Eqs (1)-(4) of the paper over the math backend ``lib`` (``math`` or ``casadi``).

    Arguments in m and rad; returns ``alpha`` [rad] (eq 1), ``phi_r`` [rad] (eq 3),
    ``r_a`` [m] (eq 2) and ``r_b`` [m] (eq 4). ``alpha`` given explicitly replaces
    eq (1) (used only to show how the paper's rounded figures arise).
    """
    pi = math.pi
    if alpha is None:
        alpha = lib.atan(4.0 * (H - h) / (pi * R_o))  # eq (1)
    phi_r = pi / 4.0 - (H - 2.0 * lib.tan(beta) * (R_o - R_i) - h) / (
        lib.tan(alpha) * R_i
    )  # eq (3)
    r_a = R_o * math.cos(pi / 4.0) - R_i * lib.sin(phi_r / 2.0) * (
        R_o - R_o * math.sin(pi / 4.0)
    ) / (R_o - R_i * lib.cos(phi_r / 2.0))  # eq (2)
    r_b = R_o - R_i  # eq (4)
    return {"alpha": alpha, "phi_r": phi_r, "r_a": r_a, "r_b": r_b}


@dataclass(frozen=True)
class GuideRingDesign:
    """Geometric parameters of the docking module's guide ring (paper Table III), SI.

    R_o  outer radius of the guide ring [m]
    R_i  inner radius of the guide ring [m]
    H    height of the guide lobe [m]
    h    width (height) of the anti-torsional surface [m]
    beta radial guide angle [rad]

    Derived: :attr:`alpha` (eq 1), :attr:`phi_r` (eq 3), :attr:`r_a` (eq 2), :attr:`r_b` (eq 4).
    A non-physical design raises :class:`~oisi_verif.errors.ConfigError` naming the parameter.
    """

    R_o: float = 47.5e-3
    R_i: float = 30.0e-3
    H: float = 30.0e-3
    h: float = 4.0e-3
    beta: float = math.radians(30.0)

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ConfigError(f"expected a finite number, got {v!r}", field=f.name)
            object.__setattr__(self, f.name, float(v))
        if self.R_o <= 0.0:
            raise ConfigError(f"outer radius must be > 0, got {self.R_o * 1e3:.6g} mm", field="R_o")
        if not 0.0 < self.R_i < self.R_o:
            raise ConfigError(
                f"inner radius must satisfy 0 < R_i < R_o = {self.R_o * 1e3:.6g} mm, "
                f"got {self.R_i * 1e3:.6g} mm",
                field="R_i",
            )
        if self.H <= 0.0:
            raise ConfigError(f"lobe height must be > 0, got {self.H * 1e3:.6g} mm", field="H")
        if not 0.0 < self.h < self.H:
            raise ConfigError(
                f"anti-torsional width must satisfy 0 < h < H = {self.H * 1e3:.6g} mm, "
                f"got {self.h * 1e3:.6g} mm",
                field="h",
            )
        if not 0.0 < self.beta < math.pi / 2.0:
            raise ConfigError(
                f"radial guide angle must lie in (0, 90) deg, got "
                f"{math.degrees(self.beta):.6g} deg",
                field="beta",
            )
        cf = closed_form(self.R_o, self.R_i, self.H, self.h, self.beta)
        if cf["phi_r"] <= 0.0:
            tb_min = (self.H - self.h) / (2.0 * self.R_o)
            raise ConfigError(
                f"eq (3) gives phi_r = {math.degrees(cf['phi_r']):.4g} deg <= 0: the radial guide "
                f"surface vanishes; needs beta > {math.degrees(math.atan(tb_min)):.4g} deg "
                f"(tan(beta) > (H - h) / (2 R_o))",
                field="phi_r",
            )
        if cf["phi_r"] >= math.pi / 4.0:
            tb_max = (self.H - self.h) / (2.0 * (self.R_o - self.R_i))
            raise ConfigError(
                f"eq (3) gives phi_r = {math.degrees(cf['phi_r']):.4g} deg >= 45 deg: the radial "
                f"guide surface covers the whole lobe at R_i; needs beta < "
                f"{math.degrees(math.atan(tb_max)):.4g} deg (tan(beta) < (H - h) / (2 (R_o - R_i)))",
                field="phi_r",
            )
        if cf["r_a"] <= 0.0:
            raise ConfigError(f"eq (2) gives r_a = {cf['r_a'] * 1e3:.4g} mm <= 0", field="r_a")

    # ---------------------------------------------------------------- derived
    @property
    def alpha(self) -> float:
        """Circumferential guide angle [rad], eq (1)."""
        return closed_form(self.R_o, self.R_i, self.H, self.h, self.beta)["alpha"]

    @property
    def phi_r(self) -> float:
        """Central angle of the radial guide surface at R_i [rad], eq (3)."""
        return closed_form(self.R_o, self.R_i, self.H, self.h, self.beta)["phi_r"]

    @property
    def r_a(self) -> float:
        """Approximate inscribed radius of the passive-interface tolerance region [m], eq (2)."""
        return closed_form(self.R_o, self.R_i, self.H, self.h, self.beta)["r_a"]

    @property
    def r_b(self) -> float:
        """Approximate inscribed radius of the lightweight-interface tolerance region [m], eq (4)."""
        return self.R_o - self.R_i

    def derived(self) -> dict[str, float]:
        """``alpha``, ``phi_r`` [rad], ``r_a``, ``r_b`` [m] in one call."""
        return closed_form(self.R_o, self.R_i, self.H, self.h, self.beta)

    # ------------------------------------------------------------ edge units
    @classmethod
    def from_mm(cls, *, source: str | None = None, **values_mm: float) -> GuideRingDesign:
        """Build from edge names ``R_o_mm, R_i_mm, H_mm, h_mm, beta_deg`` (missing: Table III)."""
        return TABLE_III.with_overrides_mm(values_mm, source=source)

    def with_overrides_mm(
        self, overrides: Mapping[str, float], *, source: str | None = None
    ) -> GuideRingDesign:
        """A copy with ``{"R_o_mm": 50.0, "beta_deg": 28.0, ...}`` applied.

        Unknown names and non-physical results raise ``ConfigError`` naming the edge field.
        """
        si: dict[str, float] = {}
        for key, value in overrides.items():
            if key not in MM_NAMES:
                raise ConfigError(
                    f"unknown design parameter '{key}' (expected one of {', '.join(MM_NAMES)})",
                    source=source,
                    field=key,
                )
            try:
                v = float(value)
            except (TypeError, ValueError):
                raise ConfigError(
                    f"expected a number, got {value!r}", source=source, field=key
                ) from None
            name = MM_NAMES[key]
            si[name] = math.radians(v) if name == "beta" else v * 1e-3
        try:
            return replace(self, **si)
        except ConfigError as exc:
            inverse = {v: k for k, v in MM_NAMES.items()}
            raise ConfigError(
                exc.detail, source=source, field=inverse.get(exc.field or "", exc.field)
            ) from None

    def to_mm(self) -> dict[str, float]:
        """Parameters in edge units: ``{"R_o_mm", "R_i_mm", "H_mm", "h_mm", "beta_deg"}``."""
        d = asdict(self)
        return {
            "R_o_mm": d["R_o"] * 1e3,
            "R_i_mm": d["R_i"] * 1e3,
            "H_mm": d["H"] * 1e3,
            "h_mm": d["h"] * 1e3,
            "beta_deg": math.degrees(d["beta"]),
        }

    def analytic_mm(self) -> dict[str, float]:
        """Closed-form results in edge units: ``alpha_deg, phi_r_deg, r_a_mm, r_b_mm``."""
        c = self.derived()
        return {
            "alpha_deg": math.degrees(c["alpha"]),
            "phi_r_deg": math.degrees(c["phi_r"]),
            "r_a_mm": c["r_a"] * 1e3,
            "r_b_mm": c["r_b"] * 1e3,
        }


#: The paper's Table III design.
TABLE_III = GuideRingDesign()


@dataclass(frozen=True)
class InterfaceVariant:
    """One version of the standard interface (paper Fig. 2, Tables I and II).

    ``diameter``/``height`` [m] are given by Table II for the active interface only;
    ``None`` where the paper gives no figure. ``mass`` [kg] from Table II (1/0.35/0.08).
    """

    name: str
    mechanical_connection: bool
    power_data_connection: bool
    visual: bool
    application: str
    diameter: float | None
    height: float | None
    mass: float


ACTIVE = InterfaceVariant(
    "active", True, True, True, "docking, crawling (active side)", 95.0e-3, 86.0e-3, 1.0
)
PASSIVE = InterfaceVariant("passive", True, True, False, "docking (passive side)", None, None, 0.35)
LIGHTWEIGHT = InterfaceVariant(
    "lightweight", True, False, False, "crawling (passive side)", None, None, 0.08
)
VARIANTS = {v.name: v for v in (ACTIVE, PASSIVE, LIGHTWEIGHT)}
