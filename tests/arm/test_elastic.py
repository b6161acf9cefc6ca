"""Elastic joints of ``oisi.arm.iiwa`` (``joint_model = "elastic"``): free-space tracking,
static stiffness against (J C_q J^T)^-1, the two-inertia frequency of one joint, energy,
both executions, rollback, refusals of non-physical values; the stiffness functions and
the ``arm-stiffness`` command."""

import json
import math

import numpy as np
import pinocchio as pin
import pytest

from oisi_verif.arm import iiwa14_data as data
from oisi_verif.arm.model import load_arm, orientation_error, rotation_from_quat_wxyz
from oisi_verif.arm.stiffness import DOCKING_Q, natural_frequencies, tool_stiffness
from oisi_verif.arm.units import IiwaArm
from oisi_verif.cli import main
from oisi_verif.cosim.simulate import prepare, simulate
from oisi_verif.cosim.variables import Causality
from oisi_verif.errors import ConfigError

H = 1e-3
ELASTIC = {"joint_model": "elastic", "integrator": "euler"}
DOCK = {f"q0.a{i + 1}": v for i, v in enumerate(DOCKING_Q)}


def make(**params):
    u = IiwaArm("arm")
    u.setup(params)
    u.initialize(0.0)
    return u


def mass_matrix(q):
    arm = load_arm()
    M = pin.crba(arm.model, arm.model.createData(), np.asarray(q, dtype=float))
    return np.triu(M) + np.triu(M, 1).T


def tool_pose_delta(u, p0, R0):
    """(dp [m], rotation vector [rad]) of the tool from (p0, R0), world axes."""
    R = rotation_from_quat_wxyz(u.tool_quat)
    return np.concatenate([u.tool_pos - p0, orientation_error(R, R0)])


# ------------------------------------------------------------------ the model
def test_free_arm_under_gravity_settles_at_the_set_point():
    # a smooth 1 s move of every joint, then 2 s of hold: the link ends on q_d, the
    # springs carry the gravity torque, the motors sit K_j^-1 g(q_d) beyond the links
    u = make(mode="position", compute_acc=False, **ELASTIC, **DOCK)
    q0 = u.q0
    dq = np.array([0.05, -0.04, 0.06, 0.05, -0.08, 0.06, 0.1])
    for k in range(3000):
        s = min(1.0, k * H / 1.0)
        u.q_d = q0 + dq * s * s * (3.0 - 2.0 * s)
        u.do_step(k * H, H)
    q_d = q0 + dq
    g = load_arm().model.createData()
    g = pin.computeGeneralizedGravity(load_arm().model, g, q_d)
    np.testing.assert_allclose(u.q, q_d, atol=1e-9)
    np.testing.assert_allclose(u.dq, 0.0, atol=1e-8)
    np.testing.assert_allclose(u.tau_J, g, atol=1e-6)
    np.testing.assert_allclose(u.theta, q_d + g / u.joints.K, atol=1e-9)
    assert abs(g[1]) > 40.0  # A2 really carries the arm
    assert u.saturated == 0 and u.at_stop == 0


def test_static_tool_deflection_is_the_compliance_times_the_wrench():
    # a wrench at the tool, gravity on: the deflection after 3 s is (J C_q J^T) W with
    # C_q = K_j^-1 + K_pm^-1 (the gravity gradient drops out of the static balance)
    u = make(mode="position", wrench_point="tool", compute_acc=False, **ELASTIC, **DOCK)
    u.q_d = u.q0
    p0, R0 = u.tool_pos.copy(), rotation_from_quat_wxyz(u.tool_quat)
    W = np.array([10.0, -6.0, 8.0, 0.3, -0.2, 0.4])
    u.wrench_ext = W
    for k in range(3000):
        u.do_step(k * H, H)
    d = tool_pose_delta(u, p0, R0)
    C = tool_stiffness(DOCKING_Q, "elastic").compliance_world()
    np.testing.assert_allclose(d, C @ W, rtol=0.01, atol=2e-7)
    assert np.linalg.norm(d[:3]) > 1e-4
    # not the rigid servo's, nor the bound of an infinitely stiff motor loop
    for other in (
        tool_stiffness(DOCKING_Q, "rigid").compliance_world(),
        tool_stiffness(DOCKING_Q, "elastic", motor_stiff=True).compliance_world(),
    ):
        assert np.linalg.norm(other @ W - d) > 0.1 * np.linalg.norm(d)


