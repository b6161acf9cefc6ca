"""One small campaign for the evidence tests: every verdict (PASS, FAIL, ERROR,
INCONCLUSIVE), an extent with a closed-form companion, a paired requirement, and a
scenario with poses; its runs logged (policy ``failures``) and its reports built."""

import json
from pathlib import Path

import pytest

from oisi_verif.cli import main
from tests.cosim import units_for_tests as _engine_units  # noqa: F401  (test.exploder)

from . import units_for_tests  # noqa: F401  (test.evidence_spinner)

HERE = Path(__file__).resolve().parent
REQS = HERE / "fixtures" / "requirements"
SCNS = HERE / "fixtures" / "scenarios"


@pytest.fixture(scope="session")
def campaign_dir(tmp_path_factory) -> Path:
    """A verify output folder: results.json, runs.jsonl (MCAP and reports not yet)."""
    out = tmp_path_factory.mktemp("campaign")
    # --jobs 1: serial in this process, where the test units are registered
    rc = main(
        [
            "verify",
            "--requirements",
            str(REQS),
            "--scenarios",
            str(SCNS),
            "--profile",
            "ci",
            "--out",
            str(out),
            "--no-report",
            "--mcap",
            "none",
            "--jobs",
            "1",
        ]
    )
    assert rc == 1  # FAIL, ERROR and INCONCLUSIVE requirements are in the fixture
    return out


@pytest.fixture(scope="session")
def evidence_dir(campaign_dir) -> Path:
    """The campaign folder with its MCAP files (as ``verify`` will write them) and reports."""
    from oisi_verif.evidence.policy import log_campaign_runs
    from oisi_verif.evidence.report import build_reports

    doc = json.loads((campaign_dir / "results.json").read_text())
    files = log_campaign_runs(campaign_dir, doc, "failures", SCNS, requirements_dir=REQS)
    for r in doc["requirements"]:
        r["evidence"] = files[r["uid"]]
    (campaign_dir / "results.json").write_text(json.dumps(doc, indent=2))
    build_reports(campaign_dir, scenarios_dir=SCNS)
    return campaign_dir


@pytest.fixture(scope="session")
def results(evidence_dir) -> dict:
    return json.loads((evidence_dir / "results.json").read_text())
