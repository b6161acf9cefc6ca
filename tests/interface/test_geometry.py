"""Specification of the guide-ring reconstruction: eqs 1 and 3 hold on it, it is androgynous."""

import math

import numpy as np
import pytest

from oisi_verif.interface.design import TABLE_III, GuideRingDesign
from oisi_verif.interface.geometry import Face, GuideRing, LightweightPlate

OTHER = GuideRingDesign(R_o=0.052, R_i=0.031, H=0.034, h=0.005, beta=math.radians(28.0))
DESIGNS = [TABLE_III, OTHER]


@pytest.mark.parametrize("design", DESIGNS)
def test_androgyny_f_theta_plus_f_theta_minus_45_deg_is_H(design):
    ring = GuideRing(design)
    rng = np.random.default_rng(7)
    r = rng.uniform(design.R_i, design.R_o, 20000)
    th = rng.uniform(-2 * math.pi, 2 * math.pi, 20000)
    s = ring.height(r, th) + ring.height(r, th - math.pi / 4)
    assert np.max(np.abs(s - design.H)) < 1e-12


@pytest.mark.parametrize("design", DESIGNS)
def test_seated_mate_surface_coincides_with_the_ring(design):
    ring = GuideRing(design)
    rng = np.random.default_rng(3)
    r = rng.uniform(design.R_i * 1.001, design.R_o * 0.999, 5000)
    th = rng.uniform(0, 2 * math.pi, 5000)
    x, y = r * np.cos(th), r * np.sin(th)
    assert np.max(np.abs(ring.mate_height(x, y) - ring.height_xy(x, y))) < 1e-12


@pytest.mark.parametrize("design", DESIGNS)
def test_eq_1_circumferential_slope_from_the_vertex_to_the_anti_torsional_face(design):
    ring = GuideRing(design)
    r = design.R_o
    a = math.pi / 8 - 1e-9
    drop = ring.height(r, 0.0) - ring.height(r, a)
    assert ring.height(r, 0.0) == pytest.approx(design.H, abs=1e-12)  # the vertex
    assert math.atan(drop / (r * a)) == pytest.approx(design.alpha, abs=1e-7)


@pytest.mark.parametrize("design", DESIGNS)
def test_eq_3_central_angle_of_the_radial_surface_at_R_i_is_phi_r(design):
    ring = GuideRing(design)
    th = np.linspace(-math.pi / 4, math.pi / 4, 400001)
    faces = ring.face(np.full_like(th, design.R_i * (1 + 1e-12)), th)
    width = np.count_nonzero(faces == Face.RADIAL) * (th[1] - th[0])
    assert width == pytest.approx(design.phi_r, abs=2e-5)
    assert float(ring.phi(design.R_o)) == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("design", DESIGNS)
def test_anti_torsional_faces_are_h_high_at_every_radius(design):
    ring = GuideRing(design)
    r = np.linspace(design.R_i, design.R_o, 50)
    for th in ring.anti_torsional_angles():
        lobe_side = ring.height(r, th - math.copysign(1e-9, math.remainder(th, math.pi / 2)))
        groove_side = ring.height(r, th + math.copysign(1e-9, math.remainder(th, math.pi / 2)))
        assert np.allclose(lobe_side - groove_side, design.h, atol=1e-9)


def test_crest_samples_lie_on_the_surface():
    ring = GuideRing()
    for name, pts in ring.crest_edges(2e-3).items():
        r = np.hypot(pts[:, 0], pts[:, 1])
        r = np.clip(r, TABLE_III.R_i * (1 + 1e-12), TABLE_III.R_o * (1 - 1e-12))
        z = ring.height(r, np.arctan2(pts[:, 1], pts[:, 0]))
        assert np.allclose(pts[:, 2], z, atol=1e-9), name


# ------------------------------------------------------------ lightweight plate
NARROW = GuideRingDesign(R_o=0.045, R_i=0.027, H=0.026, h=0.004, beta=math.radians(26.0))
PLATE_DESIGNS = [TABLE_III, OTHER, NARROW]


def _planform_points(plate, n, seed):
    rng = np.random.default_rng(seed)
    r = plate.outer_radius * np.sqrt(rng.uniform(0.0, 1.0, n))
    th = rng.uniform(-math.pi, math.pi, n)
    return r, th, r * np.cos(th), r * np.sin(th)


