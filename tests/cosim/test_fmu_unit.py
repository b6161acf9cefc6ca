"""FmuUnit: FMI 2.0 and 3.0 co-simulation FMUs (built during the tests) as units."""

# The session fixtures imported from conftest_fmu are the tests' parameters by name.
# ruff: noqa: F811

from __future__ import annotations

import ctypes
import math
import re

import pytest
from fmpy.model_description import read_model_description

from oisi_verif.cosim.fmu import FmuArchive, FmuUnit, describe_fmu
from oisi_verif.cosim.variables import Causality, VarType
from oisi_verif.errors import ConfigError, FmuError, SimulationError

from .conftest_fmu import (  # noqa: F401
    FIXTURES,
    fmu_build_dir,
    integrator2_fmu,
    msd_python_fmu,
    oscillator3_fmu,
    rewrite_fmu,
)


@pytest.fixture
def running():
    """Units made by a test are terminated after it, whatever happened."""
    units = []

    def start(path, parameters=None, t0=0.0, **kw):
        u = FmuUnit(kw.pop("name", "fmu"), path, **kw)
        units.append(u)
        u.setup(parameters or {})
        u.initialize(t0)
        return u

    yield start
    for u in units:
        u.terminate()


def values(u, *names):
    return [u.v[u.index_of(n)] for n in names]


def exact_oscillator(t, m, k, c, F, x0, v0):
    """Closed-form solution of m x'' + c x' + k x = F (under-damped), x and v at t."""
    wn = math.sqrt(k / m)
    zeta = c / (2.0 * math.sqrt(k * m))
    wd = wn * math.sqrt(1.0 - zeta**2)
    s = zeta * wn
    y0 = x0 - F / k
    a, b = y0, (v0 + s * y0) / wd
    e = math.exp(-s * t)
    x = F / k + e * (a * math.cos(wd * t) + b * math.sin(wd * t))
    v = e * ((-s * a + wd * b) * math.cos(wd * t) + (-s * b - wd * a) * math.sin(wd * t))
    return x, v


# --------------------------------------------------------------------- variables
def test_fmi3_variables_keep_causality_type_unit_start_and_expand_arrays(oscillator3_fmu):
    u = FmuUnit("osc", oscillator3_fmu)
    try:
        table = {v.name: (v.causality, v.type, v.unit, v.start) for v in u.variables}
        assert "time" not in table  # the independent variable is not a unit variable
        assert table["m"] == (Causality.PARAMETER, VarType.REAL, "kg", 1.0)
        assert table["x0"] == (Causality.PARAMETER, VarType.REAL, "m", 0.1)  # declaredType unit
        assert table["F"] == (Causality.INPUT, VarType.REAL, "N", 0.0)
        assert table["x"] == (Causality.OUTPUT, VarType.REAL, "m", None)  # initial calculated
        assert table["a"][2] == "m/s2"
        assert table["n_steps"][:2] == (Causality.LOCAL, VarType.INTEGER)  # Int32
        assert table["discarded"][:2] == (Causality.LOCAL, VarType.BOOLEAN)
        assert table["label"] == (Causality.PARAMETER, VarType.STRING, "", "osc")
        assert {"xv[0]", "xv[1]"} <= set(table) and "xv" not in table
        assert u.variable("k").default_variability == "tunable"
        assert u.variable("m").default_variability == "fixed"
        assert u.variable("k").description == "spring stiffness"
        assert [v.index for v in u.variables] == list(range(len(u.variables)))
        assert u.supports_state
    finally:
        u.terminate()


def test_fmi3_feedthrough_comes_from_output_dependencies(oscillator3_fmu):
    u = FmuUnit("osc", oscillator3_fmu)
    try:
        assert u.feedthrough_map() == {"x": (), "v": (), "a": ("F",), "xv[0]": (), "xv[1]": ()}
        assert u.has_feedthrough
    finally:
        u.terminate()


