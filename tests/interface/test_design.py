"""Specification of the closed-form design model (paper eqs 1-4, Table III)."""

import math

import pytest

from oisi_verif.errors import ConfigError
from oisi_verif.interface.casadi_model import (
    PARAMS,
    DesignBounds,
    closed_form_function,
    optimise_r_a,
    sensitivities,
)
from oisi_verif.interface.design import (
    LIGHTWEIGHT,
    PASSIVE,
    TABLE_III,
    VARIANTS,
    GuideRingDesign,
    closed_form,
)


def test_table_iii_gives_the_papers_alpha_and_r_b():
    a = TABLE_III.analytic_mm()
    assert a["alpha_deg"] == pytest.approx(34.88, abs=0.01)
    assert a["r_b_mm"] == pytest.approx(17.50, abs=0.01)


def test_table_iii_r_a_by_eq_2_is_27_90_mm_and_the_papers_27_89_uses_alpha_rounded_to_35_deg():
    # Exact arithmetic on eqs 1-3 gives 27.904 mm; the published 27.89 mm is what eq 2
    # gives with alpha rounded to 35 deg in eq 3 (the difference is reported, not hidden).
    assert TABLE_III.r_a * 1e3 == pytest.approx(27.904, abs=0.001)
    assert TABLE_III.r_a * 1e3 == pytest.approx(27.89, abs=0.015)
    d = TABLE_III
    rounded = closed_form(d.R_o, d.R_i, d.H, d.h, d.beta, alpha=math.radians(35.0))
    assert rounded["r_a"] * 1e3 == pytest.approx(27.89, abs=0.01)


def test_phi_r_of_table_iii_is_0_508_rad():
    assert TABLE_III.phi_r == pytest.approx(0.5083, abs=2e-4)


@pytest.mark.parametrize(
    "name,value,field",
    [
        ("R_i_mm", 47.5, "R_i_mm"),  # R_i >= R_o
        ("R_i_mm", 60.0, "R_i_mm"),
        ("h_mm", 30.0, "h_mm"),  # h >= H
        ("h_mm", -1.0, "h_mm"),
        ("beta_deg", 0.0, "beta_deg"),  # beta outside (0, 90)
        ("beta_deg", 90.0, "beta_deg"),
        ("beta_deg", 10.0, "phi_r"),  # phi_r <= 0: tan(beta) <= (H - h)/(2 R_o)
        ("beta_deg", 40.0, "phi_r"),  # phi_r >= 45 deg: radial surface covers the lobe
        ("R_o_mm", -3.0, "R_o_mm"),
    ],
)
def test_non_physical_designs_raise_naming_the_parameter(name, value, field):
    with pytest.raises(ConfigError) as exc:
        TABLE_III.with_overrides_mm({name: value})
    assert exc.value.field == field


def test_unknown_override_name_is_rejected():
    with pytest.raises(ConfigError) as exc:
        TABLE_III.with_overrides_mm({"R_outer": 40.0})
    assert exc.value.field == "R_outer"


def test_phi_r_vanishes_exactly_at_the_closed_form_beta_limit():
    d = TABLE_III
    beta0 = math.atan((d.H - d.h) / (2 * d.R_o))
    assert closed_form(d.R_o, d.R_i, d.H, d.h, beta0)["phi_r"] == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize(
    "design",
    [TABLE_III, GuideRingDesign(R_o=0.05, R_i=0.028, H=0.032, h=0.005, beta=math.radians(27.0))],
)
def test_ad_sensitivities_equal_central_finite_differences(design):
    sens = sensitivities(design)
    for pname in PARAMS:
        step = 1e-6 if pname != "beta" else 1e-6
        up = closed_form(**{**_kw(design), pname: getattr(design, pname) + step})
        dn = closed_form(**{**_kw(design), pname: getattr(design, pname) - step})
        for out in ("alpha", "phi_r", "r_a", "r_b"):
            fd = (up[out] - dn[out]) / (2 * step)
            assert sens[out][pname] == pytest.approx(fd, rel=1e-6, abs=1e-8), (out, pname)


def _kw(d):
    return dict(R_o=d.R_o, R_i=d.R_i, H=d.H, h=d.h, beta=d.beta)


def test_r_a_grows_with_outer_radius_by_about_0_41_mm_per_mm():
    assert sensitivities()["r_a"]["R_o"] == pytest.approx(0.412, abs=0.002)


def test_casadi_function_reproduces_float_formulas():
    y, _ = closed_form_function()([getattr(TABLE_III, k) for k in PARAMS])
    cf = TABLE_III.derived()
    for i, k in enumerate(("alpha", "phi_r", "r_a", "r_b")):
        assert float(y[i]) == pytest.approx(cf[k], rel=1e-12)


def test_ipopt_design_beats_table_iii_and_respects_every_constraint():
    res = optimise_r_a(DesignBounds())
    assert res.status == "Solve_Succeeded"
    assert res.r_a > TABLE_III.r_a + 1e-3
    d = res.design
    b = DesignBounds()
    tol = 1e-7  # IPOPT's constraint tolerance (SI units here)
    assert d.R_o <= b.R_o_max + tol and d.R_i >= b.R_i_min - tol
    assert d.R_o - d.R_i >= b.r_b_min - tol
    assert d.phi_r >= b.phi_r_min - tol
    assert d.H == pytest.approx(b.H)
    names = {c.name for c in res.constraints if c.active}
    assert "phi_r (eq 3)" in names and "R_o (95 mm diameter)" in names
    assert "r_a:" in res.report()


def test_variants_follow_tables_i_and_ii():
    assert VARIANTS["active"].diameter == pytest.approx(0.095)
    assert VARIANTS["active"].height == pytest.approx(0.086)
    assert [VARIANTS[n].mass for n in ("active", "passive", "lightweight")] == [1.0, 0.35, 0.08]
    assert PASSIVE.power_data_connection and not PASSIVE.visual
    assert not LIGHTWEIGHT.power_data_connection
