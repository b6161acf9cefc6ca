"""The docking rig of the paper's tests: the KUKA in position control carries the active
interface onto the passive interface (or the lightweight plate) on the moving chassis.
The tolerance it finds follows the interface's geometry, not a chosen spring."""

import math

import numpy as np
import pytest

from oisi_verif.cosim.scenario import load_scenario
from oisi_verif.cosim.simulate import prepare, simulate
from oisi_verif.cosim.variables import Causality
from oisi_verif.interface.design import TABLE_III, GuideRingDesign
from oisi_verif.interface.tolerance import TrialParams, rig_overrides, run_trial, success_boundary

RIG = "scenarios/rig_docking_trial.yml"
OTHER_DESIGNS = [
    GuideRingDesign(R_o=52e-3, R_i=31e-3, H=34e-3, h=5e-3, beta=math.radians(28)),
    GuideRingDesign(R_o=42e-3, R_i=26e-3, H=26e-3, h=4e-3, beta=math.radians(27)),
]


def test_the_rig_starts_at_the_stand_off_pose_its_plan_starts_from():
    """The scenario's q0 is the IK solution of the controller's stand-off pose (T1 = 0:
    no transfer), so the arm does not jump at the start."""
    units = load_scenario(RIG).raw["system"]["units"]
    q_file = [units["arm"]["parameters"][f"q0.a{i}"] for i in range(1, 8)]
    ov = rig_overrides(TABLE_III, 0.0, 0.0, 0.0, TrialParams())
    q_ik = [ov[f"arm.q0.a{i}"] for i in range(1, 8)]
    assert q_file == pytest.approx(q_ik, abs=1e-8)
    assert ov["ctrl.d_standoff"] == pytest.approx(TABLE_III.H + 2e-3)


@pytest.mark.parametrize("variant", ["passive", "lightweight"])
def test_the_rig_docks_the_tool_frame_where_the_seated_actives_lobe_tips_are(variant):
    """Closed forms of the docked tool pose (the active's lobe-tip plane), relative to the
    counterpart's base: on the passive the seated mate's base is at H and its lobes reach
    down H, to z = 0, below the passive's top at H; on the plate the active's vertices sit
    in the V bottom at (R_o, -D), D = tan(beta) (R_o - R_i) below the plate top (z = 0).
    The stand-off is the top plus the 2 mm clearance above the docked pose."""
    d = TABLE_III
    z_dock, top = (0.0, d.H) if variant == "passive" else (-math.tan(d.beta) * (d.R_o - d.R_i), 0.0)
    cz = load_scenario(RIG).raw["system"]["units"]["contact"]["parameters"]["counterpart.pos.z"]
    ov = rig_overrides(d, 0.0, 0.0, 0.0, TrialParams(variant=variant))
    assert ov["ctrl.target.pos.z"] == pytest.approx(cz + z_dock, abs=1e-12)
    assert ov["ctrl.d_standoff"] == pytest.approx(top - z_dock + 2e-3, abs=1e-12)


def test_a_rig_trial_moves_the_chassis_and_seats_the_interface():
    res, rec = run_trial(TABLE_III, 0.010, 0.0, 0.0, TrialParams(), record=True)
    assert res.success and res.docked
    names = list(rec["names"])
    x_ch = rec["data"][:, names.index("chassis.offset.x")]
    # the chassis started 10 mm off and was pushed back onto the axis by the guide
    assert x_ch[0] == pytest.approx(0.010, abs=1e-9)
    assert abs(x_ch[-1]) < 0.5e-3


def test_the_rig_runs_the_same_in_both_executions():
    ov = rig_overrides(TABLE_III, 0.012, 0.004, 0.0, TrialParams())
    _, master, _ = prepare(RIG, overrides=ov, stop_time=0.01)
    names = [
        f"{n}.{v.name}"
        for n, e in master.system.entries.items()
        for v in e.unit.variables
        if v.causality is Causality.OUTPUT
    ]
    py = simulate(RIG, overrides=ov, record=names, execution="python")
    co = simulate(RIG, overrides=ov, record=names, execution="compiled")
    assert co.info.execution == "compiled"
    assert py.info.ticks == co.info.ticks
    assert [n for n in names if not np.array_equal(py.signals[n], co.signals[n])] == []


def _boundary(design, variant, angles_deg, tol=0.5e-3, **contact):
    rays = 16
    idx = [round(a / (360.0 / rays)) for a in angles_deg]
    p = TrialParams(variant=variant, contact=contact)
    return success_boundary(
        design, p, rays=rays, only=idx, tol=tol, scan_step=1.5e-3, start_fraction=0.85
    )


@pytest.mark.parametrize("design", [TABLE_III] + OTHER_DESIGNS)
def test_the_passive_tolerance_of_the_rig_is_the_geometry_s(design):
    """Within 1.5 mm of eq 2 along a lobe axis, between, and a groove axis."""
    b = _boundary(design, "passive", (0.0, 22.5, 45.0))
    assert b.inscribed_radius == pytest.approx(design.r_a, abs=1.5e-3)


@pytest.mark.parametrize("design", [TABLE_III] + OTHER_DESIGNS)
def test_the_lightweight_tolerance_of_the_rig_follows_eq_4(design):
    """Along the lobe axes, where eq 4's rule is exact, the boundary is R_o - R_i within
    1.5 mm; it moves with R_i as eq 4 says (the other designs)."""
    b = _boundary(design, "lightweight", (0.0, 90.0))
    assert b.inscribed_radius == pytest.approx(design.r_b, abs=1.5e-3)


@pytest.mark.parametrize("variant", ["passive", "lightweight"])
def test_halving_every_crest_sample_spacing_moves_the_boundary_by_less_than_half_a_mm(variant):
    base = _boundary(TABLE_III, variant, (0.0,), tol=0.1e-3)
    half = _boundary(
        TABLE_III,
        variant,
        (0.0,),
        tol=0.1e-3,
        edge_spacing=1.5e-3,
        rim_spacing=3e-3,
        bridge_spacing=0.5e-3,
    )
    assert abs(half.inscribed_radius - base.inscribed_radius) < 0.5e-3


@pytest.mark.parametrize(
    "variant,path",
    [
        ("passive", "scenarios/interface_tolerance_passive.yml"),
        ("lightweight", "scenarios/interface_tolerance_lightweight.yml"),
    ],
)
def test_the_requirement_scenarios_start_the_rig_where_the_tolerance_command_does(variant, path):
    """The requirement scenarios extend the rig; their start pose, target and stand-off are
    what rig_overrides computes for the counterpart (written into the files)."""
    units = load_scenario(path).raw["system"]["units"]
    ov = rig_overrides(TABLE_III, 0.0, 0.0, 0.0, TrialParams(variant=variant))
    assert units["contact"]["parameters"]["counterpart"] == variant
    for key, want in ov.items():
        unit, par = key.split(".", 1)
        if unit in ("arm", "ctrl") and par != "T1":
            assert units[unit]["parameters"][par] == pytest.approx(want, abs=1e-8), key


def test_a_rig_whose_arm_does_not_start_at_the_plans_stand_off_is_a_file_error(capsys):
    from oisi_verif.cli import main

    code = main(["simulate", RIG, "--stop-time", "0.01", "--set", "ctrl.d_standoff=0.05"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1
    assert "system.units.ctrl.q0" in err[0] and "stand-off" in err[0]
