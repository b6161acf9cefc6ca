"""The ``oisi.arm.iiwa`` unit: energy, joint stops, saturation, wrench frame, servo, state."""

import logging

import numpy as np
import pinocchio as pin
import pytest

from oisi_verif.arm.model import load_arm
from oisi_verif.arm.units import IiwaArm
from oisi_verif.errors import ConfigError

H = 1e-3
FREE_SPIN = {
    "dq0.a1": 0.3,
    "dq0.a2": -0.4,
    "dq0.a3": 0.2,
    "dq0.a4": 0.5,
    "dq0.a5": -0.3,
    "dq0.a6": 0.6,
    "dq0.a7": 1.0,
}


def make(**params):
    u = IiwaArm("arm")
    u.setup(params)
    u.initialize(0.0)
    return u


def run(u, n, t0=0.0):
    for k in range(n):
        u.do_step(t0 + k * H, H)


@pytest.mark.parametrize("integrator,substeps", [("rk4", 1), ("euler", 8)])
def test_free_arm_conserves_energy_over_2_s(integrator, substeps):
    # gravity, damping and control off; the arm spins freely from a non-zero velocity
    u = make(
        mode="torque",
        gravity=False,
        damping=0.0,
        compute_energy=True,
        integrator=integrator,
        n_substeps=substeps,
        **FREE_SPIN,
    )
    e0 = u.energy_kinetic
    worst = 0.0
    for k in range(2000):
        u.do_step(k * H, H)
        worst = max(worst, abs(u.energy_kinetic / e0 - 1.0))
    assert e0 > 0.5
    assert u.at_stop == 0  # no joint stop touched (they would dissipate)
    assert worst < 1e-3


def test_hanging_arm_conserves_kinetic_plus_potential_energy():
    # the arm upside down (gravity along +z), released in a bent planar pose: it swings
    # in its plane (a triple pendulum through A2, A4, A6) about the hanging equilibrium
    q0 = {f"q0.a{i}": v for i, v in zip(range(1, 8), (0, 0.3, 0, 0.4, 0, -0.3, 0))}
    u = make(mode="torque", gravity=True, **{"g_world.z": 9.81}, compute_energy=True, **q0)
    e0 = u.energy_kinetic + u.energy_potential
    ke_max = 0.0
    worst = 0.0
    for k in range(2000):
        u.do_step(k * H, H)
        ke_max = max(ke_max, u.energy_kinetic)
        worst = max(worst, abs(u.energy_kinetic + u.energy_potential - e0))
    assert u.at_stop == 0
    assert ke_max > 1.0  # it really swings: joules of kinetic energy
    assert worst < 1e-3 * ke_max  # 0.1 % of the energy exchanged


def test_joint_stop_holds_joint_at_limit_and_warns_once(caplog):
    tau = np.zeros(7)
    tau[3] = -20.0  # A4 driven towards its -120 deg stop (gravity off)
    u = make(mode="torque", gravity=False)
    u.tau = tau
    with caplog.at_level(logging.WARNING):
        run(u, 3000)
    q4 = u.q[3]
    assert q4 >= -np.radians(120.0) - 1e-12
    assert q4 == pytest.approx(-np.radians(120.0), abs=1e-9)
    assert u.at_stop > 0
    msgs = [r.getMessage() for r in caplog.records if "stop" in r.getMessage()]
    assert len(msgs) == 1 and "A4" in msgs[0]


def test_torque_saturation_clips_to_datasheet_and_warns_once(caplog):
    u = make(mode="torque", gravity=False)
    tau = np.zeros(7)
    tau[0] = 1000.0
    u.tau = tau
    with caplog.at_level(logging.WARNING):
        run(u, 5)
    assert u.tau_applied[0] == pytest.approx(320.0)
    assert u.saturated > 0
    msgs = [r.getMessage() for r in caplog.records if "saturated" in r.getMessage()]
    assert len(msgs) == 1 and "A1" in msgs[0]


def test_external_wrench_acts_at_tool_origin_in_world_axes():
    # from rest, gravity off: the tool's first acceleration is J M^-1 J^T W
    u = make(mode="torque", gravity=False)
    W = np.array([3.0, -2.0, 5.0, 0.2, 0.1, -0.3])
    u.wrench_ext = W
    arm = load_arm()
    d = arm.model.createData()
    q = u.q
    J = pin.computeFrameJacobian(
        arm.model, d, q, arm.tool_id, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    )
    M = pin.crba(arm.model, d, q)
    M = np.triu(M) + np.triu(M, 1).T
    ddq_expected = np.linalg.solve(M, J.T @ W)
    u.do_step(0.0, 1e-6)  # a tiny step: the acceleration at the start
    # ddq of the last substep is the one at the start of the step
    np.testing.assert_allclose(u._ddq, ddq_expected, rtol=1e-6, atol=1e-9)


def test_position_mode_holds_pose_under_gravity():
    u = make()
    u.q_d = u.q0
    p0 = u.tool_pos
    run(u, 500)
    np.testing.assert_allclose(u.tool_pos, p0, atol=1e-9)


