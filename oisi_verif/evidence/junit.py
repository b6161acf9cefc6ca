"""``junit.xml``: one test case per requirement, so a CI test view lists requirements.

Mapping of verdicts (chosen to agree with ``verify``'s exit code, which is 1 for every
verdict but PASS, so that a red build always shows a red test):

- PASS: a passing test case;
- FAIL: a ``<failure type="FAIL">`` with the criterion, value, margin and replay command;
- ERROR: an ``<error type="ERROR">`` (runs raised or diverged: nothing can be claimed);
- INCONCLUSIVE: a ``<failure type="INCONCLUSIVE">``: |margin| is below the criterion's
  resolution, neither compliance nor violation is shown. ``<skipped>`` was rejected:
  CI views hide skipped tests and count them as green while the build fails.

Each test case carries ``<properties>`` (margin, value, threshold, unit, method,
quantifier, runs, errors, verdict, evidence files): the ``<properties>`` element inside a
``<testcase>`` as pytest's ``record_property`` writes it and JUnit consumers (Jenkins,
GitLab, junitparser's xunit2 reader) read it. ``time`` is the requirement's wall time.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any, Mapping

from .plots import _num

SUITE = "oisi-verif"


def _s(x: Any) -> str:
    if x is None:
        return ""
    return repr(x) if isinstance(x, float) else str(x)


def junit_tree(doc: Mapping[str, Any], evidence: Mapping[str, list[dict]] | None = None
               ) -> ET.ElementTree:
    reqs = doc["requirements"]
    camp = doc.get("campaign") or {}
    timing = camp.get("timing_s") or {}
    n_fail = sum(r["verdict"] in ("FAIL", "INCONCLUSIVE") for r in reqs)
    n_err = sum(r["verdict"] == "ERROR" for r in reqs)
    total = sum((_num(timing.get(r["uid"])) or 0.0) for r in reqs)
    root = ET.Element("testsuites", name=SUITE, tests=str(len(reqs)), failures=str(n_fail),
                      errors=str(n_err), time=f"{total:.3f}")
    suite = ET.SubElement(root, "testsuite", name=f"{SUITE} requirements",
                          tests=str(len(reqs)), failures=str(n_fail), errors=str(n_err),
                          skipped="0", time=f"{total:.3f}",
                          timestamp=str(camp.get("started", "")))
    props = ET.SubElement(suite, "properties")
    for k in ("profile", "seed", "version", "executor", "workers", "runs_executed"):
        if k in camp:
            ET.SubElement(props, "property", name=k, value=_s(camp[k]))
    for r in reqs:
        uid = r["uid"]
        unit = r.get("unit") or ""
        case = ET.SubElement(suite, "testcase",
                             classname=f"requirements.{r.get('method') or 'unknown'}",
                             name=f"{uid}: {r.get('title', '')}",
                             time=f"{(_num(timing.get(uid)) or 0.0):.3f}")
        cp = ET.SubElement(case, "properties")
        files = [e["file"] for e in (evidence or {}).get(uid, [])]
        for k, v in (("uid", uid), ("verdict", r["verdict"]), ("margin", r.get("margin")),
                     ("value", r.get("value")), ("threshold", r.get("threshold")),
                     ("comparator", r.get("comparator")), ("unit", unit),
                     ("method", r.get("method")), ("quantifier", r.get("quantifier")),
                     ("runs", r.get("runs")), ("errors", r.get("errors")),
                     ("criterion", r.get("criterion")), ("evidence", "; ".join(files))):
            ET.SubElement(cp, "property", name=k, value=_s(v))
        cx = r.get("counterexample") or r.get("worst_case") or {}
        body = [f"{r.get('criterion', '')}: value {_s(r.get('value'))} {unit}, margin "
                f"{_s(r.get('margin'))} {unit} over {r.get('runs', 0)} runs"]
        if cx.get("replay"):
            body.append(f"replay: {cx['replay']}")
        body += list(r.get("diagnostics") or [])[:10]
        text = "\n".join(body)
        v = r["verdict"]
        if v == "FAIL":
            ET.SubElement(case, "failure", type="FAIL",
                          message=f"margin {_s(r.get('margin'))} {unit} < 0").text = text
        elif v == "INCONCLUSIVE":
            ET.SubElement(case, "failure", type="INCONCLUSIVE",
                          message=f"|margin| {_s(r.get('margin'))} {unit} below the "
                                  "criterion's resolution").text = text
        elif v == "ERROR":
            ET.SubElement(case, "error", type="ERROR",
                          message=f"{r.get('errors', 0)} run(s) failed; nothing can be "
                                  "claimed").text = text
        out = [f"{r.get('text', '')}", text]
        ET.SubElement(case, "system-out").text = "\n".join(out)
    ET.indent(root)
    return ET.ElementTree(root)


def write_junit(path: Path, doc, evidence=None) -> None:
    junit_tree(doc, evidence).write(path, encoding="utf-8", xml_declaration=True)
