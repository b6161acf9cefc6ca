"""Kinematic crawling units and the crawling co-simulation (issue #9, Build 5)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from oisi_verif.cosim.registry import get_unit_class
from oisi_verif.cosim.simulate import simulate
from oisi_verif.crawling.cosim import crawl_system, run_crawl
from oisi_verif.crawling.planner import plan_crawl
from oisi_verif.crawling.robot import BRANCHES, CrawlerModel, attach_rotation
from oisi_verif.crawling.schedule import GaitSchedule
from oisi_verif.crawling.spec import parse_crawl

SMALL = {
    "truss": {"nx": 16, "ny": 12, "pitch_m": 0.5},
    "obstacles": [
        {
            "name": "warehouse",
            "a_m": 0.6,
            "b_m": 0.4,
            "eps": 0.5,
            "x_m": 3.6,
            "y_m": 2.4,
            "yaw_deg": 30,
        }
    ],
    "start": [2, 3],
    "goal": [13, 8],
    "gait": {"step_s": 0.1},
}


@pytest.fixture(scope="module")
def spec():
    return parse_crawl(SMALL, "small.yml")


@pytest.fixture(scope="module")
def plan(spec):
    p = plan_crawl(spec)
    assert p.reached, p.reason
    return p


def test_units_are_registered_under_the_crawling_layer():
    for name in ("gait", "body", "branch", "monitor"):
        assert get_unit_class(f"oisi.crawling.{name}").type_name == f"oisi.crawling.{name}"


def test_branch_unit_docks_where_commanded_and_reports_attachment():
    cls = get_unit_class("oisi.crawling.branch")
    u = cls("C")
    u.setup({"branch": "C"})
    u.body = (1.0, 2.0, 0.0)
    u.target = (1.5, 3.0, 0.0, 0.0)  # C's node (+1, +2) pitches away: in reach
    u.stance = True
    u.update_outputs(0.0)
    assert u.attached and u.ik_error < 1e-5
    np.testing.assert_allclose(u.ipos, [1.5, 3.0, 0.0], atol=1e-5)
    u.stance = False  # commanded to swing: not attached
    u.do_step(0.0, 0.1)
    assert not u.attached
    u.target = (1.0, 5.0, 0.0, 0.0)  # 2.5 m away: out of reach
    u.stance = True
    u.do_step(0.1, 0.1)
    assert not u.attached and u.ik_error > 0.5


def test_schedule_swings_one_branch_at_a_time_and_ends_at_the_goal(spec, plan):
    sched = GaitSchedule(spec, plan.gait, spec.start, CrawlerModel(spec.robot))
    assert sched.duration == pytest.approx(plan.gait.swings * 1.5 + (len(plan.path.path) - 1) * 2.0)
    for t in np.linspace(0.0, sched.duration, 400):
        swinging = [b for b, tg in sched.targets(t).items() if not tg.stance]
        assert len(swinging) <= 1
    np.testing.assert_allclose(sched.body_xy(sched.duration), spec.truss.xy(spec.goal))
    feet = sched.targets(0.0)
    assert {
        b: tuple(np.round(feet[b].xyz[:2] / 0.5).astype(int)) for b in BRANCHES
    } == plan.gait.initial


def test_roll_stays_inside_its_limits_over_the_whole_gait(spec, plan):
    """The docking yaw is chosen over each stance so that the roll joint (+-180 deg) is
    never driven into its stop while the body moves under an attached branch."""
    model = CrawlerModel(spec.robot)
    sched = GaitSchedule(spec, plan.gait, spec.start, model)
    q = model.neutral()
    seeded = set()
    worst = math.inf
    for t in np.arange(0.0, sched.duration, 0.1):
        xy = sched.body_xy(t)
        model.set_body(q, xy[0], xy[1], 0.0)
        for b, tg in sched.targets(t).items():
            if b not in seeded:
                q = model.seed(q, b, tg.xyz[:2])
                seeded.add(b)
            res = model.solve_ik(q, b, tg.xyz, attach_rotation(tg.yaw), max_iter=30)
            assert res.success, (t, b, res.position_error)
            q = res.q
            worst = min(worst, math.pi - abs(model.branch_angles(q, b)[4]))
    assert worst > 0.3


def test_crawl_cosimulation_reaches_goal_with_three_branches_always_attached(spec, plan):
    res = simulate(crawl_system(spec))
    s = res.signals
    assert s["gait.reached"][-1] and s["gait.done"][-1]
    assert res.time[-1] == pytest.approx(
        GaitSchedule(spec, plan.gait, spec.start, CrawlerModel(spec.robot)).duration, abs=0.11
    )
    n = s["monitor.n_attached"]
    assert n.min() >= 3 and n.max() == 4
    att = np.column_stack([s[f"{b}.attached"] for b in BRANCHES])
    assert np.array_equal(att.sum(axis=1), n)
    assert s["monitor.limit_margin"].min() > 0.0
    assert np.nanmax(s["monitor.ik_error"]) < 1e-3
    assert s["gait.clearance"].min() >= 0.0
    assert s["gait.clearance"].min() == pytest.approx(plan.min_clearance, abs=1e-4)
    np.testing.assert_allclose(
        [s["body.pos.x"][-1], s["body.pos.y"][-1]], spec.truss.xy(spec.goal), atol=1e-9
    )


def test_unreachable_goal_stops_at_once_with_reached_false():
    data = dict(SMALL, goal=[7, 5])  # the warehouse sits on this node
    spec = parse_crawl(data, "blocked.yml")
    run = run_crawl(spec)
    assert not run.reached and run.sim_time_s == 0.0
    res = simulate(crawl_system(spec), record=["gait.path_cost", "gait.reached", "A.attached"])
    assert res.final["gait.path_cost"] == -1.0 and res.final["gait.reached"] == 0.0
    assert res.final["A.attached"] == 1.0  # the start is a valid stance: it holds on


def test_campaign_scenario_validates_and_its_defaults_are_the_warehouse_crawl():
    """scenarios/crawl_campaign.yml varies scenarios/crawl_warehouse.yml: the gait unit's
    defaults must describe the same crawl."""
    from pathlib import Path

    from oisi_verif.cosim.simulate import prepare
    from oisi_verif.crawling.commands import load_crawl_file

    root = Path(__file__).resolve().parents[2]
    _, master, _ = prepare(str(root / "scenarios" / "crawl_campaign.yml"))
    gait = master.system.unit("gait")
    gait.setup({})
    expected = load_crawl_file(str(root / "scenarios" / "crawl_warehouse.yml"))
    got = gait.crawl_spec()
    assert (got.truss, got.start, got.goal, got.obstacles) == (
        expected.truss,
        expected.start,
        expected.goal,
        expected.obstacles,
    )
    for a, b in (
        (got.robot.branch.q_min, expected.robot.branch.q_min),
        (got.robot.branch.q_max, expected.robot.branch.q_max),
    ):
        assert a == pytest.approx(b, abs=1e-12)
    p_got, p_exp = plan_crawl(got), plan_crawl(expected)
    assert p_got.path.path == p_exp.path.path and p_got.gait.steps == p_exp.gait.steps


def test_segment_mask_removes_a_move_whose_straight_line_grazes_an_obstacle():
    from oisi_verif.crawling.astar import MOVES
    from oisi_verif.crawling.environment import Truss, build_map
    from oisi_verif.crawling.planner import segment_mask
    from oisi_verif.crawling.superellipse import Superellipse

    ws = {b: ((0, 0),) for b in BRANCHES}
    pin_ = Superellipse(0.03, 0.03, 1.0, 0.0, 1.25, 1.25)  # at the middle of a diagonal
    m = build_map(Truss(5, 5, 0.5), [pin_], Superellipse(0.2, 0.2, 1.0), ws, interface_radius=0.0)
    assert not m.colliding[2, 2] and not m.colliding[3, 3]  # both ends are clear ...
    mask = segment_mask(m)
    k = MOVES.index((1, 1))
    assert not mask[2, 2, k]  # ... the move between is not
    assert mask[2, 2, MOVES.index((1, 0))] and mask[0, 0, k]


def test_crawl_run_is_logged_to_mcap_with_body_and_interface_frames(spec, tmp_path):
    from oisi_verif.evidence.mcap_observer import McapObserver
    from oisi_verif.evidence.mcap_read import read_run

    path = tmp_path / "crawl.mcap"
    run = run_crawl(spec, observers=[McapObserver(path, decimation=4, scene_period=5.0)])
    log = read_run(path)
    assert log.topics["/tf"][1] > 0 and log.topics["/scene"][1] > 0
    t, n = log.series("monitor.n_attached")
    assert len(t) > 10 and min(n) == run.min_attached_branches == 3
    for b in BRANCHES:
        assert f"/signals/{b}" in log.topics