@pytest.mark.parametrize("joint", [1, 3])
def test_one_joint_oscillates_at_its_two_inertia_frequency(joint):
    # torque mode, motors free, no damping, gravity off; the other joints held (huge
    # rotors, stiff springs): joint i is a two-mass oscillator, omega^2 = K (1/B + 1/M_ii)
    held = {}
    for i in range(7):
        if i != joint:
            held.update(
                {
                    f"rotor_inertia.a{i + 1}": 10.0,
                    f"gear_stiffness.a{i + 1}": 1e9,
                    f"sensor_stiffness.a{i + 1}": 1e9,
                }
            )
    u = make(
        mode="torque",
        gravity=False,
        joint_zeta=0.0,
        n_substeps=10,
        compute_acc=False,
        **ELASTIC,
        **DOCK,
        **held,
    )
    j = u.joints
    w = math.sqrt(j.K[joint] * (1.0 / j.B[joint] + 1.0 / mass_matrix(u.q0)[joint, joint]))
    u._theta[joint] += 1e-4  # a twist of the spring, released at rest
    n = int(12 * 2 * math.pi / w / H)
    t = (np.arange(n) + 1) * H
    tj = np.empty(n)
    for k in range(n):
        u.do_step(k * H, H)
        tj[k] = u.tau_J[joint]
    tj -= tj.mean()
    i = np.nonzero(np.sign(tj[:-1]) * np.sign(tj[1:]) < 0)[0]
    tc = t[i] - tj[i] * (t[i + 1] - t[i]) / (tj[i + 1] - tj[i])  # zero crossings
    w_meas = math.pi / np.mean(np.diff(tc))
    assert len(tc) >= 20
    assert w_meas == pytest.approx(w, rel=0.01)
    assert j.natural_frequency_free(np.diag(mass_matrix(u.q0)))[joint] == pytest.approx(w)


def test_free_spinning_elastic_arm_does_not_gain_energy():
    # torque mode, zero torque, gravity off, no joint damping: links + motors + springs;
    # the implicit springs may only lose energy (numerical damping), never gain it
    spin = {f"dq0.a{i + 1}": v for i, v in enumerate((0.1, -0.12, 0.06, 0.15, -0.1, 0.2, 0.3))}
    u = make(mode="torque", gravity=False, joint_zeta=0.0, compute_energy=True, **ELASTIC, **spin)
    e0 = u.energy_kinetic + u.energy_potential
    e = np.empty(2000)
    for k in range(2000):
        u.do_step(k * H, H)
        e[k] = u.energy_kinetic + u.energy_potential
    assert u.at_stop == 0
    assert e0 > 0.1
    assert e.max() <= e0 * (1.0 + 1e-6)
    assert np.diff(e).max() <= 1e-6 * e0
    assert e[-1] > 0.5 * e0  # and it is a spin, not a crash into damping


def test_rollback_replays_the_elastic_arm_bit_identically():
    u = make(mode="position", compute_acc=False, **ELASTIC, **DOCK)
    u.q_d = u.q0 + 0.01
    for k in range(10):
        u.do_step(k * H, H)
    s = u.get_state()
    u.do_step(0.01, H)
    a, th = list(u.v), u._theta.copy()
    u.do_step(0.011, H)
    u.set_state(s)
    u.do_step(0.01, H)
    assert list(u.v) == a
    assert np.array_equal(u._theta, th)
    assert not np.array_equal(u.theta, u.q)  # the motors are their own state


