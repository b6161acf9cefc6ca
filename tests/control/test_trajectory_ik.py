"""Approach plan and damped-least-squares IK."""

import math

import numpy as np
import pinocchio as pin
import pytest

from oisi_verif.arm.model import load_arm
from oisi_verif.control.ik import DampedLeastSquaresIK
from oisi_verif.control.trajectory import ApproachPlan, R_flip, min_jerk
from oisi_verif.errors import SimulationError

DOWN = np.diag([-1.0, 1.0, -1.0])


def plan(**kw):
    base = dict(
        p0=np.array([0.5, 0.1, 0.45]),
        R0=DOWN,
        p_T=np.array([0.55, 0.0, 0.30]),
        R_T=np.eye(3),
        d_standoff=0.02,
        T1=1.0,
        v=0.01,
        t_acc=0.1,
    )
    base.update(kw)
    return ApproachPlan(**base)


def test_min_jerk_profile_endpoints_and_midpoint():
    assert min_jerk(0.0) == (0.0, 0.0, 0.0)
    assert min_jerk(1.0) == (1.0, 0.0, 0.0)
    s, ds, dds = min_jerk(0.5)
    assert s == pytest.approx(0.5) and ds == pytest.approx(1.875) and dds == pytest.approx(0.0)


def test_transfer_ends_at_standoff_facing_the_target_at_rest():
    p = plan()
    ref = p.at(1.0)
    np.testing.assert_allclose(ref.p, [0.55, 0.0, 0.32], atol=1e-12)
    np.testing.assert_allclose(ref.R, DOWN, atol=1e-12)  # R_T R_y(pi)
    np.testing.assert_allclose(ref.v, 0.0, atol=1e-12)
    # just before T1 the min-jerk velocity has come down to (almost) zero too
    assert np.linalg.norm(p.at(1.0 - 1e-4).v) < 1e-6


def test_feed_depth_is_the_integral_of_feed_speed_and_stops_at_overtravel():
    p = plan(d_over=0.005)
    ts = np.linspace(0.9, 1.0 + p.feed_duration + 0.5, 200001)
    speed = np.array([p.feed_speed(t) for t in ts])
    depth = np.concatenate([[0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * np.diff(ts))])
    expected = np.array([p.feed_depth(t) for t in ts])
    np.testing.assert_allclose(depth, expected, atol=1e-8)
    assert p.feed_depth(100.0) == pytest.approx(0.025, abs=1e-15)
    np.testing.assert_allclose(p.at(100.0).p, [0.55, 0.0, 0.295], atol=1e-12)
    assert max(speed) == pytest.approx(0.01)


def test_nominal_contact_time_accounts_for_the_speed_ramp():
    p = plan(d_over=0.005)
    assert p.t_contact_nominal == pytest.approx(1.0 + 0.1 + (0.02 - 0.0005) / 0.01)
    assert p.feed_depth(p.t_contact_nominal) == pytest.approx(0.02)


def test_flip_with_yaw_keeps_the_tool_axis_against_the_target_axis():
    R = R_flip(math.radians(30.0))
    np.testing.assert_allclose(R[:, 2], [0, 0, -1], atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0)


def test_ik_reaches_a_docking_pose_to_tolerance():
    arm = load_arm()
    ik = DampedLeastSquaresIK(arm)
    q = ik.solve(np.array([0, 0.4, 0, -1.4, 0, 1.3, 0.0]), np.array([0.6, 0.1, 0.25]), DOWN)
    oMf = ik.tool_pose(q)
    assert np.linalg.norm(oMf.translation - [0.6, 0.1, 0.25]) < 1e-6
    assert np.linalg.norm(pin.log3(DOWN @ oMf.rotation.T)) < 1e-5
    assert np.all(q >= arm.q_min) and np.all(q <= arm.q_max)


def test_ik_on_unreachable_target_raises_with_the_distance():
    ik = DampedLeastSquaresIK(load_arm())
    with pytest.raises(SimulationError, match=r"out of reach.*|distance from the shoulder"):
        ik.solve(np.array([0, 0.4, 0, -1.4, 0, 1.3, 0.0]), np.array([1.4, 0.0, 0.3]), DOWN)
