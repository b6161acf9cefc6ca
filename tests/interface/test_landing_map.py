"""Specification of the landing map: the paper's vertex rule, both directions."""

import math

import numpy as np
import pytest

from oisi_verif.interface.design import TABLE_III, GuideRingDesign
from oisi_verif.interface.geometry import Face, GuideRing, LightweightPlate
from oisi_verif.interface.landing_map import Outcome, inscribed_radius, predict, predict_lightweight

DESIGNS = [
    TABLE_III,
    GuideRingDesign(R_o=0.052, R_i=0.031, H=0.034, h=0.005, beta=math.radians(28.0)),
    GuideRingDesign(R_o=0.045, R_i=0.027, H=0.026, h=0.004, beta=math.radians(26.0)),
]


@pytest.mark.parametrize("design", DESIGNS)
def test_chord_boundary_reproduces_eq_2_exactly(design):
    # eq 2 is the landing rule with the curved radial boundary replaced by its chord
    res = inscribed_radius(GuideRing(design), boundary="chord", rays=360)
    assert res.radius == pytest.approx(design.r_a, abs=2e-6)


@pytest.mark.parametrize("design", DESIGNS)
def test_exact_boundary_gives_a_slightly_smaller_radius_than_eq_2(design):
    res = inscribed_radius(GuideRing(design), rays=360)
    assert 0.0 < design.r_a - res.radius < 0.5e-3


def test_table_iii_landing_map_inscribed_radius_is_27_77_mm_on_the_lobe_axes():
    res = inscribed_radius(GuideRing(), rays=720)
    assert res.radius * 1e3 == pytest.approx(27.772, abs=0.005)
    assert math.degrees(res.angle_of_min) % 90.0 == pytest.approx(0.0, abs=0.01)


def test_failure_on_a_lobe_axis_comes_from_active_vertices_on_passive_radial_surfaces():
    ring = GuideRing()
    assert predict(ring, 27.0e-3, 0.0).outcome is Outcome.SUCCESS
    p = predict(ring, 28.5e-3, 0.0)
    assert p.outcome is Outcome.FAIL_ACTIVE_ON_PASSIVE
    on_radial = [v.index for v in p.landings if v.ring == "active" and v.face == Face.RADIAL]
    assert len(on_radial) == 2 and (on_radial[1] - on_radial[0]) % 4 in (1, 3)


def test_failure_near_a_diagonal_needs_the_rule_applied_from_the_passive_side():
    ring = GuideRing()
    c = 29.5e-3
    ang = math.radians(40.0)
    p = predict(ring, c * math.cos(ang), c * math.sin(ang))
    assert p.outcome is Outcome.FAIL_PASSIVE_ON_ACTIVE
    # a one-sided (active-on-passive) rule would have called this a success
    act = [v for v in p.landings if v.ring == "active"]
    assert sum(v.face == Face.RADIAL for v in act) < 2


def test_zero_offset_with_any_yaw_below_45_deg_is_predicted_to_succeed():
    ring = GuideRing()
    for yaw in np.radians([0.0, 12.0, 30.0, 44.0]):
        assert predict(ring, 0.0, 0.0, yaw).success


def test_seated_vertices_first_touch_in_the_grooves():
    p = predict(GuideRing(), 0.0, 0.0)
    assert all(
        v.face == Face.GROOVE_CIRCUMFERENTIAL or v.face == Face.GROOVE_RADIAL for v in p.landings
    )
    assert p.first.touch_height == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("design", DESIGNS)
def test_lightweight_rule_inscribed_radius_is_eq_4(design):
    ring = GuideRing(design)
    res = inscribed_radius(ring, variant="lightweight", rays=360, plate=LightweightPlate(design))
    assert res.radius == pytest.approx(design.r_b, abs=2e-6)
    # eq 4 binds on the lobe axes (island, land); the diagonals leave more room
    assert math.degrees(res.angle_of_min) % 90.0 == pytest.approx(0.0, abs=0.01)
    assert res.boundary[45] > design.r_b + 1.0e-3


def test_lightweight_diagonal_limit_is_where_the_inner_vertices_reach_the_bridges():
    plate = LightweightPlate()
    res = inscribed_radius(GuideRing(), variant="lightweight", rays=8, plate=plate)
    # inner vertex (-R_o + c, c) at the bridge end theta_s: c = R_o t / (1 + t), t = tan
    t = math.tan(plate.theta_s)
    c = TABLE_III.R_o * t / (1.0 + t)
    assert res.boundary[1] == pytest.approx(math.sqrt(2.0) * c, abs=2e-6)
    assert res.boundary[1] * 1e3 == pytest.approx(19.07, abs=0.01)


def test_lightweight_failure_modes_island_land_and_bridge():
    ring, plate = GuideRing(), LightweightPlate()
    assert predict_lightweight(ring, plate, 17.0e-3, 0.0).success
    assert predict_lightweight(ring, plate, 18.0e-3, 0.0).outcome is Outcome.FAIL_ON_ISLAND
    c = 20.0e-3 / math.sqrt(2.0)
    assert predict_lightweight(ring, plate, c, c).outcome is Outcome.FAIL_ON_BRIDGE
    # turned at zero offset: the vertices stay in the slot arcs up to theta_s
    ts = math.degrees(plate.theta_s)
    assert predict_lightweight(ring, plate, 0.0, 0.0, math.radians(ts - 0.5)).success
    late = predict_lightweight(ring, plate, 0.0, 0.0, math.radians(ts + 0.5))
    assert late.outcome is Outcome.FAIL_ON_BRIDGE


def test_lightweight_seated_vertices_touch_at_the_v_bottom():
    p = predict_lightweight(GuideRing(), LightweightPlate(), 0.0, 0.0)
    assert all(v.face == Face.SLOT for v in p.landings)
    assert all(v.touch_height == pytest.approx(0.0, abs=1e-12) for v in p.landings)
    # displaced along x, the vertex moving out lands on the outer wall tan(beta) dx higher
    p = predict_lightweight(GuideRing(), LightweightPlate(), 5.0e-3, 0.0)
    assert p.landings[0].face == Face.SLOT_OUTER
    assert p.landings[0].touch_height == pytest.approx(math.tan(TABLE_III.beta) * 5e-3)