def test_fmi2_dependencies_attribute_decides_feedthrough():
    md = read_model_description(str(FIXTURES / "feedthrough2" / "modelDescription.xml"))
    iface = describe_fmu(md)
    assert iface.feedthrough == {
        "y_none": (),  # dependencies=""
        "y_both": ("u1", "u2"),  # dependencies="2 3"
        "y_u2": ("u2",),
        "y_param": (),  # depends on a parameter only: no feed-through
        "y_default": ("u1", "u2"),  # no dependencies attribute: every input
        "y_unlisted": ("u1", "u2"),  # not in ModelStructure: conservative
    }
    assert [v.name for v in iface.variables][:3] == ["p", "u1", "u2"]


def test_pythonfmu_outputs_without_dependencies_depend_on_every_input(msd_python_fmu):
    u = FmuUnit("msd", msd_python_fmu)
    try:
        assert u.feedthrough_map() == {"x": ("F",), "v": ("F",), "n_steps": ("F",)}
        kinds = {v.name: v.type for v in u.variables}
        assert kinds["frozen"] is VarType.BOOLEAN and kinds["label"] is VarType.STRING
        assert kinds["n_steps"] is VarType.INTEGER
    finally:
        u.terminate()


def test_locals_option_limits_the_exposed_locals(oscillator3_fmu):
    u = FmuUnit("osc", oscillator3_fmu, locals=["n_steps"])
    try:
        names = [v.name for v in u.variables if v.causality is Causality.LOCAL]
        assert names == ["n_steps"]
    finally:
        u.terminate()


def test_all_real_fmu_steps_straight_in_a_c_double_value_array(integrator2_fmu, running):
    u = running(integrator2_fmu)
    assert isinstance(u.v, ctypes.Array) and u.v._type_ is ctypes.c_double
    # parameters, then inputs, then outputs: one Set and one Get per step
    assert [v.name for v in u.variables] == ["k", "x0", "h_max", "t_fail", "u", "y"]


# ----------------------------------------------------------------------- stepping
def test_fmi3_oscillator_follows_the_closed_form_solution(oscillator3_fmu, running):
    p = dict(m=2.0, k=50.0, c=1.0, x0=0.2, v0=-0.5)
    F = 3.0
    u = running(oscillator3_fmu, {**p, "F": F})
    h = 0.01
    worst = 0.0
    for n in range(150):
        assert u.do_step(n * h, h) is True
        x, v = values(u, "x", "v")
        xe, ve = exact_oscillator((n + 1) * h, p["m"], p["k"], p["c"], F, p["x0"], p["v0"])
        worst = max(worst, abs(x - xe), abs(v - ve))
    assert worst < 1e-8  # RK4 with 1 ms sub-steps
    x, v, a = values(u, "x", "v", "a")
    assert a == pytest.approx((F - p["c"] * v - p["k"] * x) / p["m"], rel=1e-12)
    assert values(u, "xv[0]", "xv[1]") == [x, v]
    assert values(u, "n_steps") == [150]


def test_feedthrough_output_follows_a_new_input_without_a_step(oscillator3_fmu, running):
    u = running(oscillator3_fmu)  # m = 1, k = 100, c = 0.5, x0 = 0.1, v0 = 0
    assert values(u, "a") == [pytest.approx(-10.0)]
    u.v[u.index_of("F")] = 5.0
    u.update_outputs(0.0)
    assert values(u, "a") == [pytest.approx(-5.0)]
    assert values(u, "x") == [pytest.approx(0.1)]


def test_fmi2_c_integrator_is_exact_for_a_held_input(integrator2_fmu, running):
    u = running(integrator2_fmu, {"k": 2.0, "x0": 0.5, "u": 3.0})
    assert values(u, "y") == [0.5]
    for n in range(100):
        u.do_step(n * 0.01, 0.01)
        assert values(u, "y")[0] == pytest.approx(0.5 + 6.0 * (n + 1) * 0.01, abs=1e-12)


def test_parameters_of_every_type_reach_the_fmu(msd_python_fmu, running):
    u = running(msd_python_fmu, {"frozen": True, "label": "dock", "m": 3.0, "F": 1.0})
    for n in range(10):
        u.do_step(n * 0.01, 0.01)
    x, n_steps, frozen, label, m = values(u, "x", "n_steps", "frozen", "label", "m")
    assert x == 0.05  # frozen: the state is held
    assert n_steps == 10 and isinstance(n_steps, int)
    assert frozen is True and label == "dock" and m == 3.0


