"""Specification of the contact mechanics unit (oisi.interface.contact)."""

import math

import numpy as np
import pytest

from oisi_verif.cosim.registry import get_unit_class
from oisi_verif.interface.contact import ContactModel
from oisi_verif.interface.contact_queries import BB_SIZE, ring_query
from oisi_verif.interface.design import TABLE_III
from oisi_verif.interface.geometry import LightweightPlate
from oisi_verif.interface.tolerance import TrialParams, run_trial
from oisi_verif.interface.units import ContactUnit, hall_field


def _query(model, p):
    dep = np.zeros(8)
    nrm = np.zeros((8, 3))
    cd = np.zeros(8)
    cn = np.zeros((8, 3))
    bb = np.zeros(BB_SIZE)
    k = ring_query(p[0], p[1], p[2], model.ga, dep, nrm, 0, 8, cd, cn, bb)
    return dep[:k], nrm[:k]


def test_unit_is_registered_under_its_type_name():
    assert get_unit_class("oisi.interface.contact") is ContactUnit


def test_point_below_the_radial_guide_surface_gets_its_cone_normal_and_depth():
    m = ContactModel()
    d = TABLE_III
    r, z_gap = 0.045, 0.01e-3  # on a lobe axis, 10 um below the cone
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
    assert len(dep) == 1  # the floor only: the flanks are lower here
    th = math.radians(24.0)  # next to the anti-torsional face, below the flank
    flank = 0.5 * (d.H - d.h) + math.tan(d.alpha) * r * (math.pi / 8 - th)
    dep, nrm = _query(m, (r * math.cos(th), r * math.sin(th), flank - 2e-6))
    assert len(dep) == 1 and nrm[0][2] > 0.5


def test_hall_field_on_axis_is_the_dipole_formula():
    m = 0.0877
    d = 0.0138
    b = hall_field(np.array([0, 0, d]), np.array([0, 0, 1.0]), np.zeros(3), np.array([0, 0, m]))
    assert b == pytest.approx(1e-7 * 2 * m / d**3, rel=1e-12)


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


# the contact model's own behaviour, on the simplified lumped-mount trial (fast); the rig
# trials are in test_rig.py
MOUNT = TrialParams(model="mount")


def test_seated_active_transmits_the_axial_mount_force_and_reports_docked():
    p = MOUNT
    res, rec = run_trial(TABLE_III, 0.0, 0.0, 0.0, p, record=True)
    assert res.outcome == "success" and res.docked
    names = list(rec["names"])
    fz = rec["data"][-1, names.index("contact.wrench.fz")]
    # the contact carries k_ax * overtravel (the interface frame's z points at the passive)
    assert -fz == pytest.approx(4000.0 * p.overtravel, rel=0.01)
    assert abs(res.seat_depth) < 1e-5 and res.lateral_error < 1e-6


def test_ten_mm_offset_is_corrected_by_the_guide_surfaces():
    res = run_trial(TABLE_III, 0.010, 0.0, 0.0, MOUNT)
    assert res.success
    assert res.lateral_error < 0.05e-3


@pytest.mark.parametrize("dx,dy", [(0.012, 0.004), (-0.004, 0.012), (-0.012, -0.004)])
def test_outcome_has_the_90_degree_symmetry_of_the_design(dx, dy):
    a = run_trial(TABLE_III, 0.012, 0.004, 0.0, MOUNT)
    b = run_trial(TABLE_III, dx, dy, 0.0, MOUNT)
    assert a.outcome == b.outcome
    assert b.lateral_error == pytest.approx(a.lateral_error, abs=1e-6)


def test_offset_beyond_the_ring_fails():
    res = run_trial(TABLE_III, 0.032, 0.0, 0.0, MOUNT)
    assert not res.success and res.outcome in ("slid_off", "stalled")


def test_lightweight_plate_centres_within_eq_4_and_stalls_beyond_it_on_a_lobe_axis():
    p = TrialParams(variant="lightweight", model="mount")
    assert run_trial(TABLE_III, 0.017, 0.0, 0.0, p).success
    stalled = run_trial(TABLE_III, 0.018, 0.0, 0.0, p)
    # a vertex on the island, the opposite one on the land, both flat: no centring push,
    # the active rests a slot depth above its seat
    assert not stalled.success and stalled.lateral_error > TABLE_III.r_b
    assert stalled.seat_depth > 0.9 * LightweightPlate().slot_depth


def test_lightweight_plate_centres_along_a_diagonal():
    # the former island-and-slot plate jammed beyond 4.5 mm along the diagonals
    c = 0.015 / math.sqrt(2.0)
    res = run_trial(TABLE_III, c, c, 0.0, TrialParams(variant="lightweight", model="mount"))
    assert res.success and res.lateral_error < 0.05e-3