@pytest.mark.parametrize("design", PLATE_DESIGNS)
def test_seated_active_lies_on_the_inner_wall_and_nowhere_penetrates_the_plate(design):
    plate = LightweightPlate(design)
    r, th, x, y = _planform_points(plate, 200000, 11)
    gap = plate.active_height(x, y) - plate.height_xy(x, y)
    assert gap.min() > -1e-12
    # the radial guide surfaces (|a| < phi(r)/2) lie on the inner wall outside the relief
    ring = GuideRing(design)
    radial = ring.face(r, th) == Face.RADIAL
    conformal = radial & (r > design.R_i + plate.relief_width)
    assert np.abs(gap[conformal]).max() < 1e-12 and conformal.sum() > 1000
    relieved = radial & (r < design.R_i + plate.relief_width)
    assert gap[relieved].max() <= plate.island_relief + 1e-12


@pytest.mark.parametrize("design", PLATE_DESIGNS)
def test_seated_vertices_sit_in_the_v_bottom(design):
    plate = LightweightPlate(design)
    R, p = plate.seated_transform()
    v = GuideRing(design).vertices() @ R.T + p
    assert np.allclose(np.hypot(v[:, 0], v[:, 1]), design.R_o, atol=1e-12)
    assert np.allclose(v[:, 2], -math.tan(design.beta) * (design.R_o - design.R_i), atol=1e-12)
    assert np.allclose(plate.height_xy(v[:, 0], v[:, 1]), v[:, 2], atol=1e-12)


def test_slot_is_10_1_mm_deep_and_its_arcs_wide_enough_for_eq_4_on_table_iii():
    plate = LightweightPlate()
    assert plate.slot_depth * 1e3 == pytest.approx(10.104, abs=1e-3)
    assert plate.slot_outer_radius * 1e3 == pytest.approx(65.0)
    # a vertex displaced by r_b perpendicular to the bridge end just reaches it
    assert math.sin(plate.theta_s) * TABLE_III.R_o == pytest.approx(TABLE_III.r_b, rel=1e-12)
    assert math.degrees(plate.theta_s) == pytest.approx(21.618, abs=1e-3)


@pytest.mark.parametrize("design", PLATE_DESIGNS)
def test_seated_lobes_clear_the_bridges_at_yaw_0_and_touch_them_beyond_the_yaw_play(design):
    plate = LightweightPlate(design)
    r, th, x, y = _planform_points(plate, 200000, 5)
    bridge = ~plate.in_slot_sector(th) & (r >= design.R_i)
    assert plate.active_height(x[bridge], y[bridge]).min() > 1.0e-3
    # the lobes dip below the bridges' top only within lobe_dip_half_angle of their axis
    dip = float(plate.lobe_dip_half_angle(design.R_o))
    assert dip == pytest.approx(math.pi * plate.slot_depth / (4 * (design.H - design.h)))
    assert plate.yaw_play == pytest.approx(plate.theta_s - dip) and plate.yaw_play > 0.0
    # turned by the yaw play (+- 0.2 deg) a lobe's outer rim reaches the bridge end
    th_edge = np.full(50, plate.theta_s + 1e-9)
    rr = np.linspace(design.R_i, design.R_o * (1 - 1e-9), 50)
    xe, ye = rr * np.cos(th_edge), rr * np.sin(th_edge)
    inside = plate.active_height(xe, ye, yaw=plate.yaw_play - math.radians(0.2)).min()
    beyond = plate.active_height(xe, ye, yaw=plate.yaw_play + math.radians(0.2)).min()
    assert inside > 0.0 > beyond


def test_table_iii_bridges_are_46_8_deg_wide_and_allow_4_1_deg_of_yaw():
    """By hand from Table III (R_o 47.5, R_i 30, H 30, h 4 mm, beta 30 deg): theta_s =
    asin(17.5 / 47.5) = 21.618 deg, bridges 90 - 2 theta_s = 46.763 deg; D = tan(30 deg)
    17.5 = 10.104 mm, a lobe dips below the top within pi D / (4 (H - h)) = 0.30521 rad =
    17.487 deg of its axis at R_o (eq 1), so the yaw play is 21.618 - 17.487 = 4.131 deg."""
    plate = LightweightPlate()
    assert math.degrees(2 * plate.bridge_half_width) == pytest.approx(46.763, abs=1e-3)
    assert math.degrees(plate.yaw_play) == pytest.approx(4.131, abs=1e-3)


def test_lightweight_vertices_leave_the_slot_beyond_r_b_along_a_lobe_axis():
    ring, plate = GuideRing(), LightweightPlate()
    rb = TABLE_III.r_b
    for dx, inside in ((rb - 0.2e-3, True), (rb + 0.2e-3, False)):
        R, p = plate.mate_transform(dx, 0.0)
        v = ring.vertices() @ R.T + p
        faces = plate.face_xy(v[:, 0], v[:, 1])
        assert np.all(np.isin(faces, (Face.SLOT, Face.SLOT_OUTER))) == inside
        assert (Face.ISLAND in faces) != inside


