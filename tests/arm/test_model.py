"""The iiwa 14 model against the published data and hand calculations (no Pinocchio in
the reference values)."""

import math

import numpy as np
import pinocchio as pin
import pytest

from oisi_verif.arm.iiwa14_data import ArmSpec
from oisi_verif.arm.model import load_arm
from oisi_verif.arm.urdf import URDF_PATH, urdf_xml

# Published data, typed here again on purpose (REFERENCES.md), so that a typo in the
# data module shows up as a failing test.
IDENTIFIED = [3.948, 4.503, 2.455, 2.612, 3.410, 3.388, 0.354]  # links 1..7 [kg]
TUNED = [5.76, 6.35, 3.5, 3.5, 3.5, 1.8, 1.2]
OFFSETS = [0.1575, 0.2025, 0.2045, 0.2155, 0.1845, 0.2155, 0.081, 0.045]  # to the flange
SENSOR_MASS, SENSOR_H = 0.3, 0.035  # assumed F/T sensor
IFACE_MASS, IFACE_H = 1.0, 0.086  # Table II active interface
G = 9.81


@pytest.fixture(scope="module")
def arm():
    return load_arm()


def test_total_mass_is_links_plus_sensor_plus_interface(arm):
    expected = sum(IDENTIFIED) + SENSOR_MASS + IFACE_MASS
    assert pin.computeTotalMass(arm.model) == pytest.approx(expected, abs=1e-9)
    assert expected == pytest.approx(21.97, abs=1e-9)


def test_tuned_mass_set_total_mass():
    arm = load_arm(ArmSpec(mass_set="tuned"))
    assert pin.computeTotalMass(arm.model) == pytest.approx(sum(TUNED) + 1.3, abs=1e-9)


def test_committed_urdf_is_the_written_one():
    assert URDF_PATH.read_text() == urdf_xml()


def test_joint_limits_are_the_data_sheet_ones(arm):
    deg = [170, 120, 170, 120, 170, 120, 175]
    np.testing.assert_allclose(arm.q_max, np.radians(deg), atol=1e-9)
    np.testing.assert_allclose(arm.q_min, -np.radians(deg), atol=1e-9)
    np.testing.assert_allclose(arm.model.effortLimit, [320, 320, 176, 176, 110, 40, 40])
    np.testing.assert_allclose(arm.dq_max, np.radians([85, 85, 100, 75, 130, 135, 135]), atol=1e-9)


def test_stretched_arm_height_is_dh_sum(arm):
    d = arm.model.createData()
    pin.framesForwardKinematics(arm.model, d, np.zeros(7))
    # DH: 0.36 + 0.42 + 0.40 + 0.126 = 1.306 m to the flange
    assert d.oMf[arm.flange_id].translation[2] == pytest.approx(1.306, abs=1e-12)
    assert d.oMf[arm.tool_id].translation[2] == pytest.approx(1.306 + SENSOR_H + IFACE_H, abs=1e-12)


def test_reach_shoulder_to_wrist_is_820_mm(arm):
    d = arm.model.createData()
    q = np.zeros(7)
    q[1] = math.pi / 2  # A2: the arm horizontal along +x
    pin.forwardKinematics(arm.model, d, q)
    shoulder, wrist = d.oMi[2].translation, d.oMi[6].translation
    np.testing.assert_allclose(wrist - shoulder, [0.82, 0.0, 0.0], atol=1e-12)
    # any pose: the wrist centre never gets farther than 0.82 m from the shoulder
    rng = np.random.default_rng(1)
    for _ in range(200):
        q = rng.uniform(arm.q_min, arm.q_max)
        pin.forwardKinematics(arm.model, d, q)
        assert np.linalg.norm(d.oMi[6].translation - d.oMi[2].translation) <= 0.82 + 1e-12


def planar_gravity_torques(q2, q4, q6):
    """Hand calculation: A1 = A3 = A5 = A7 = 0, the arm in the x-z plane.

    Joint points along the chain; each link a point mass at the middle of its segment;
    sensor and interface point masses at their mid-heights above the flange. The segment
    direction after A2 is (sin th, 0, cos th) with th = q2, then th = q2 - q4 after A4
    (its axis is -y), th = q2 - q4 + q6 after A6. Holding torque about +y of the masses
    beyond a joint at x_j: -sum m g (x - x_j); A4 turns about -y, hence the sign flip.
    """
    th_of_seg = [0, 0, q2, q2, q2 - q4, q2 - q4, q2 - q4 + q6, q2 - q4 + q6]
    # segment k goes from joint point k (A_{k+1}) to the next (k = 0 is base -> A1)
    pts = [np.array([0.0, 0.0])]  # (x, z)
    for k, L in enumerate(OFFSETS):
        th = th_of_seg[k]
        pts.append(pts[-1] + L * np.array([math.sin(th), math.cos(th)]))
    # pts[i] = joint A_i for i = 1..7, pts[8] = flange
    masses = []  # (m, x)
    for i in range(7):  # link i+1 spans pts[i+1] -> pts[i+2]
        masses.append((IDENTIFIED[i], 0.5 * (pts[i + 1][0] + pts[i + 2][0])))
    th = th_of_seg[7]
    for m, z in ((SENSOR_MASS, SENSOR_H / 2), (IFACE_MASS, SENSOR_H + IFACE_H / 2)):
        masses.append((m, pts[8][0] + z * math.sin(th)))
    tau = np.zeros(7)
    for j, sign in ((1, -1.0), (3, 1.0), (5, -1.0)):  # A2, A4, A6 (0-based index)
        xj = pts[j + 1][0]
        # masses beyond joint j: links j+1.. (0-based index j..) plus the tool stack
        tau[j] = sign * sum(m * G * (x - xj) for m, x in masses[j:])
    return tau


@pytest.mark.parametrize(
    "q2,q4,q6", [(math.pi / 2, 0.0, 0.0), (0.4, -1.4, 1.3), (-0.8, 0.6, -1.0), (0.0, 1.2, 0.0)]
)
def test_gravity_torques_match_hand_calculation(arm, q2, q4, q6):
    q = np.array([0.0, q2, 0.0, q4, 0.0, q6, 0.0])
    model = pin.Model(arm.model)
    model.gravity.linear = np.array([0.0, 0.0, -G])
    tau = pin.computeGeneralizedGravity(model, model.createData(), q)
    np.testing.assert_allclose(tau, planar_gravity_torques(q2, q4, q6), atol=1e-9)


def test_horizontal_arm_shoulder_torque_magnitude(arm):
    # A2 holding the stretched horizontal arm: about 110 N m, well inside its 320 N m
    tau = planar_gravity_torques(math.pi / 2, 0.0, 0.0)
    assert -130.0 < tau[1] < -90.0