def test_string_parameter_round_trips_through_an_fmi3_fmu(oscillator3_fmu, running):
    u = running(oscillator3_fmu, {"label": "guide ring"})
    assert values(u, "label") == ["guide ring"]


def test_tunable_parameter_changed_during_a_run_reaches_the_fmu(oscillator3_fmu, running):
    # k = c = 0: x = t^2 under F = 2 N (RK4 is exact for it); then damping from t = 0.5 s:
    # v(t) = F/c + (v(0.5) - F/c) exp(-c (t - 0.5)) / m with m = 1
    u = running(oscillator3_fmu, {"k": 0.0, "c": 0.0, "x0": 0.0, "F": 2.0})
    h = 0.01
    for n in range(50):
        u.do_step(n * h, h)
    assert values(u, "x", "v") == [pytest.approx(0.25, abs=1e-12), pytest.approx(1.0, abs=1e-12)]
    u.set_value("c", 1.0)
    for n in range(50, 100):
        u.do_step(n * h, h)
    assert values(u, "v")[0] == pytest.approx(2.0 + (1.0 - 2.0) * math.exp(-0.5), abs=1e-10)
    with pytest.raises(FmuError, match="fixed"):
        u.set_value("m", 2.0)


# --------------------------------------------------------------------- state
@pytest.mark.parametrize("which", ["oscillator3", "integrator2", "msd"])
def test_restoring_a_state_reproduces_the_run_bit_for_bit(
    which, oscillator3_fmu, integrator2_fmu, msd_python_fmu, running
):
    path, inp = {
        "oscillator3": (oscillator3_fmu, "F"),
        "integrator2": (integrator2_fmu, "u"),
        "msd": (msd_python_fmu, "F"),
    }[which]
    u = running(path)
    i = u.index_of(inp)
    h = 0.01

    def run(n0, n1):
        out = []
        for n in range(n0, n1):
            u.v[i] = math.sin(3.0 * n * h)
            assert u.do_step(n * h, h)
            out.append(list(u.v))
        return out

    run(0, 20)
    saved = u.get_state()
    first = run(20, 40)
    u.set_state(saved)
    again = run(20, 40)
    assert again == first
    assert first[-1] != first[0]  # the run did move


def test_dropped_states_are_freed_and_terminate_frees_the_rest(integrator2_fmu):
    u = FmuUnit("i", integrator2_fmu)
    u.setup({})
    u.initialize(0.0)
    for _ in range(2000):  # the master saves a state every step under rollback
        u.get_state()
    assert len(u._live) == 0  # every dropped state was freed at once
    kept = u.get_state()
    assert len(u._live) == 1
    u.terminate()
    assert len(u._live) == 0  # the state still held was freed by terminate
    with pytest.raises(SimulationError):
        u.set_state(kept)
    del kept  # and dropping it now calls nothing in the freed instance


def test_fmu_without_state_capability_says_so(integrator2_fmu, tmp_path):
    path = rewrite_fmu(
        integrator2_fmu,
        tmp_path / "nostate.fmu",
        xml=lambda t: t.replace('canGetAndSetFMUstate="true"', 'canGetAndSetFMUstate="false"'),
    )
    u = FmuUnit("i", path)
    try:
        assert not u.supports_state
        with pytest.raises(NotImplementedError):
            u.get_state()
    finally:
        u.terminate()


# ------------------------------------------------------------- discard and error
def test_discarded_step_returns_false_and_leaves_the_unit_at_the_start(oscillator3_fmu, running):
    u = running(oscillator3_fmu, {"h_max": 0.005})
    before = list(u.v)
    assert u.do_step(0.0, 0.01) is False
    assert list(u.v) == before
    assert u.do_step(0.0, 0.005) is True
    assert values(u, "n_steps") == [1]


def test_pythonfmu_discard_returns_false(msd_python_fmu, running):
    u = running(msd_python_fmu, {"h_max": 0.005})
    assert u.do_step(0.0, 0.01) is False
    assert u.do_step(0.0, 0.005) is True


