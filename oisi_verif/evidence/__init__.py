"""Evidence: MCAP run logs for Foxglove and compliance reports built from results.json.

- ``mcap_observer.McapObserver``: an engine observer writing one MCAP file per run;
- ``policy.log_campaign_runs``: which campaign runs are re-run and logged;
- ``report.build_reports``: report.html, summary.md, junit.xml and vcd.csv.

See ``docs/evidence.md``.
"""
