"""Wall and CPU time of one 2 s docking trial (target: <= 50 ms on one core).

    python benchmarks/docking_trial.py [--repeat N]

The trial: Table III passive interface, active on the default compliant mount, 20 mm
lateral offset along x, approach along -Z at 30 mm/s from 32 mm above the seat to 6 mm
below it, 2 s simulated (no early stop), communication step 10 ms, contact substep
0.5 ms. Reported: the first call (numba kernels loaded from the on-disk cache or
compiled), then the median and min over ``--repeat`` calls, with sleeping (default) and
without it (every substep computed), and a 72-ray-like single-ray search for scale.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

from oisi_verif.interface.design import TABLE_III
from oisi_verif.interface.tolerance import TrialParams, run_trial


def _time(fn, n):
    wall, cpu = [], []
    for _ in range(n):
        w0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - w0)
        cpu.append(time.process_time() - c0)
    return wall, cpu


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=10)
    args = ap.parse_args(argv)
    p = TrialParams(stop_at_rest=False)
    w0 = time.perf_counter()
    res = run_trial(TABLE_III, 0.020, 0.0, 0.0, p)
    first = time.perf_counter() - w0
    print(f"first call (kernel load/compile + trial): {first * 1e3:.0f} ms; outcome {res.outcome}")
    for label, prm in (("sleeping on (default)", p),
                       ("sleeping off", TrialParams(stop_at_rest=False, contact={"sleep": False}))):
        wall, cpu = _time(lambda: run_trial(TABLE_III, 0.020, 0.0, 0.0, prm), args.repeat)
        print(f"2 s docking trial, {label}: wall median {statistics.median(wall) * 1e3:.1f} ms "
              f"(min {min(wall) * 1e3:.1f}), cpu median {statistics.median(cpu) * 1e3:.1f} ms "
              f"(min {min(cpu) * 1e3:.1f}) over {args.repeat}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
