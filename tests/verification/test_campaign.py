"""The campaign on a fixture document whose answers are known in closed form.

The fixture: two undamped orthogonal oscillators released from rest at radius r0
(0..50 mm, any angle). Each coordinate peaks at its start value, so the peak radius
is r0, the X peak is r0 |cos(angle)|, and the region whose peak stays within 30 mm
has radius exactly 30 mm.
"""

import json
import shutil
from pathlib import Path

import pytest

from oisi_verif.cli import main

FIX = Path(__file__).parent / "fixtures"


def verify(tmp_path, *extra, name="out", req=FIX / "requirements", scn=FIX / "scenarios"):
    out = tmp_path / name
    code = main(
        [
            "verify",
            "--requirements",
            str(req),
            "--scenarios",
            str(scn),
            "--out",
            str(out),
            "--profile",
            "ci",
            "--no-report",
            *map(str, extra),
        ]
    )
    return code, out


@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("campaign")
    code, out = verify(tmp, "--jobs", "1")
    data = json.loads((out / "results.json").read_text())
    return code, out, data, {r["uid"]: r for r in data["requirements"]}


def test_results_json_has_the_documented_shape(campaign):
    code, _, data, _ = campaign
    assert code == 1  # FIX-003 fails on purpose
    assert {"profile", "seed", "started", "wall_time_s", "version"} <= set(data["campaign"])
    for r in data["requirements"]:
        assert {
            "uid",
            "title",
            "method",
            "verdict",
            "margin",
            "unit",
            "threshold",
            "runs",
            "worst_case",
            "counterexample",
        } <= set(r)
        assert r["verdict"] in ("PASS", "FAIL", "ERROR", "INCONCLUSIVE")


def test_value_margin_is_threshold_minus_value(campaign):
    r = campaign[3]["FIX-001"]
    assert (
        r["verdict"] == "PASS"
        and r["value"] == pytest.approx(10.0)
        and r["margin"] == pytest.approx(1.0)
    )


def test_forall_finds_the_worst_corner(campaign):
    r = campaign[3]["FIX-002"]
    assert r["verdict"] == "PASS" and r["margin"] == pytest.approx(10.0)
    assert r["worst_case"]["parameters"]["r0_mm"] == pytest.approx(50.0)


def test_failing_forall_has_a_shrunk_counterexample_that_replays(campaign, capsys):
    r = campaign[3]["FIX-003"]
    assert r["verdict"] == "FAIL" and r["unit"] == "m" and r["margin"] == pytest.approx(-0.01)
    ce = r["counterexample"]
    assert 40.0 < ce["parameters"]["r0_mm"] < 50.0  # shrunk from the 50 mm corner
    argv = ce["replay"].split()[1:]
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["metrics"]["peak_r_mm"] == pytest.approx(ce["parameters"]["r0_mm"])


def test_extent_matches_the_closed_form_radius(campaign):
    r = campaign[3]["FIX-004"]
    assert r["verdict"] == "PASS"
    assert 30.0 - 0.25 - 1e-9 <= r["value"] <= 30.0
    assert len(r["details"]["boundary"]) == 8


def test_paired_ratio_uses_common_points_and_leaves_out_undefined_pairs(campaign):
    r = campaign[3]["FIX-005"]
    assert r["verdict"] == "PASS" and r["value"] > 5.0
    assert any("undefined" in d for d in r["diagnostics"])


def test_percentile_and_convergence(campaign):
    res = campaign[3]
    assert res["FIX-006"]["verdict"] == "PASS" and res["FIX-006"]["value"] <= 50.0
    conv = res["FIX-007"]
    assert conv["verdict"] == "PASS" and 0.0 <= conv["value"] < 1.0
    assert set(conv["details"]["changes_percent"]) >= {"FIX-004@step"}


def _requirements_only(out):
    data = json.loads((out / "results.json").read_text())
    return json.dumps(data["requirements"], sort_keys=True), data["campaign"]


def test_same_seed_same_results_with_one_or_two_jobs(campaign, tmp_path):
    ref, _ = _requirements_only(campaign[1])
    _, out = verify(tmp_path, "--jobs", "2")
    assert _requirements_only(out)[0] == ref


