"""Discretisations a convergence check refines: the base step and the scenario's own
``discretisation`` sections (factors on unit parameters, e.g. a sample spacing)."""

from pathlib import Path

import pytest
import yaml

from oisi_verif.cosim.scenario import load_scenario
from oisi_verif.errors import ConfigError
from oisi_verif.verification.runner import Task, discretisation, refined_values, run_task

FIX = Path(__file__).parent / "fixtures" / "scenarios"


def _with_section(tmp_path, section):
    raw = yaml.safe_load((FIX / "osc2d.yml").read_text())
    raw["discretisation"] = section
    p = tmp_path / "osc2d.yml"
    p.write_text(yaml.safe_dump(raw))
    return p


def test_a_refined_run_multiplies_the_named_parameters(tmp_path):
    p = _with_section(tmp_path, {"stiffer": {"x.k": 4.0}, "step": {"y.k": 1.0}})
    scn = load_scenario(p)
    assert discretisation(scn, "stiffer") == {"x.k": 4.0}
    # the scenario's value (x.k = 40) times the factor; an override wins over the file
    assert refined_values(scn, "stiffer", {}) == {"x.k": 160.0}
    assert refined_values(scn, "stiffer", {"x.k": 10.0}) == {"x.k": 40.0}
    base = run_task(Task(str(p), {"r0_mm": 20.0}, 0))
    fine = run_task(Task(str(p), {"r0_mm": 20.0}, 0, refine="stiffer"))
    assert base["status"] == fine["status"] == "ok"
    assert base["key"] != fine["key"]
    # a stiffer x oscillates faster: its RMS over 1 s changes, its peak does not
    assert fine["metrics"]["peak_x_mm"] == pytest.approx(base["metrics"]["peak_x_mm"])
    assert fine["metrics"]["rms_x_mm"] != base["metrics"]["rms_x_mm"]


def test_a_parameter_left_at_its_default_is_taken_from_the_unit_type(tmp_path):
    p = _with_section(tmp_path, {"damped": {"x.c": 2.0}})
    scn = load_scenario(p)
    # osc2d binds c_x (0 N s/m) to x.c through the parameters section: an override
    assert refined_values(scn, "damped", {"x.c": 0.5}) == {"x.c": 1.0}
    from oisi_verif.cosim.registry import get_unit_class

    c0 = next(v for v in get_unit_class("oisi.lib.oscillator").variables if v.name == "c").start
    assert refined_values(scn, "damped", {}) == {"x.c": 2.0 * float(c0)}


@pytest.mark.parametrize(
    "section,field,msg",
    [
        ({"g": {"x.k": -1.0}}, "discretisation.g.x.k", "positive factor"),
        ({"g": {"k": 2.0}}, "discretisation.g", "unit.param"),
        ({"g": {"z.k": 2.0}}, "discretisation.g.z.k", "not a unit"),
        ({"g": {"x.nope": 2.0}}, "discretisation.g.x.nope", "no parameter"),
        ({"other": {"x.k": 2.0}}, "discretisation.g", "no discretisation 'g'"),
    ],
)
def test_a_malformed_or_missing_section_is_a_file_error_naming_it(tmp_path, section, field, msg):
    scn = load_scenario(_with_section(tmp_path, section))
    with pytest.raises(ConfigError, match=msg) as e:
        refined_values(scn, "g", {})
    assert e.value.field == field
    assert str(tmp_path) in str(e.value)


def test_the_step_axis_needs_no_section():
    scn = load_scenario(FIX / "osc2d.yml")
    assert discretisation(scn, "step") == {}
