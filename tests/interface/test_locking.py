"""Specification of the locking module (oisi.interface.locking)."""

import math
from pathlib import Path

import numpy as np
import pytest

from oisi_verif.cosim.simulate import simulate
from oisi_verif.interface.locking import (
    LockingParams,
    LockingUnit,
    cam_lift,
    overlap,
    phase_sequence,
)

SCENARIO = Path(__file__).resolve().parents[2] / "scenarios" / "interface_lock.yml"
D = math.pi / 180


@pytest.fixture(scope="module")
def lock_run():
    return simulate(str(SCENARIO))


def test_lock_runs_through_extraction_maintenance_contraction_in_a_scenario(lock_run):
    seq = phase_sequence(lock_run.signals["lock.phase"])
    assert seq[:5] == [0, 1, 2, 3, 4]  # retracted, extraction, maintenance, contraction, dwell
    t = lock_run.time
    locked = lock_run.signals["lock.locked"].astype(bool)
    t_lock = t[np.argmax(locked)]
    assert 0.1 < t_lock < 0.8
    i = np.searchsorted(t, 0.95)
    assert lock_run.signals["lock.preload"][i] == pytest.approx(200.0, rel=1e-6)


def test_hooks_clear_the_outer_hooks_while_they_turn_over_them():
    p = LockingParams()
    for phi in np.linspace(0, p.phi_end, 2001):
        z, _ = cam_lift(phi, p)
        if overlap(phi, p) > 0 and phi < p.phi_m:
            assert z > p.z_top  # above the outer hooks during maintenance
        if phi < p.phi_e:
            assert overlap(phi, p) == 0.0  # still in the gaps during extraction


def test_failed_active_motor_cannot_unlock_and_holds_the_preload(lock_run):
    t = lock_run.time
    i = np.searchsorted(t, 1.55)
    assert lock_run.signals["lock.locked"][i]
    assert lock_run.signals["lock.preload"][i] == pytest.approx(200.0, rel=1e-6)
    assert lock_run.signals["lock.motor.current"][i] == 0.0


def test_passive_side_reverse_rotation_unlocks_with_the_active_motor_failed(lock_run):
    f = lock_run.final
    assert not f["lock.locked"] and f["lock.preload"] == 0.0 and f["lock.overlap"] == 0.0
    assert f["lock.passive.angle"] < -40 * D
    # the active cam has not moved: the self-locking gear held it against the hook friction
    assert f["lock.cam.angle"] == pytest.approx(
        lock_run.signals["lock.cam.angle"][np.searchsorted(lock_run.time, 1.5)], abs=1e-9
    )


def test_no_lock_unless_docked():
    u = LockingUnit("l")
    u.setup({})
    u.initialize(0.0)
    u.set_value("docked", False)
    u.set_value("cmd", 1)
    for k in range(500):
        u.do_step(k * 1e-3, 1e-3)
    assert u.get_value("phase") == 0 and u.get_value("cam.angle") == 0.0


def test_active_unlock_returns_to_retracted_and_releases():
    u = LockingUnit("l")
    u.setup({})
    u.initialize(0.0)
    u.set_value("cmd", 1)
    for k in range(800):
        u.do_step(k * 1e-3, 1e-3)
    assert u.get_value("locked")
    u.set_value("cmd", -1)
    for k in range(800):
        u.do_step(k * 1e-3, 1e-3)
    assert not u.get_value("locked") and u.get_value("phase") == 0
    assert u.get_value("preload") == 0.0


def test_encoder_is_12_bit_absolute():
    u = LockingUnit("l")
    u.setup({})
    u.initialize(0.0)
    u.set_value("cmd", 1)
    for k in range(137):
        u.do_step(k * 1e-3, 1e-3)
    true, enc = u.get_value("cam.angle"), u.get_value("encoder.angle")
    assert 0.0 <= true - enc < 2 * math.pi / 4096
    assert u.get_value("encoder.counts") == int(true / (2 * math.pi) * 4096)