def test_another_seed_explores_other_points(campaign, tmp_path):
    ref, _ = _requirements_only(campaign[1])
    _, out = verify(tmp_path, "--jobs", "1", "--seed", "7")
    assert _requirements_only(out)[0] != ref


def test_same_results_on_a_dask_cluster(campaign, tmp_path):
    distributed = pytest.importorskip("distributed")
    ref, _ = _requirements_only(campaign[1])
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        _, out = verify(tmp_path, "--scheduler", cluster.scheduler_address)
    text, camp = _requirements_only(out)
    assert camp["executor"] == "dask"
    assert text == ref


def test_resume_reruns_nothing_that_finished(campaign, tmp_path):
    ref, ref_camp = _requirements_only(campaign[1])
    out = tmp_path / "resumed"
    shutil.copytree(campaign[1], out)
    lines = (out / "runs.jsonl").read_text().splitlines()
    kept = len(lines) // 2
    # an interruption: half the runs on disk, the last one cut mid-line, no results.json
    (out / "runs.jsonl").write_text("\n".join(lines[:kept]) + "\n" + lines[kept][:20])
    (out / "results.json").unlink()
    code, _ = verify(tmp_path, "--jobs", "1", "--resume", name="resumed")
    text, camp = _requirements_only(out)
    assert text == ref
    assert camp["runs_executed"] == ref_camp["runs_executed"] - kept
    assert camp["runs_reused"] >= kept


def test_broken_design_override_flips_the_verdict_and_fails_the_gate(campaign, tmp_path, capsys):
    _, out = verify(tmp_path, "--jobs", "1", "--set", "limit_mm=20")
    data = {r["uid"]: r for r in json.loads((out / "results.json").read_text())["requirements"]}
    assert data["FIX-004"]["verdict"] == "FAIL"
    ce = data["FIX-004"]["counterexample"]
    assert ce is not None and "--set limit_mm=20" in ce["replay"]
    assert 20.0 < abs(ce["parameters"]["r0_mm"]) <= 25.0 + 1e-9
    capsys.readouterr()
    code = main(
        [
            "gate",
            "--baseline",
            str(campaign[1] / "results.json"),
            "--current",
            str(out / "results.json"),
        ]
    )
    text = capsys.readouterr().out
    assert code == 1 and "REGRESSION" in text and "FIX-004" in text


def test_gate_passes_against_itself_and_on_improvement(campaign, tmp_path, capsys):
    base = campaign[1] / "results.json"
    assert main(["gate", "--baseline", str(base), "--current", str(base)]) == 0
    data = json.loads(base.read_text())
    for r in data["requirements"]:
        if r["uid"] == "FIX-003":
            r["verdict"], r["margin"] = "PASS", 0.001
    better = tmp_path / "better.json"
    better.write_text(json.dumps(data))
    assert main(["gate", "--baseline", str(base), "--current", str(better)]) == 0
    assert "improved" in capsys.readouterr().out


def test_gate_fails_on_a_shrunk_margin_beyond_tolerance(campaign, tmp_path):
    base = campaign[1] / "results.json"
    data = json.loads(base.read_text())
    for r in data["requirements"]:
        if r["uid"] == "FIX-002":
            r["margin"] = r["margin"] * 0.9  # 10 % smaller, still PASS
    cur = tmp_path / "cur.json"
    cur.write_text(json.dumps(data))
    assert main(["gate", "--baseline", str(base), "--current", str(cur)]) == 1
    assert (
        main(["gate", "--baseline", str(base), "--current", str(cur), "--margin-tolerance", "0.2"])
        == 0
    )


def test_the_document_loads_with_doorstop_itself():
    from doorstop.core.document import Document

    doc = Document(str(FIX / "requirements"))
    assert doc.prefix == "FIX"
    items = {str(i.uid): i for i in doc.items}
    assert len(items) == 7
    assert items["FIX-004"].get("criterion")["quantifier"] == "extent"
    assert [str(x) for x in items["FIX-002"].links] == ["FIX-001"]
