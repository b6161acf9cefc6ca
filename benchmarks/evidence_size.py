"""Evidence benchmark: size and cost of the MCAP of a 2 s run, and report build time.

    python benchmarks/evidence_size.py [--scenario FILE] [--stop-time 2.0]

1. The scenario (default: scenarios/dock_compliant.yml when it exists, else
   scenarios/vision_pbvs.yml, else the verification fixture osc2d.yml) is run for
   ``--stop-time`` seconds without and with a ``McapObserver`` (decimation 1, zstd):
   file size, messages per topic, and the wall time the logging adds.
2. The evidence test campaign (tests/evidence/fixtures, profile ci, 7 requirements) is
   run once; its runs are logged with the ``failures`` policy and ``build_reports`` is
   timed (first call including the matplotlib/jinja2 imports, then a second call).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def default_scenario() -> Path:
    for cand in (
        "scenarios/dock_compliant.yml",
        "scenarios/vision_pbvs.yml",
        "tests/verification/fixtures/scenarios/osc2d.yml",
    ):
        if (ROOT / cand).exists():
            return ROOT / cand
    raise SystemExit("no scenario found")


def bench_run(scenario: Path, stop_time: float, tmp: Path) -> dict:
    from oisi_verif.cosim.simulate import simulate
    from oisi_verif.evidence.mcap_observer import McapObserver

    simulate(scenario, stop_time=min(stop_time, 0.05))  # imports, registry, caches
    t0 = time.perf_counter()
    res = simulate(scenario, stop_time=stop_time)
    plain = time.perf_counter() - t0
    path = tmp / "run.mcap"

    class Timed(McapObserver):
        """Accumulates the wall time spent inside the observer (the logging cost, free of
        the noise of the simulation's own wall time)."""

        spent = 0.0

        def start(self, master):
            t = time.perf_counter()
            super().start(master)
            Timed.spent += time.perf_counter() - t

        def observe(self, tick, t_sim):
            t = time.perf_counter()
            super().observe(tick, t_sim)
            Timed.spent += time.perf_counter() - t

        def finish(self, master, error=None):
            t = time.perf_counter()
            super().finish(master, error)
            Timed.spent += time.perf_counter() - t

    obs = Timed(path, metadata={"scenario": scenario.name}, attachments=[scenario])
    t0 = time.perf_counter()
    simulate(scenario, stop_time=stop_time, observers=[obs])
    logged = time.perf_counter() - t0
    n = sum(obs.messages.values())
    size = path.stat().st_size
    return {
        "scenario": str(scenario.relative_to(ROOT)),
        "sim_time_s": res.sim_time_s,
        "ticks": res.steps,
        "wall_plain_s": plain,
        "wall_logged_s": logged,
        "messages": n,
        "per_topic": obs.messages,
        "bytes": size,
        "bytes_per_sim_s": size / max(res.sim_time_s, 1e-9),
        "observer_s": Timed.spent,
        "us_per_message": Timed.spent / max(n, 1) * 1e6,
    }


def bench_reports(tmp: Path) -> dict:
    import tests.cosim.units_for_tests  # noqa: F401  (test.exploder)
    import tests.evidence.units_for_tests  # noqa: F401  (test.evidence_spinner)
    from oisi_verif.cli import main
    from oisi_verif.evidence.policy import log_campaign_runs

    fx = ROOT / "tests/evidence/fixtures"
    out = tmp / "campaign"
    t0 = time.perf_counter()
    main(
        [
            "verify",
            "--requirements",
            str(fx / "requirements"),
            "--scenarios",
            str(fx / "scenarios"),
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
    t_campaign = time.perf_counter() - t0
    doc = json.loads((out / "results.json").read_text())
    t0 = time.perf_counter()
    files = log_campaign_runs(
        out, doc, "failures", fx / "scenarios", requirements_dir=fx / "requirements"
    )
    t_log = time.perf_counter() - t0
    for r in doc["requirements"]:
        r["evidence"] = files[r["uid"]]
    (out / "results.json").write_text(json.dumps(doc))
    t0 = time.perf_counter()
    from oisi_verif.evidence.report import build_reports

    paths = build_reports(out, scenarios_dir=fx / "scenarios")
    t_first = time.perf_counter() - t0
    t0 = time.perf_counter()
    build_reports(out, scenarios_dir=fx / "scenarios")
    t_second = time.perf_counter() - t0
    n_files = sum(len(v) for v in files.values())
    return {
        "requirements": len(doc["requirements"]),
        "campaign_s": t_campaign,
        "mcap_files": n_files,
        "log_runs_s": t_log,
        "report_first_s": t_first,
        "report_second_s": t_second,
        "sizes": {k: p.stat().st_size for k, p in paths.items()},
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", type=Path, default=None)
    ap.add_argument("--stop-time", type=float, default=2.0)
    ap.add_argument("--skip-report", action="store_true")
    args = ap.parse_args()
    scenario = args.scenario.resolve() if args.scenario else default_scenario()
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        r = bench_run(scenario, args.stop_time, tmp)
        print(f"MCAP of a {r['sim_time_s']:g} s run of {r['scenario']} ({r['ticks']} ticks):")
        print(
            f"  size               {r['bytes'] / 1024:.1f} KiB "
            f"({r['bytes_per_sim_s'] / 1024:.1f} KiB per simulated second)"
        )
        print(
            f"  messages           {r['messages']}  "
            + ", ".join(f"{k} {v}" for k, v in r["per_topic"].items())
        )
        print(f"  wall, no logging   {r['wall_plain_s']:.3f} s")
        print(
            f"  wall, MCAP logging {r['wall_logged_s']:.3f} s, of which "
            f"{r['observer_s']:.3f} s inside the observer "
            f"({r['us_per_message']:.1f} us per message)"
        )
        if not args.skip_report:
            b = bench_reports(tmp)
            print(
                f"Reports of the evidence fixture campaign ({b['requirements']} requirements, "
                f"{b['mcap_files']} MCAP files):"
            )
            print(f"  campaign (ci, serial)  {b['campaign_s']:.2f} s")
            print(f"  logging the runs       {b['log_runs_s']:.2f} s")
            print(f"  build_reports, first   {b['report_first_s']:.2f} s (imports included)")
            print(f"  build_reports, again   {b['report_second_s']:.2f} s")
            print(
                "  sizes                  "
                + ", ".join(f"{k} {v / 1024:.1f} KiB" for k, v in b["sizes"].items())
            )


if __name__ == "__main__":
    main()
