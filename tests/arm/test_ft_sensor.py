"""The F/T sensor unit and the paper's processing stage (gravity compensation, zero shift)."""

import math

import numpy as np
import pytest

from oisi_verif.arm.ft_sensor import FTSensorModel, FTSensorParams
from oisi_verif.arm.model import quat_wxyz
from oisi_verif.arm.units import FTSensor
from oisi_verif.errors import SimulationError

H = 1e-3
DOWN = np.diag([-1.0, 1.0, -1.0])  # tool z along world -z (docking pose)


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def make(R=DOWN, **params):
    u = FTSensor("ft")
    params.setdefault("noise_force", 0.0)
    params.setdefault("noise_torque", 0.0)
    u.setup(params)
    u.tool_quat = quat_wxyz(R)
    u.initialize(0.0)
    return u


def run(u, n, t0=0.0):
    for k in range(n):
        u.do_step(t0 + k * H, H)


def test_raw_reading_of_hanging_payload_is_its_weight_along_sensor_z():
    u = make()
    run(u, 5)
    # the 1 kg interface hangs below the sensor, pulling along +z_s with m g
    np.testing.assert_allclose(u.F_s, [0, 0, 9.81, 0, 0, 0], atol=1e-12)


def test_tilted_payload_gives_the_lever_arm_torque():
    a = math.radians(30.0)
    u = make(R=DOWN @ rot_y(a), filter_order=0)
    run(u, 2)
    # in S, gravity has a component m g sin(a) along x_s (sign from R^T g), and the
    # centre of mass 43 mm along z_s gives tau_y = z_c f_x
    f_s = (DOWN @ rot_y(a)).T @ np.array([0, 0, -9.81])
    np.testing.assert_allclose(u.F_s[:3], f_s, atol=1e-12)
    assert abs(f_s[0]) == pytest.approx(9.81 * math.sin(a), abs=1e-12)
    np.testing.assert_allclose(u.F_s[3:], [-0.043 * f_s[1], 0.043 * f_s[0], 0.0], atol=1e-12)


def test_processing_removes_gravity_and_zero_shift_in_any_orientation():
    shift = {
        "zero_shift.fx": 1.5,
        "zero_shift.fy": -0.7,
        "zero_shift.fz": 3.0,
        "zero_shift.tx": 0.05,
        "zero_shift.ty": -0.02,
        "zero_shift.tz": 0.01,
    }
    u = make(**shift)
    run(u, 30)  # tare (20 samples) in free space
    np.testing.assert_allclose(u.F_r, 0.0, atol=1e-12)
    for a in (0.2, -0.5, 0.9):  # the arm turns: compensation follows the orientation
        u.tool_quat = quat_wxyz(DOWN @ rot_y(a))
        run(u, 50, 1.0)  # let the filter settle
        np.testing.assert_allclose(u.F_r, 0.0, atol=1e-9)
        assert np.linalg.norm(u.F_s[:3] - [1.5, -0.7, 3.0]) > 9.0  # the raw reading is not


def test_processed_force_is_the_contact_wrench_at_the_tool():
    u = make(**{"zero_shift.fz": 2.0})
    run(u, 25)
    Wc = np.array([4.0, -3.0, 12.0, 0.1, 0.0, -0.05])  # on the tool, world axes, tool origin
    u.wrench_c = Wc
    run(u, 50, 1.0)
    np.testing.assert_allclose(u.F_r_world, Wc, atol=1e-9)
    # tool axes: R^T applied to force and torque
    np.testing.assert_allclose(u.F_r[:3], DOWN.T @ Wc[:3], atol=1e-9)
    np.testing.assert_allclose(u.F_r[3:], DOWN.T @ Wc[3:], atol=1e-9)


def test_lateral_contact_force_shows_as_torque_at_the_sensor():
    u = make(filter_order=0)
    run(u, 25)
    u.wrench_c = np.array([10.0, 0, 0, 0, 0, 0])  # +x world = -x_s in the docking pose
    run(u, 1, 1.0)
    # r_t = 0.086 z_s, f = -10 x_s: tau = r_t x f = 0.086 * -10 (z_s x x_s = y_s)
    assert u.F_s[0] == pytest.approx(-10.0, abs=1e-12)
    assert u.F_s[4] == pytest.approx(-0.86, abs=1e-12)
    # processing moves it back to the tool origin: no torque there
    assert u.F_r[4] == pytest.approx(0.0, abs=1e-12)


def test_wrong_payload_mass_leaves_the_gravity_error_after_turning():
    u = make(payload_mass_est=0.9)
    run(u, 25)  # the tare absorbs the error in this orientation
    np.testing.assert_allclose(u.F_r, 0.0, atol=1e-9)
    u.tool_quat = quat_wxyz(DOWN @ rot_y(math.pi / 2))  # turned 90 deg
    run(u, 60, 1.0)
    # 0.1 kg of unmodelled payload: 0.981 N appears along the old and the new axis
    assert np.linalg.norm(u.F_r_world[:3]) == pytest.approx(0.981 * math.sqrt(2), rel=1e-6)


def test_noise_is_seeded_and_has_the_configured_sigma():
    a = make(seed=7, noise_force=0.2, noise_torque=0.01, filter_order=0)
    b = make(seed=7, noise_force=0.2, noise_torque=0.01, filter_order=0)
    c = make(seed=8, noise_force=0.2, noise_torque=0.01, filter_order=0)
    xs = []
    for k in range(4000):
        for u in (a, b, c):
            u.do_step(k * H, H)
        assert a.F_s.tolist() == b.F_s.tolist()
        xs.append(a.F_s - c.F_s)
    xs = np.array(xs)
    assert np.abs(xs).max() > 0.0
    # difference of two independent samples: sigma sqrt(2)
    assert xs[:, 0].std() == pytest.approx(0.2 * math.sqrt(2), rel=0.05)
    assert xs[:, 5].std() == pytest.approx(0.01 * math.sqrt(2), rel=0.05)


@pytest.mark.parametrize("order", [1, 2, 4])
def test_butterworth_filter_is_3_db_down_at_cutoff(order):
    p = FTSensorParams(
        noise_force=0.0,
        noise_torque=0.0,
        filter_order=order,
        cutoff=100.0,
        payload_mass=0.0,
        gravity=(0.0, 0.0, 0.0),
        tare_samples=0,
    )
    m = FTSensorModel(p, np.random.default_rng(0))
    f = 100.0
    ys = []
    for k in range(3000):
        w = np.array([math.sin(2 * math.pi * f * k * H), 0, 0, 0, 0, 0])
        ys.append(m.sample(w, np.eye(3))[0][0])
    amp = math.sqrt(2.0) * np.array(ys[1000:]).std()  # 200 whole periods
    # digital Butterworth (bilinear, pre-warped cut-off): |H| = 1/sqrt(2) at the cut-off
    assert amp == pytest.approx(1 / math.sqrt(2), rel=0.01)


def test_rollback_restores_noise_generator_and_filter():
    u = make(noise_force=0.1, noise_torque=0.005, seed=3)
    run(u, 30)
    s = u.get_state()
    u.do_step(0.03, H)
    a = list(u.v)
    u.set_state(s)
    u.do_step(0.03, H)
    assert list(u.v) == a


def test_sensor_refuses_a_step_other_than_its_sampling_period():
    u = make()
    with pytest.raises(SimulationError, match="rate"):
        u.do_step(0.0, 2e-3)
