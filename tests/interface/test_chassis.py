"""The moving chassis: floor friction with a true stick state, on the passive interface.

The chassis carries the passive ring; the active interface is seated in it on a stiff
mount whose target is moved sideways, so the mount's push reaches the chassis through
the seat. Below the static limit the chassis must not move at all (no creep); above it,
it slides; when the push goes, it stops and sticks again.
"""

import math

import numpy as np
import pytest

from oisi_verif.errors import ConfigError
from oisi_verif.interface.chassis import (
    ChassisParams,
    breakaway_wrench,
    friction_wrench,
    inside,
    limit_axes,
)
from oisi_verif.interface.contact import ContactModel, MountParams
from oisi_verif.interface.contact_layout import P, Q

MOUNT = MountParams(
    k_lat=1.0e4, k_ax=1.0e4, k_tilt=50.0, k_yaw=50.0, c_lat=200.0, c_ax=200.0, c_tilt=1.0, c_yaw=1.0
)


def _seated(chassis=ChassisParams(), push_z=2.0e-3):  # noqa: B008 (frozen dataclass)
    """A chassis-borne passive with the active seated, its mount pressed push_z into the
    seat (k_ax push_z of axial load); returns the model and the mount's seated pose."""
    m = ContactModel(mount=MOUNT, chassis=chassis)
    R, x = m.seated_pose()
    m.set_pose(R, x)
    Rs, xs = m.sensor_pose_of(R, x)
    # the active is turned over: its axis points down, so pressing moves the mount down
    xs = xs + np.array([0.0, 0.0, -push_z])
    m.set_mount(Rs, xs)
    for _ in range(50):
        m.advance(1e-3)
    return m, Rs, xs


def test_limit_surface_kernels_are_an_ellipsoid_with_normality():
    p = np.zeros(P.SIZE)
    ChassisParams(mu_s=0.3, mu_k=0.2, lever=0.25).fill(p)
    ax = np.empty(3)
    limit_axes(p, 100.0, True, ax)
    assert ax == pytest.approx([30.0, 30.0, 7.5])
    assert inside(ax, 20.0, 20.0, 0.0) and not inside(ax, 25.0, 20.0, 0.0)
    limit_axes(p, 100.0, False, ax)
    w = np.empty(3)
    assert friction_wrench(ax, 0.01, -0.02, 0.05, w)
    # on the kinetic surface, opposite the twist, its normal parallel to the twist
    assert (w[0] / ax[0]) ** 2 + (w[1] / ax[1]) ** 2 + (w[2] / ax[2]) ** 2 == pytest.approx(1.0)
    assert np.dot(w, [0.01, -0.02, 0.05]) < 0
    n = -w / ax**2
    assert np.cross(n, [0.01, -0.02, 0.05]) == pytest.approx(np.zeros(3), abs=1e-12)
    assert not friction_wrench(ax, 0.0, 0.0, 0.0, w)
    # a pure push along x breaks away along x, the kinetic force opposing it
    breakaway_wrench(np.array([30.0, 30.0, 7.5]), ax, 40.0, 0.0, 0.0, w)
    assert w == pytest.approx([-20.0, 0.0, 0.0])


def test_a_push_below_the_static_limit_does_not_move_the_chassis_at_all():
    ch = ChassisParams(mass=20.0, mu_s=0.05, mu_k=0.04)
    m, Rs, xs = _seated(ch)
    load = m.q[Q.LOAD]
    assert load == pytest.approx(20.0 * 9.81 + 1.0e4 * 2.0e-3, rel=0.02)
    # 70 % of the static limit, sideways
    f = 0.7 * ch.mu_s * load
    m.set_mount(Rs, xs + np.array([f / MOUNT.k_lat, 0.0, 0.0]))
    x0 = m.q[Q.X]
    for _ in range(500):
        m.advance(1e-3)
        assert m.q[Q.STUCK] == 1.0
    assert m.q[Q.X] == x0 and m.q[Q.VX] == 0.0  # exactly: no creep
    # the floor holds the push (friction opposite to it)
    assert m.q[Q.FRICTION] == pytest.approx(-f, rel=0.02)


