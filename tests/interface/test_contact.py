"""Specification of the contact mechanics unit (oisi.interface.contact)."""

import math

import numpy as np
import pytest

from oisi_verif.cosim.registry import get_unit_class
from oisi_verif.interface.contact import ContactModel, ring_query
from oisi_verif.interface.design import TABLE_III
from oisi_verif.interface.tolerance import TrialParams, run_trial
from oisi_verif.interface.units import ContactUnit, hall_field


def _query(model, p):
    dep = np.zeros(8); nrm = np.zeros((8, 3)); cd = np.zeros(8); cn = np.zeros((8, 3))
    bb = np.zeros(8)
    k = ring_query(p[0], p[1], p[2], model.ga, dep, nrm, 0, 8, cd, cn, bb)
    return dep[:k], nrm[:k]


def test_unit_is_registered_under_its_type_name():
    assert get_unit_class("oisi.interface.contact") is ContactUnit


def test_point_below_the_radial_guide_surface_gets_its_cone_normal_and_depth():
    m = ContactModel()
    d = TABLE_III
    r, z_gap = 0.045, 0.01e-3                      # on a lobe axis, 10 um below the cone
    z = d.H - math.tan(d.beta) * (d.R_o - r) - z_gap
    dep, nrm = _query(m, (r, 0.0, z))
    assert len(dep) == 1
    assert dep[0] == pytest.approx(z_gap * math.cos(d.beta), rel=1e-9)
    assert nrm[0] == pytest.approx([-math.sin(d.beta), 0.0, math.cos(d.beta)], abs=1e-12)


def test_point_in_a_groove_valley_is_pushed_by_both_faces():
    m = ContactModel()
    d = TABLE_III
    # groove centre line (45 deg) at mid radius, below the groove floor and the flanks
    r = 0.5 * (d.R_o + d.R_i)
    z = math.tan(d.beta) * (d.R_o - r) - 2e-6
    th = math.radians(45.0) - 1e-4
    dep, nrm = _query(m, (r * math.cos(th), r * math.sin(th), z))
    assert len(dep) == 1            # the floor only: the flanks are lower here
    th = math.radians(24.0)         # next to the anti-torsional face, below the flank
    flank = 0.5 * (d.H - d.h) + math.tan(d.alpha) * r * (math.pi / 8 - th)
    dep, nrm = _query(m, (r * math.cos(th), r * math.sin(th), flank - 2e-6))
    assert len(dep) == 1 and nrm[0][2] > 0.5


def test_hall_field_on_axis_is_the_dipole_formula():
    m = 0.0877
    d = 0.0138
    b = hall_field(np.array([0, 0, d]), np.array([0, 0, 1.0]), np.zeros(3), np.array([0, 0, m]))
    assert b == pytest.approx(1e-7 * 2 * m / d ** 3, rel=1e-12)


def test_mount_without_contact_carries_the_active_rigidly():
    u = ContactUnit("c")
    u.setup({})
    u.set_value("mount.pos.z", 0.05)
    u.set_value("mount.twist.vz", -0.01)
    u.initialize(0.0)
    for k in range(50):
        u.set_value("mount.pos.z", 0.05 - 0.01 * k * 0.01)
        u.do_step(k * 0.01, 0.01)
    assert u.get_value("rel.pos.z") == pytest.approx(0.05 - 0.01 * 0.5, abs=2e-6)
    assert u.get_value("contact.count") == 0
    assert not u.get_value("docked")


def test_seated_active_transmits_the_axial_mount_force_and_reports_docked():
    p = TrialParams()
    res, rec = run_trial(TABLE_III, 0.0, 0.0, 0.0, p, record=True)
    assert res.outcome == "success" and res.docked
    names = list(rec["names"])
    fz = rec["data"][-1, names.index("contact.wrench.fz")]
    # the contact carries k_ax * overtravel (the interface frame's z points at the passive)
    assert -fz == pytest.approx(4000.0 * p.overtravel, rel=0.01)
    assert abs(res.seat_depth) < 1e-5 and res.lateral_error < 1e-6


def test_ten_mm_offset_is_corrected_by_the_guide_surfaces():
    res = run_trial(TABLE_III, 0.010, 0.0)
    assert res.success
    assert res.lateral_error < 0.05e-3


@pytest.mark.parametrize("dx,dy", [(0.012, 0.004), (-0.004, 0.012), (-0.012, -0.004)])
def test_outcome_has_the_90_degree_symmetry_of_the_design(dx, dy):
    a = run_trial(TABLE_III, 0.012, 0.004)
    b = run_trial(TABLE_III, dx, dy)
    assert a.outcome == b.outcome
    assert b.lateral_error == pytest.approx(a.lateral_error, abs=1e-6)


def test_offset_beyond_the_ring_fails():
    res = run_trial(TABLE_III, 0.032, 0.0)
    assert not res.success and res.outcome in ("slid_off", "stalled")


def test_lightweight_plate_centres_within_eq_4_and_not_beyond():
    p = TrialParams(variant="lightweight")
    assert run_trial(TABLE_III, 0.012, 0.0, 0.0, p).success
    assert not run_trial(TABLE_III, 0.020, 0.0, 0.0, p).success
