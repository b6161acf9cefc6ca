"""FMUs built from the units' own declarations: valid FMI 2.0, runnable, faithful."""

from __future__ import annotations

import math
import zipfile
from concurrent.futures import ThreadPoolExecutor

import pytest
from fmpy.model_description import read_model_description
from fmpy.validation import validate_fmu

from oisi_verif.cosim.fmu import FmuUnit
from oisi_verif.cosim.registry import get_unit_class
from oisi_verif.cosim.variables import Causality
from oisi_verif.fmus.export import build_fmus, fmu_type_name, model_units

from .conftest import FAST_UNITS, PROBE_START, fmpy_simulate


def test_model_units_are_the_oisi_units_without_the_generic_library():
    names = model_units()
    assert {
        "oisi.interface.contact",
        "oisi.arm.iiwa",
        "oisi.control.impedance",
        "oisi.vision.pbvs",
        "oisi.crawling.gait",
    } <= set(names)
    assert not [n for n in names if n.startswith("oisi.lib.")]


@pytest.mark.parametrize("type_name", FAST_UNITS)
def test_built_fmu_validates_with_no_problem(fast_fmus, type_name):
    assert validate_fmu(str(fast_fmus[type_name])) == []


@pytest.mark.parametrize("type_name", FAST_UNITS)
def test_fmu_variables_are_the_units_declared_variables(fast_fmus, type_name):
    cls = get_unit_class(type_name)
    md = read_model_description(str(fast_fmus[type_name]))
    got = [(v.name, v.causality, v.type, v.valueReference) for v in md.modelVariables]
    want = [(v.name, v.causality.value, v.type.value.capitalize(), v.index) for v in cls.variables]
    assert got == want
    units = {v.name: v.unit for v in md.modelVariables if v.type == "Real"}
    assert all(units[v.name] == (v.unit or None) for v in cls.variables if v.type.value == "real")
    for v, mv in zip(cls.variables, md.modelVariables):
        if v.causality is Causality.PARAMETER:
            assert mv.variability == v.default_variability
            if isinstance(v.start, float) and math.isnan(v.start):
                assert math.isnan(float(mv.start))  # a "derive it" sentinel survives
            else:
                assert str(mv.start).lower() == str(v.start).lower() or float(
                    mv.start
                ) == pytest.approx(v.start, rel=1e-15)
    assert fmu_type_name(fast_fmus[type_name]) == type_name


def test_model_structure_carries_the_units_feedthrough_map(fast_fmus):
    # contact: outputs depend on the state only (feedthrough = {})
    u = FmuUnit("c", fast_fmus["oisi.interface.contact"])
    try:
        assert not any(u.feedthrough_map().values())
    finally:
        u.terminate()
    native = get_unit_class("oisi.interface.locking")("l")
    u = FmuUnit("l", fast_fmus["oisi.interface.locking"])
    try:
        assert u.feedthrough_map() == native.feedthrough_map()
    finally:
        u.terminate()


@pytest.mark.parametrize("type_name", FAST_UNITS)
def test_fmu_runs_in_fmpy_simulate_fmu(fast_fmus, type_name):
    out = fmpy_simulate(fast_fmus[type_name], 0.02, 0.001, PROBE_START.get(type_name))
    assert "error" not in out, out
    assert out["rows"] == 21 and out["time_end"] == pytest.approx(0.02)


def test_fmu_state_includes_internal_state_and_replays_a_step_bit_identically(fast_fmus):
    """get/set FMU state restores the unit's internal state (contact substep history),
    not only its variables: the replayed steps give the same numbers."""
    u = FmuUnit("c", fast_fmus["oisi.interface.contact"])
    try:
        u.setup({"counterpart": "passive"})
        u.initialize(0.0)
        z = u.index_of("mount.pos.z")
        u.v[u.index_of("mount.quat.w")] = 1.0

        def run(t0, n):
            for k in range(n):
                u.v[z] = 0.001 - 0.03 * (t0 + k * 0.005)  # into the seat from 1 mm above
                assert u.do_step(t0 + k * 0.005, 0.005) is not False
            return list(u.v)

        run(0.0, 20)
        s = u.get_state()
        first = run(0.1, 10)
        u.set_state(s)
        again = run(0.1, 10)
        assert again == first
        assert first[u.index_of("contact.wrench.fz")] != 0.0  # in contact: a real test
    finally:
        u.terminate()


@pytest.mark.slow
def test_every_model_unit_builds_validates_and_runs_in_fmpy(tmp_path):
    paths = build_fmus(None, tmp_path)
    assert len(paths) == len(model_units())
    problems = {p.name: validate_fmu(str(p)) for p in paths}
    assert all(not v for v in problems.values()), problems
    names = {p: fmu_type_name(p) for p in paths}
    with ThreadPoolExecutor(2) as ex:
        outs = list(
            ex.map(lambda p: fmpy_simulate(p, 0.01, 0.001, PROBE_START.get(names[p])), paths)
        )
    errors = [o for o in outs if "error" in o]
    assert not errors, errors
    with zipfile.ZipFile(paths[0]) as zf:
        assert "modelDescription.xml" in zf.namelist()
