"""The evidence step of ``verify``: MCAP logs of the selected runs, then the reports.

``write_evidence`` is the evidence plug-in of the verification layer
(``oisi_verif.verification.api.evidence_writer``): the campaign hands it the finished
result, it logs the runs the ``mcap`` policy selects (``policy.py``), writes the MCAP
files into each requirement's ``evidence``, rewrites ``results.json`` and builds
report.html, summary.md, junit.xml and vcd.csv (``report.py``) unless ``report`` is false.
"""

from __future__ import annotations

from pathlib import Path

from ..verification.results import CampaignResult


def write_evidence(
    out: Path,
    result: CampaignResult,
    *,
    mcap: str = "failures",
    scenarios_dir: Path | None = None,
    requirements_dir: Path | None = None,
    jobs: int = 2,
    report: bool = True,
) -> CampaignResult:
    from .policy import log_campaign_runs
    from .report import build_reports

    out = Path(out)
    files = log_campaign_runs(
        out,
        result,
        policy=mcap,
        scenarios_dir=scenarios_dir,
        requirements_dir=requirements_dir,
        jobs=jobs,
    )
    result = result.with_evidence(files)
    result.write(out / "results.json")
    if report:
        build_reports(out, scenarios_dir=scenarios_dir)
    return result
