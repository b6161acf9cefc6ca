"""The error study: summary contract, fusion against single camera, the CLI."""

import argparse
import json

import pytest

from oisi_verif.errors import ConfigError
from oisi_verif.vision import study
from oisi_verif.vision.commands import cmd_vision_study

SMALL = study.StudyConfig(
    distances=(0.15, 0.3, 0.45),
    laterals=((0.0, 0.0), (0.03, 0.0)),
    tilts=((0.0, "x"), (25.0, "y")),
    led=(True, False),
    repeats=1,
    seed=4,
)


@pytest.fixture(scope="module")
def small_summary():
    return study.summarize(study.run_study(SMALL))


def test_summary_has_the_documented_keys(small_summary):
    s = small_summary
    assert s["cases"] == SMALL.n_cases == 24
    for key in ("fused", "single"):
        assert set(s[key]) >= {"mean_mm", "p95_mm", "max_mm", "rot_mean_deg"}
    assert {"fused", "single", "criterion"} <= set(s["envelope_below_2mm"])
    assert s["frames_per_second"] > 0
    assert [r["distance_m"] for r in s["by_distance"]] == [0.15, 0.3, 0.45]


def test_led_off_in_the_dark_is_never_valid_and_led_on_always_is(small_summary):
    assert small_summary["detection_rate"] == {"led_on": 1.0, "led_off": 0.0}


def test_fusion_is_not_worse_than_a_single_camera(small_summary):
    f, s = small_summary["fused"], small_summary["single"]
    assert f["mean_mm"] <= s["mean_mm"] and f["p95_mm"] <= s["p95_mm"]
    assert f["max_mm"] <= s["max_mm"]
    assert f["rot_mean_deg"] <= s["rot_mean_deg"]


def test_single_camera_error_grows_with_distance(small_summary):
    means = [r["single"]["mean_mm"] for r in small_summary["by_distance"]]
    assert means[0] < means[1] < means[2]


@pytest.mark.slow
def test_default_study_fusion_not_worse_than_single_camera():
    s = study.summarize(study.run_study(study.default_config()))
    assert s["fused"]["mean_mm"] <= s["single"]["mean_mm"]
    assert s["fused"]["p95_mm"] <= s["single"]["p95_mm"]
    assert s["fused"]["max_mm"] <= s["single"]["max_mm"]
    assert s["detection_rate"]["led_off"] == 0.0


def test_cli_writes_json_and_plot(monkeypatch, tmp_path, capsys):
    tiny = study.StudyConfig(
        distances=(0.2, 0.4), laterals=((0.0, 0.0),), tilts=((0.0, "x"),), led=(True,), repeats=1
    )
    monkeypatch.setattr(study, "default_config", lambda seed=0: tiny)
    png = tmp_path / "err.png"
    rc = cmd_vision_study(argparse.Namespace(json=True, plot=str(png), seed=2, full=False))
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    assert out["cases"] == 2 and out["fused"]["max_mm"] < 2.0
    assert png.stat().st_size > 10_000


def test_cli_rejects_a_plot_name_that_is_not_png():
    with pytest.raises(ConfigError, match="--plot"):
        cmd_vision_study(argparse.Namespace(json=False, plot="x.jpg", seed=0, full=False))
