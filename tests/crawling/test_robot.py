"""The four-branch Pinocchio model and its per-branch IK (issue #9, Build 1)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from oisi_verif.crawling.robot import (
    BRANCHES,
    BranchParameters,
    CrawlerModel,
    RobotParameters,
    attach_rotation,
)


@pytest.fixture(scope="module")
def crawler() -> CrawlerModel:
    return CrawlerModel()


def analytic_ik(params: RobotParameters, branch: str, target_xy):
    """Closed-form elbow-up solution, independent of Pinocchio.

    Returns ``(angles, margin)``: angles (yaw, shoulder, elbow, wrist) [rad] and the
    smallest distance to a joint limit [rad] (negative when one is violated); ``(None, m)``
    when out of reach, with ``m`` minus the excess of the elbow cosine over 1.
    """
    br = params.branch
    rel = np.asarray(target_xy) - params.shoulder_xy(branch)
    psi = params.azimuth[BRANCHES.index(branch)]
    r = math.hypot(*rel)
    yaw = (math.atan2(rel[1], rel[0]) - psi + math.pi) % (2 * math.pi) - math.pi
    dz = params.body_height - br.l3  # wrist pitch axis sits l3 above the face
    c3 = (r * r + dz * dz - br.l1**2 - br.l2**2) / (2 * br.l1 * br.l2)
    if abs(c3) > 1.0:
        return None, -(abs(c3) - 1.0)
    q3 = math.acos(c3)  # elbow up: forearm turned further down
    q2 = math.atan2(dz, r) - math.atan2(br.l2 * math.sin(q3), br.l1 + br.l2 * math.cos(q3))
    q4 = math.pi / 2 - q2 - q3  # interface pointing straight down
    q = (yaw, q2, q3, q4)
    margin = min(min(v - lo, hi - v) for v, lo, hi in zip(q, br.q_min, br.q_max))
    return q, margin


def test_tree_has_a_planar_body_and_five_joints_per_branch(crawler):
    model = crawler.model
    assert model.nq == 4 + 5 * 4 and model.nv == 3 + 5 * 4
    for b in BRANCHES:
        chain = []
        jid = model.frames[crawler.frame_id[b]].parentJoint
        while jid != 0:
            chain.append(model.names[jid])
            jid = model.parents[jid]
        assert chain == [
            f"{b}_roll",
            f"{b}_wrist",
            f"{b}_elbow",
            f"{b}_shoulder",
            f"{b}_yaw",
            "body",
        ]


def test_stretched_branch_reaches_offset_plus_link_lengths(crawler):
    p = crawler.params
    q = crawler.neutral(1.0, -2.0, 0.3)
    q[crawler.q_index["C"]] = 0.0  # all pitches zero: arm horizontal, straight out
    x = crawler.interface_pose(q, "C").translation
    reach = p.shoulder_offset + p.branch.l1 + p.branch.l2 + p.branch.l3
    expected = np.array([1.0, -2.0]) + reach * np.array(
        [math.cos(0.3 + math.pi / 2), math.sin(0.3 + math.pi / 2)]
    )
    np.testing.assert_allclose(x[:2], expected, atol=1e-12)
    assert x[2] == pytest.approx(p.body_height)


def test_ik_docks_interface_face_down_and_truss_aligned(crawler):
    q = crawler.seed(crawler.neutral(0.2, 0.1), "B", np.array([1.2, 0.6]))
    res = crawler.solve_ik(q, "B", np.array([1.2, 0.6, 0.0]))
    assert res.success and res.iterations < 40
    M = crawler.interface_pose(res.q, "B")
    np.testing.assert_allclose(M.translation, [1.2, 0.6, 0.0], atol=1e-5)
    np.testing.assert_allclose(M.rotation[:, 2], [0, 0, -1], atol=1e-4)
    yaw = math.atan2(M.rotation[1, 0], M.rotation[0, 0])
    assert min(abs(yaw - k * math.pi / 2) for k in range(-2, 3)) < 1e-4
    # only branch B moved
    others = np.setdiff1d(np.arange(crawler.model.nq), crawler.q_index["B"])
    np.testing.assert_array_equal(res.q[others], q[others])


@pytest.mark.parametrize("branch", BRANCHES)
def test_ik_agrees_with_the_closed_form_elbow_up_solution(crawler, branch):
    rng = np.random.default_rng(3)
    params = crawler.params
    agree = 0
    for _ in range(60):
        target = params.shoulder_xy(branch) + rng.uniform(-1.3, 1.3, 2)
        expect, margin = analytic_ik(params, branch, target)
        if abs(margin) < 0.02:
            continue  # within 0.02 rad of a limit: no verdict
        res = crawler.reachable(branch, target)
        assert res.success == (margin > 0.0), (target, expect, margin)
        if res.success:
            np.testing.assert_allclose(crawler.branch_angles(res.q, branch)[:4], expect, atol=1e-3)
            agree += 1
    assert agree > 10


def test_ik_refuses_targets_beyond_reach_or_behind_the_yaw_limit(crawler):
    assert not crawler.reachable("A", np.array([-2.0, 0.0])).success  # 1.5 m from shoulder
    assert not crawler.reachable("A", np.array([0.0, 0.0])).success  # 180 deg behind
    assert not crawler.reachable("A", np.array([-0.5, 0.0])).success  # under the shoulder


def test_paper_like_workspace_holds_five_nodes_per_branch(crawler):
    """With a 0.5 m pitch the annulus 0.21-0.89 m and the +-110 deg yaw sector contain the
    nodes 1 and sqrt(2) pitches from the shoulder, outward and sideways: five (Fig. 9b)."""
    expected = {
        "A": {(-2, 0), (-2, 1), (-2, -1), (-1, 1), (-1, -1)},
        "B": {(2, 0), (2, 1), (2, -1), (1, 1), (1, -1)},
        "C": {(0, 2), (1, 2), (-1, 2), (1, 1), (-1, 1)},
        "D": {(0, -2), (1, -2), (-1, -2), (1, -1), (-1, -1)},
    }
    for b in BRANCHES:
        assert set(crawler.workspace(b, 0.5)) == expected[b]


def test_workspace_follows_the_reach_parameter():
    short = CrawlerModel(RobotParameters(branch=BranchParameters(l1=0.3, l2=0.3)))
    # max horizontal reach sqrt(0.6^2 - 0.1^2) = 0.59 m < sqrt(2) * 0.5: only r = 0.5 m nodes
    assert set(short.workspace("B", 0.5)) == {(2, 0), (1, 1), (1, -1)}


def test_attach_rotation_points_z_down_with_x_at_yaw():
    R = attach_rotation(0.7)
    np.testing.assert_allclose(R @ [0, 0, 1], [0, 0, -1])
    np.testing.assert_allclose(R @ [1, 0, 0], [math.cos(0.7), math.sin(0.7), 0], atol=1e-15)
    assert np.linalg.det(R) == pytest.approx(1.0)


@pytest.mark.parametrize(
    "kw", [dict(l1=0.0), dict(q_min=(0.0,) * 5, q_max=(0.0,) * 5), dict(q_min=(0.0,) * 4)]
)
def test_invalid_branch_parameters_are_refused(kw):
    with pytest.raises(ValueError):
        BranchParameters(**kw)
