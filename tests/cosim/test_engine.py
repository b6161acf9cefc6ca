"""The master's numbers: accuracy order, multi-rate, events, loops, rollback, determinism."""

import numpy as np
import pytest
from scipy.linalg import expm

from oisi_verif.cosim.simulate import simulate
from oisi_verif.errors import AlgebraicLoopError, ConfigError, SimulationError

from . import units_for_tests  # noqa: F401  (registers the test units)

M1, M2, K, KC, X0 = 1.0, 2.0, 10.0, 20.0, 0.1


def two_mass(step, algorithm="gauss-seidel", stop=2.0, **extra):
    return {
        "name": "two-mass",
        "system": {
            "step": step,
            "stop_time": stop,
            "algorithm": algorithm,
            "units": {
                "m1": {
                    "type": "oisi.lib.oscillator",
                    "parameters": {"m": M1, "k": K, "k_c": KC, "x0": X0, **extra},
                },
                "m2": {"type": "oisi.lib.oscillator", "parameters": {"m": M2, "k_c": KC}},
            },
            "connections": [{"from": "m1.x", "to": "m2.x_c"}, {"from": "m2.x", "to": "m1.x_c"}],
            "record": ["m1.x", "m2.x"],
        },
    }


def exact_two_mass(t):
    """Monolithic solution of M x'' = -K x for the same two masses."""
    a = np.zeros((4, 4))
    a[0, 2] = a[1, 3] = 1.0
    a[2, 0], a[2, 1] = -(K + KC) / M1, KC / M1
    a[3, 0], a[3, 1] = KC / M2, -KC / M2
    x0 = np.array([X0, 0.0, 0.0, 0.0])
    return np.array([expm(a * ti) @ x0 for ti in t])


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_split_two_mass_oscillator_converges_at_first_order(algorithm):
    errors = []
    for h in (4e-3, 2e-3, 1e-3, 5e-4):
        res = simulate(two_mass(h, algorithm))
        ref = exact_two_mass(res.time)
        err = max(np.max(np.abs(res["m1.x"] - ref[:, 0])), np.max(np.abs(res["m2.x"] - ref[:, 1])))
        errors.append(err)
    ratios = [errors[i] / errors[i + 1] for i in range(len(errors) - 1)]
    # zero-order-hold coupling is a first-order method: halving h halves the error
    assert all(1.8 < r < 2.2 for r in ratios), (errors, ratios)
    assert errors[-1] < 2e-3 * X0 * 10


def test_gauss_seidel_is_more_accurate_than_jacobi_on_the_two_mass_oscillator():
    gs = simulate(two_mass(1e-3, "gauss-seidel"))
    ja = simulate(two_mass(1e-3, "jacobi"))
    ref = exact_two_mass(gs.time)[:, 0]
    assert np.max(np.abs(gs["m1.x"] - ref)) < np.max(np.abs(ja["m1.x"] - ref))


def test_time_grid_has_no_drift_after_ten_thousand_steps():
    res = simulate(two_mass(1e-3, stop=10.0))
    assert res.time[-1] == 10.0
    assert res.steps == 10_000
    # integer nanoseconds, converted once: no accumulation
    assert np.all(res.time == (np.arange(10_001) * 1_000_000) / 1e9)


def logger_system(step=0.01, stop=0.1, multiples=(1, 3), algorithm="gauss-seidel", events=None):
    units = {
        f"u{k}": {"type": "test.step_logger", "step_multiple": m} for k, m in enumerate(multiples)
    }
    sysm = {
        "step": step,
        "stop_time": stop,
        "algorithm": algorithm,
        "units": units,
        "connections": [{"from": "u0.y", "to": "u1.u"}],
        "record": ["u0.y", "u1.y"],
    }
    if events:
        sysm["events"] = events
    return {"name": "loggers", "system": sysm}


def _run_and_get_units(spec):
    from oisi_verif.cosim.simulate import prepare

    scn, master, rec = prepare(spec)
    master.run()
    return master.system.units, rec


def test_multi_rate_units_step_exactly_at_their_multiples():
    units, _ = _run_and_get_units(logger_system(step=0.01, stop=0.1, multiples=(1, 3)))
    fast, slow = units["u0"].log, units["u1"].log
    assert [round(t / 0.01) for t, _, _ in fast] == list(range(10))
    assert [t for t, _, _ in slow] == [0.0, 0.03, 0.06, 0.09]
    assert all(h == 0.03 for _, h, _ in slow)
    # Gauss-Seidel: the slow unit sees the fast unit's output at the end of the fast step
    assert [u for _, _, u in slow] == [1.0, 4.0, 7.0, 10.0]


def test_jacobi_takes_inputs_from_the_start_of_the_step():
    units, _ = _run_and_get_units(logger_system(multiples=(1, 1), algorithm="jacobi"))
    assert [u for _, _, u in units["u1"].log] == [float(k) for k in range(10)]


def test_event_fires_at_exactly_its_tick():
    units, rec = _run_and_get_units(
        {
            "name": "ev",
            "system": {
                "step": 0.001,
                "stop_time": 1.0,
                "units": {"u": {"type": "test.step_logger"}},
                "events": [
                    {"at": 0.5, "set": {"u.u": 7.0}},
                    {"at": 0.75, "bias": {"u.u": 1.0}},
                    {"at": 0.9, "reset": "u.u"},
                ],
            },
        }
    )
    log = units["u"].log
    first = next(k for k, (_, _, u) in enumerate(log) if u == 7.0)
    assert first == 500 and log[first][0] == 0.5
    assert log[749][2] == 7.0 and log[750][2] == 8.0
    assert log[899][2] == 8.0 and log[900][2] == 0.0


