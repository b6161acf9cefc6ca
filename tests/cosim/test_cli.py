"""The command line: simulate/inspect outputs, and one-line errors with exit code 2."""

import json
import subprocess
import sys

import pytest
import yaml

from oisi_verif.cli import main

from . import units_for_tests  # noqa: F401

GOOD = {
    "name": "cli",
    "system": {
        "step": 0.001,
        "stop_time": 0.1,
        "units": {
            "a": {"type": "oisi.lib.oscillator", "parameters": {"k": 4.0, "x0": 0.1}},
            "g": {"type": "oisi.lib.gain", "parameters": {"k": 2.0}},
        },
        "connections": [{"from": "a.x", "to": "g.u"}],
        "record": ["a.x", "g.y"],
    },
}


def write(tmp_path, spec, name="s.yml"):
    p = tmp_path / name
    p.write_text(spec if isinstance(spec, str) else yaml.safe_dump(spec))
    return p


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_simulate_json_has_the_documented_keys_and_final_values(tmp_path, capsys):
    code, out, _ = run(capsys, "simulate", write(tmp_path, GOOD), "--json")
    assert code == 0
    data = json.loads(out)
    assert {"sim_time_s", "wall_time_s", "steps", "final"} <= set(data)
    assert data["steps"] == 100 and data["sim_time_s"] == pytest.approx(0.1)
    assert data["final"]["g.y"] == pytest.approx(2 * data["final"]["a.x"])


def test_simulate_writes_csv_with_time_and_unit_variable_columns(tmp_path, capsys):
    csv = tmp_path / "out.csv"
    code, _, _ = run(
        capsys,
        "simulate",
        write(tmp_path, GOOD),
        "--csv",
        csv,
        "--stop-time",
        "0.01",
        "--set",
        "a.k=9.0",
        "--algorithm",
        "jacobi",
    )
    assert code == 0
    lines = csv.read_text().splitlines()
    assert lines[0] == "time,a.x,g.y"
    assert len(lines) == 12
    assert float(lines[1].split(",")[1]) == pytest.approx(0.1)


def test_set_changes_the_result(tmp_path, capsys):
    p = write(tmp_path, GOOD)
    _, out1, _ = run(capsys, "simulate", p, "--json")
    _, out2, _ = run(capsys, "simulate", p, "--json", "--set", "a.k=100")
    assert json.loads(out1)["final"]["a.x"] != json.loads(out2)["final"]["a.x"]


def test_inspect_lists_variables_with_causality_type_unit_and_start(tmp_path, capsys):
    code, out, _ = run(capsys, "inspect", write(tmp_path, GOOD), "--json")
    assert code == 0
    data = json.loads(out)
    rows = {r["name"]: r for r in data["a"]["variables"]}
    assert rows["x"] == {
        "name": "x",
        "causality": "output",
        "type": "real",
        "unit": "m",
        "start": 0.0,
        "description": "position",
    }
    assert data["g"]["feedthrough"] == {"y": ["u"]}


def _mutate(path_value):
    def f(spec):
        node = spec
        *keys, last = path_value[0]
        for k in keys:
            node = node[k]
        if path_value[1] is KeyError:
            del node[last]
        else:
            node[last] = path_value[1]
        return spec

    return f


BAD_CASES = {
    "unknown unit type": (("system", "units", "g", "type"), "oisi.lib.nope", "system.units.g.type"),
    "unknown variable": (("system", "connections", 0, "to"), "g.uu", "system.connections[0].to"),
    "unknown unit in connection": (
        ("system", "connections", 0, "from"),
        "zz.x",
        "system.connections[0].from",
    ),
    "causality mismatch": (
        ("system", "connections", 0, "from"),
        "a.f",
        "system.connections[0].from",
    ),
    "non-positive step": (("system", "step"), 0.0, "system.step"),
    "non-integer step multiple": (
        ("system", "units", "g", "step_multiple"),
        1.5,
        "system.units.g.step_multiple",
    ),
    "missing stop time": (("system", "stop_time"), KeyError, "system.stop_time"),
    "unknown parameter": (
        ("system", "units", "a", "parameters", "kk"),
        1.0,
        "system.units.a.parameters.kk",
    ),
    "wrong parameter type": (
        ("system", "units", "a", "parameters", "k"),
        "stiff",
        "system.units.a.parameters.k",
    ),
    "unknown system key": (("system", "stepp"), 0.1, "system"),
    "bad algorithm": (("system", "algorithm"), "runge-kutta", "system.algorithm"),
    "unit rejects its parameter": (
        ("system", "units", "a", "parameters", "m"),
        -1.0,
        "system.units.a.parameters.m",
    ),
    "missing fmu file": (("system", "units", "g"), {"fmu": "nowhere.fmu"}, "system.units.g.fmu"),
}


