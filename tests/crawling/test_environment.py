"""Node classification of the environment map against brute force (issue #9, Build 2)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from oisi_verif.crawling.environment import Truss, build_map, fit_envelope, support_count
from oisi_verif.crawling.robot import BRANCHES, CrawlerModel
from oisi_verif.crawling.superellipse import Superellipse

from .brute import body_polygon, polygon_signed_distance, polygons_overlap
from .test_robot import analytic_ik

PITCH = 0.5
R_IFACE = 0.0475


@pytest.fixture(scope="module")
def crawler():
    return CrawlerModel()


@pytest.fixture(scope="module")
def workspaces(crawler):
    return {b: crawler.workspace(b, PITCH) for b in BRANCHES}


def poly(s: Superellipse):
    return body_polygon(s.a, s.b, s.eps, s.theta, s.cx, s.cy)


def brute_classify(truss, obstacles, envelope, params, map_):
    """Colliding by polygon overlap, support by polygon distance, suspending by the
    closed-form IK of every branch towards every truss node: no Minkowski sum, no support
    function, no workspace offsets. Where a polygon verdict is within its sampling error
    (``near``), the map's own verdict is carried over so that the suspending check of the
    neighbours stays decidable; those nodes are excluded from the comparison."""
    nx, ny = truss.shape
    obs_polys = [poly(o) for o in obstacles]
    colliding = np.zeros((nx, ny), bool)
    support = truss.interfaces()
    near_c = np.abs(map_.clearance) < 5e-3
    near_s = np.zeros((nx, ny), bool)
    for i in range(nx):
        for j in range(ny):
            c = truss.xy((i, j))
            env = poly(envelope.moved(*c))
            for op in obs_polys:
                colliding[i, j] |= polygons_overlap(env, op)
                d_node = polygon_signed_distance(op, c[None])[0]
                support[i, j] &= d_node > R_IFACE
                near_s[i, j] |= abs(d_node - R_IFACE) < 5e-3
    colliding[near_c] = map_.colliding[near_c]
    support[near_s] = map_.support[near_s]
    suspending = np.zeros((nx, ny), bool)
    all_nodes = [(k, l) for k in range(nx) for l in range(ny)]
    for i in range(nx):
        for j in range(ny):
            if colliding[i, j]:
                continue
            c = truss.xy((i, j))
            for b in BRANCHES:
                if not any(
                    support[n] and analytic_ik(params, b, truss.xy(n) - c)[1] > 0 for n in all_nodes
                ):
                    suspending[i, j] = True
    return colliding, suspending, support, near_c | near_s


obstacle = st.builds(
    Superellipse,
    a=st.floats(0.2, 2.0),
    b=st.floats(0.2, 2.0),
    eps=st.floats(0.2, 1.8),
    theta=st.floats(-math.pi, math.pi),
    cx=st.floats(0.0, 5.0),
    cy=st.floats(0.0, 4.0),
)


@settings(max_examples=12, deadline=None)
@example(
    obstacles=[Superellipse(1.2, 0.6, 0.5, 0.3, 2.6, 2.1)],
    nx=11,
    ny=9,
    env_eps=0.6,
    holes={(3, 7), (8, 1), (9, 2)},
)
@given(
    st.lists(obstacle, min_size=0, max_size=2),
    st.integers(5, 11),
    st.integers(5, 9),
    st.floats(0.3, 1.9),
    st.sets(st.tuples(st.integers(0, 10), st.integers(0, 8)), max_size=8),
)
def test_node_classification_matches_brute_force(
    crawler, workspaces, obstacles, nx, ny, env_eps, holes
):
    truss = Truss(nx, ny, PITCH, missing=frozenset(h for h in holes if h[0] < nx and h[1] < ny))
    envelope = Superellipse(1.1, 0.9, env_eps)
    m = build_map(truss, obstacles, envelope, workspaces, interface_radius=R_IFACE)
    colliding, suspending, support, near = brute_classify(
        truss, obstacles, envelope, crawler.params, m
    )
    assert np.array_equal(m.colliding[~near], colliding[~near])
    assert np.array_equal(m.support[~near], support[~near])
    assert np.array_equal(m.suspending, suspending)
    assert not (m.colliding & m.suspending).any()


def test_open_truss_removes_only_the_border_band_as_suspending(workspaces):
    """Without obstacles a centre node is suspending iff a branch's five nodes are all off
    the truss: on the border row/column the outward branch has nothing; one node in, its
    two out-and-side nodes (offset 1 p outward) are back on the truss."""
    m = build_map(Truss(12, 10, PITCH), [], Superellipse(1.0, 1.0, 1.0), workspaces)
    assert not m.colliding.any()
    expected = np.ones((12, 10), bool)
    expected[1:-1, 1:-1] = False
    assert np.array_equal(m.suspending, expected)
    assert m.stats()["free"] == 10 * 8


def test_warehouse_removes_its_configuration_obstacle(workspaces):
    truss = Truss(20, 20, PITCH)
    warehouse = Superellipse(1.5, 1.0, 0.5, 0.0, 5.0, 5.0)
    envelope = Superellipse(1.2, 1.2, 0.6)
    m = build_map(truss, [warehouse], envelope, workspaces)
    # along the x axis through the warehouse centre the sum spans 1.5 + 1.2 = 2.7 m each way
    row = m.colliding[:, 10]
    xs = truss.nodes_xy()[:, 10, 0][row]
    assert xs.min() == pytest.approx(5.0 - 2.5) and xs.max() == pytest.approx(5.0 + 2.5)
    assert m.clearance[15, 10] == pytest.approx(7.5 - 5.0 - 2.7, abs=1e-6)
    # the nodes under the warehouse are not support points
    assert not m.support[10, 10] and m.support[0, 0]


def test_support_count_shifts_offsets_inside_the_grid():
    support = np.zeros((4, 3), bool)
    support[2, 1] = True
    count = support_count(support, [(1, 0), (0, 1), (-3, -3)])
    assert count[1, 1] == 1 and count[2, 0] == 1 and count.sum() == 2


def test_fit_envelope_is_the_smallest_square_superellipse_holding_the_points():
    pts = np.array([[0.9, 0.0], [0.0, -0.5], [0.7, 0.7]])
    env = fit_envelope(pts, 1.0)
    assert env.a == pytest.approx(math.hypot(0.7, 0.7))
    assert env.implicit(pts).max() == pytest.approx(1.0)