def test_event_off_the_time_grid_is_rejected_naming_the_field():
    spec = logger_system(events=[{"at": 0.0123, "set": {"u0.u": 1.0}}])
    with pytest.raises(ConfigError, match=r"system.events\[0\].at.*multiple of the base step"):
        simulate(spec)


def test_set_overrides_a_connected_input_until_reset():
    units, _ = _run_and_get_units(
        logger_system(
            multiples=(1, 1),
            events=[{"at": 0.05, "set": {"u1.u": -1.0}}, {"at": 0.08, "reset": "u1.u"}],
        )
    )
    us = [u for _, _, u in units["u1"].log]
    assert us[:5] == [1.0, 2.0, 3.0, 4.0, 5.0]
    assert us[5:8] == [-1.0] * 3
    assert us[8:] == [9.0, 10.0]


def test_algebraic_loop_is_reported_with_the_units_that_form_it():
    spec = {
        "name": "loop",
        "system": {
            "step": 0.01,
            "stop_time": 0.1,
            "units": {
                "g1": {"type": "oisi.lib.gain"},
                "g2": {"type": "oisi.lib.gain"},
                "lag": {"type": "oisi.lib.lag"},
            },
            "connections": [
                {"from": "g1.y", "to": "g2.u"},
                {"from": "g2.y", "to": "g1.u"},
                {"from": "g2.y", "to": "lag.u"},
            ],
        },
    }
    with pytest.raises(AlgebraicLoopError) as exc:
        simulate(spec)
    assert set(exc.value.units) >= {"g1", "g2"} and "lag" not in exc.value.units
    assert "g1" in str(exc.value) and "g2" in str(exc.value)


def test_loop_through_a_unit_without_feedthrough_is_not_algebraic():
    spec = {
        "name": "ok",
        "system": {
            "step": 0.01,
            "stop_time": 1.0,
            "units": {
                "g": {"type": "oisi.lib.gain", "parameters": {"k": -1.0}},
                "lag": {"type": "oisi.lib.lag", "parameters": {"tau": 0.1, "y0": 1.0}},
            },
            "connections": [{"from": "lag.y", "to": "g.u"}, {"from": "g.y", "to": "lag.u"}],
        },
    }
    res = simulate(spec)
    # y' = -2 y / tau: decays with time constant tau/2 (Gauss-Seidel, lag first)
    assert res["lag.y"][-1] < 1e-6


def test_rollback_halves_the_step_and_reproduces_a_clean_run():
    rolled = simulate(two_mass(2e-3, max_step=1e-3))
    clean = simulate(two_mass(1e-3))
    assert rolled.info.rejected_steps == 1000
    np.testing.assert_array_equal(rolled["m1.x"], clean["m1.x"][::2])
    np.testing.assert_array_equal(rolled["m2.x"], clean["m2.x"][::2])


def test_discard_without_rollback_is_a_simulation_error():
    spec = two_mass(2e-3, max_step=1e-3)
    spec["system"]["rollback"] = False
    with pytest.raises(SimulationError, match="m1.*discarded"):
        simulate(spec)


def test_reruns_are_bit_identical():
    a = simulate(two_mass(1e-3, "jacobi"))
    b = simulate(two_mass(1e-3, "jacobi"))
    for k in a.signals:
        assert a[k].tobytes() == b[k].tobytes()


def test_stop_condition_ends_the_run_at_the_first_crossing():
    spec = two_mass(1e-3)
    spec["system"]["stop_when"] = {"signal": "m1.x", "below": 0.0}
    res = simulate(spec)
    assert res.info.stopped_by == "m1.x below 0"
    assert res["m1.x"][-1] < 0.0 <= res["m1.x"][-2]
    assert res.time[-1] < 2.0


def test_a_unit_that_raises_becomes_a_simulation_error_and_keeps_the_partial_record():
    spec = {
        "name": "x",
        "system": {"step": 0.01, "stop_time": 1.0, "units": {"e": {"type": "test.exploder"}}},
    }
    with pytest.raises(SimulationError, match=r"unit 'e'.*boom") as exc:
        simulate(spec)
    part = exc.value.result
    assert len(part.time) == 51 and part.time[-1] == 0.5  # the step from 0.49 to 0.5 passed


def test_divergence_is_detected_by_the_recorder():
    spec = {
        "name": "x",
        "system": {
            "step": 0.01,
            "stop_time": 1.0,
            "units": {"e": {"type": "test.exploder", "parameters": {"nan": True}}},
        },
    }
    with pytest.raises(SimulationError, match="diverged.*e.y"):
        simulate(spec)


def test_record_decimation_keeps_every_nth_point():
    spec = two_mass(1e-3)
    spec["system"]["record_every"] = 10
    res = simulate(spec)
    assert len(res.time) == 201 and res.time[1] == pytest.approx(0.01)


def test_a_run_past_its_wall_clock_limit_is_a_simulation_error_with_its_partial_record():
    spec = {
        "name": "long",
        "system": {
            "step": 1e-3,
            "stop_time": 1e5,
            "max_wall_time_s": 0.05,
            "units": {"u": {"type": "test.step_logger"}},
            "record": ["u.y"],
        },
    }
    with pytest.raises(SimulationError, match="wall-clock limit of 0.05 s") as exc:
        simulate(spec)
    assert 0 < len(exc.value.result.time) < 1e8
