"""``verify --backend fmu``: the campaign with every unit as its FMU gives the native verdicts."""

import json
from pathlib import Path

from oisi_verif.cli import main

ROOT = Path(__file__).resolve().parents[2]


def test_verify_with_fmus_gives_the_native_results(tmp_path):
    common = [
        "verify",
        "--profile",
        "ci",
        "--req",
        "OISI-001",
        "--req",
        "OISI-008",
        "--mcap",
        "none",
        "--no-report",
        "--jobs",
        "1",
        "--requirements",
        str(ROOT / "requirements"),
        "--scenarios",
        str(ROOT / "scenarios"),
    ]
    assert main(common + ["--out", str(tmp_path / "native")]) == 0
    assert main(common + ["--out", str(tmp_path / "fmu"), "--backend", "fmu"]) == 0
    native = json.loads((tmp_path / "native" / "results.json").read_text())
    fmu = json.loads((tmp_path / "fmu" / "results.json").read_text())
    assert fmu["campaign"]["backend"] == "fmu"
    for a, b in zip(native["requirements"], fmu["requirements"]):
        assert (a["uid"], a["verdict"], a["value"]) == (b["uid"], b["verdict"], b["value"])
