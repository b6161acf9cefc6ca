"""A unit's ``period`` (sampled-data units keep their rate when the base step changes), and
the master's slice copies of vector connections."""

import copy

import pytest

import tests.cosim.units_for_tests  # noqa: F401  (registers test.step_logger)
from oisi_verif.cosim.master import _runs
from oisi_verif.cosim.scenario import load_scenario
from oisi_verif.cosim.simulate import prepare
from oisi_verif.errors import ConfigError
from oisi_verif.verification.runner import Task, run_task

BASE = {
    "name": "period",
    "system": {
        "step": 0.001,
        "stop_time": 0.01,
        "units": {
            "fast": {"type": "test.step_logger"},
            "slow": {"type": "test.step_logger", "period": 0.002},
        },
        "connections": [{"from": "fast.y", "to": "slow.u"}],
    },
}


def _with(**units):
    raw = copy.deepcopy(BASE)
    raw["system"]["units"]["slow"].update(units)
    return raw


def test_period_sets_the_step_multiple_and_follows_the_base_step():
    _, master, _ = prepare(load_scenario(copy.deepcopy(BASE), source="<t>"))
    assert master.system.entries["slow"].step_multiple == 2
    raw = copy.deepcopy(BASE)
    raw["system"]["step"] = 0.0005
    _, master, _ = prepare(load_scenario(raw, source="<t>"))
    assert master.system.entries["slow"].step_multiple == 4
    master.run()
    log = master.system.entries["slow"].unit.log
    assert [round(h, 12) for _, h, _ in log] == [0.002] * 5


@pytest.mark.parametrize(
    "spec,field,text",
    [
        ({"period": 0.0015}, "system.units.slow.period", "whole multiple"),
        ({"period": -1.0}, "system.units.slow.period", "positive"),
        ({"period": "fast"}, "system.units.slow.period", "positive"),
        ({"period": 0.002, "step_multiple": 2}, "system.units.slow", "not both"),
    ],
)
def test_a_bad_period_names_the_field(spec, field, text):
    raw = copy.deepcopy(BASE)
    raw["system"]["units"]["slow"] = {"type": "test.step_logger", **spec}
    with pytest.raises(ConfigError) as err:
        load_scenario(raw, source="bad.yml")
    assert err.value.field == field and text in str(err.value)
    assert "bad.yml" in str(err.value)


def test_halving_the_base_step_keeps_a_period_unit_at_its_rate(tmp_path):
    """The convergence check halves the base step; a unit with a period keeps it."""
    import yaml

    raw = copy.deepcopy(BASE)
    raw["metrics"] = {
        "n_slow": {"fn": "final", "signal": "slow.y"},
        "n_fast": {"fn": "final", "signal": "fast.y"},
    }
    path = tmp_path / "p.yml"
    path.write_text(yaml.safe_dump(raw))
    full = run_task(Task(str(path), {}, 0, 1.0, {}))
    half = run_task(Task(str(path), {}, 0, 0.5, {}))
    assert full["metrics"]["n_slow"] == half["metrics"]["n_slow"] == 5
    assert (full["metrics"]["n_fast"], half["metrics"]["n_fast"]) == (10, 20)


def test_consecutive_plain_copies_merge_into_slices_with_the_same_effect():
    src, dst = list(range(10)), [None] * 10
    other = [100, 101]
    plain = [
        (src, 3, dst, 0),
        (src, 4, dst, 1),
        (src, 5, dst, 2),  # a run of 3
        (src, 9, dst, 7),  # alone
        (other, 0, dst, 8),
        (other, 1, dst, 9),  # another source
        (src, 7, dst, 5),
    ]  # not consecutive
    runs = _runs(plain)
    slices = [r for r in runs if isinstance(r[1], slice)]
    assert len(slices) == 2 and len(runs) == 4
    expect = [None] * 10
    for sv, si, _dv, di in plain:
        expect[di] = sv[si]
    for sv, si, dv, di in runs:
        dv[di] = sv[si]
    assert dst == expect
