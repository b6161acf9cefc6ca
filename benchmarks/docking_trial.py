"""Wall and CPU time of one docking trial: the rig model (target <= 150 ms on one core)
beside the simplified lumped-mount model, measured side by side in one run.

    python benchmarks/docking_trial.py [--repeat N]

Trials: Table III passive interface, 20 mm lateral misalignment along x.
- rig (``TrialParams(model="rig")``, what ``oisi-verif tolerance`` and OISI-002/004/005
  run): the co-simulation of ``scenarios/rig_docking_trial.yml`` through ``simulate()``
  (system building included; the scenario file is parsed once per process, as in a
  tolerance study) -- the iiwa with elastic joints in
  position mode, the F/T sensor, the position controller, the contact unit with the
  passive on the moving chassis, the docking monitor; 1 ms step; stopped when seated
  (about 1.3 s simulated);
- mount (``TrialParams(model="mount")``): the active on the lumped mount, 2 s, 10 ms
  communication step, no early stop.
Reported: the first call (kernels loaded from the on-disk cache or compiled, compiled
blocks built), then the median and min over ``--repeat`` calls alternating the two
models, and the ratio of their CPU medians.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

from oisi_verif.interface.design import TABLE_III
from oisi_verif.interface.tolerance import TrialParams, run_trial


def _one(fn):
    w0, c0 = time.perf_counter(), time.process_time()
    out = fn()
    return time.perf_counter() - w0, time.process_time() - c0, out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=10)
    args = ap.parse_args(argv)
    models = {
        "rig": TrialParams(model="rig"),
        "mount": TrialParams(model="mount", stop_at_rest=False),
    }
    for name, p in models.items():
        # called at once, inside the iteration
        w, _, res = _one(lambda: run_trial(TABLE_III, 0.020, 0.0, 0.0, p))  # noqa: B023
        print(
            f"{name}: first call (kernel load/compile + trial): {w * 1e3:.0f} ms; "
            f"outcome {res.outcome}, t_end {res.t_end:.3f} s"
        )
    times: dict[str, tuple[list, list]] = {n: ([], []) for n in models}
    for _ in range(args.repeat):
        for name, p in models.items():
            w, c, _ = _one(lambda: run_trial(TABLE_III, 0.020, 0.0, 0.0, p))  # noqa: B023 (called at once)
            times[name][0].append(w)
            times[name][1].append(c)
    for name, (wall, cpu) in times.items():
        print(
            f"{name}: wall median {statistics.median(wall) * 1e3:.1f} ms "
            f"(min {min(wall) * 1e3:.1f}), cpu median {statistics.median(cpu) * 1e3:.1f} ms "
            f"(min {min(cpu) * 1e3:.1f}) over {args.repeat}"
        )
    r = statistics.median(times["rig"][1]) / statistics.median(times["mount"][1])
    print(f"rig / mount CPU: {r:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
