"""``--backend fmu``: every unit of a scenario as its FMU gives the native signals."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from oisi_verif.cosim.simulate import simulate

ROOT = Path(__file__).resolve().parents[2]


def max_relative_difference(a, b) -> float:
    worst = 0.0
    assert set(a.signals) == set(b.signals)
    for k in a.signals:
        x = np.asarray(a.signals[k], float)
        y = np.asarray(b.signals[k], float)
        assert x.shape == y.shape, k
        scale = max(np.abs(x).max(), 1e-12)
        worst = max(worst, float(np.max(np.abs(x - y)) / scale))
    return worst


@pytest.mark.parametrize(
    "scenario,stop_time", [("interface_docking_trial.yml", None), ("interface_lock.yml", 2.0)]
)
def test_scenario_with_every_unit_as_fmu_gives_the_native_signals(scenario, stop_time):
    path = ROOT / "scenarios" / scenario
    native = simulate(str(path), stop_time=stop_time)
    fmu = simulate(str(path), stop_time=stop_time, backend="fmu")
    assert len(fmu.time) == len(native.time) > 100
    assert max_relative_difference(native, fmu) <= 1e-9
    # the runs did something: the docking trial makes contact, the lock moves its cam
    assert any(np.abs(np.asarray(v, float)).max() > 0 for v in fmu.signals.values())


@pytest.mark.slow
@pytest.mark.parametrize("scenario", ["dock_compliant.yml", "dock_impedance.yml"])
def test_arm_docking_with_every_unit_as_fmu_gives_the_native_signals(scenario):
    path = ROOT / "scenarios" / scenario
    native = simulate(str(path))
    fmu = simulate(str(path), backend="fmu")
    assert max_relative_difference(native, fmu) <= 1e-9