def test_a_push_above_the_static_limit_slides_it_and_it_sticks_again_when_released():
    ch = ChassisParams(mass=20.0, mu_s=0.05, mu_k=0.04)
    m, Rs, xs = _seated(ch)
    load = m.q[Q.LOAD]
    m.set_mount(Rs, xs + np.array([1.5 * ch.mu_s * load / MOUNT.k_lat, 0.0, 0.0]))
    moved = False
    for _ in range(200):
        m.advance(1e-3)
        moved = moved or m.q[Q.STUCK] == 0.0
    assert moved and m.q[Q.X] > 1e-4
    # the mount stops pushing: the chassis decelerates, stops and stays
    tc, _ = m.counterpart_pose()
    m.set_mount(Rs, xs + np.array([tc[0], 0.0, 0.0]))
    for _ in range(1000):
        m.advance(1e-3)
    assert m.q[Q.STUCK] == 1.0
    x1 = m.q[Q.X]
    for _ in range(200):
        m.advance(1e-3)
    assert m.q[Q.X] == x1


def test_a_sliding_chassis_decelerates_at_the_kinetic_friction():
    """Coast-down: the chassis with the seated active (no push, mount following) sliding at
    20 mm/s stops after v^2 / (2 mu_k g') where g' = N / (m_c + m_a)."""
    ch = ChassisParams(mass=20.0, mu_s=0.05, mu_k=0.04)
    m, Rs, xs = _seated(ch, push_z=0.0)
    v0 = 0.02
    m.q[Q.VX] = v0
    m.q[Q.STUCK] = 0.0
    s = m.s
    s[12] = v0  # the active rides along
    # the mount follows the active (no spring force)
    x0 = m.q[Q.X]
    for _ in range(2000):
        Rn, xn = m.sensor_pose_of(m.R, m.x_A)
        m.set_mount(Rn, xn, v_m=(float(s[12]), 0.0, 0.0))
        m.advance(1e-3)
        if m.q[Q.STUCK] == 1.0:
            break
    dist = m.q[Q.X] - x0
    expected = v0**2 * (ch.mass + 1.0) / (2.0 * ch.mu_k * ch.mass * ch.g)
    assert dist == pytest.approx(expected, rel=0.05)


def test_a_torque_about_the_axis_turns_it_against_the_torsional_friction():
    ch = ChassisParams(mass=10.0, mu_s=0.05, mu_k=0.04, lever=0.2)
    m, Rs, xs = _seated(ch)
    # twist the mount by an angle whose yaw spring torque exceeds mu_s N lever
    load = m.q[Q.LOAD]
    ang = 1.5 * ch.mu_s * load * ch.lever / MOUNT.k_yaw
    c, s = math.cos(ang), math.sin(ang)
    Rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    m.set_mount(Rz @ Rs, xs)
    for _ in range(300):
        m.advance(1e-3)
    assert abs(m.q[Q.PSI]) > 1e-3


@pytest.mark.parametrize(
    "field,value,msg",
    [
        ("mass", 0.0, "positive"),
        ("mass", -2.0, "positive"),
        ("mu_k", -0.1, ">= 0"),
        ("mu_s", 0.01, "kinetic"),
        ("size", 0.0, "positive"),
        ("inertia", -1.0, "positive"),
    ],
)
def test_non_physical_chassis_parameters_are_errors_naming_them(field, value, msg):
    kw = {"mu_s": 0.03, "mu_k": 0.02, field: value}
    with pytest.raises(ConfigError, match=msg) as e:
        ChassisParams(**kw)
    assert e.value.field == f"chassis.{field}"


def test_a_bad_chassis_parameter_in_a_scenario_is_a_one_line_cli_error(capsys):
    from oisi_verif.cli import main

    code = main(
        [
            "simulate",
            "scenarios/rig_docking_trial.yml",
            "--stop-time",
            "0.01",
            "--set",
            "contact.chassis.mu_s=0.01",
            "--set",
            "contact.chassis.mu_k=0.02",
        ]
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "chassis.mu_s" in err[0]