def test_general_elastic_step_equals_the_fast_step():
    # compute_acc takes the general path (step_unit_block_elastic + _publish), without it
    # the kernel step (arm_elastic_kernel, run from Python): the same state, bit for bit
    a = make(mode="position", compute_acc=True, **ELASTIC, **DOCK)
    b = make(mode="position", compute_acc=False, **ELASTIC, **DOCK)
    for u in (a, b):
        u.wrench_ext = np.array([5.0, -3.0, 2.0, 0.1, 0.0, -0.1])
        for k in range(50):
            u.q_d = u.q0 + 1e-3 * k
            u.do_step(k * H, H)
    assert np.array_equal(a._q, b._q) and np.array_equal(a._theta, b._theta)
    assert np.array_equal(a.tau_J, b.tau_J) and np.array_equal(a.tau_applied, b.tau_applied)


def _outputs(path, overrides):
    _, master, _ = prepare(path, stop_time=0.01, overrides=overrides)
    return [
        f"{n}.{v.name}"
        for n, e in master.system.entries.items()
        for v in e.unit.variables
        if v.causality is Causality.OUTPUT
    ]


@pytest.mark.parametrize("ctrl", ["compliant", "impedance"])
def test_elastic_arm_compiled_equals_python(ctrl):
    """Position mode (compliant) and torque mode (impedance), with the contact's mount
    stiffness coupled: every output, every tick, bit for bit."""
    path = f"scenarios/dock_{ctrl}.yml"
    ov = {"arm.joint_model": "elastic"}
    names = _outputs(path, ov)
    py = simulate(path, record=names, execution="python", overrides=ov, stop_time=0.6)
    co = simulate(path, record=names, execution="compiled", overrides=ov, stop_time=0.6)
    assert co.info.execution == "compiled", co.info.execution_note
    assert (py.time == co.time).all()
    assert not [n for n in names if not (py.signals[n] == co.signals[n]).all()]
    assert np.abs(py.signals["arm.tau_J.a2"]).max() > 40.0


# ------------------------------------------------------------------ refusals
@pytest.mark.parametrize(
    "param,value,field",
    [
        ("gear_stiffness.a2", -1.0e4, "gear_stiffness.a2"),
        ("sensor_stiffness.a6", 0.0, "sensor_stiffness.a6"),
        ("rotor_inertia.a3", -1.0e-4, "rotor_inertia.a3"),
        ("gear_ratio.a1", 0.0, "gear_ratio.a1"),
        ("joint_zeta", -0.1, "joint_zeta"),
        ("motor_omega", 0.0, "motor_omega"),
        ("motor_zeta", float("nan"), "motor_zeta"),
        ("integrator", "rk4", "integrator"),
        ("joint_model", "flexible", "joint_model"),
    ],
)
def test_non_physical_joint_parameters_are_config_errors_naming_the_field(param, value, field):
    params = {**ELASTIC, param: value}
    with pytest.raises(ConfigError) as exc:
        make(**params)
    assert exc.value.field == field
    assert "\n" not in str(exc.value)


def test_a_scenarios_bad_arm_parameter_names_its_field_once():
    """The unit names the parameter, the master says where in the file it is: the field
    is system.units.<unit>.<parameter> (the unit's name not repeated)."""
    from oisi_verif.cosim.simulate import simulate

    with pytest.raises(ConfigError) as exc:
        simulate(
            "scenarios/dock_compliant.yml",
            overrides={"arm.joint_model": "flexible"},
            stop_time=0.01,
        )
    assert exc.value.field == "system.units.arm.joint_model"


def test_rigid_default_has_no_motor_state_and_reports_q_and_tau():
    u = make()
    assert u.joint_model == "rigid" and u.joints is None
    u.q_d = u.q0
    u.do_step(0.0, H)
    assert np.array_equal(u.theta, u.q) and np.array_equal(u.tau_J, u.tau_applied)


