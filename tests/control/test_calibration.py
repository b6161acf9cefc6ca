"""Calibration by bisection (oisi_verif.control.calibration) on cheap stand-ins whose
answers are known in closed form."""

import math

import pytest

from oisi_verif.control.calibration import CalibrationError, calibrate


def _counted(f):
    calls = []

    def evaluate(x):
        calls.append(x)
        return f(x), {"fz": 3.0 * x}

    return evaluate, calls


def test_bisection_finds_the_ratio_target_and_the_tolerance_band():
    # a stand-in for the docking's F_x ratio: a lateral spring k plus a constant part,
    # r(k) = (0.5 + k / 800) / 1.5 -> r = 1 at k = 800, 0.75 at k = 500, 1.25 at k = 1100
    evaluate, calls = _counted(lambda k: (0.5 + k / 800.0) / 1.5)
    cal = calibrate(evaluate, 0.0, 5000.0, parameter="K_lat", x_tol=5000.0 / 1024)
    assert abs(cal.value - 800.0) <= 5000.0 / 1024
    assert cal.accepted and cal.monotonic and abs(cal.ratio - 1.0) < 0.01
    lo, hi = cal.band
    assert 500.0 <= lo <= 500.0 + 5000.0 / 1024 and 1100.0 - 5000.0 / 1024 <= hi <= 1100.0
    assert cal.band_censored == (False, False)
    assert len(calls) == len(set(calls)) <= 9 + 3 * 10  # each value simulated once
    assert cal.crossings == ((cal.value, +1),)
    # the prediction is read at the calibrated value from the same evaluation
    assert cal.at(cal.value).data["fz"] == pytest.approx(3.0 * cal.value)
    # the calibrated value is one that was evaluated (what a scenario file gets)
    assert cal.value in calls


def test_a_decreasing_ratio_and_a_band_reaching_the_end_of_the_range():
    # r falls from 1.2 at 0 to 0.2 at 10: r = 1 at 2; within 25 % down to 0 (censored);
    # no rising crossing, so the falling one is taken
    evaluate, _ = _counted(lambda x: 1.2 - 0.1 * x)
    cal = calibrate(evaluate, 0.0, 10.0, x_tol=1e-3)
    assert cal.value == pytest.approx(2.0, abs=1e-3) and cal.crossings[0][1] == -1
    assert cal.band[0] == 0.0 and cal.band_censored == (True, False)
    assert cal.band[1] == pytest.approx(4.5, abs=1e-3)  # r = 0.75


def test_a_ratio_with_a_dip_is_calibrated_on_its_rising_branch():
    # the docking's shape: high at zero stiffness (no spring and, with D = 2 zeta
    # sqrt(K Lambda), no damping), a dip below 1, then the spring's rise:
    # r = 1.6 - k / 50 up to k = 40 (0.8), then 0.8 + (k - 40) / 200:
    # falling crossing at k = 30, rising at k = 80; 1.25 at 17.5 and 130
    def r(k):
        return 1.6 - k / 50.0 if k <= 40.0 else 0.8 + (k - 40.0) / 200.0

    evaluate, _ = _counted(r)
    cal = calibrate(evaluate, 0.0, 5000.0, x_tol=0.05, levels=8)
    assert [d for _, d in cal.crossings] == [-1, +1]
    assert cal.crossings[0][0] == pytest.approx(30.0, abs=0.05)
    assert cal.value == pytest.approx(80.0, abs=0.05) and not cal.monotonic
    assert cal.band[0] == pytest.approx(17.5, abs=0.05)
    assert cal.band[1] == pytest.approx(130.0, abs=0.05)
    assert cal.band_censored == (False, False)


def test_a_ratio_never_within_the_tolerance_is_an_error_naming_the_parameter():
    evaluate, _ = _counted(lambda k: 2.0 + k)
    with pytest.raises(CalibrationError, match="K_lat: the ratio ranges over 2 .. 5002"):
        calibrate(evaluate, 0.0, 5000.0, parameter="K_lat")


def test_a_ratio_that_comes_near_the_target_without_crossing_it_on_the_scan():
    # a dip to 1.02 at a scan point (5000 / 2^7 = 39.0625): no crossing, the scan point
    # nearest the target is taken, and the band (ratio 1.25) is bisected around it
    evaluate, _ = _counted(lambda k: 1.02 + abs(k - 39.0625) / 100.0)
    cal = calibrate(evaluate, 0.0, 5000.0, x_tol=0.05)
    assert cal.crossings == () and cal.value == 39.0625 and cal.accepted
    assert cal.band[0] == pytest.approx(39.0625 - 23.0, abs=0.05)
    assert cal.band[1] == pytest.approx(39.0625 + 23.0, abs=0.05)


def test_a_non_monotonic_ratio_is_flagged():
    evaluate, _ = _counted(lambda x: 0.5 + x + 0.4 * math.sin(12 * x))
    cal = calibrate(evaluate, 0.0, 1.0, x_tol=1e-3)
    assert abs(cal.ratio - 1.0) < 0.05
    assert not cal.monotonic
