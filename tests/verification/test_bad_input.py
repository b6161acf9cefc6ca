"""Malformed requirement and scenario files: one line naming file and field, exit 2,
and the output folder left untouched."""

import shutil
from pathlib import Path

import pytest

from oisi_verif.cli import main

FIX = Path(__file__).parent / "fixtures"


def edit(path: Path, old: str, new: str):
    text = path.read_text()
    assert old in text, (path, old)
    path.write_text(text.replace(old, new))


CASES = {
    "missing field": ("requirements/FIX-001.yml", "title: Nominal peak (analysis)\n", "", "title"),
    "wrong type": (
        "requirements/FIX-001.yml",
        "threshold: 11",
        "threshold: eleven",
        "criterion.threshold",
    ),
    "unknown metric": (
        "requirements/FIX-002.yml",
        "metric: peak_x_mm",
        "metric: peak_z_mm",
        "criterion.metric",
    ),
    "unknown scenario": (
        "requirements/FIX-002.yml",
        "scenario: osc2d.yml",
        "scenario: nope.yml",
        "verification.scenario",
    ),
    "threshold without unit": (
        "requirements/FIX-002.yml",
        ", unit: mm, quantifier: forall",
        ", quantifier: forall",
        "criterion.unit",
    ),
    "broken link": ("requirements/FIX-002.yml", "links: [FIX-001]", "links: [FIX-099]", "links[0]"),
    "yaml syntax error": ("requirements/FIX-003.yml", "text: Over", "text: [Over", "line"),
    "unknown quantifier": (
        "requirements/FIX-002.yml",
        "quantifier: forall",
        "quantifier: always",
        "criterion.quantifier",
    ),
    "unknown method": (
        "requirements/FIX-002.yml",
        "method: test",
        "method: guess",
        "verification.method",
    ),
    "bad comparator": (
        "requirements/FIX-002.yml",
        "comparator: '<='",
        "comparator: '=<'",
        "criterion.comparator",
    ),
    "incompatible units": (
        "requirements/FIX-002.yml",
        "unit: mm, quantifier: forall",
        "unit: N, quantifier: forall",
        "criterion.unit",
    ),
    "unknown metric function": (
        "scenarios/osc2d.yml",
        "fn: peak_abs",
        "fn: peakiest",
        "metrics.peak_x_mm.fn",
    ),
    "metric argument of wrong type": (
        "scenarios/osc2d.yml",
        "signal: x.x, unit: mm}",
        "signal: 3, unit: mm}",
        "metrics.peak_x_mm.signal",
    ),
    "space range reversed": (
        "scenarios/osc2d.yml",
        "range: [0.0, 50.0]",
        "range: [50.0, 0.0]",
        "space.r0_mm.range",
    ),
    "binding to a missing parameter": (
        "scenarios/osc2d.yml",
        "to: [mon.limit]",
        "to: [mon.limmit]",
        "parameters.limit_mm.to",
    ),
    "unknown pair success metric": (
        "requirements/FIX-005.yml",
        "quantifier: paired_ratio}",
        "quantifier: paired_ratio, pair_success: landed}",
        "criterion.pair_success",
    ),
    "pair success outside a paired ratio": (
        "requirements/FIX-002.yml",
        "quantifier: forall}",
        "quantifier: forall, pair_success: within}",
        "criterion.pair_success",
    ),
    "unknown extent dimension": (
        "requirements/FIX-004.yml",
        "radius: r0_mm",
        "radius: r_mm",
        "criterion.extent.radius",
    ),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_malformed_input_is_one_line_exit_2_and_touches_nothing(tmp_path, capsys, case):
    shutil.copytree(FIX, tmp_path / "fx")
    rel, old, new, field = CASES[case]
    edit(tmp_path / "fx" / rel, old, new)
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("previous results")
    code = main(
        [
            "verify",
            "--requirements",
            str(tmp_path / "fx/requirements"),
            "--scenarios",
            str(tmp_path / "fx/scenarios"),
            "--out",
            str(out),
            "--profile",
            "ci",
        ]
    )
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert Path(rel).name in err and field in err, err
    assert sorted(p.name for p in out.iterdir()) == ["keep.txt"]


def test_duplicated_uid(tmp_path, capsys):
    shutil.copytree(FIX, tmp_path / "fx")
    shutil.copy(tmp_path / "fx/requirements/FIX-001.yml", tmp_path / "fx/requirements/FIX-01.yml")
    code = main(
        [
            "verify",
            "--requirements",
            str(tmp_path / "fx/requirements"),
            "--scenarios",
            str(tmp_path / "fx/scenarios"),
            "--out",
            str(tmp_path / "o"),
        ]
    )
    err = capsys.readouterr().err
    assert code == 2 and "duplicated UID" in err and not (tmp_path / "o").exists()


def test_unknown_set_name_and_unknown_req(tmp_path, capsys):
    args = [
        "verify",
        "--requirements",
        str(FIX / "requirements"),
        "--scenarios",
        str(FIX / "scenarios"),
        "--out",
        str(tmp_path / "o"),
    ]
    assert main(args + ["--set", "R_o_mm=40"]) == 2
    assert "R_o_mm" in capsys.readouterr().err
    assert main(args + ["--req", "FIX-999"]) == 2
    assert "FIX-999" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()
