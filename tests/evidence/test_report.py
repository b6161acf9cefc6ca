"""The reports built from results.json: JUnit XML read by a real JUnit parser, the
compliance matrix, the pull-request summary, and the HTML report in headless Chromium."""

import base64
import csv
import io
import re
import shutil
import subprocess
from html.parser import HTMLParser

import numpy as np
import pytest

from oisi_verif.cli import main

VERDICTS = {
    "EV-001": "PASS",
    "EV-002": "PASS",
    "EV-003": "FAIL",
    "EV-004": "PASS",
    "EV-005": "INCONCLUSIVE",
    "EV-006": "ERROR",
    "EV-007": "PASS",
}


def test_campaign_fixture_has_every_verdict(results):
    assert {r["uid"]: r["verdict"] for r in results["requirements"]} == VERDICTS


def test_junit_has_one_case_per_requirement_with_failures_errors_and_properties(
    evidence_dir, results
):
    from junitparser import Error, Failure
    from junitparser.xunit2 import JUnitXml

    xml = JUnitXml.fromfile(str(evidence_dir / "junit.xml"))
    suites = list(xml)
    assert len(suites) == 1
    cases = {c.name.split(":")[0]: c for c in suites[0]}
    assert set(cases) == set(VERDICTS)
    assert suites[0].tests == 7 and suites[0].failures == 2 and suites[0].errors == 1
    kinds = {uid: [type(x).__name__ for x in c.result] for uid, c in cases.items()}
    assert kinds == {
        "EV-001": [],
        "EV-002": [],
        "EV-003": ["Failure"],
        "EV-004": [],
        "EV-005": ["Failure"],
        "EV-006": ["Error"],
        "EV-007": [],
    }
    fail = cases["EV-003"].result[0]
    assert isinstance(fail, Failure) and fail.type == "FAIL"
    assert "replay: oisi-verif simulate" in fail.text
    assert cases["EV-005"].result[0].type == "INCONCLUSIVE"
    assert isinstance(cases["EV-006"].result[0], Error)
    assert cases["EV-001"].is_passed and not cases["EV-003"].is_passed
    props = {p.name: p.value for p in cases["EV-003"].properties()}
    r3 = next(r for r in results["requirements"] if r["uid"] == "EV-003")
    assert float(props["margin"]) == r3["margin"] == pytest.approx(-10.0)
    assert props["method"] == "test" and int(props["runs"]) == r3["runs"]
    assert props["unit"] == "mm" and "mcap/EV-003-counterexample.mcap" in props["evidence"]


def test_vcd_lists_every_requirement_with_method_verdict_margin_and_evidence(evidence_dir):
    rows = list(csv.DictReader(io.StringIO((evidence_dir / "vcd.csv").read_text())))
    assert [r["UID"] for r in rows] == list(VERDICTS)
    row = {r["UID"]: r for r in rows}
    assert row["EV-003"]["verdict"] == "FAIL" and float(row["EV-003"]["margin"]) == -10.0
    assert row["EV-002"]["method"] == "test" and row["EV-001"]["method"] == "analysis"
    assert row["EV-003"]["text"].endswith("below 40 mm.")
    assert row["EV-003"]["evidence"].split("; ") == [
        "mcap/EV-003-worst.mcap",
        "mcap/EV-003-counterexample.mcap",
        "results.json#EV-003",
    ]


def test_summary_fits_a_pull_request_comment_and_says_how_to_replay(evidence_dir):
    md = (evidence_dir / "summary.md").read_text()
    assert len(md) < 65_536 and md.count("\n") < 60
    assert md.startswith("### oisi-verif: 1 ERROR, 1 FAIL, 1 INCONCLUSIVE, 4 PASS")
    assert re.search(r"\| EV-003 \| ❌ FAIL \| -10 mm \|", md)
    assert "--set r0_mm=" in md  # the counterexample's replay command