def test_lightweight_active_from_zero_offset_seats_and_reports_docked():
    res = run_trial(TABLE_III, 0.0, 0.0, 0.0, TrialParams(variant="lightweight", model="mount"))
    assert res.outcome == "success" and res.docked
    assert abs(res.seat_depth) < 0.05e-3 and res.lateral_error < 0.05e-3


def _plate_query(model, p):
    from oisi_verif.interface.contact_queries import plate_query

    dep = np.zeros(8)
    nrm = np.zeros((8, 3))
    cd = np.zeros(8)
    cn = np.zeros((8, 3))
    k = plate_query(p[0], p[1], p[2], model.gc, dep, nrm, 0, 8, cd, cn, np.zeros(BB_SIZE))
    return dep[:k], nrm[:k]


def test_point_under_the_plate_walls_and_bridges_gets_their_normals():
    m = ContactModel(counterpart="lightweight")
    d, tb, b = TABLE_III, math.tan(TABLE_III.beta), TABLE_III.beta
    gap = 10e-6
    # inner wall on a lobe axis, below the relief band
    dep, nrm = _plate_query(m, (0.042, 0.0, -tb * (0.042 - d.R_i) - gap))
    assert dep == pytest.approx([gap * math.cos(b)]) and nrm[0] == pytest.approx(
        [math.sin(b), 0.0, math.cos(b)]
    )
    # V bottom: both walls
    dep, nrm = _plate_query(m, (0.0, d.R_o, -tb * (d.R_o - d.R_i) - gap))
    assert len(dep) == 2 and sorted(n[1] for n in nrm) == pytest.approx([-math.sin(b), math.sin(b)])
    # bridge top (diagonal) and a bridge end (vertical radial face, normal into the slot)
    dep, nrm = _plate_query(m, (0.03, 0.03, -gap))
    assert dep == pytest.approx([gap]) and nrm[0] == pytest.approx([0.0, 0.0, 1.0])
    ts = m.plate.theta_s
    r, a = 0.040, ts + 1e-4  # 4 um inside the end, 3 mm below the top
    dep, nrm = _plate_query(m, (r * math.cos(a), r * math.sin(a), -3e-3))
    assert dep == pytest.approx([r * math.sin(1e-4)], rel=1e-6)
    assert nrm[0] == pytest.approx([math.sin(ts), -math.cos(ts), 0.0], abs=1e-12)
    # island top (relieved) and nothing above it
    assert _plate_query(m, (0.0, 0.01, -m.plate.island_relief - gap))[0] == pytest.approx([gap])
    assert len(_plate_query(m, (0.0, 0.01, -m.plate.island_relief + gap))[0]) == 0


def test_plate_envelope_never_clears_a_point_the_exact_query_touches():
    from oisi_verif.interface.contact_queries import _clear

    m = ContactModel(counterpart="lightweight")
    rng = np.random.default_rng(3)
    # a box around the plate's edges and walls, and points in a shell 1 mm around the top
    P = np.vstack(
        [
            rng.uniform([-0.07, -0.07, -0.013], [0.07, 0.07, 0.001], size=(60000, 3)),
            rng.uniform([-0.07, -0.07, -0.001], [0.07, 0.07, 0.0005], size=(60000, 3)),
        ]
    )
    cleared = touching = 0
    for p in P:
        if _clear(m.kind, *p, m.gc):
            cleared += 1
            assert len(_plate_query(m, p)[0]) == 0, p
        elif len(_plate_query(m, p)[0]):
            touching += 1
    assert cleared > 20000 and touching > 20000


def test_the_vectorised_envelope_flags_exactly_the_points_clear_does_not_clear():
    """The broad phase (_envelope, branch-free over all points) and the scalar _clear
    state the same envelope: no point the exact query could find is skipped."""
    from oisi_verif.interface.contact_queries import _clear, _envelope

    rng = np.random.default_rng(7)
    for counterpart in ("passive", "lightweight"):
        m = ContactModel(counterpart=counterpart)
        g = m.gc
        P = rng.uniform([-0.06, -0.06, -0.01], [0.06, 0.06, 0.035], size=(20000, 3))
        F = np.empty(len(P))
        _envelope(m.kind, P[:, 0].copy(), P[:, 1].copy(), P[:, 2].copy(), g, F, 0.0)
        expect = np.array([not _clear(m.kind, *p, g) for p in P], dtype=float)
        assert np.array_equal(F, expect)
        assert 0.05 < F.mean() < 0.95  # both outcomes occur


def test_the_unit_publishes_its_mount_stiffness_and_damping_in_the_mount_frame():
    u = ContactUnit("c")
    u.setup(
        {
            "k_lat": 1.0e4,
            "k_ax": 2.0e4,
            "k_tilt": 30.0,
            "k_yaw": 4.0,
            "c_lat": 5.0,
            "c_ax": 6.0,
            "c_tilt": 0.7,
            "c_yaw": 0.8,
        }
    )
    u.initialize(0.0)
    assert list(u.mount_stiffness) == [1.0e4, 1.0e4, 2.0e4, 30.0, 30.0, 4.0]
    assert list(u.mount_damping) == [5.0, 5.0, 6.0, 0.7, 0.7, 0.8]
    u.do_step(0.0, 1e-3)
    assert list(u.mount_stiffness) == [1.0e4, 1.0e4, 2.0e4, 30.0, 30.0, 4.0]


