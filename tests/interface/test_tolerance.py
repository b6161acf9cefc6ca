"""Specification of the docking-trial tolerance mapping and the ``tolerance`` command.

Most trials here run the simplified lumped-mount model (``model="mount"``, fast); the rig
model that the command and the requirements use is specified in ``test_rig.py``."""

import json
import math

import pytest

from oisi_verif.interface.design import TABLE_III, GuideRingDesign
from oisi_verif.interface.tolerance import (
    TrialParams,
    classify,
    run_trial,
    success_boundary,
    yaw_tolerance,
)

# two designs other than Table III, with eq (2) radii on either side of it
WIDE = GuideRingDesign(R_o=0.052, R_i=0.031, H=0.034, h=0.005, beta=math.radians(28.0))
NARROW = GuideRingDesign(R_o=0.042, R_i=0.026, H=0.026, h=0.004, beta=math.radians(27.0))


MOUNT = TrialParams(model="mount")


def _critical(design, p=MOUNT):
    """Simulated boundary on the two rays where it is smallest (lobe axis, groove axis)."""
    b = success_boundary(design, p, rays=8)  # 0, 45, ... deg: by symmetry two distinct rays
    return b.inscribed_radius


def test_classification_names_the_failure_modes():
    p = TrialParams()
    H = TABLE_III.H
    assert classify(True, 0.1e-3, 0.1e-3, 0.02, H, p) == "success"
    assert classify(True, 0.6e-3, 0.1e-3, 0.02, H, p) == "jammed"
    assert classify(False, 0.03, 0.01, 0.02, H, p) == "slid_off"
    assert classify(False, 0.015, 0.025, 0.02, H, p) == "stalled"


def test_simulated_tolerance_moves_with_the_closed_form_on_two_other_designs():
    sims = {
        name: _critical(d) for name, d in (("narrow", NARROW), ("table", TABLE_III), ("wide", WIDE))
    }
    closed = {"narrow": NARROW.r_a, "table": TABLE_III.r_a, "wide": WIDE.r_a}
    assert closed["narrow"] < closed["table"] < closed["wide"]
    assert sims["narrow"] < sims["table"] < sims["wide"]
    for name in sims:
        assert abs(sims[name] - closed[name]) < 1.5e-3, (name, sims[name], closed[name])


def test_halving_the_contact_substep_moves_the_inscribed_radius_by_less_than_half_a_mm():
    r1 = _critical(TABLE_III, TrialParams(model="mount", contact={"substep": 5e-4}))
    r2 = _critical(TABLE_III, TrialParams(model="mount", contact={"substep": 2.5e-4}))
    assert abs(r1 - r2) < 0.5e-3


@pytest.mark.slow
def test_halving_the_substep_on_72_rays_moves_the_inscribed_radius_by_less_than_half_a_mm():
    r1 = success_boundary(TABLE_III, TrialParams(contact={"substep": 5e-4}), rays=72)
    r2 = success_boundary(TABLE_III, TrialParams(contact={"substep": 2.5e-4}), rays=72)
    # the rig model (the default) at both substeps
    assert abs(r1.inscribed_radius - r2.inscribed_radius) < 0.5e-3


def test_rotational_tolerance_at_zero_offset_is_limited_and_shrinks_with_a_stiffer_yaw_mount():
    soft, _ = yaw_tolerance(TABLE_III, MOUNT)
    stiff, _ = yaw_tolerance(TABLE_III, TrialParams(model="mount", contact={"k_yaw": 8.0}))
    assert math.radians(5.0) < soft < math.radians(45.0)
    assert stiff < soft


def test_a_stiff_lateral_mount_jams_where_the_default_one_docks():
    ok = run_trial(TABLE_III, 0.015, 0.0, 0.0, MOUNT)
    stiff = run_trial(
        TABLE_III, 0.015, 0.0, 0.0, TrialParams(model="mount", contact={"k_lat": 20000.0})
    )
    assert ok.success and not stiff.success


def test_tolerance_command_prints_the_documented_json(capsys):
    from oisi_verif.cli import main

    rc = main(
        ["tolerance", "--variant", "passive", "--rays", "4", "--json", "--set", "R_o_mm=47.5"]
    )
    assert rc == 0
    doc = json.loads(capsys.readouterr().out)
    assert set(doc) == {"variant", "design", "analytic", "landing_map", "simulated", "rig"}
    assert set(doc["analytic"]) == {"alpha_deg", "phi_r_deg", "r_a_mm", "r_b_mm"}
    assert set(doc["landing_map"]) == {"inscribed_radius_mm"}
    sim = doc["simulated"]
    assert set(sim) == {
        "model",
        "inscribed_radius_mm",
        "rotation_tolerance_deg",
        "yaw_capture_deg",
        "rays",
        "trials",
        "boundary_mm",
        "geometric_convergence_mm",
        "geometric_convergence_rays_deg",
    }
    assert sim["model"] == "rig" and len(sim["boundary_mm"]) == 4
    assert [o for o, _ in sim["yaw_capture_deg"]] == [0.0, 10.0, 20.0]
    assert sim["rotation_tolerance_deg"] == sim["yaw_capture_deg"][0][1]
    # a capture of 45 deg or more would seat the lobes one pitch (90 deg / 2) over
    assert 0.0 < sim["rotation_tolerance_deg"] < 45.0
    assert 0.0 <= sim["geometric_convergence_mm"] < 0.5
    assert doc["analytic"]["r_a_mm"] == pytest.approx(27.904, abs=1e-3)
    assert abs(sim["inscribed_radius_mm"] - doc["analytic"]["r_a_mm"]) < 1.5
    rig = doc["rig"]
    assert rig["arm"]["joint_model"] == "elastic" and rig["chassis"]["mounted"]
    assert {"mass", "mu_s", "mu_k", "torsion_lever"} <= set(rig["chassis"])
    assert rig["mount"]["k_ax"] == pytest.approx(1.8e7)


def test_tolerance_command_runs_the_simplified_model_on_request(capsys):
    from oisi_verif.cli import main

    assert main(["tolerance", "--model", "mount", "--rays", "4", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["simulated"]["model"] == "mount" and "rig" not in doc


def test_tolerance_command_rejects_unknown_names_with_exit_code_2(capsys):
    from oisi_verif.cli import main

    assert main(["tolerance", "--set", "R_outer=3", "--rays", "4"]) == 2
    assert "R_outer" in capsys.readouterr().err
    assert main(["tolerance", "--set", "R_i_mm=60", "--rays", "4"]) == 2