def test_report_command_rebuilds_the_files(evidence_dir, capsys):
    (evidence_dir / "summary.md").unlink()
    assert main(["report", str(evidence_dir)]) == 0
    assert (evidence_dir / "summary.md").exists()
    assert "report.html" in capsys.readouterr().out


def test_report_command_without_results_is_a_bad_input(tmp_path, capsys):
    assert main(["report", str(tmp_path)]) == 2
    assert "results.json" in capsys.readouterr().err


class _Dom(HTMLParser):
    """Summary-table rows, plot images and the body's self-check attribute."""

    def __init__(self):
        super().__init__()
        self.rows, self.imgs, self.body = [], [], {}
        self._in_table = self._in_row = False
        self._cell = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "body":
            self.body = a
        if tag == "table" and a.get("id") == "summary-table":
            self._in_table = True
        if self._in_table and tag == "tr":
            self._in_row = True
            self.rows.append([])
        if self._in_row and tag == "td":
            self._cell = ""
        if tag == "img" and "plot" in (a.get("class") or ""):
            self.imgs.append(a)

    def handle_endtag(self, tag):
        if tag == "table":
            self._in_table = False
        if tag == "tr":
            self._in_row = False
        if tag == "td" and self._cell is not None:
            self.rows[-1].append(self._cell.strip())
            self._cell = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data


def _chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def _run_chromium(exe, tmp_path, *args):
    cmd = [
        exe,
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--no-first-run",
        f"--user-data-dir={tmp_path / 'profile'}",
        *args,
    ]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120)


def test_html_report_renders_in_headless_chromium_with_table_and_plots(evidence_dir, tmp_path):
    exe = _chromium()
    if exe is None:
        pytest.skip(
            "chromium not installed (Debian: apt-get install chromium); the HTML "
            "report is not rendered by a browser in this run"
        )
    url = (evidence_dir / "report.html").as_uri()
    dom = _run_chromium(exe, tmp_path, "--virtual-time-budget=5000", "--dump-dom", url)
    assert dom.returncode == 0, dom.stderr[-2000:]
    parsed = _Dom()
    parsed.feed(dom.stdout)
    # the summary table: one row per requirement (UID, title, method, verdict, margin, runs)
    body_rows = [r for r in parsed.rows if r]
    assert [r[0] for r in body_rows] == list(VERDICTS)
    assert {r[0]: r[3] for r in body_rows} == VERDICTS
    assert {r[0]: r[4] for r in body_rows}["EV-003"] == "-10 mm"
    # every plot is an embedded PNG the browser decoded (the page's own load-time check)
    assert len(parsed.imgs) >= 8
    decoded, total = parsed.body.get("data-plots-decoded", "0/0").split("/")
    assert int(total) == len(parsed.imgs) and int(decoded) == int(total)
    for img in parsed.imgs:
        assert img["src"].startswith("data:image/png;base64,")
        assert base64.b64decode(img["src"].split(",", 1)[1])[:8] == b"\x89PNG\r\n\x1a\n"
    alts = " ".join(i["alt"] for i in parsed.imgs)
    assert "Tolerance boundary" in alts and "both scenarios" in alts and "Margin" in alts
    # the screenshot is not blank: the table and the plots put ink on the page
    shot = tmp_path / "report.png"
    res = _run_chromium(
        exe, tmp_path, f"--screenshot={shot}", "--window-size=1200,3000", "--hide-scrollbars", url
    )
    assert res.returncode == 0 and shot.exists(), res.stderr[-2000:]
    import matplotlib.image as mpimg

    px = mpimg.imread(str(shot))[..., :3]
    assert px.shape[:2] == (3000, 1200)
    assert float(px.std()) > 0.05
    ink = (px.mean(axis=2) < 0.5).mean()  # dark pixels: text, lines, plot axes
    colour = (np.ptp(px, axis=2) > 0.25).mean()  # saturated pixels: verdict cells, curves
    assert ink > 0.005 and colour > 0.001
