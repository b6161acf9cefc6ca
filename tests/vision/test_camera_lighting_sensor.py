"""Camera model, LED lighting and sensor: the numbers each model is built from."""

import cv2
import numpy as np
import pytest

from oisi_verif.vision.camera import d405_intrinsics, d405_rig
from oisi_verif.vision.lighting import Led, Lighting
from oisi_verif.vision.sensor import Exposure, SensorParams, auto_exposure, defocus_sigma_px, expose
from oisi_verif.vision.transforms import inv_T, make_T, rot_x


def test_d405_intrinsics_reproduce_the_published_87_by_58_deg_field_of_view():
    intr = d405_intrinsics()
    assert intr.fx == pytest.approx(674.4, abs=0.1)
    assert intr.fy == pytest.approx(649.5, abs=0.1)
    assert (intr.cx, intr.cy) == (639.5, 359.5)  # centre of pixel-centre coordinates
    assert intr.fov_deg() == pytest.approx((87.0, 58.0), abs=1e-9)


@pytest.mark.parametrize("dist", [(0.0,) * 5, (-0.05, 0.02, 0.001, -0.0005, 0.003)])
def test_projection_matches_cv2_projectPoints(dist):
    intr = d405_intrinsics(dist=dist)
    X = np.random.default_rng(0).uniform([-0.1, -0.06, 0.1], [0.1, 0.06, 0.5], (50, 3))
    ref, _ = cv2.projectPoints(X, np.zeros(3), np.zeros(3), intr.K, intr.dist_coeffs)
    assert np.max(np.abs(intr.project(X) - ref.reshape(-1, 2))) < 1e-9


def test_rig_has_the_documented_baseline_and_axes_crossing_on_the_interface_axis():
    rig = d405_rig(baseline=0.14, convergence_distance=0.25)
    c1, c2 = rig.cameras
    assert np.linalg.norm(c1.T_C_E[:3, 3] - c2.T_C_E[:3, 3]) == pytest.approx(0.14)
    p = np.array([0.0, 0.0, 0.25, 1.0])  # on z_E at 0.25 m
    for cam in rig:
        X_C = inv_T(cam.T_C_E) @ p
        assert abs(X_C[0]) < 1e-12 and abs(X_C[1]) < 1e-12 and X_C[2] > 0


def test_led_illuminance_follows_inverse_square_and_surface_cosine():
    light = Lighting(Led(intensity_cd=30.0, half_angle=np.radians(60)), led_on=True)
    n_facing = np.array([0.0, 0.0, -1.0])  # faces the LED at the origin
    E = light.illuminance(np.array([[0, 0, 0.1], [0, 0, 0.2]]), n_facing, np.eye(4))
    assert E[0] == pytest.approx(30.0 / 0.01)
    assert E[1] / E[0] == pytest.approx(0.25)
    n_tilted = rot_x(np.radians(60)) @ n_facing  # 60 deg incidence: half
    assert light.illuminance(np.array([[0, 0, 0.2]]), n_tilted, np.eye(4))[0] == pytest.approx(
        E[1] / 2
    )
    # outside the 60 deg cone: dark; facing away: dark
    assert light.illuminance(np.array([[0.2, 0, 0.1]]), n_facing, np.eye(4))[0] == 0.0
    assert light.illuminance(np.array([[0, 0, 0.2]]), -n_facing, np.eye(4))[0] == 0.0


def test_led_off_leaves_only_the_ambient_light():
    light = Lighting(led_on=False, ambient_lux=3.0)
    E = light.illuminance(
        np.array([[0, 0, 0.1]]), np.array([0, 0, -1.0]), make_T(np.eye(3), [0, 0, 0])
    )
    assert E[0] == 3.0


def test_shot_and_read_noise_give_poisson_plus_gaussian_variance():
    s = SensorParams()
    rate = np.full((400, 400), 2000.0 / 5e-3, np.float32)  # 2000 e- in 5 ms
    img = expose(rate, s, Exposure(5e-3, 1.0), np.random.default_rng(1)).astype(float)
    g = s.dn_per_electron
    assert img.mean() == pytest.approx(2000 * g, rel=0.01)
    # quantisation adds 1/12 DN^2
    assert img.var() == pytest.approx(g * g * (2000 + s.read_noise_e**2) + 1 / 12, rel=0.05)


def test_exposure_is_reproducible_from_the_generator_and_changes_with_the_seed():
    s = SensorParams()
    rate = np.full((50, 50), 1e5, np.float32)
    a = expose(rate, s, Exposure(0.01, 1.0), np.random.default_rng(7))
    b = expose(rate, s, Exposure(0.01, 1.0), np.random.default_rng(7))
    c = expose(rate, s, Exposure(0.01, 1.0), np.random.default_rng(8))
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_full_well_clips_and_noise_off_is_exact():
    s = SensorParams(noise=False)
    img = expose(np.array([[1e9, 39.2156 / 1e-3]], np.float32), s, Exposure(1e-3, 1.0), None)
    assert img.tolist() == [[255, 1]]


def test_auto_exposure_targets_70_percent_and_saturates_at_frame_time_and_max_gain():
    s = SensorParams()
    e = auto_exposure(s, 7000.0 / 2e-3)  # would reach 7000 e- in 2 ms
    assert e == Exposure(pytest.approx(2e-3), 1.0)
    dark = auto_exposure(s, 0.0)
    assert dark == Exposure(s.exposure_max_s, s.gain_max)


def test_defocus_is_smallest_at_the_focus_distance():
    s = SensorParams()
    assert defocus_sigma_px(s, 0.123) == pytest.approx(s.sigma0_px)
    assert defocus_sigma_px(s, 0.5) > defocus_sigma_px(s, 0.3) > defocus_sigma_px(s, 0.15)
    assert defocus_sigma_px(SensorParams(blur=False), 0.5) == 0.0


def test_undistortion_inverts_distortion():
    intr = d405_intrinsics(dist=(-0.06, 0.03, 0.0005, -0.0003, 0.001))
    # inside the field of view (|x/z| < 0.9, |y/z| < 0.5)
    X = np.random.default_rng(3).uniform([-0.18, -0.1, 0.2], [0.18, 0.1, 0.5], (200, 3))
    uv = intr.project(X)
    ideal = np.column_stack(
        (intr.fx * X[:, 0] / X[:, 2] + intr.cx, intr.fy * X[:, 1] / X[:, 2] + intr.cy)
    )
    assert np.max(np.abs(intr.undistort_pixels(uv) - ideal)) < 1e-8