def test_compiled_unit_outputs_equal_the_model_accessors():
    """ContactUnit.do_step is one compiled call; its outputs must be what the model's
    Python accessors say of the same state (world mount frame, turned counterpart)."""
    from oisi_verif.interface.contact import quat_to_rot, rot_to_quat

    u = ContactUnit("c")
    u.setup(
        {
            "mount_frame": "world",
            "counterpart.pos.x": 0.2,
            "counterpart.pos.z": 0.1,
            "counterpart.quat.w": math.cos(0.15),
            "counterpart.quat.z": math.sin(0.15),
            "gravity.z": -9.81,
        }
    )
    m = u.model
    R_seat, x_seat = m.sensor_pose_of(*m.seated_pose(0.004, -0.002, 0.012, 0.05))
    Rw, pw = quat_to_rot(*u.counterpart_quat), np.array(u.counterpart_pos)
    q = rot_to_quat(Rw @ R_seat)
    u.mount_pos = Rw @ x_seat + pw
    u.mount_quat = q
    u.mount_twist = np.array([0.0, 0.0, -0.01, 0.0, 0.0, 0.02])
    u.initialize(0.0)
    for k in range(600):
        u.do_step(k * 1e-3, 1e-3)
    assert u.contact_count > 0
    np.testing.assert_allclose(u.contact_wrench, m.contact_wrench_interface(), atol=1e-12)
    np.testing.assert_allclose(u.sensor_wrench, m.contact_wrench_sensor(), atol=1e-12)
    np.testing.assert_allclose(u.mount_wrench[:3], Rw @ m.mount_wrench[:3], atol=1e-12)
    dp, _ = m.relative_pose()
    np.testing.assert_allclose(u.rel_pos, dp, atol=1e-15)
    yaw, tilt = m.relative_yaw_tilt()
    assert u.rel_tilt == pytest.approx(tilt, abs=1e-15)
    assert u.rel_yaw == pytest.approx((yaw + math.pi / 4) % (math.pi / 2) - math.pi / 4, abs=1e-15)
    np.testing.assert_allclose(u.active_pos, Rw @ m.x_A + pw, atol=1e-15)
    np.testing.assert_allclose(quat_to_rot(*u.active_quat), Rw @ m.R, atol=1e-12)
    assert u.penetration == m.max_depth


def _rounded_depth(faces, rho):
    """_bb_contact on faces given as (depth, normal) pairs."""
    from oisi_verif.interface.contact_queries import BB_SIZE, _bb_add, _bb_contact, _bb_reset

    bb = np.zeros(BB_SIZE)
    cd = np.zeros(8)
    cn = np.zeros((8, 3))
    _bb_reset(bb)
    for d, n in faces:
        _bb_add(bb, d, *n)
    k = _bb_contact(bb, rho, cd, cn, 0)
    return (cd[0], cn[0].copy()) if k else (None, None)


def test_rounding_at_a_three_face_vertex_uses_all_three_faces():
    """A point at depth d below three orthogonal faces (a box corner rounded with rho):
    the eroded corner is sqrt(3) (rho - d) away, so the depth is rho - sqrt(3) (rho - d)
    along the diagonal -- not the two-face value rho - sqrt(2) (rho - d), which put
    points near the vertices of the guide pieces up to 0.1 mm too deep."""
    rho = 0.5e-3
    ex, ey, ez = np.eye(3)
    for d in (0.3e-3, 0.4e-3, 0.45e-3):
        depth, n = _rounded_depth([(d, ex), (d, ey), (d, ez)], rho)
        assert depth == pytest.approx(rho - math.sqrt(3.0) * (rho - d), rel=1e-12)
        assert n == pytest.approx(np.ones(3) / math.sqrt(3.0), abs=1e-12)
    # in the rounded-off corner: no contact although inside the sharp box
    assert _rounded_depth([(0.1e-3, ex), (0.1e-3, ey), (0.1e-3, ez)], rho)[0] is None
    # a far third face changes nothing: the two-face edge value
    depth, _ = _rounded_depth([(0.4e-3, ex), (0.4e-3, ey), (0.9e-3, ez)], rho)
    assert depth == pytest.approx(rho - math.sqrt(2.0) * (rho - 0.4e-3), rel=1e-12)
    # nearest to one face of the three: that face's depth
    depth, n = _rounded_depth([(0.05e-3, ex), (0.8e-3, ey), (0.9e-3, ez)], rho)
    assert depth == pytest.approx(0.05e-3) and n == pytest.approx(ex)