@pytest.mark.parametrize("case", sorted(BAD_CASES))
def test_bad_input_gives_one_line_naming_file_and_field_and_exit_2(tmp_path, capsys, case):
    import copy

    keys, value, field = BAD_CASES[case]
    spec = _mutate((keys, value))(copy.deepcopy(GOOD))
    p = write(tmp_path, spec)
    code, out, err = run(capsys, "simulate", p)
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err
    assert str(p) in lines[0] and field in lines[0], lines[0]


def test_type_mismatch_in_a_connection(tmp_path, capsys):
    spec = {
        "name": "t",
        "system": {
            "step": 0.01,
            "stop_time": 0.1,
            "units": {
                "n": {"type": "test.needs_input", "parameters": {"u": 0.0}},
                "g": {"type": "oisi.lib.gain"},
            },
            "connections": [{"from": "n.flag", "to": "g.u"}],
        },
    }
    code, _, err = run(capsys, "simulate", write(tmp_path, spec))
    assert code == 2 and "type mismatch" in err and "system.connections[0]" in err


def test_unit_mismatch_in_a_connection(tmp_path, capsys):
    spec = {
        "name": "t",
        "system": {
            "step": 0.01,
            "stop_time": 0.1,
            "units": {"a": {"type": "oisi.lib.oscillator"}, "b": {"type": "oisi.lib.oscillator"}},
            "connections": [{"from": "a.x", "to": "b.f"}],
        },
    }
    code, _, err = run(capsys, "simulate", write(tmp_path, spec))
    assert code == 2 and "unit mismatch" in err and "m" in err and "N" in err


def test_input_fed_twice(tmp_path, capsys):
    spec = {
        "name": "t",
        "system": {
            "step": 0.01,
            "stop_time": 0.1,
            "units": {
                "a": {"type": "oisi.lib.oscillator"},
                "b": {"type": "oisi.lib.oscillator"},
                "c": {"type": "oisi.lib.oscillator"},
            },
            "connections": [{"from": "a.x", "to": "c.x_c"}, {"from": "b.x", "to": "c.x_c"}],
        },
    }
    code, _, err = run(capsys, "simulate", write(tmp_path, spec))
    assert code == 2 and "fed twice" in err and "system.connections[1].to" in err


def test_unconnected_input_without_start_value(tmp_path, capsys):
    spec = {
        "name": "t",
        "system": {"step": 0.01, "stop_time": 0.1, "units": {"n": {"type": "test.needs_input"}}},
    }
    code, _, err = run(capsys, "simulate", write(tmp_path, spec))
    assert code == 2 and "'n.u' is not connected and has no start value" in err


def test_malformed_yaml_names_the_line(tmp_path, capsys):
    p = write(tmp_path, "system:\n  step: [0.1\n  stop_time: 1\n")
    code, _, err = run(capsys, "simulate", p)
    assert code == 2 and str(p) in err and "YAML syntax error at line" in err


def test_missing_scenario_file(tmp_path, capsys):
    code, _, err = run(capsys, "simulate", tmp_path / "nope.yml")
    assert code == 2 and "nope.yml" in err and "not found" in err


def test_corrupt_fmu(tmp_path, capsys):
    bad = tmp_path / "bad.fmu"
    bad.write_bytes(b"this is not a zip file")
    spec = {
        "name": "t",
        "system": {"step": 0.01, "stop_time": 0.1, "units": {"f": {"fmu": str(bad)}}},
    }
    code, _, err = run(capsys, "simulate", write(tmp_path, spec))
    assert code == 2 and "bad.fmu" in err and "system.units.f.fmu" in err
    assert len(err.strip().splitlines()) == 1


def test_set_on_unknown_unit_is_a_cli_error(tmp_path, capsys):
    code, _, err = run(capsys, "simulate", write(tmp_path, GOOD), "--set", "zz.k=1")
    assert code == 2 and "--set" in err and "zz" in err


def test_console_script_prints_no_traceback_unless_debug(tmp_path):
    p = write(tmp_path, {"system": {"step": -1, "stop_time": 1, "units": {}}})
    r = subprocess.run(
        [sys.executable, "-m", "oisi_verif.cli", "simulate", str(p)], capture_output=True, text=True
    )
    assert r.returncode == 2 and "Traceback" not in r.stderr and "system.step" in r.stderr
    r = subprocess.run(
        [sys.executable, "-m", "oisi_verif.cli", "--debug", "simulate", str(p)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "Traceback" in r.stderr
