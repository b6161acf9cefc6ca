"""Benchmark: the docking trial (scenarios/interface_docking_trial.yml, 2 s at 5 ms, 400
steps, Jacobi) natively, with every unit as an FMU under the engine, and as the exported
SSP under libcosim. Same run, same machine; wall times of the stepping only for libcosim,
of ``simulate`` (build + run) for the engine, best of ``--repeat``.

    python benchmarks/fmu_docking.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

from oisi_verif.cosim.simulate import simulate
from oisi_verif.fmus.libcosim_run import run_ssp_in_libcosim
from oisi_verif.fmus.ssp import export_ssp

ROOT = Path(__file__).resolve().parents[1]
DOCK = ROOT / "scenarios" / "interface_docking_trial.yml"


def best(fn, repeat):
    times, out = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return min(times), out


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    simulate(str(DOCK), stop_time=0.05)  # warm numba and imports
    simulate(str(DOCK), stop_time=0.05, backend="fmu")  # build/cache the FMUs
    t_nat, nat = best(lambda: simulate(str(DOCK), algorithm="jacobi"), a.repeat)
    t_fmu, fmu = best(lambda: simulate(str(DOCK), algorithm="jacobi", backend="fmu"), a.repeat)
    n = len(nat.time) - 1
    with tempfile.TemporaryDirectory() as tmp:
        ssp = export_ssp(DOCK, Path(tmp) / "dock.ssp")
        reals = [k for k in nat.signals if k not in ("contact.contact.count", "contact.docked")]
        walls, sig = [], None
        for _ in range(a.repeat):
            _, sig, w = run_ssp_in_libcosim(ssp, reals, 0.005, n)
            walls.append(w)
    t_cos = min(walls)
    d_fmu = max(
        float(np.max(np.abs(np.asarray(nat.signals[k]) - np.asarray(fmu.signals[k]))))
        for k in nat.signals
    )
    d_cos = max(
        float(
            np.max(
                np.abs(np.asarray(nat.signals[k])[1:] - sig[k][1:])
                / max(np.abs(np.asarray(nat.signals[k])).max(), 1e-9)
            )
        )
        for k in reals
    )
    print(f"docking trial, {n} steps of 5 ms, Jacobi, best of {a.repeat}")
    print(f"  engine, native units       {t_nat:8.3f} s  {t_nat / n * 1e6:8.1f} us/step")
    print(
        f"  engine, units as FMUs      {t_fmu:8.3f} s  {t_fmu / n * 1e6:8.1f} us/step"
        f"   max |FMU - native| = {d_fmu:.3g}"
    )
    from oisi_verif.cosim.scenario import load_scenario

    scn = load_scenario(DOCK)
    scn.raw["system"]["step_convention"] = "endpoint"
    end = simulate(scn, algorithm="jacobi")
    d_end = max(
        float(
            np.max(
                np.abs(np.asarray(end.signals[k])[1:] - sig[k][1:])
                / max(np.abs(np.asarray(end.signals[k])).max(), 1e-9)
            )
        )
        for k in reals
    )
    print(
        f"  libcosim, exported SSP     {t_cos:8.3f} s  {t_cos / n * 1e6:8.1f} us/step"
        f"   max rel. difference to the engine = {d_cos:.3g} (nominal step lengths), "
        f"{d_end:.3g} (step_convention: endpoint, libcosim's)"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