# ------------------------------------------------------------------ data and stiffness
def test_drive_data_are_the_catalogue_and_assumption_values():
    # typed again: CSG 32 K2 and the sensor's 0.1 deg at 320 N m, in series (A2)
    k_gear, k_sensor = 11.0e4, 320.0 / math.radians(0.1)
    assert data.DEFAULT_DRIVES.joint_stiffness[1] == pytest.approx(
        k_gear * k_sensor / (k_gear + k_sensor)
    )
    assert data.DEFAULT_DRIVES.reflected_inertia[0] == pytest.approx(1.737e-4 * 160**2)
    for k, (a, b) in zip(data.GEAR_STIFFNESS, data.GEAR_STIFFNESS_RANGE):
        assert a <= k <= b
    for j, (a, b) in zip(data.ROTOR_INERTIA, data.ROTOR_INERTIA_RANGE):
        assert a <= j <= b


def test_gear_segments_follow_the_gravity_torque_at_the_docking_pose():
    arm = load_arm()
    g = pin.computeGeneralizedGravity(arm.model, arm.model.createData(), np.array(DOCKING_Q))
    for i, (size, kg) in enumerate(zip(data.HD_SIZE, data.GEAR_STIFFNESS)):
        t1, t2, k1, k2, _ = data.HD_STIFFNESS[size]
        assert kg == (k1 if abs(g[i]) < t1 else k2), i


def test_rigid_tool_stiffness_is_omega_squared_times_the_cartesian_inertia():
    arm = load_arm()
    q = np.array(DOCKING_Q)
    d = arm.model.createData()
    J = pin.computeFrameJacobian(arm.model, d, q, arm.tool_id, pin.ReferenceFrame.LOCAL)
    Lam = np.linalg.inv(J @ np.linalg.solve(mass_matrix(q), J.T))
    ts = tool_stiffness(q, "rigid")
    np.testing.assert_allclose(
        ts.K, (2 * math.pi * 20.0) ** 2 * Lam, rtol=1e-6, atol=1e-6 * np.abs(ts.K).max()
    )
    np.testing.assert_allclose(natural_frequencies(q, "rigid"), 2 * math.pi * 20.0, rtol=1e-9)


def test_elastic_tool_stiffness_is_the_series_joint_compliance_mapped_to_the_tool():
    q = np.array(DOCKING_Q)
    j = data.DEFAULT_DRIVES
    B = np.array(j.reflected_inertia)
    c = 1.0 / np.array(j.joint_stiffness) + 1.0 / (j.motor_omega**2 * B)
    arm = load_arm()
    J = pin.computeFrameJacobian(
        arm.model, arm.model.createData(), q, arm.tool_id, pin.ReferenceFrame.LOCAL
    )
    ts = tool_stiffness(q, "elastic")
    np.testing.assert_allclose(ts.C, J @ np.diag(c) @ J.T, rtol=1e-12, atol=1e-18)
    assert ts.k_force[0] == pytest.approx(1.0 / ts.C[0, 0])
    # softer than the joints alone, and the lowest mode below the motor loop's frequency
    stiff = tool_stiffness(q, "elastic", motor_stiff=True)
    assert (stiff.k_force > ts.k_force).all()
    assert natural_frequencies(q, "elastic")[0] < j.motor_omega


# ------------------------------------------------------------------ the command
def test_arm_stiffness_command_prints_the_tool_stiffness(capsys):
    assert main(["arm-stiffness", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    ts = tool_stiffness(DOCKING_Q, "elastic")
    assert rep["k_force"]["x"] == pytest.approx(ts.k_force[0], rel=1e-12)
    assert rep["k_force"]["rz"] == pytest.approx(ts.k_force[5], rel=1e-12)
    assert rep["lowest_natural_frequency_hz"] == pytest.approx(
        natural_frequencies(DOCKING_Q, "elastic")[0] / (2 * math.pi)
    )
    assert (
        main(
            [
                "arm-stiffness",
                "--joint-model",
                "rigid",
                "--q",
                "0",
                "30",
                "0",
                "-80",
                "0",
                "60",
                "0",
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "rigid joints" in out and "20.00 Hz" in out


def test_arm_stiffness_command_refuses_a_pose_outside_the_limits(capsys):
    assert main(["arm-stiffness", "--q", "0", "30", "0", "-80", "0", "60", "200"]) == 2
    err = capsys.readouterr().err
    assert "--q" in err and "A7" in err and err.count("\n") == 1
