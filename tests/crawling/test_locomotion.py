"""Transition support points, the gait, and the computed Table IV (issue #9, Build 4)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oisi_verif.crawling.astar import astar
from oisi_verif.crawling.environment import Truss, build_map, fit_envelope
from oisi_verif.crawling.locomotion import (
    PAPER_TABLE_IV,
    compare_with_table_iv,
    footprint_points,
    format_transition_table,
    locomotion_mask,
    plan_gait,
    point_labels,
    swing_point,
    transition_offsets,
    transition_table,
)
from oisi_verif.crawling.robot import BRANCHES, CrawlerModel, RobotParameters
from oisi_verif.crawling.superellipse import Superellipse

PITCH = 0.5


@pytest.fixture(scope="module")
def crawler():
    return CrawlerModel()


@pytest.fixture(scope="module")
def workspaces(crawler):
    return {b: crawler.workspace(b, PITCH) for b in BRANCHES}


def test_transition_points_are_the_intersection_of_current_and_target_sets():
    w = [(0, 0), (1, 0), (0, 1), (1, 1)]  # a 2 x 2 block of support points
    assert transition_offsets(w, (1, 0)) == ((1, 0), (1, 1))
    assert transition_offsets(w, (1, 1)) == ((1, 1),)
    assert transition_offsets(w, (2, 0)) == ()


def test_paper_like_table_has_two_points_axially_and_one_diagonally(workspaces):
    table = transition_table(workspaces)
    for d in range(1, 9):
        axial = d % 2 == 1
        for b in BRANCHES:
            assert len(table[d][b]) == (2 if axial else 1), (d, b)


def test_computed_table_matches_table_iv_cell_by_cell(crawler, workspaces):
    table = transition_table(workspaces)
    labels = point_labels(crawler.params, workspaces, PITCH)
    cmp = compare_with_table_iv(table, labels)
    assert cmp["structure_match"]
    assert cmp["cell_matches"] == cmp["cells"] == 32
    text = format_transition_table(table, labels)
    assert text.splitlines()[2].split() == [
        "1",
        "A_2,",
        "A_4",
        "B_1,",
        "B_5",
        "C_2,",
        "C_3",
        "D_3,",
        "D_4",
    ]


def test_corner_mounted_branches_give_a_different_table():
    """The table is computed: branches on the body diagonals change it."""
    params = RobotParameters(
        shoulder_offset=0.5 * math.sqrt(2),
        azimuth=(3 * math.pi / 4, -math.pi / 4, math.pi / 4, -3 * math.pi / 4),
    )
    model = CrawlerModel(params)
    ws = {b: model.workspace(b, PITCH) for b in BRANCHES}
    cmp = compare_with_table_iv(transition_table(ws), point_labels(params, ws, PITCH))
    assert cmp["cell_matches"] < cmp["cells"]


def test_paper_example_moving_left(workspaces):
    """'If the robot plans to move left, its branch A should move to A_2 or A_4 point first,
    then branch B to B_1 or B_5, subsequently branches C and D.'"""
    m = build_map(Truss(9, 9, PITCH), [], Superellipse(1.0, 1.0, 1.0), workspaces)
    gait = plan_gait(m, [(5, 4), (4, 4)])
    swings = [s for s in gait.steps if s.kind == "branch"]
    labels = point_labels(CrawlerModel().params, workspaces, PITCH)
    for s in swings:
        off = (s.end[0] - 5, s.end[1] - 4)
        assert labels[s.branch][off] in PAPER_TABLE_IV[1][s.branch]
    assert [s.branch for s in swings] == sorted(s.branch for s in swings)
    assert gait.steps[-1].kind == "body" and gait.steps[-1].attached == 4


