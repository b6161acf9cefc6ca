"""Scenario files may extend another: the base's content with the file's sections merged in."""

import pytest

from oisi_verif.cosim.scenario import load_scenario, scenario_files
from oisi_verif.cosim.simulate import simulate
from oisi_verif.errors import ConfigError
from oisi_verif.verification.runner import file_digest, prepared

BASE = """\
name: base
system:
  step: 0.01
  stop_time: 0.5
  units:
    m1: {type: oisi.lib.oscillator, parameters: {m: 1.0, k: 4.0, x0: 1.0}}
  record: [m1.x]
metrics:
  peak: {fn: peak_abs, signal: m1.x}
"""


def _write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_a_child_changes_one_parameter_and_keeps_the_rest(tmp_path):
    _write(tmp_path, "base.yml", BASE)
    child = _write(
        tmp_path,
        "child.yml",
        "extends: base.yml\nname: child\nsystem: {units: {m1: {parameters: {k: 16.0}}}}\n",
    )
    scn = load_scenario(child)
    assert scn.name == "child"
    assert scn.raw["system"]["units"]["m1"]["parameters"] == {"m": 1.0, "k": 16.0, "x0": 1.0}
    assert scn.raw["system"]["stop_time"] == 0.5 and "metrics" in scn.raw
    assert "extends" not in scn.raw
    # the merged system runs: omega = 4 rad/s instead of 2
    r = simulate(str(child))
    assert r.final["m1.x"] == pytest.approx(__import__("math").cos(4 * 0.5), abs=0.05)


def test_null_removes_a_key_and_lists_are_replaced(tmp_path):
    _write(tmp_path, "base.yml", BASE)
    child = _write(
        tmp_path, "child.yml", "extends: base.yml\nmetrics: null\nsystem: {record: [m1.v]}\n"
    )
    raw = load_scenario(child).raw
    assert "metrics" not in raw and raw["system"]["record"] == ["m1.v"]


def test_a_chain_of_bases_and_its_digest(tmp_path):
    base = _write(tmp_path, "base.yml", BASE)
    mid = _write(tmp_path, "mid.yml", "extends: base.yml\nsystem: {stop_time: 0.2}\n")
    top = _write(tmp_path, "top.yml", "extends: mid.yml\nname: top\n")
    assert scenario_files(top) == [top.resolve(), mid.resolve(), base.resolve()]
    assert load_scenario(top).raw["system"]["stop_time"] == 0.2
    d0 = file_digest(str(top))
    assert prepared(str(top))[0].raw["system"]["units"]["m1"]["parameters"]["k"] == 4.0
    # a change in the base changes the run key's digest and what prepared() reads
    import os
    import time

    base.write_text(BASE.replace("k: 4.0", "k: 9.0"))
    st = base.stat()
    os.utime(base, (st.st_atime, st.st_mtime + 5))
    time.sleep(0.01)
    assert file_digest(str(top)) != d0
    assert prepared(str(top))[0].raw["system"]["units"]["m1"]["parameters"]["k"] == 9.0


def test_a_cycle_or_a_missing_base_is_a_file_error(tmp_path):
    _write(tmp_path, "a.yml", "extends: b.yml\n")
    _write(tmp_path, "b.yml", "extends: a.yml\n")
    with pytest.raises(ConfigError, match="cycle") as e:
        load_scenario(tmp_path / "a.yml")
    assert e.value.field == "extends"
    _write(tmp_path, "c.yml", "extends: nowhere.yml\n")
    with pytest.raises(ConfigError, match="no such scenario file") as e:
        load_scenario(tmp_path / "c.yml")
    assert e.value.field == "extends"
