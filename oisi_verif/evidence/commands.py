"""``oisi-verif report DIR``: rebuild report.html, summary.md, junit.xml and vcd.csv from
DIR/results.json (and the MCAP files in DIR/mcap)."""

from __future__ import annotations

import sys
from pathlib import Path


def add_commands(sub) -> None:
    p = sub.add_parser("report", help="rebuild the reports of a verify output folder")
    p.add_argument("dir", metavar="DIR", help="folder holding results.json")
    p.add_argument(
        "--scenarios",
        metavar="DIR",
        help="scenario folder, to describe each scenario space (default: found "
        "from the replay commands, else the project's scenarios/)",
    )
    p.set_defaults(func=cmd_report)


def cmd_report(args) -> int:
    from .report import build_reports

    paths = build_reports(Path(args.dir), scenarios_dir=args.scenarios)
    for name, path in paths.items():
        sys.stdout.write(f"{name:12s} {path}\n")
    return 0