def check_gait(m, path, gait):
    """Invariants of a gait (independent of how it was chosen)."""
    foot = dict(gait.initial)
    centre = path[0]
    assert len(set(foot.values())) == 4
    for b, n in foot.items():
        assert n in m.available(centre, b)
    for s in gait.steps:
        if s.kind == "branch":
            assert foot[s.branch] == s.start
            assert s.end in m.available(centre, s.branch)  # reachable where it stands
            assert s.end not in [foot[o] for o in BRANCHES if o != s.branch]
            foot[s.branch] = s.end
            assert s.attached == 3
        else:
            assert s.start == centre
            for b in BRANCHES:  # every foothold is reachable before and after the move
                assert foot[b] in m.available(centre, b) and foot[b] in m.available(s.end, b)
            centre = s.end
            assert s.attached == 4
    assert centre == path[-1]


maps = st.tuples(st.integers(0, 2**32 - 1), st.floats(0.0, 0.25))


@settings(max_examples=40, deadline=None)
@given(maps)
def test_planned_gait_keeps_three_attached_and_every_foothold_reachable(workspaces, spec):
    seed, hole_density = spec
    rng = np.random.default_rng(seed)
    nx, ny = 14, 12
    holes = frozenset(
        (int(i), int(j)) for i, j in zip(*np.nonzero(rng.random((nx, ny)) < hole_density))
    )
    obstacle = Superellipse(
        float(rng.uniform(0.3, 1.0)),
        float(rng.uniform(0.3, 1.0)),
        0.7,
        float(rng.uniform(-3, 3)),
        float(rng.uniform(1, 6)),
        float(rng.uniform(1, 5)),
    )
    m = build_map(
        Truss(nx, ny, PITCH, missing=holes), [obstacle], Superellipse(1.2, 1.2, 0.6), workspaces
    )
    free = np.argwhere(m.free)
    if len(free) < 2:
        return
    start, goal = (tuple(map(int, free[i])) for i in rng.choice(len(free), 2, replace=False))
    res = astar(m.free, start, goal, edge_ok=locomotion_mask(m))
    if not res.reached:
        return
    gait = plan_gait(m, res.path)
    assert gait.feasible, gait.reason
    check_gait(m, res.path, gait)
    assert gait.min_attached == 3 or gait.swings == 0


def test_locomotion_mask_forbids_a_move_whose_transition_points_are_missing(workspaces):
    truss = Truss(9, 9, PITCH, missing=frozenset({(2, 3), (2, 5)}))  # A's left-move points
    m = build_map(truss, [], Superellipse(1.0, 1.0, 1.0), workspaces)
    mask = locomotion_mask(m)
    assert not mask[4, 4, 0]  # left from (4, 4): A needs (2, 3) or (2, 5)
    assert mask[4, 4, 4] and mask[4, 4, 2]
    gait = plan_gait(m, [(4, 4), (3, 4)])
    assert not gait.feasible and "branch A has no transition support point" in gait.reason


def test_swing_goes_round_the_shoulder_not_under_it():
    sh = np.array([0.0, 0.0])
    mid = swing_point(sh, np.array([0.0, 0.5]), np.array([0.0, -0.5]), 0.5, 0.1)
    # from beside the shoulder on one side to the other: through the outward side (x < 0
    # or x > 0), never through r = 0
    assert math.hypot(mid[0], mid[1]) == pytest.approx(0.5) and mid[2] == pytest.approx(0.1)
    end = swing_point(sh, np.array([0.3, 0.4]), np.array([-0.5, 0.5]), 1.0, 0.1)
    np.testing.assert_allclose(end, [-0.5, 0.5, 0.0], atol=1e-12)


def test_envelope_fitted_to_the_footprint_covers_every_foothold(crawler, workspaces):
    pts = footprint_points(crawler.params, workspaces, PITCH, 0.0475)
    env = fit_envelope(pts, 0.6)
    feet = np.array([np.array(w) * PITCH for b in BRANCHES for w in workspaces[b]])
    assert env.implicit(feet).max() < 1.0
    # the outward swing between the two out-and-side points reaches sqrt(2) p + offset
    assert env.a >= 0.5 + math.sqrt(2) * 0.5 + 0.0475 - 1e-9
