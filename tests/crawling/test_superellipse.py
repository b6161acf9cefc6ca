"""Superellipse closed forms and Minkowski sums against brute force (issue #9, Build 2)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oisi_verif.crawling.superellipse import (
    MinkowskiSum,
    Superellipse,
    configuration_obstacle,
    unit_normals,
)

from .brute import (
    body_polygon,
    polygon_signed_distance,
    polygons_distance,
    polygons_overlap,
    sample_body,
    sum_polygon,
)

bodies = st.builds(
    Superellipse,
    a=st.floats(0.05, 3.0),
    b=st.floats(0.05, 3.0),
    eps=st.floats(0.15, 1.85),
    theta=st.floats(-math.pi, math.pi),
    cx=st.floats(-3.0, 3.0),
    cy=st.floats(-3.0, 3.0),
)


def samples(body: Superellipse, count: int = 600) -> np.ndarray:
    return sample_body(body.a, body.b, body.eps, body.theta, body.cx, body.cy, count)


def test_boundary_point_lies_on_the_body_and_touches_its_support_line():
    body = Superellipse(2.0, 0.7, 0.4, 0.6, 1.5, -2.0)
    n = unit_normals(np.linspace(0.0, 2 * np.pi, 50, endpoint=False))
    x = body.boundary_point(n)
    np.testing.assert_allclose(body.implicit(x), 1.0, atol=1e-12)
    np.testing.assert_allclose((n * x).sum(-1), body.support(n), atol=1e-12)


def test_ellipse_case_matches_sigma_n_over_sqrt_nt_sigma_n():
    # REFERENCES.md: eps = 1, Sigma = diag(a^2, b^2): x(n) = Sigma n / sqrt(n^T Sigma n)
    body = Superellipse(1.3, 0.4, 1.0)
    n = unit_normals(np.linspace(0.0, 2 * np.pi, 37))
    sigma = np.diag([1.3**2, 0.4**2])
    expected = (n @ sigma) / np.sqrt(np.einsum("ij,jk,ik->i", n, sigma, n))[:, None]
    np.testing.assert_allclose(body.boundary_point(n), expected, atol=1e-12)


def test_small_eps_approaches_the_rectangle_support_a_nx_plus_b_ny():
    body = Superellipse(2.0, 1.0, 0.02)
    n = unit_normals(np.array([0.3, 1.0, 2.5]))
    np.testing.assert_allclose(body.support(n), 2.0 * np.abs(n[:, 0]) + np.abs(n[:, 1]), rtol=2e-2)


@pytest.mark.parametrize(
    "field,value", [("a", 0.0), ("b", -1.0), ("eps", 2.0), ("eps", 0.0), ("cx", math.nan)]
)
def test_invalid_body_parameters_are_refused(field, value):
    kw = dict(a=1.0, b=1.0, eps=1.0, theta=0.0, cx=0.0, cy=0.0)
    kw[field] = value
    with pytest.raises(ValueError, match=field):
        Superellipse(**kw)


@settings(max_examples=40, deadline=None)
@given(bodies)
def test_support_function_equals_max_over_dense_parametric_samples(body):
    n = unit_normals(np.linspace(0.0, 2 * np.pi, 64, endpoint=False))
    brute = (samples(body, 20000) @ n.T).max(axis=0)
    closed = body.support(n)
    # sampled maximum is a lower bound; with 20000 samples the gap is tiny
    assert np.all(brute <= closed + 1e-9)
    np.testing.assert_allclose(brute, closed, atol=2e-3 * max(body.a, body.b))


@settings(max_examples=30, deadline=None)
@given(bodies, bodies)
def test_minkowski_boundary_lies_on_the_brute_force_hull_of_pairwise_sums(A, B):
    poly = sum_polygon(samples(A), samples(B))
    x = MinkowskiSum((A, B)).boundary(200)
    scale = max(A.a, A.b, B.a, B.b)
    d = polygon_signed_distance(poly, x)
    # the sampled hull is inscribed in the true sum: closed-form points are on or just
    # outside it, never inside by more than round-off
    assert d.min() > -1e-9
    assert d.max() < 5e-3 * scale


@settings(max_examples=30, deadline=None)
@given(bodies, bodies, st.integers(0, 2**32 - 1))
def test_signed_distance_to_a_sum_matches_brute_force_polygon(A, B, seed):
    rng = np.random.default_rng(seed)
    C = MinkowskiSum((A, B))
    reach = A.bounding_radius + B.bounding_radius
    pts = C.center + rng.uniform(-1.6 * reach, 1.6 * reach, (300, 2))
    brute = polygon_signed_distance(sum_polygon(samples(A), samples(B)), pts)
    closed = C.signed_distance(pts)
    scale = max(A.a, A.b, B.a, B.b)
    np.testing.assert_allclose(closed, brute, atol=5e-3 * scale)
    clear = np.abs(brute) > 5e-3 * scale
    assert np.array_equal(C.contains(pts)[clear], (brute <= 0.0)[clear])


@settings(max_examples=30, deadline=None)
@given(bodies, bodies, st.integers(0, 2**32 - 1))
def test_configuration_obstacle_gap_is_the_clearance_between_the_bodies(O, B, seed):
    """p outside O (+) (-B) by g iff the body B moved by p is g away from O (eq. S4/S5)."""
    rng = np.random.default_rng(seed)
    C = configuration_obstacle(O, B)
    reach = O.bounding_radius + B.bounding_radius
    o_poly = body_polygon(O.a, O.b, O.eps, O.theta, O.cx, O.cy)
    scale = max(O.a, O.b, B.a, B.b)
    checked = 0
    for p in O.center - B.center + rng.uniform(-1.5 * reach, 1.5 * reach, (15, 2)):
        m = B.moved(*p)
        b_poly = body_polygon(m.a, m.b, m.eps, m.theta, m.cx, m.cy)
        overlap = polygons_overlap(o_poly, b_poly)
        g = float(C.signed_distance(p[None, :])[0])
        if abs(g) < 5e-3 * scale:
            continue  # touching within the sampling resolution: no verdict
        checked += 1
        assert (g <= 0.0) == overlap
        if not overlap:
            assert g == pytest.approx(polygons_distance(o_poly, b_poly), abs=5e-3 * scale)
    assert checked > 0


def test_refinement_never_lowers_and_agrees_with_very_dense_sampling():
    A = Superellipse(3.0, 0.3, 0.2, 0.4)  # long, nearly rectangular: sharp kinks in g
    B = Superellipse(0.5, 0.5, 1.9, 0.1)  # nearly a rhombus
    C = configuration_obstacle(A, B)
    pts = np.random.default_rng(7).uniform(-5.0, 5.0, (400, 2))
    coarse = C.signed_distance(pts, refine=0)
    refined = C.signed_distance(pts)
    dense = C.signed_distance(pts, samples=65536, refine=0)
    assert np.all(refined >= coarse)
    assert np.all(refined >= dense - 1e-12)  # every value found is a true value
    assert np.abs(refined - dense).max() < 1e-4
