"""FMUs of the model units, built once per test session into a temporary folder."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from oisi_verif.fmus.export import build_fmu

#: the fast subset: the docking trial's units and the locking module
FAST_UNITS = ("oisi.interface.approach", "oisi.interface.contact", "oisi.interface.locking")

#: probe inputs for fmpy: an arm controller needs a non-singular arm at its inputs (its
#: own q0), as in every scenario that uses it
PROBE_START = {"oisi.control.impedance": {"q.a2": 0.3979, "q.a4": -1.426, "q.a6": 1.3176}}

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def fmu_dir(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("unit_fmus")


@pytest.fixture(scope="session")
def fast_fmus(fmu_dir) -> dict[str, Path]:
    return {n: build_fmu(n, fmu_dir) for n in FAST_UNITS}


@pytest.fixture(scope="session", autouse=True)
def fmu_cache(tmp_path_factory):
    """The backend's FMU cache in a session folder (not the user's ~/.cache)."""
    d = tmp_path_factory.mktemp("fmu_cache")
    old = os.environ.get("OISI_FMU_CACHE")
    os.environ["OISI_FMU_CACHE"] = str(d)
    yield d
    if old is None:
        os.environ.pop("OISI_FMU_CACHE", None)
    else:
        os.environ["OISI_FMU_CACHE"] = old


def fmpy_simulate(path: Path, stop_time: float, step: float, start: dict | None = None) -> dict:
    """fmpy.simulate_fmu on one FMU in a fresh process (see tests/fmus/fmpy_run.py)."""
    args = [f"{k}={json.dumps(v)}" for k, v in (start or {}).items()]
    res = subprocess.run(
        [sys.executable, "-m", "tests.fmus.fmpy_run", str(stop_time), str(step), str(path), *args],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
    )
    assert res.returncode == 0, res.stderr[-2000:]
    return json.loads(res.stdout.strip().splitlines()[-1])