def test_position_mode_static_deflection_is_J_Kp_inv_Jt_W():
    u = make(mode="position")
    u.q_d = u.q0
    W = np.array([10.0, 0.0, -5.0, 0.0, 0.0, 0.0])
    u.wrench_ext = W
    run(u, 2000)  # the servo is critically damped at 20 Hz: settled after 2 s
    arm = load_arm()
    J = pin.computeFrameJacobian(
        arm.model, arm.model.createData(), u.q0, arm.tool_id, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    )
    dx = J @ np.linalg.solve(u.servo.kp, J.T @ W)
    p0 = pin.framesForwardKinematics(arm.model, d := arm.model.createData(), u.q0)
    p0 = d.oMf[arm.tool_id].translation
    # linear theory vs the nonlinear arm: deflections of ~0.7 mm agree to a few percent
    np.testing.assert_allclose(u.tool_pos - p0, dx[:3], rtol=0.05, atol=2e-6)
    assert np.linalg.norm(dx[:3]) > 1e-4


def test_servo_puts_every_joint_mode_at_the_servo_frequency():
    u = make(servo_omega=100.0, servo_zeta=0.7)
    arm = load_arm()
    M = pin.crba(arm.model, arm.model.createData(), u.q0)
    M = np.triu(M) + np.triu(M, 1).T
    A = np.block(
        [
            [np.zeros((7, 7)), np.eye(7)],
            [-np.linalg.solve(M, u.servo.kp), -np.linalg.solve(M, u.servo.kd)],
        ]
    )
    ev = np.linalg.eigvals(A)
    np.testing.assert_allclose(np.abs(ev), 100.0, rtol=1e-6)  # natural frequency
    np.testing.assert_allclose(-ev.real / np.abs(ev), 0.7, rtol=1e-6)  # damping ratio


def test_gravity_off_arm_at_rest_stays_at_rest():
    u = make(mode="torque", gravity=False)
    run(u, 200)
    np.testing.assert_allclose(u.q, u.q0, atol=1e-15)


def test_gravity_on_unpowered_arm_falls():
    u = make(mode="torque", gravity=True)
    run(u, 100)
    assert np.linalg.norm(u.q - u.q0) > 1e-3


def test_tool_pose_and_twist_outputs_match_pinocchio():
    u = make(mode="torque", gravity=False, **FREE_SPIN)
    run(u, 37)
    arm = load_arm()
    d = arm.model.createData()
    pin.forwardKinematics(arm.model, d, u.q, u.dq)
    oMf = pin.updateFramePlacement(arm.model, d, arm.tool_id)
    np.testing.assert_allclose(u.tool_pos, oMf.translation, atol=1e-12)
    Rq = pin.Quaternion(
        np.array([u.tool_quat[1], u.tool_quat[2], u.tool_quat[3], u.tool_quat[0]])
    ).toRotationMatrix()
    np.testing.assert_allclose(Rq, oMf.rotation, atol=1e-12)
    tw = pin.getFrameVelocity(
        arm.model, d, arm.tool_id, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    ).vector
    np.testing.assert_allclose(u.tool_twist, tw, atol=1e-12)


def test_rollback_replays_bit_identically():
    u = make(mode="torque", gravity=True, **FREE_SPIN)
    run(u, 10)
    s = u.get_state()
    u.do_step(0.01, H)
    a = list(u.v)
    u.set_state(s)
    u.do_step(0.01, H)
    assert list(u.v) == a


def test_bad_mode_and_start_outside_limits_are_config_errors():
    with pytest.raises(ConfigError, match="mode"):
        make(mode="velocity")
    with pytest.raises(ConfigError, match="q0"):
        make(**{"q0.a2": 2.5})


def test_sensor_frame_outputs_match_pinocchio_frame():
    u = make(mode="torque", gravity=False, **FREE_SPIN)
    run(u, 25)
    arm = load_arm()
    d = arm.model.createData()
    pin.forwardKinematics(arm.model, d, u.q, u.dq)
    oMs = pin.updateFramePlacement(arm.model, d, arm.sensor_id)
    np.testing.assert_allclose(
        u.v[u.index_of("sensor.pos.x") : u.index_of("sensor.pos.x") + 3],
        oMs.translation,
        atol=1e-12,
    )
    tw = pin.getFrameVelocity(
        arm.model, d, arm.sensor_id, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    ).vector
    i = u.index_of("sensor.twist.vx")
    np.testing.assert_allclose(u.v[i : i + 6], tw, atol=1e-12)


def test_wrench_given_at_the_sensor_point_equals_the_same_wrench_moved_to_the_tool():
    a = make(mode="torque", gravity=False, wrench_point="sensor")
    b = make(mode="torque", gravity=False)
    f = np.array([3.0, -2.0, 5.0])
    a.wrench_ext = np.concatenate([f, [0.1, 0.0, 0.0]])
    # the sensor origin is 86 mm behind the tool along the tool z (pointing down: world -z)
    r = a.v[a.index_of("sensor.pos.x") : a.index_of("sensor.pos.x") + 3] - a.tool_pos
    b.wrench_ext = np.concatenate([f, np.array([0.1, 0.0, 0.0]) + np.cross(r, f)])
    run(a, 1)  # one step: afterwards the lever arm turns with the tool in a, not in b
    run(b, 1)
    np.testing.assert_allclose(a._ddq, b._ddq, rtol=1e-12, atol=1e-12)
    assert np.abs(a._ddq).max() > 1e-3


def test_payload_out_of_the_model_removes_the_interface_mass():
    u = make(payload_in_model=False)
    assert pin.computeTotalMass(u.dyn.model) == pytest.approx(21.97 - 1.0, abs=1e-9)