@pytest.mark.parametrize("which", ["oscillator3", "msd"])
def test_fmu_error_raises_simulation_error_with_unit_time_and_fmu_message(
    which, oscillator3_fmu, msd_python_fmu
):
    path = oscillator3_fmu if which == "oscillator3" else msd_python_fmu
    # pythonfmu turns a Python exception into fmi2Fatal and logs it only with logging on
    status = "error" if which == "oscillator3" else "fatal"
    u = FmuUnit("probe", path, logging_on=which == "msd")
    u.setup({"t_fail": 0.05})
    u.initialize(0.0)
    h = 0.01
    with pytest.raises(SimulationError) as err:
        for n in range(10):
            u.do_step(n * h, h)
    assert err.value.unit == "probe"
    assert err.value.time == pytest.approx(0.05)
    assert f"returned {status}" in str(err.value) and "forced failure" in str(err.value)
    u.terminate()  # frees the instance after the error without raising
    u.terminate()


# ------------------------------------------------------------------ bad FMUs
def test_missing_fmu_file_is_a_config_error_naming_it(tmp_path):
    path = tmp_path / "nowhere.fmu"
    with pytest.raises(FmuError) as err:
        FmuUnit("m", path)
    assert isinstance(err.value, ConfigError)
    assert str(path) in str(err.value) and "not found" in str(err.value)


def test_truncated_fmu_is_reported_as_corrupt(integrator2_fmu, tmp_path):
    bad = tmp_path / "broken.fmu"
    bad.write_bytes(integrator2_fmu.read_bytes()[:300])
    with pytest.raises(FmuError, match=re.escape(str(bad)) + ".*not a zip archive"):
        FmuUnit("m", bad)


def test_archive_without_model_description_is_not_an_fmu(integrator2_fmu, tmp_path):
    path = rewrite_fmu(integrator2_fmu, tmp_path / "nomd.fmu", drop_prefix="modelDescription")
    with pytest.raises(FmuError, match="no modelDescription.xml"):
        FmuUnit("m", path)


def test_model_exchange_only_fmu_is_refused(oscillator3_fmu, tmp_path):
    def me_only(text):
        return re.sub(
            r"<CoSimulation[^>]*/>", '<ModelExchange modelIdentifier="oscillator3"/>', text
        )

    path = rewrite_fmu(oscillator3_fmu, tmp_path / "me.fmu", xml=me_only)
    with pytest.raises(FmuError, match="does not support co-simulation.*model exchange") as err:
        FmuUnit("m", path)
    assert str(path) in str(err.value)


def test_fmu_without_a_binary_for_this_platform_lists_what_it_has(integrator2_fmu, tmp_path):
    path = rewrite_fmu(
        integrator2_fmu,
        tmp_path / "win.fmu",
        drop_prefix="binaries/",
        add={"binaries/win64/integrator2.dll": b"MZ"},
    )
    with pytest.raises(FmuError, match=r"no binary for this platform.*win64") as err:
        FmuUnit("m", path)
    assert str(path) in str(err.value)


def test_setting_an_output_or_an_unknown_name_names_the_field(oscillator3_fmu):
    u = FmuUnit("osc", oscillator3_fmu)
    try:
        with pytest.raises(FmuError) as err:
            u.setup({"x": 1.0})
        assert err.value.field == "parameters.x" and "cannot be set" in str(err.value)
        with pytest.raises(FmuError) as err:
            u.setup({"stiffness": 1.0})
        assert err.value.field == "parameters.stiffness"
    finally:
        u.terminate()


def test_units_sharing_an_archive_step_independently(integrator2_fmu):
    archive = FmuArchive(integrator2_fmu)
    a, b = FmuUnit("a", archive), FmuUnit("b", archive)
    try:
        a.setup({"k": 1.0, "u": 1.0})
        b.setup({"k": 2.0, "u": 1.0})
        a.initialize(0.0)
        b.initialize(0.0)
        for n in range(10):
            a.do_step(n * 0.1, 0.1)
            b.do_step(n * 0.1, 0.1)
        assert values(a, "y")[0] == pytest.approx(1.0)
        assert values(b, "y")[0] == pytest.approx(2.0)
    finally:
        a.terminate()
        b.terminate()
    assert archive.unzip_dir.exists()  # the caller owns a shared archive
    archive.close()
    assert not archive.unzip_dir.exists()


