"""The vision units: camera pair (30 Hz, seeded, rollback), PBVS, kinematic end effector."""

import numpy as np
import pytest

from oisi_verif.cosim.registry import get_unit_class
from oisi_verif.errors import ConfigError
from oisi_verif.vision.pbvs import pbvs_twist, predocking_pose
from oisi_verif.vision.transforms import R_to_quat, make_T, pose_to_T, rot_x, rot_y, rotation_angle

H = 0.033  # frame period of the 30 Hz unit (step_multiple 33 on a 1 ms base step)


def _camera(**params):
    u = get_unit_class("oisi.vision.camera_pair")("cam")
    u.setup(params)
    u.initialize(0.0)
    return u


def _set_module(u, T_G_W):
    u.module_pos = T_G_W[:3, 3]
    u.module_quat = R_to_quat(T_G_W[:3, :3])


def test_camera_pair_declares_dotted_pose_variables():
    cls = get_unit_class("oisi.vision.camera_pair")
    names = {v.name for v in cls.variables}
    for n in (
        "ee.pos.x",
        "ee.quat.w",
        "module.pos.z",
        "module.quat.z",
        "est.pos.x",
        "est.quat.w",
        "valid",
        "latency",
        "seed",
        "err.pos",
    ):
        assert n in names
    assert cls.feedthrough == {}


def test_camera_pair_estimates_the_module_pose_within_a_millimetre():
    u = _camera(seed=3)
    T_E_W = make_T(rot_y(0.2), [0.3, -0.1, 0.5])
    u.ee_pos, u.ee_quat = T_E_W[:3, 3], R_to_quat(T_E_W[:3, :3])
    T_G_W = T_E_W @ make_T(rot_x(np.pi) @ rot_y(np.radians(10)), [0.01, 0.0, 0.3])
    _set_module(u, T_G_W)
    assert u.valid is False and u.latency == 0.0
    u.do_step(0.0, H)
    assert u.valid and u.n_cameras == 2
    est = pose_to_T(u.est_pos, u.est_quat)
    assert np.linalg.norm(est[:3, 3] - T_G_W[:3, 3]) < 1e-3
    assert u.err_pos == pytest.approx(np.linalg.norm(est[:3, 3] - T_G_W[:3, 3]), abs=1e-12)
    assert rotation_angle(est[:3, :3], T_G_W[:3, :3]) < np.radians(1.0)
    assert u.latency == pytest.approx(H)


def test_rollback_replays_the_same_noise_and_seeds_differ():
    u = _camera(seed=11)
    u.do_step(0.0, H)
    state = u.get_state()
    u.do_step(H, H)
    first = (u.est_pos.tolist(), u.est_quat.tolist())
    u.set_state(state)
    u.do_step(H, H)
    assert (u.est_pos.tolist(), u.est_quat.tolist()) == first
    v = _camera(seed=12)
    v.do_step(0.0, H)
    v.do_step(H, H)
    assert v.est_pos.tolist() != first[0]


def test_led_off_in_the_dark_gives_invalid_and_an_ageing_estimate():
    u = _camera(seed=0)
    u.do_step(0.0, H)
    assert u.valid
    held = u.est_pos.tolist()
    u.set_value("led_on", False)
    u.do_step(H, H)
    u.do_step(2 * H, H)
    assert u.valid is False and u.n_cameras == 0
    assert u.est_pos.tolist() == held  # last estimate held
    assert u.latency == pytest.approx(3 * H)  # captured at t = 0


def test_bad_dictionary_is_a_config_error_naming_the_parameter():
    with pytest.raises(ConfigError, match="parameters.dictionary"):
        _camera(dictionary="DICT_NOPE")


def test_predocking_pose_faces_the_module_at_the_standoff():
    T_G_W = make_T(rot_y(0.4), [0.1, 0.2, 0.3])
    T = predocking_pose(T_G_W, 0.15)
    assert np.allclose(T[:3, 2], -T_G_W[:3, 2])  # z_E* = -z_G
    assert np.allclose(T[:3, 3], T_G_W[:3, 3] + 0.15 * T_G_W[:3, 2])


