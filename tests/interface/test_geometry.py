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
    assert ring.height(r, 0.0) == pytest.approx(design.H, abs=1e-12)   # the vertex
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


def test_lightweight_vertices_leave_the_slot_beyond_r_b_along_a_lobe_axis():
    ring, plate = GuideRing(), LightweightPlate()
    rb = TABLE_III.r_b
    for dx, expect in ((rb - 0.2e-3, Face.SLOT), (rb + 0.2e-3, Face.ISLAND)):
        R, p = plate.mate_transform(dx, 0.0)
        v = ring.vertices() @ R.T + p
        faces = plate.face_xy(v[:, 0], v[:, 1])
        assert Face.ISLAND in faces if expect == Face.ISLAND else np.all(faces == Face.SLOT)


def test_seated_active_has_its_vertices_on_the_slot_floor_and_the_island_in_its_bore():
    ring, plate = GuideRing(), LightweightPlate()
    R, p = plate.seated_transform()
    d = TABLE_III
    v = ring.vertices() @ R.T + p
    assert np.allclose(v[:, 2], -plate.slot_depth, atol=1e-12)
    # the lowest point of the bore wall (lobe cone at R_i) reaches below the island top
    z_bore_low = p[2] - (d.H - math.tan(d.beta) * (d.R_o - d.R_i))
    assert z_bore_low == pytest.approx(-plate.clearance, abs=1e-12)
    assert plate.island_radius < d.R_i
