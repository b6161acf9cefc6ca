"""Position, compliant (eqs 6-7) and impedance controllers on the iiwa model, in closed
loop with the engine; contact is a linear test wall (tests/control/harness.py)."""

import numpy as np
import pinocchio as pin
import pytest

from oisi_verif.arm.model import load_arm
from oisi_verif.arm.units import IiwaArm
from oisi_verif.control.laws import (
    CartesianImpedance,
    CompliantDocking,
    CompliantGains,
    ImpedanceGains,
)
from oisi_verif.control.units import ImpedanceController
from oisi_verif.cosim.simulate import simulate
from oisi_verif.errors import SimulationError

from .harness import scenario

# the default start pose has the tool at (0.55, 0, 0.40), pointing down; a target 10 mm
# lower with a 10 mm stand-off makes the transfer a no-op, so runs start with the feed
START_AT_STANDOFF = {"target.pos.z": 0.39, "d_standoff": 0.01, "T1": 0.05}


def test_compliant_law_is_eq_6_by_hand():
    g = CompliantGains(K_f=1e-6, K_c=2e-6, K_c_rot=3e-4, F_d=10.0)
    F_r = np.array([1.0, -2.0, -4.0, 0.1, 0.2, -0.3])
    dx = CompliantDocking(g).delta(F_r)
    # z: (F_rz - F_d,z) K_f with F_d,z = -10 N; others: F_r K_c
    np.testing.assert_allclose(dx, [2e-6, -4e-6, 6e-6, 3e-5, 6e-5, -9e-5], rtol=1e-12)
    assert CompliantDocking(g).delta(np.zeros(6), scale=0.5)[2] == pytest.approx(5e-6)


def test_position_controller_tracks_the_plan_to_standoff_and_along_the_feed():
    res = simulate(
        scenario(
            "position",
            stop_time=0.6,
            ctrl_params={"target.pos.z": 0.30, "d_standoff": 0.08, "T1": 0.3},
            record=["arm.tool.pos.x", "arm.tool.pos.z", "ctrl.x_d.pos.z"],
        )
    )
    z, zd = res.signals["arm.tool.pos.z"], res.signals["ctrl.x_d.pos.z"]
    assert z[0] == pytest.approx(0.40, abs=1e-4)
    assert zd[300] == pytest.approx(0.38, abs=1e-12)  # stand-off 80 mm above 0.30
    # feed: 0.3 s after T1 = 0.5 mm of speed ramp + 2.0 mm at 10 mm/s
    assert zd[-1] == pytest.approx(0.38 - 0.0025, abs=1e-9)
    # the 20 Hz critically damped servo lags a 10 mm/s ramp by 2 zeta / omega v = 0.16 mm
    # (+ one cycle of latency)
    assert z[-1] - zd[-1] == pytest.approx(0.01 * 2 / (2 * np.pi * 20) + 1e-5, abs=3e-5)
    assert abs(res.signals["arm.tool.pos.x"][-1] - 0.55) < 5e-5


def test_compliant_free_space_feed_speed_is_K_f_F_d_over_T_and_matches_the_plan():
    rec = ["arm.tool.twist.vz"]
    comp = simulate(
        scenario(
            "compliant",
            stop_time=0.8,
            record=rec,
            ctrl_params={**START_AT_STANDOFF, "K_f": 1e-6, "F_d": 10.0},
        )
    )
    pos = simulate(
        scenario(
            "position", stop_time=0.8, record=rec, ctrl_params={**START_AT_STANDOFF, "v_feed": 0.01}
        )
    )
    vc = comp.signals["arm.tool.twist.vz"][500:800].mean()
    vp = pos.signals["arm.tool.twist.vz"][500:800].mean()
    assert vc == pytest.approx(-0.01, rel=0.02)  # K_f F_d / T = 1e-6 * 10 / 1e-3
    assert vp == pytest.approx(-0.01, rel=0.01)


def test_compliant_settles_at_F_d_and_yields_laterally_against_a_guide():
    wall = {"z_wall": 0.395, "k": 2e5, "c": 100.0, "k_lat": 2000.0, "x_centre": 0.56}
    res = simulate(
        scenario(
            "compliant",
            stop_time=2.5,
            wall_params=wall,
            ctrl_params={**START_AT_STANDOFF, "F_d": 10.0},
            record=["wall.wrench.fz", "wall.wrench.fx", "ft.F_r.fz", "arm.tool.pos.x"],
        )
    )
    fz = res.signals["wall.wrench.fz"]
    assert fz[-1] == pytest.approx(10.0, abs=0.3)  # integral force control on z
    assert res.signals["ft.F_r.fz"][-1] == pytest.approx(-10.0, abs=0.3)
    # pure damper laterally: the guide force dies out as the tool moves to the centre
    assert abs(res.signals["wall.wrench.fx"][-1]) < 1.0
    assert res.signals["arm.tool.pos.x"][-1] > 0.5595


def test_impedance_presses_with_K_t_times_the_overtravel():
    wall = {"z_wall": 0.395, "k": 2e5, "c": 100.0}
    res = simulate(
        scenario(
            "impedance",
            stop_time=2.5,
            wall_params=wall,
            ctrl_params={
                **START_AT_STANDOFF,
                "d_over": 0.005,
                "target.pos.z": 0.395,
                "d_standoff": 0.005,
            },
            record=["wall.wrench.fz"],
        )
    )
    # overtravel 5 mm: the 2000 N/m spring in series with the 2e5 N/m wall
    assert res.signals["wall.wrench.fz"][-1] == pytest.approx(10.0 * 2e5 / 2.02e5, rel=0.02)


