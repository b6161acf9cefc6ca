"""Metric functions on hand-made signals."""

import math

import numpy as np
import pytest

from oisi_verif.errors import ConfigError
from oisi_verif.verification.metrics import compute_all, parse_metrics

T = np.linspace(0.0, 1.0, 11)
SIG = {
    "f": np.array([0, 1, -5, 2, 0, 0, 0, 3, 0, 0, 0], float),
    "flag": np.array([0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1], float),
    "never": np.zeros(11),
    "x": np.full(11, 0.003),
    "y": np.full(11, 0.004),
}
UNITS = {"f": "N", "x": "m", "y": "m"}


def run(spec):
    return compute_all(parse_metrics(spec, "<test>"), T, SIG, UNITS)


def test_peaks_windows_and_events():
    m = run(
        {
            "p": {"fn": "peak_abs", "signal": "f"},
            "after": {"fn": "peak_abs", "signal": "f", "start_when": "flag"},
            "impact": {"fn": "peak_abs", "signal": "f", "start_when": "flag", "duration_s": 0.1},
            "t": {"fn": "time_to", "signal": "flag", "above": 0.5},
            "t_never": {"fn": "time_to", "signal": "never", "above": 0.5},
            "empty": {
                "fn": "peak_abs",
                "signal": "f",
                "start_when": "never",
                "empty_value": math.inf,
            },
        }
    )
    assert m["p"] == 5.0 and m["after"] == 3.0 and m["impact"] == 2.0
    assert m["t"] == pytest.approx(0.3) and m["t_never"] == math.inf and m["empty"] == math.inf


def test_norm_with_unit_conversion_and_all_of():
    m = run(
        {
            "lat_mm": {"fn": "norm", "signals": ["x", "y"], "unit": "mm"},
            "docked": {"fn": "success", "signal": "flag"},
            "ok": {"fn": "all_of", "conditions": ["docked", {"lat_mm": {"below": 5.5}}]},
            "not_ok": {"fn": "all_of", "conditions": ["docked", {"lat_mm": {"below": 4.5}}]},
        }
    )
    assert m["lat_mm"] == pytest.approx(5.0)
    assert m["ok"] == 1.0 and m["not_ok"] == 0.0


def test_a_unit_of_another_dimension_is_an_error():
    with pytest.raises(ConfigError, match="cannot convert"):
        run({"bad": {"fn": "peak", "signal": "f", "unit": "mm"}})


def test_all_of_with_an_unknown_metric_is_an_error():
    with pytest.raises(ConfigError, match="unknown metric"):
        run({"ok": {"fn": "all_of", "conditions": ["nope"]}})


def test_simulate_records_the_scenarios_list_and_the_signals_its_metrics_need(tmp_path, capsys):
    import json

    import yaml

    from oisi_verif.cli import main

    spec = {
        "name": "m",
        "system": {
            "step": 0.01,
            "stop_time": 0.1,
            "record": "outputs",
            "units": {
                "a": {"type": "oisi.lib.oscillator", "parameters": {"k": 4.0, "x0": 0.1}},
                "mon": {"type": "oisi.lib.norm_monitor"},
            },
            "connections": [{"from": "a.x", "to": "mon.u1"}],
        },
        "metrics": {"x0_mm": {"fn": "initial", "signal": "a.x", "unit": "mm"}},
    }
    p = tmp_path / "s.yml"
    p.write_text(yaml.safe_dump(spec))
    assert main(["simulate", str(p), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert {"a.x", "a.xd", "a.f_c", "mon.norm", "mon.peak", "mon.ok"} <= set(out["final"])
    assert out["metrics"]["x0_mm"] == pytest.approx(100.0)
