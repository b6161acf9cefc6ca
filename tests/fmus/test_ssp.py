"""SSP export: the package reads back into the same scenario and runs in libcosim."""

from __future__ import annotations

import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest

from oisi_verif.cosim.simulate import simulate
from oisi_verif.fmus.ssp import NS, export_ssp, load_ssp_scenario

ROOT = Path(__file__).resolve().parents[2]
DOCK = ROOT / "scenarios" / "interface_docking_trial.yml"
STOP = 0.5  # first 100 steps with the engine's nominal step lengths
# the first touch is at 0.51 s (K_line = 1.35e10): 120 steps reach the contact phase
STOP_CONTACT = 0.6


@pytest.fixture(scope="module")
def dock_ssp(tmp_path_factory, fmu_dir) -> Path:
    return export_ssp(DOCK, tmp_path_factory.mktemp("ssp") / "dock.ssp", fmu_dir=fmu_dir)


def test_ssp_package_holds_the_components_connections_parameters_and_fmus(dock_ssp):
    with zipfile.ZipFile(dock_ssp) as zf:
        names = set(zf.namelist())
        root = ET.fromstring(zf.read("SystemStructure.ssd"))
    assert {
        "SystemStructure.ssd",
        "resources/oisi_interface_approach.fmu",
        "resources/oisi_interface_contact.fmu",
    } <= names
    comps = {c.get("name"): c for c in root.iterfind("ssd:System/ssd:Elements/ssd:Component", NS)}
    assert set(comps) == {"approach", "contact"}
    assert len(root.findall("ssd:System/ssd:Connections/ssd:Connection", NS)) == 13
    mu = comps["contact"].find(".//ssv:Parameter[@name='mu']/ssv:Real", NS)
    assert float(mu.get("value")) == 0.2
    cp = comps["contact"].find(".//ssv:Parameter[@name='counterpart']/ssv:String", NS)
    assert cp.get("value") == "passive"


def test_simulating_the_ssp_gives_the_scenarios_signals(dock_ssp):
    native = simulate(str(DOCK), stop_time=STOP)
    back = simulate(load_ssp_scenario(dock_ssp), stop_time=STOP)
    for k, x in native.signals.items():
        np.testing.assert_array_equal(np.asarray(back.signals[k]), np.asarray(x), err_msg=k)


def test_exported_ssp_runs_in_libcosim_like_the_engines_jacobi_run(dock_ssp):
    pytest.importorskip("libcosimpy")
    from oisi_verif.fmus.libcosim_run import run_ssp_in_libcosim

    eng = simulate(str(DOCK), stop_time=STOP_CONTACT, algorithm="jacobi")
    reals = [k for k in eng.signals if k not in ("contact.contact.count", "contact.docked")]
    n = int(round(STOP_CONTACT / 0.005))
    _, sig, _ = run_ssp_in_libcosim(dock_ssp, reals, 0.005, n)
    fz = np.asarray(eng.signals["contact.contact.wrench.fz"])
    # the 120 steps reach contact (the first touch is resolved by the contact's event
    # control: a few newtons, not the spike of a substep that started it too deep)
    assert np.asarray(eng.signals["contact.contact.count"]).max() > 0
    assert np.abs(fz).max() > 1.0
    for k in reals:
        x = np.asarray(eng.signals[k], float)[1 : n + 1]
        # relative to the signal's range (1e-6); signals that stay at rounding noise
        # (|x| < 1e-9 in SI, e.g. the lateral pose of a centred trial) to 1e-12 absolute:
        # through the contact phase the nominal step convention drifts by ulps that
        # friction amplifies (the next test)
        scale = max(np.abs(x).max(), 1e-9)
        assert np.max(np.abs(x - sig[k][1:])) <= max(1e-6 * scale, 1e-12), k


def test_the_whole_trial_in_libcosim_equals_the_engine_with_libcosims_step_convention(dock_ssp):
    """libcosim passes h = t_next - t (as doubles); the engine does so with
    ``step_convention: endpoint``. Then the two runs agree to the last bit over the whole
    2 s trial, through the contact phase, where the nominal convention drifts to ~1e-5
    (the approach unit's pose at t + h differs by an ulp and friction amplifies it)."""
    pytest.importorskip("libcosimpy")
    from oisi_verif.cosim.scenario import load_scenario
    from oisi_verif.fmus.libcosim_run import run_ssp_in_libcosim

    scn = load_scenario(DOCK)
    scn.raw["system"]["step_convention"] = "endpoint"
    eng = simulate(scn, algorithm="jacobi")
    reals = [k for k in eng.signals if k not in ("contact.contact.count", "contact.docked")]
    n = int(round(2.0 / 0.005))
    _, sig, _ = run_ssp_in_libcosim(dock_ssp, reals, 0.005, n)
    assert np.abs(np.asarray(eng.signals["contact.contact.wrench.fz"])).max() > 10.0
    for k in reals:
        x = np.asarray(eng.signals[k], float)[1 : n + 1]
        scale = max(np.abs(x).max(), 1e-9)
        assert np.max(np.abs(x - sig[k][1:])) / scale <= 1e-6, k