def _impedance_pair(**ctrl):
    arm = IiwaArm("arm")
    arm.setup({"mode": "torque"})
    arm.initialize(0.0)
    c = ImpedanceController("ctrl")
    c.setup({"T1": 100.0, "target.pos.z": 0.39, "d_standoff": 0.01, **ctrl})
    c.initialize(0.0)
    return arm, c


def test_impedance_static_stiffness_is_K_t():
    arm, c = _impedance_pair()
    p0 = arm.tool_pos
    arm.wrench_ext = np.array([10.0, 0.0, -6.0, 0.0, 0.0, 0.0])
    for k in range(1500):
        t = k * 1e-3
        arm.tau = c.tau
        arm.do_step(t, 1e-3)
        c.q, c.dq = arm.q, arm.dq
        c.do_step(t, 1e-3)
    np.testing.assert_allclose(arm.tool_pos - p0, [0.005, 0.0, -0.003], atol=5e-5)


def test_impedance_damping_is_2_zeta_sqrt_K_Lambda():
    arm = load_arm()
    law = CartesianImpedance(arm, ImpedanceGains())
    q = np.array([0.1, 0.45, -0.1, -1.5, 0.05, 1.1, 0.2])
    law.torque(q, np.zeros(7), np.zeros(3), np.eye(3), np.zeros(3), np.zeros(3))
    d = arm.model.createData()
    M = pin.crba(arm.model, d, q)
    M = np.triu(M) + np.triu(M, 1).T
    J = pin.computeFrameJacobian(
        arm.model, d, q, arm.tool_id, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    )
    Lam = np.linalg.inv(J @ np.linalg.solve(M, J.T))
    K = np.array([2000.0] * 3 + [200.0] * 3)
    np.testing.assert_allclose(law.last_D, 2 * 0.7 * np.sqrt(K * np.diag(Lam)), rtol=1e-9)
    assert 20.0 < law.last_D[2] < 400.0  # N s/m: a few kg of Cartesian mass


def test_impedance_gains_outside_kuka_ranges_are_rejected():
    with pytest.raises(ValueError, match="5000"):
        ImpedanceGains(K_t=8000.0)


@pytest.mark.parametrize("ctrl", ["position", "compliant", "impedance"])
def test_unreachable_target_fails_at_initialize_with_a_clear_message(ctrl):
    with pytest.raises(SimulationError, match="inverse kinematics failed"):
        simulate(scenario(ctrl, stop_time=0.01, ctrl_params={"target.pos.x": 1.5}))


def test_impedance_kernel_matches_the_numpy_law():
    arm = load_arm()
    law = CartesianImpedance(arm, ImpedanceGains(), q_rest=np.zeros(7))
    q = np.array([0.1, 0.45, -0.1, -1.5, 0.05, 1.1, 0.2])
    dq = np.array([0.02, -0.01, 0.03, 0.0, -0.02, 0.01, 0.05])
    args = (
        q,
        dq,
        np.array([0.5, 0.05, 0.3]),
        pin.exp3(np.array([3.0, 0.1, -0.2])),
        np.array([0.0, 0.0, -0.01]),
        np.array([0.0, 0.01, 0.0]),
    )
    np.testing.assert_allclose(law.torque(*args), law.torque_reference(*args), atol=1e-10)


def test_compliant_kernel_applies_eq_6_in_the_tool_frame():
    from oisi_verif.control.kernels import compliant_update

    g = CompliantGains(K_f=1e-6, K_c=2e-6, K_c_rot=3e-4, F_d=10.0)
    F_r = np.array([1.0, -2.0, -4.0, 0.1, 0.2, -0.3])
    R = pin.exp3(np.array([3.0, 0.2, 0.1]))
    p, Rd = np.array([0.5, 0.0, 0.3]), R.copy()
    compliant_update(p, Rd, F_r, 0.7, g.K_f, g.K_c, g.K_c_rot, g.F_d)
    dx = CompliantDocking(g).delta(F_r, 0.7)
    np.testing.assert_allclose(p, [0.5, 0.0, 0.3] + R @ dx[:3], atol=1e-15)
    np.testing.assert_allclose(Rd, R @ pin.exp3(dx[3:]), atol=1e-14)


def test_pose_error_moves_the_believed_target_not_the_true_one():
    from oisi_verif.control.units import PositionController

    c = PositionController("c")
    c.setup({"pose_error.x": 0.01, "pose_error_yaw": np.radians(5.0)})
    np.testing.assert_allclose(c.plan.p_T, [0.56, 0.0, 0.30], atol=1e-15)
    # the believed face is turned by 5 deg about world z: so is the docking orientation
    R_ref = PositionController("r")
    R_ref.setup({})
    dR = c.plan.R_dock @ R_ref.plan.R_dock.T
    assert np.degrees(np.arctan2(dR[1, 0], dR[0, 0])) == pytest.approx(5.0)


def test_impedance_lateral_stiffness_can_differ_from_the_axial_one():
    np.testing.assert_allclose(ImpedanceGains(K_lat=500.0).K, [500, 500, 2000, 200, 200, 200])
    np.testing.assert_allclose(ImpedanceGains().K, [2000, 2000, 2000, 200, 200, 200])
