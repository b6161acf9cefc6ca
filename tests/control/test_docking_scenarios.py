"""The two docking scenarios: same system but for the controller; monitor; and (slow) the
10 mm X docking of the paper with both controllers."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from oisi_verif.control.monitor import DockingMonitor
from oisi_verif.cosim.scenario import load_scenario
from oisi_verif.cosim.simulate import prepare

ROOT = Path(__file__).resolve().parents[2]
COMP = ROOT / "scenarios" / "dock_compliant.yml"
IMP = ROOT / "scenarios" / "dock_impedance.yml"

pytestmark = pytest.mark.skipif(
    not (ROOT / "oisi_verif" / "interface" / "units.py").exists(),
    reason="needs the interface contact unit (oisi.interface.contact)",
)


def _raw(path):
    return yaml.safe_load(path.read_text())


def test_scenarios_differ_only_in_the_controller():
    a, b = _raw(COMP), _raw(IMP)
    assert a["parameters"] == b["parameters"]
    assert a["metrics"] == b["metrics"]
    sa, sb = a["system"], b["system"]
    for key in ("step", "stop_time", "algorithm", "order", "stop_when", "record"):
        assert sa[key] == sb[key]
    for unit in ("ft", "contact", "mon"):
        assert sa["units"][unit] == sb["units"][unit]
    pa, pb = sa["units"]["arm"]["parameters"], sb["units"]["arm"]["parameters"]
    assert {k: v for k, v in pa.items() if k != "mode"} == {
        k: v for k, v in pb.items() if k != "mode"
    }
    # the approach (target, plan timing, speed, start pose) is the same
    ca, cb = sa["units"]["ctrl"]["parameters"], sb["units"]["ctrl"]["parameters"]
    shared = (
        "target.pos.x",
        "target.pos.y",
        "target.pos.z",
        "yaw",
        "t_start",
        "T1",
        "d_standoff",
        "v_feed",
        "t_acc",
    ) + tuple(f"q0.a{i}" for i in range(1, 8))
    for k in shared:
        assert ca[k] == cb[k], k
    # the compliant free-space feed speed K_f F_d / T equals the plan's
    assert ca["K_f"] * ca["F_d"] / 1e-3 == pytest.approx(cb["v_feed"])
    # the baseline: KUKA's defaults but for the calibrated lateral stiffness, inside
    # KUKA's range (section 6 of docs/arm-and-control.md)
    assert (cb["K_t"], cb["K_r"], cb["zeta"]) == (2000.0, 200.0, 0.7)
    assert 0.0 <= cb["K_lat"] <= 5000.0
    # both stop once seated, the monitor reading the contact's seat depth and lateral error
    assert sa["stop_when"] == {"signal": "mon.seated", "above": 0.5}
    for c in (
        {"from": "contact.seat_depth", "to": "mon.seat_depth"},
        {"from": "contact.lateral_error", "to": "mon.lateral_error"},
    ):
        assert c in sa["connections"] and c in sb["connections"]


@pytest.mark.parametrize("path", [COMP, IMP])
def test_scenarios_build_and_validate(path):
    scn, master, rec = prepare(load_scenario(path))
    assert set(master.system.entries) == {"arm", "ft", "ctrl", "contact", "mon"}


def test_monitor_boxcar_average_and_contact_latch():
    m = DockingMonitor("mon")
    m.setup({"window": 0.005})
    m.initialize(0.0)
    for k in range(20):
        m.F_r = np.array([0, 0, 10.0 if k >= 10 else 0.0, 0, 0, 0])
        m.n_contacts = 1.0 if 10 <= k < 12 else 0.0
        m.do_step(k * 1e-3, 1e-3)
        if k == 12:
            assert m.F_qs[2] == pytest.approx(6.0)  # 3 of the last 5 samples at 10 N
    assert m.F_qs[2] == pytest.approx(10.0)
    assert m.in_contact  # latched after the count fell
    assert m.t_contact == pytest.approx(0.009)


@pytest.mark.parametrize("path", [COMP, IMP])
def test_both_controllers_dock_at_the_papers_10_mm_x_error(path):
    # about half a second each since the scenarios step at 1 ms (docs/arm-and-control.md)
    from oisi_verif.cosim.simulate import simulate
    from oisi_verif.verification.metrics import evaluate_scenario_metrics
    from oisi_verif.verification.runner import metric_signals

    scn = load_scenario(path)
    res = simulate(scn, extra_record=metric_signals(scn))
    m = evaluate_scenario_metrics(scn, res)
    assert m["docked"] == 1.0
    assert m["time_to_dock_s"] < 12.0
    assert 0.0 < m["peak_fz_impact_N"] <= m["peak_fz_N"]
    assert m["peak_fz_quasi_static_N"] <= m["peak_fz_N"]