def test_plate_crest_samples_lie_on_its_edges():
    plate = LightweightPlate()
    e = plate.crest_edges(2e-3, 5e-3)
    assert np.allclose(e["island_rim"][:, 2], -plate.island_relief)
    z = plate.profile(np.hypot(e["relief_edge"][:, 0], e["relief_edge"][:, 1]))
    assert np.allclose(e["relief_edge"][:, 2], z, atol=1e-12)
    for name in ("outer_rim", "bridge_edges", "bridge_steps"):
        assert np.allclose(e[name][:, 2], 0.0), name
    b = e["bridge_edges"]
    a = np.abs(np.mod(np.arctan2(b[:, 1], b[:, 0]) + math.pi / 4, math.pi / 2) - math.pi / 4)
    assert np.allclose(a, plate.theta_s, atol=1e-12)
    r = np.hypot(b[:, 0], b[:, 1])
    assert np.max(np.abs(np.diff(r))[np.abs(np.diff(r)) < 0.02]) <= plate.bridge_spacing + 1e-12


def test_plate_crest_lengths_add_up_to_the_edges_lengths():
    plate = LightweightPlate()
    d = plate.design
    w = plate.crest_lengths(3e-3, 6e-3)
    assert len(w) == len(plate.contact_points(3e-3, 6e-3))
    arcs = 8 * plate.theta_s * (d.R_i + (d.R_i + plate.relief_width) + plate.slot_outer_radius)
    steps = 8 * plate.bridge_half_width * d.R_i
    ends = 8 * (plate.slot_outer_radius - d.R_i)
    assert w.sum() == pytest.approx(arcs + steps + ends, rel=1e-12)


def test_relief_clears_the_lobes_interference_at_the_island_rim():
    """Displaced towards a diagonal, a level active would reach 0.18 mm into a conformal
    wall at the island rim before its vertices land; the relief is deeper than that. (The
    0.180 mm is a regression pin of lobe_interference, whose value docs/interface-geometry.md
    quotes; the property is that the relief exceeds it.)"""
    from oisi_verif.interface.geometry import lobe_interference

    plate = LightweightPlate()
    reach = lobe_interference(TABLE_III, np.array([TABLE_III.R_i]), angles=np.radians([45.0]))[0]
    assert reach * 1e3 == pytest.approx(0.180, abs=0.005)
    assert plate.island_relief > reach


def test_mass_is_the_sheet_area_times_thickness_and_density():
    """Independent check of surface_area(): the area of the height field integrated on a
    polar grid, plus the eight vertical bridge-end walls."""
    plate = LightweightPlate()
    d = plate.design
    r = np.linspace(0.0, plate.outer_radius, 3001)
    th = np.linspace(0.0, math.pi / 2, 3601)
    R_, T_ = np.meshgrid(r, th, indexing="ij")
    z = plate.height(R_, T_)
    dz_dr = np.gradient(z, r, axis=0)
    top = 4.0 * np.trapezoid(np.trapezoid(np.sqrt(1.0 + dz_dr**2) * R_, th, axis=1), r)
    end = 8.0 * np.trapezoid(-plate.profile(r[r > d.R_i]), r[r > d.R_i])
    assert plate.surface_area() == pytest.approx(top + end, rel=2e-3)
    assert plate.mass() == pytest.approx(2700.0 * 2.0e-3 * (top + end), rel=2e-3)
    assert plate.mass() == pytest.approx(0.0903, abs=0.0005)  # Table II: 0.08 kg


def test_hub_deflection_closed_form_equals_the_integrated_guided_beam():
    plate = LightweightPlate()
    Ri, R2 = TABLE_III.R_i, plate.slot_outer_radius
    r = np.linspace(Ri, R2, 20001)
    EI = 70e9 * 2 * r * math.sin(plate.bridge_half_width) * plate.thickness**3 / 12
    x0 = np.trapezoid(r / EI, r) / np.trapezoid(1 / EI, r)
    delta = 72.0 / 4 * np.trapezoid((r - x0) ** 2 / EI, r)
    assert plate.hub_deflection(72.0) == pytest.approx(delta, rel=1e-6)
    assert plate.hub_deflection(72.0) < 0.05e-3  # 10 % of the 0.5 mm seat tolerance


def test_plate_magnet_gives_the_seated_hall_sensor_the_passive_gap():
    ring, plate = GuideRing(), LightweightPlate()
    z_sensor = ring.z_centre - 1.0e-3  # active ring frame
    gap_passive = TABLE_III.H - 2 * z_sensor
    gap_plate = (plate.seated_transform()[1][2] - z_sensor) - plate.magnet_z
    assert gap_plate == pytest.approx(gap_passive, abs=1e-12)
    assert gap_passive * 1e3 == pytest.approx(13.793, abs=1e-3)
    assert plate.magnet_z * 1e3 == pytest.approx(-2.0, abs=1e-6)
