"""Paired comparisons with a success metric: a pair in which either run did not succeed is a
failed pair; it fails the requirement with a replayable counterexample and is never left
out of it.

The fixture: the two oscillators of test_campaign.py, undamped (baseline) and damped
(scenario), released from rest at r0 (0..50 mm). Each coordinate peaks at its start value,
so both releases stay within the 30 mm limit (metric ``within``) exactly when r0 <= 30 mm:
the pairs beyond it are failed pairs, in both scenarios at once."""

import json
from pathlib import Path

import pytest

from oisi_verif.cli import main

FIX = Path(__file__).parent / "fixtures"


def verify(tmp_path, *extra, name="out"):
    out = tmp_path / name
    code = main(
        [
            "verify",
            "--requirements",
            str(FIX / "paired_requirements"),
            "--scenarios",
            str(FIX / "scenarios"),
            "--out",
            str(out),
            "--profile",
            "ci",
            "--no-report",
            "--jobs",
            "1",
            *map(str, extra),
        ]
    )
    data = json.loads((out / "results.json").read_text())
    return code, {r["uid"]: r for r in data["requirements"]}


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    return verify(tmp_path_factory.mktemp("paired"))


def test_a_failed_pair_fails_the_requirement_with_a_replayable_counterexample(results, capsys):
    code, res = results
    r = res["PAIR-001"]
    assert code == 1
    assert r["verdict"] == "FAIL" and r["value"] is None and r["margin"] is None
    ce = r["counterexample"]
    fp = ce["failed_pair"]
    assert fp["success_metric"] == "within"
    assert fp["did_not_succeed"] == ["osc2d_damped.yml", "osc2d.yml"]
    assert fp["success"] == {"scenario": 0.0, "baseline_scenario": 0.0}
    assert ce["parameters"]["r0_mm"] > 30.0
    assert "osc2d_damped.yml" in ce["replay"] and ce["run"] == fp["run"]
    listed = [json.dumps(p["point"], sort_keys=True) for p in r["details"]["failed_pairs"]]
    assert len(listed) == len(set(listed)) >= 2  # each failed point once
    assert all(p["point"]["r0_mm"] > 30.0 for p in r["details"]["failed_pairs"])
    assert any("failed pair" in d for d in r["diagnostics"])
    # the pairs where both runs succeeded are still reported: worst case and its ratio
    assert r["worst_case"]["value"] > 5.0
    assert all(p["point"]["r0_mm"] <= 30.0 for p in r["details"]["pairs"])
    capsys.readouterr()
    assert main(ce["replay"].split()[1:]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["metrics"]["within"] == 0.0


def test_without_a_success_metric_the_same_pairs_count_by_their_ratio(results):
    r = results[1]["PAIR-002"]
    assert r["verdict"] == "PASS" and r["counterexample"] is None
    assert any(p["point"]["r0_mm"] > 30.0 for p in r["details"]["pairs"])
    assert "failed_pairs" not in r["details"]


def test_when_every_pair_succeeds_the_verdict_is_the_ratios(tmp_path, results):
    code, res = verify(tmp_path, "--set", "limit_mm=100")
    a, b = res["PAIR-001"], res["PAIR-002"]
    assert code == 0 and a["verdict"] == b["verdict"] == "PASS"
    assert a["value"] == b["value"] and a["margin"] == b["margin"] > 0.0
    assert "failed_pairs" not in a["details"]


def test_error_runs_stay_errors_not_failed_pairs(tmp_path):
    code, res = verify(tmp_path, "--set", "c_x=nan")
    r = res["PAIR-001"]
    assert r["verdict"] == "ERROR" and r["errors"] > 0
    assert r["counterexample"] is None and "failed_pairs" not in r["details"]
