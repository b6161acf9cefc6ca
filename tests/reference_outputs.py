"""Stored reference outputs of the docking and interface scenarios (issue 20).

A restructuring of the step code (one step definition per unit, named layouts, executions
as strategies) must not move a single bit of any output. This module runs a scenario with
every output of every unit recorded and reduces the run to a *fingerprint*: the SHA-256 (its first
64 bits) of the float64 bytes of the time vector and of each signal, the number of ticks, the stop
reason and the last value of each signal (for a readable report when a hash differs).

Two sets are stored in ``tests/data/``:

- ``reference_outputs.json``: each scenario at its nominal parameters;
- ``reference_points.json``: 20 points per docking scenario, drawn from the scenario's own
  space with a seeded generator (:func:`campaign_points`), as a campaign draws them.

Both executions (``python``, ``compiled``) must give the stored fingerprints
(tests/test_reference_outputs.py); a scenario outside the compiled execution's scope
(``"compiled": false`` in the file, e.g. a Jacobi system) is checked in Python. Regenerate only when a change is meant to move the
outputs, and say why in the commit::

    python -m tests.reference_outputs --write            # nominal set
    python -m tests.reference_outputs --write --points   # the 20-point set (slow)
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DATA = Path(__file__).resolve().parent / "data"
NOMINAL_FILE = DATA / "reference_outputs.json"
POINTS_FILE = DATA / "reference_points.json"

#: Every docking and interface scenario (two of them, a Jacobi system and one with events,
#: are outside the compiled execution's scope and are checked in Python only).
SCENARIOS = (
    "dock_compliant",
    "dock_impedance",
    "rig_docking_trial",
    "interface_docking_trial",
    "interface_rotation_passive",
    "interface_tolerance_passive",
    "interface_tolerance_lightweight",
    "interface_lock",
)
#: The docking scenarios of the 20-point set (those a campaign samples): all but the lock.
DOCKING = tuple(n for n in SCENARIOS if n != "interface_lock")
N_POINTS = 20
POINT_SEED = 20


def scenario_path(name: str) -> Path:
    return ROOT / "scenarios" / f"{name}.yml"


def all_outputs(path: Path) -> list[str]:
    """Names of every output of every unit of the scenario's system."""
    from oisi_verif.cosim.simulate import prepare
    from oisi_verif.cosim.variables import Causality

    _, master, _ = prepare(path)
    return [
        f"{n}.{v.name}"
        for n, e in master.system.entries.items()
        for v in e.unit.variables
        if v.causality is Causality.OUTPUT
    ]


def _digest(a: np.ndarray) -> str:
    # 64 bits of the SHA-256: a chance difference of 5e-20 per signal
    return hashlib.sha256(np.ascontiguousarray(a, dtype=np.float64).tobytes()).hexdigest()[:16]


def fingerprint(name: str, execution: str, overrides: dict[str, Any] | None = None) -> dict:
    """The run of scenario ``name`` in ``execution`` reduced to hashes (see the module)."""
    from oisi_verif.cosim.simulate import simulate

    path = scenario_path(name)
    names = all_outputs(path)
    res = simulate(path, record=names, execution=execution, overrides=overrides or None)
    last = {n: (float(s[-1]) if len(s) else None) for n, s in res.signals.items()}
    return {
        "ticks": int(res.info.ticks),
        "stopped_by": str(res.info.stopped_by),
        "time": _digest(res.time),
        "signals": {n: _digest(s) for n, s in sorted(res.signals.items())},
        "last": {n: (None if v is None or math.isnan(v) else v) for n, v in sorted(last.items())},
    }


def campaign_points(name: str, n: int = N_POINTS, seed: int = POINT_SEED) -> list[dict]:
    """``n`` points of the scenario's space (uniform in each range, a seeded generator;
    choices drawn among their values), each with a run seed, as campaign overrides."""
    from oisi_verif.verification.runner import prepared

    _, space, _ = prepared(str(scenario_path(name)))
    rng = np.random.default_rng([seed, sum(name.encode())])
    out = []
    for _ in range(n):
        point: dict[str, Any] = {}
        for d in space.space.values():
            if d.kind == "value":
                point[d.name] = d.args[0]
            elif d.kind == "choice":
                point[d.name] = d.args[int(rng.integers(len(d.args)))]
            else:
                v = d.from_unit(float(rng.random()))
                point[d.name] = int(round(v)) if d.integer else float(v)
        point["seed"] = int(rng.integers(2**31))
        out.append(point)
    return out


def differences(stored: dict, got: dict) -> list[str]:
    """Readable differences between two fingerprints (empty: bit-identical)."""
    out = []
    for key in ("ticks", "stopped_by", "time"):
        if stored[key] != got[key]:
            out.append(f"{key}: stored {stored[key]!r}, got {got[key]!r}")
    for n in sorted(set(stored["signals"]) | set(got["signals"])):
        a, b = stored["signals"].get(n), got["signals"].get(n)
        if a != b:
            out.append(
                f"{n}: last value stored {stored['last'].get(n)!r}, got {got['last'].get(n)!r}"
                if a and b
                else f"{n}: {'missing' if b is None else 'new'}"
            )
    return out


def compiled_fingerprint(name: str, overrides: dict[str, Any] | None = None) -> dict | None:
    """:func:`fingerprint` in the compiled execution, or None when the scenario's system
    is outside that execution's scope (e.g. a Jacobi system): it is checked in Python."""
    from oisi_verif.errors import ConfigError

    try:
        return fingerprint(name, "compiled", overrides)
    except ConfigError as exc:
        if exc.field != "system.execution":
            raise
        return None


def _write(points: bool) -> None:
    DATA.mkdir(exist_ok=True)
    if not points:
        ref = {}
        for name in SCENARIOS:
            fp = fingerprint(name, "python")
            co = compiled_fingerprint(name)
            fp["compiled"] = co is not None
            if co is not None and differences(fp, co):
                raise SystemExit(
                    f"{name}: python and compiled differ:\n  " + "\n  ".join(differences(fp, co))
                )
            ref[name] = fp
            print(name, "compiled" if fp["compiled"] else "python only", flush=True)
        NOMINAL_FILE.write_text(json.dumps(ref, indent=1, sort_keys=True) + "\n")
        print(f"wrote {NOMINAL_FILE}")
        return
    ref = {}
    nominal = json.loads(NOMINAL_FILE.read_text())
    for name in DOCKING:
        execution = "compiled" if nominal[name]["compiled"] else "python"
        rows = []
        for point in campaign_points(name):
            rows.append({"point": point, "fingerprint": fingerprint(name, execution, point)})
        ref[name] = rows
        print(name, "done", flush=True)
    POINTS_FILE.write_text(json.dumps(ref, indent=1, sort_keys=True) + "\n")
    print(f"wrote {POINTS_FILE}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--write", action="store_true", help="regenerate the stored set")
    ap.add_argument("--points", action="store_true", help="the 20-point set")
    args = ap.parse_args()
    if not args.write:
        ap.error("nothing to do without --write (the checks are tests/test_reference_outputs.py)")
    _write(args.points)