def test_terminate_removes_the_extracted_files(integrator2_fmu):
    u = FmuUnit("i", integrator2_fmu)
    d = u.archive.unzip_dir
    assert (d / "modelDescription.xml").exists()
    u.terminate()
    assert not d.exists()


# ------------------------------------------------------------- native stepping
def real_only_oscillator3(oscillator3_fmu, tmp_path):
    """oscillator3 with its string, integer and boolean variables left out of the model
    description: every variable a Float64, so it steps through the native path."""

    def drop(text):
        text = re.sub(r'\s*<String name="label".*?</String>', "", text, flags=re.S)
        return re.sub(r'\s*<(Int32|Boolean) name="\w+"[^>]*/>', "", text)

    return rewrite_fmu(oscillator3_fmu, tmp_path / "osc_real.fmu", xml=drop)


native_available = pytest.mark.skipif(
    not __import__("importlib").util.find_spec("numba"), reason="numba not installed"
)


@native_available
@pytest.mark.parametrize("which", ["integrator2", "oscillator3-real"])
def test_native_and_ctypes_stepping_agree_bit_for_bit(
    which, integrator2_fmu, oscillator3_fmu, tmp_path, running
):
    path, inp = (
        (integrator2_fmu, "u")
        if which == "integrator2"
        else (real_only_oscillator3(oscillator3_fmu, tmp_path), "F")
    )
    runs = []
    for native in (True, False):
        u = running(path, native=native)
        assert u.native is native
        i = u.index_of(inp)
        trace = []
        for n in range(200):
            u.v[i] = math.cos(0.05 * n)
            assert u.do_step(n * 0.01, 0.01) is True
            trace.append(list(u.v))
        u.v[i] = 2.0
        u.update_outputs(2.0)
        trace.append(list(u.v))
        runs.append(trace)
    assert runs[0] == runs[1]


@native_available
@pytest.mark.parametrize("which", ["integrator2", "oscillator3-real"])
def test_native_stepping_reports_discard_and_error(
    which, integrator2_fmu, oscillator3_fmu, tmp_path, running
):
    path = (
        integrator2_fmu
        if which == "integrator2"
        else real_only_oscillator3(oscillator3_fmu, tmp_path)
    )
    u = running(path, {"h_max": 0.005, "t_fail": 0.02}, name="probe")
    assert u.native
    before = list(u.v)
    assert u.do_step(0.0, 0.01) is False
    assert list(u.v) == before
    assert u.do_step(0.0, 0.005) is True
    with pytest.raises(SimulationError) as err:
        for n in range(1, 10):
            u.do_step(n * 0.005, 0.005)
    assert err.value.unit == "probe" and err.value.time == pytest.approx(0.02)
    assert "returned error" in str(err.value) and "forced failure" in str(err.value)


@native_available
def test_native_step_after_terminate_is_an_error_not_a_crash(integrator2_fmu):
    u = FmuUnit("i", integrator2_fmu, native=True)
    u.setup({})
    u.initialize(0.0)
    u.terminate()
    with pytest.raises(SimulationError, match="not instantiated"):
        u.do_step(0.0, 0.01)


def test_process_using_a_pythonfmu_fmu_exits_cleanly(msd_python_fmu):
    # pythonfmu 0.7 frees its Python-state helper twice when its library unloads (at
    # process exit here); loading numba afterwards makes the heap damage abort the
    # process in most runs, unless FmuUnit empties that helper first
    # (release_pythonfmu_state). The unit is deliberately not terminated.
    import subprocess
    import sys

    script = (
        "import oisi_verif.cosim.fmu as F\n"
        f"u = F.FmuUnit('m', {str(msd_python_fmu)!r})\n"
        "u.setup({}); u.initialize(0.0)\n"
        "[u.do_step(k * 0.01, 0.01) for k in range(10)]\n"
        "import numba\n"
        "print('ok')\n"
    )
    for _ in range(2):
        res = subprocess.run(
            [sys.executable, "-c", script], capture_output=True, text=True, timeout=120
        )
        assert res.returncode == 0 and res.stdout.strip() == "ok", res.stderr[-500:]
