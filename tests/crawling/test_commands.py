"""``oisi-verif crawl``: output, unreachable goals and malformed files (issue #9, Build 6)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
import yaml

from oisi_verif.cli import main

ROOT = Path(__file__).resolve().parents[2]
WAREHOUSE = ROOT / "scenarios" / "crawl_warehouse.yml"
WALLED = ROOT / "scenarios" / "crawl_walled.yml"
KEYS = {
    "reached",
    "reason",
    "path",
    "path_cost",
    "removed_nodes",
    "min_clearance_m",
    "min_attached_branches",
    "gait_steps",
    "planning_time_s",
    "transition_table",
}


def run(capsys, *argv):
    code = main(["crawl", *map(str, argv)])
    out, err = capsys.readouterr()
    return code, out, err


def write(tmp_path, crawl) -> Path:
    p = tmp_path / "crawl_case.yml"
    p.write_text(yaml.safe_dump({"name": "case", "crawl": crawl}))
    return p


def base() -> dict:
    return yaml.safe_load(WAREHOUSE.read_text())["crawl"]


def test_warehouse_crawl_is_reached_with_clearance_and_three_branches_attached(capsys, tmp_path):
    png = tmp_path / "map.png"
    code, out, err = run(capsys, WAREHOUSE, "--json", "--plot", png)
    assert code == 0, err
    res = json.loads(out)
    assert set(res) == KEYS
    assert res["reached"] and res["reason"] is None
    assert res["path"][0] == [1.0, 3.5] and res["path"][-1] == [10.5, 4.0]
    steps = [math.dist(a, b) for a, b in zip(res["path"], res["path"][1:])]
    assert res["path_cost"] == pytest.approx(sum(steps))
    assert all(s == pytest.approx(0.5) or s == pytest.approx(0.5 * math.sqrt(2)) for s in steps)
    assert res["min_clearance_m"] > 0.0
    assert res["min_attached_branches"] == 3  # from the co-simulation
    assert res["removed_nodes"]["colliding"] > 0 and res["removed_nodes"]["suspending"] > 0
    assert res["gait_steps"] > len(res["path"]) - 1
    assert res["planning_time_s"] < 5.0
    assert res["transition_table"]["1"] == {
        "A": ["A_2", "A_4"],
        "B": ["B_1", "B_5"],
        "C": ["C_2", "C_3"],
        "D": ["D_3", "D_4"],
    }
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_text_output_prints_map_path_gait_and_both_tables(capsys):
    code, out, _ = run(capsys, WAREHOUSE, "--no-sim")
    assert code == 0
    for piece in (
        "map: 24 x 16 nodes",
        "reached: yes",
        "path (i, j): (2,7)",
        "gait:",
        "period   0:",
        "Table IV of the paper:",
        "identical cells 32/32",
    ):
        assert piece in out


def test_walled_off_goal_gives_reached_false_and_the_reason(capsys):
    code, out, _ = run(capsys, WALLED, "--json")
    res = json.loads(out)
    assert code == 1
    assert res["reached"] is False and "not connected" in res["reason"]
    assert res["path"] == [] and res["path_cost"] is None and res["gait_steps"] == 0


def test_goal_on_a_colliding_node_names_the_obstacle(capsys, tmp_path):
    crawl = base()
    crawl["goal"] = [11, 7]  # (5.5 m, 3.5 m): under the warehouse
    code, out, _ = run(capsys, write(tmp_path, crawl), "--json", "--no-sim")
    res = json.loads(out)
    assert code == 1 and not res["reached"]
    assert (
        res["reason"].startswith("goal node (11, 7) is colliding") and "warehouse" in res["reason"]
    )


def test_goal_on_a_suspending_node_names_the_branch(capsys, tmp_path):
    crawl = base()
    crawl["goal"] = [23, 8]  # right edge: branch B has no support point
    code, out, _ = run(capsys, write(tmp_path, crawl), "--json", "--no-sim")
    res = json.loads(out)
    assert code == 1
    assert "goal node (23, 8) is suspending: branch B" in res["reason"]


@pytest.mark.parametrize(
    "mutate,field",
    [
        (lambda c: c["truss"].pop("pitch_m"), "crawl.truss.pitch_m"),
        (lambda c: c["truss"].update(nx="wide"), "crawl.truss.nx"),
        (lambda c: c["obstacles"][0].update(a_m=-1.0), "crawl.obstacles[0].a_m"),
        (lambda c: c["obstacles"][0].update(eps=2.5), "crawl.obstacles[0].eps"),
        (lambda c: c.update(goal=[40, 2]), "crawl.goal"),
        (lambda c: c.update(start=[1]), "crawl.start"),
        (lambda c: c.setdefault("robot", {}).update(l1_m=0), "crawl.robot.l1_m"),
        (lambda c: c.setdefault("robot", {}).update(elbow_deg=[150, 10]), "crawl.robot.elbow_deg"),
        (lambda c: c.setdefault("robot", {}).update(placement="diagonal"), "crawl.robot.placement"),
        (lambda c: c["robot"].update(reach_m=1.0), "crawl.robot"),
    ],
)
def test_malformed_description_is_a_one_line_error_naming_file_and_field(
    capsys, tmp_path, mutate, field
):
    crawl = base()
    mutate(crawl)
    path = write(tmp_path, crawl)
    code, out, err = run(capsys, path)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1
    assert str(path) in err and f"field '{field}'" in err


def test_file_without_a_crawl_section_is_refused(capsys, tmp_path):
    p = tmp_path / "other.yml"
    p.write_text("name: x\nsystem: {step: 1, stop_time: 1, units: {}}\n")
    code, _, err = run(capsys, p)
    assert code == 2 and "field 'crawl'" in err


def test_mcap_without_the_cosimulation_is_refused(capsys, tmp_path):
    code, _, err = run(capsys, WAREHOUSE, "--no-sim", "--mcap", tmp_path / "x.mcap")
    assert code == 2 and "field '--mcap'" in err