def test_pbvs_saturates_by_scaling_and_keeps_the_direction():
    T_t = make_T(rot_x(0.5), [0.3, 0.4, 0.0])
    v, w, e_t, th = pbvs_twist(np.eye(4), T_t, 2.0, 2.0, 0.1, 0.2)
    assert np.linalg.norm(v) == pytest.approx(0.1)
    assert np.allclose(v / np.linalg.norm(v), e_t / np.linalg.norm(e_t))
    assert np.linalg.norm(w) == pytest.approx(0.2) and np.allclose(th, [0.5, 0, 0])
    v, w, _, _ = pbvs_twist(np.eye(4), make_T(np.eye(3), [0.01, 0, 0]), 2.0, 2.0, 0.1, 0.2)
    assert np.allclose(v, [0.02, 0, 0])  # unsaturated: K_p e_t


def test_pbvs_commands_zero_without_a_valid_estimate():
    p = get_unit_class("oisi.vision.pbvs")("pbvs")
    p.setup({})
    p.est_pos = [0.0, 0.0, 0.5]
    p.valid = False
    p.update_outputs(0.0)
    assert np.all(p.vel == 0.0) and np.all(p.omega == 0.0) and not p.converged


def test_pbvs_with_an_ideal_arm_converges_exponentially():
    """Sampled loop e <- (1 - K h) e with an exact estimate and no saturation."""
    p = get_unit_class("oisi.vision.pbvs")("pbvs")
    K, h = 1.5, 0.033
    p.setup({"K_p": K, "K_r": K, "v_max": 10.0, "omega_max": 10.0})
    ee = get_unit_class("oisi.vision.kinematic_ee")("ee")
    ee.setup({})
    ee.initialize(0.0)
    T_G_W = make_T(rot_x(np.pi) @ rot_y(0.2), [0.05, -0.02, 0.4])
    p.est_pos, p.est_quat, p.valid = T_G_W[:3, 3], R_to_quat(T_G_W[:3, :3]), True
    errs = []
    for n in range(60):
        p.ee_pos, p.ee_quat = ee.pos, ee.quat
        p.update_outputs(n * h)
        errs.append(p.err_pos)
        ee.vel, ee.omega = p.vel, p.omega
        ee.do_step(n * h, h)
    ratio = (1 - K * h) ** 59
    assert errs[-1] == pytest.approx(errs[0] * ratio, rel=0.02)


def test_pbvs_scenario_reaches_the_predocking_pose_through_the_vision_loop():
    from pathlib import Path

    from oisi_verif.cosim.simulate import simulate

    scn = Path(__file__).resolve().parents[2] / "scenarios" / "vision_pbvs.yml"
    r = simulate(str(scn))
    s = r.signals
    assert s["pbvs.converged"][-1] == 1.0 and r.time[-1] < 8.0
    assert s["pbvs.err.pos"][-1] <= 1e-3
    valid = s["cam.valid"] > 0.5
    assert valid[1:].all() and np.max(s["cam.err.pos"][valid]) < 2e-3


def test_led_outage_scenario_turns_invalid_without_error_and_recovers():
    from pathlib import Path

    from oisi_verif.cosim.simulate import simulate

    scn = Path(__file__).resolve().parents[2] / "scenarios" / "vision_led_outage.yml"
    r = simulate(str(scn))
    t, s = r.time, r.signals
    dark = (t > 0.55) & (t < 0.99)
    lit = ((t > 0.05) & (t < 0.49)) | (t > 1.05)
    assert np.all(s["cam.valid"][dark] == 0.0) and np.all(s["cam.valid"][lit] == 1.0)
    assert s["cam.latency"][dark].max() > 0.45  # age of the held estimate
    assert np.max(s["cam.err.pos"][lit]) < 0.5e-3


def test_published_quaternion_keeps_its_sign_for_a_module_facing_the_camera():
    """Facing the camera the module's quaternion has w ~ 0; noise must not flip q to -q."""
    u = _camera(seed=5)
    T_G_W = make_T(rot_x(np.pi) @ rot_y(np.radians(0.5)), [0.0, 0.0, 0.3])
    _set_module(u, T_G_W)
    qs = []
    for n in range(8):
        u.do_step(n * H, H)
        qs.append(u.est_quat)
    dots = [float(np.dot(a, b)) for a, b in zip(qs, qs[1:])]
    assert min(dots) > 0.99
