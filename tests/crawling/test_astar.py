"""A* for the robot centre: least cost equals Dijkstra's on random maps (issue #9, Build 3)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from oisi_verif.crawling.astar import MOVES, allowed_moves, astar, move_cost, octile


def dijkstra_reference(free, start, goal, edge_ok=None):
    """scipy's Dijkstra on a graph built here edge by edge from the rules in the docstring
    of oisi_verif.crawling.astar (8-connected, 1 / sqrt 2, no corner cutting)."""
    nx, ny = free.shape
    rows, cols, vals = [], [], []
    for i in range(nx):
        for j in range(ny):
            if not free[i, j]:
                continue
            for k, (di, dj) in enumerate(MOVES):
                a, b = i + di, j + dj
                if not (0 <= a < nx and 0 <= b < ny) or not free[a, b]:
                    continue
                if di and dj and not (free[i + di, j] and free[i, j + dj]):
                    continue
                if edge_ok is not None and not edge_ok[i, j, k]:
                    continue
                rows.append(i * ny + j)
                cols.append(a * ny + b)
                vals.append(math.sqrt(di * di + dj * dj))
    if not (free[start] and free[goal]):
        return math.inf
    g = csr_matrix((vals, (rows, cols)), shape=(nx * ny, nx * ny))
    return float(dijkstra(g, indices=start[0] * ny + start[1])[goal[0] * ny + goal[1]])


def path_cost(path):
    return sum(move_cost((b[0] - a[0], b[1] - a[1])) for a, b in zip(path, path[1:]))


maps = st.tuples(
    st.integers(2, 14), st.integers(2, 14), st.floats(0.0, 0.45), st.integers(0, 2**32 - 1)
)


@settings(max_examples=150, deadline=None)
@given(maps, st.booleans())
def test_astar_cost_equals_dijkstra_on_random_maps(spec, with_edge_mask):
    nx, ny, density, seed = spec
    rng = np.random.default_rng(seed)
    free = rng.random((nx, ny)) >= density
    start = (int(rng.integers(nx)), int(rng.integers(ny)))
    goal = (int(rng.integers(nx)), int(rng.integers(ny)))
    edge_ok = rng.random((nx, ny, 8)) > 0.2 if with_edge_mask else None
    res = astar(free, start, goal, edge_ok=edge_ok)
    ref = dijkstra_reference(free, start, goal, edge_ok)
    if math.isinf(ref):
        assert not res.reached and res.reason and math.isinf(res.cost)
        return
    assert res.reached
    assert res.cost == pytest.approx(ref, abs=1e-9)
    # the path itself is valid and its cost is the reported one
    assert res.path[0] == start and res.path[-1] == goal
    allowed = allowed_moves(free, edge_ok)
    for a, b in zip(res.path, res.path[1:]):
        assert allowed[a[0], a[1], MOVES.index((b[0] - a[0], b[1] - a[1]))]
    assert path_cost(res.path) == pytest.approx(res.cost, abs=1e-9)


def test_diagonal_is_forbidden_past_a_removed_orthogonal_neighbour():
    free = np.ones((2, 2), bool)
    free[1, 0] = False
    res = astar(free, (0, 0), (1, 1))
    assert res.path == ((0, 0), (0, 1), (1, 1)) and res.cost == pytest.approx(2.0)
    assert astar(np.ones((2, 2), bool), (0, 0), (1, 1)).cost == pytest.approx(math.sqrt(2))


def test_walled_off_goal_is_not_reached_and_says_why():
    free = np.ones((7, 5), bool)
    free[3, :] = False
    res = astar(free, (0, 2), (6, 2))
    assert not res.reached and "not connected" in res.reason and res.expanded == 15


def test_removed_goal_is_reported_as_removed():
    free = np.ones((4, 4), bool)
    free[3, 3] = False
    assert "goal node (3, 3) is removed" in astar(free, (0, 0), (3, 3)).reason


def test_octile_heuristic_never_overestimates_the_open_grid_cost():
    free = np.ones((9, 9), bool)
    for goal in [(8, 8), (8, 3), (0, 5), (4, 4)]:
        assert octile((0, 0), goal) == pytest.approx(astar(free, (0, 0), goal).cost)


def test_moves_follow_the_fig9a_numbering():
    assert MOVES[0] == (-1, 0) and MOVES[2] == (0, 1) and MOVES[4] == (1, 0)
    assert MOVES[6] == (0, -1)
    assert all(MOVES[k][0] and MOVES[k][1] for k in (1, 3, 5, 7))
