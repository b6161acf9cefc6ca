"""Run FMUs in fmpy.simulate_fmu, one JSON line per FMU (a helper run in a subprocess).

``python -m tests.fmus.fmpy_run STOP_TIME STEP A.fmu [NAME=VALUE ...]`` prints
``{"fmu", "rows", "time_end", "outputs": {name: last value}}`` or ``{"fmu", "error"}``.
One FMU per process: after one pythonfmu library of the process has been unloaded, the
next one fails in ctypes (dlsym) or dies. The instance is made here (``fmu_instance=``) so that the pythonfmu unload work-around
(``release_pythonfmu_state``) runs before the library is unloaded.
"""

from __future__ import annotations

import json
import math
import sys

from fmpy import extract, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.model_description import read_model_description

from oisi_verif.cosim.fmu import release_pythonfmu_state


def run(path: str, stop_time: float, step: float, start_values: dict) -> dict:
    md = read_model_description(path, validate=True)
    unzip = extract(path)
    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzip,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="probe",
    )
    fmu.instantiate()
    try:
        res = simulate_fmu(
            unzip,
            model_description=md,
            fmu_instance=fmu,
            stop_time=stop_time,
            output_interval=step,
            validate=True,
            start_values=start_values,
        )
    finally:
        fmu.freeInstance()
        release_pythonfmu_state(fmu.dll, md)
        fmu.freeLibrary()
    names = [n for n in res.dtype.names if n != "time"]
    last = {n: float(res[n][-1]) for n in names}
    return {
        "fmu": path,
        "rows": int(len(res)),
        "time_end": float(res["time"][-1]),
        "outputs": {k: (v if math.isfinite(v) else str(v)) for k, v in last.items()},
    }


def main(argv: list[str]) -> int:
    stop_time, step = float(argv[0]), float(argv[1])
    path = argv[2]
    start = {k: json.loads(v) for k, v in (a.split("=", 1) for a in argv[3:])}
    try:
        out = run(path, stop_time, step, start)
    except Exception as exc:  # reported to the test, which fails on it
        out = {"fmu": path, "error": f"{type(exc).__name__}: {exc}"}
    sys.stdout.write(json.dumps(out) + "\n")
    sys.stdout.flush()
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
