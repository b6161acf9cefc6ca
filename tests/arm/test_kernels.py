"""Compiled kernels against their numpy / Pinocchio references."""

import numpy as np
import pinocchio as pin
import pytest

from oisi_verif.arm.kernels import dls_step, log3, quat_wxyz_of
from oisi_verif.arm.model import load_arm, quat_wxyz

RNG = np.random.default_rng(42)


def random_rotations(n):
    out = [
        np.eye(3),
        np.diag([-1.0, 1.0, -1.0]),
        np.diag([1.0, -1.0, -1.0]),
        pin.exp3(np.array([0.0, 0.0, np.pi - 1e-6])),
    ]
    out += [pin.exp3(RNG.normal(size=3) * RNG.uniform(0, 3)) for _ in range(n)]
    return out


def test_quaternion_kernel_matches_pinocchio():
    q = np.zeros(4)
    for R in random_rotations(200):
        quat_wxyz_of(R, q)
        np.testing.assert_allclose(q, quat_wxyz(R), atol=1e-12)


def test_log3_kernel_matches_pinocchio_also_near_pi():
    w = np.zeros(3)
    for R in random_rotations(200):
        log3(R, w)
        ref = pin.log3(R)
        if np.linalg.norm(ref) > np.pi - 1e-3:  # the sign of the axis is free at pi
            np.testing.assert_allclose(pin.exp3(w), R, atol=1e-6)
        else:
            np.testing.assert_allclose(w, ref, atol=1e-9)


def test_dls_step_kernel_is_the_damped_least_squares_update():
    arm = load_arm()
    d = arm.model.createData()
    q = np.array([0.1, 0.5, -0.2, -1.3, 0.1, 1.2, 0.3])
    J = pin.computeFrameJacobian(
        arm.model, d, q, arm.tool_id, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    )
    oMf = d.oMf[arm.tool_id]
    p_d = oMf.translation + [0.003, -0.002, 0.001]
    R_d = pin.exp3(np.array([0.01, -0.02, 0.005])) @ oMf.rotation
    out, e = np.zeros(7), np.zeros(6)
    ep, er = dls_step(
        q, J, oMf.translation, oMf.rotation, p_d, R_d, 4e-4, arm.q_min, arm.q_max, out, e
    )
    e_ref = np.concatenate([p_d - oMf.translation, pin.log3(R_d @ oMf.rotation.T)])
    np.testing.assert_allclose(e, e_ref, atol=1e-12)
    dq = J.T @ np.linalg.solve(J @ J.T + 4e-4 * np.eye(6), e_ref)
    np.testing.assert_allclose(out, q + dq, atol=1e-12)
    assert ep == pytest.approx(np.linalg.norm(e_ref[:3]))
    assert er == pytest.approx(np.linalg.norm(e_ref[3:]))
