"""The ``oisi-verif`` command line.

Exit codes: 0 success; 1 a verification or gate failure (``verify``/``gate``); 2 bad
input (one line on stderr naming the file and field; ``--debug`` adds the traceback);
3 a simulation that failed while running.

Model layers add subcommands through ``<layer>/commands.py: add_commands(subparsers)``.
"""

from __future__ import annotations

import argparse
import importlib
import json
import logging
import sys
import traceback
from pathlib import Path
from typing import Any, Sequence

from . import __version__
from .errors import ConfigError, OisiError, SimulationError

log = logging.getLogger("oisi_verif")

#: Layers that contribute subcommands (a missing one is skipped).
COMMAND_MODULES = (
    "oisi_verif.interface.commands",
    "oisi_verif.arm.commands",
    "oisi_verif.control.commands",
    "oisi_verif.vision.commands",
    "oisi_verif.crawling.commands",
    "oisi_verif.verification.commands",
    "oisi_verif.evidence.commands",
    "oisi_verif.fmus.commands",
)


def parse_sets(items: Sequence[str] | None, *, field: str = "--set") -> dict[str, Any]:
    """``["a.b=1", "c=true"]`` -> ``{"a.b": 1, "c": True}`` (values as YAML scalars)."""
    from .cosim.scenario import parse_cli_value
    out: dict[str, Any] = {}
    for item in items or []:
        if "=" not in item:
            raise ConfigError(f"'{item}' is not NAME=VALUE", source="<cli>", field=field)
        k, v = item.split("=", 1)
        k = k.strip()
        if not k:
            raise ConfigError(f"'{item}' has an empty name", source="<cli>", field=field)
        out[k] = parse_cli_value(v.strip())
    return out


def _json_default(o: Any):
    import numpy as np
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, Path):
        return str(o)
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


def print_json(obj: Any) -> None:
    sys.stdout.write(json.dumps(obj, indent=2, default=_json_default, allow_nan=True) + "\n")


# ------------------------------------------------------------------ simulate
def cmd_simulate(args) -> int:
    from .cosim.observers import write_csv
    from .cosim.simulate import simulate
    path = Path(args.scenario)
    if path.suffix.lower() == ".ssp":
        from .fmus.ssp import load_ssp_scenario  # optional layer (FMU packaging)
        scenario = load_ssp_scenario(path)
    else:
        scenario = str(path)
    overrides = parse_sets(args.set)
    try:
        res = simulate(scenario, overrides=overrides, stop_time=args.stop_time,
                       algorithm=args.algorithm, backend=args.backend,
                       extra_record=_metric_signals(scenario), execution=args.execution)
    except SimulationError as exc:
        partial = getattr(exc, "result", None)
        if args.csv and partial is not None:
            write_csv(args.csv, partial.time, partial.signals)
        raise
    if args.csv:
        write_csv(args.csv, res.time, res.signals)
    metrics = _metrics_for(scenario, res)
    if args.json:
        out = {"scenario": res.scenario, "sim_time_s": res.sim_time_s,
               "wall_time_s": res.wall_time_s, "steps": res.steps,
               "stopped_by": res.info.stopped_by, "execution": res.info.execution,
               "final": res.final}
        if res.info.execution_note:
            out["execution_note"] = res.info.execution_note
        if metrics is not None:
            out["metrics"] = metrics
        print_json(out)
    else:
        print(f"{res.scenario}: {res.steps} steps to t = {res.sim_time_s:.6g} s in "
              f"{res.wall_time_s:.3f} s wall ({res.info.execution} execution)"
              + (f" (stopped: {res.info.stopped_by})" if res.info.stopped_by else ""))
        for k, v in res.final.items():
            print(f"  {k:40s} {v: .9g}")
        for k, v in (metrics or {}).items():
            print(f"  metric {k:33s} {v}")
    return 0


def _metric_signals(scenario) -> list[str]:
    """The signals the scenario's metrics read, if the verification layer is there."""
    try:
        mod = importlib.import_module("oisi_verif.verification.runner")
    except ModuleNotFoundError:
        return []
    return mod.metric_signals(scenario)


def _metrics_for(scenario, res):
    """Metrics declared in the scenario's ``metrics`` section, if the layer exists."""
    try:
        mod = importlib.import_module("oisi_verif.verification.metrics")
    except ModuleNotFoundError:
        return None
    fn = getattr(mod, "evaluate_scenario_metrics", None)
    return fn(scenario, res) if fn else None


# ------------------------------------------------------------------- inspect
def cmd_inspect(args) -> int:
    from .cosim.unit import unit_variables_table
    path = Path(args.target)
    rows_by_unit: dict[str, list[dict]] = {}
    if path.suffix.lower() == ".fmu":
        from .cosim.fmu import FmuUnit
        u = FmuUnit(path.stem, str(path))
        rows_by_unit[u.name] = unit_variables_table(u)
        extra = {u.name: getattr(u, "describe", lambda: {})()}
    elif path.suffix.lower() in (".yml", ".yaml"):
        from .cosim.scenario import build_system, load_scenario
        scn = load_scenario(path)
        system = build_system(scn)
        for n, e in system.entries.items():
            rows_by_unit[n] = unit_variables_table(e.unit)
        extra = {n: {"type": e.unit.type_name, "step_multiple": e.step_multiple,
                     "feedthrough": {o: list(i) for o, i in e.unit.feedthrough_map().items()
                                     if i}}
                 for n, e in system.entries.items()}
    else:
        from .cosim.registry import REGISTRY
        if args.target in REGISTRY.names():
            u = REGISTRY.get(args.target)("unit")
            rows_by_unit[args.target] = unit_variables_table(u)
            extra = {args.target: {"type": args.target}}
        else:
            raise ConfigError("expected an .fmu, a scenario .yml or a registered unit type "
                              f"(known: {', '.join(REGISTRY.names())})", source=str(path))
    if args.json:
        print_json({n: {"variables": rows, **extra.get(n, {})}
                    for n, rows in rows_by_unit.items()})
        return 0
    for n, rows in rows_by_unit.items():
        meta = extra.get(n, {})
        print(f"{n}" + (f"  [{meta.get('type')}]" if meta.get("type") else ""))
        print(f"  {'name':32s} {'causality':10s} {'type':8s} {'unit':8s} {'start':>12s}  description")
        for r in rows:
            start = "" if r["start"] is None else str(r["start"])
            print(f"  {r['name']:32s} {r['causality']:10s} {r['type']:8s} {r['unit']:8s} "
                  f"{start:>12s}  {r['description']}")
    return 0


# ---------------------------------------------------------------------- main
def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="oisi-verif",
        description="Co-simulation and requirement verification of the On-orbit Standard "
                    "Interface (OISI). Exit codes: 0 ok, 1 a verification or gate failure, "
                    "2 bad input, 3 a simulation that failed.")
    p.add_argument("--version", action="version", version=f"oisi-verif {__version__}")
    p.add_argument("--debug", action="store_true", help="tracebacks and debug logging")
    p.add_argument("-v", "--verbose", action="store_true", help="info logging")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")

    s = sub.add_parser("simulate", help="run one scenario (.yml, or .ssp)")
    s.add_argument("scenario")
    s.add_argument("--set", action="append", metavar="UNIT.PARAM=VALUE",
                   help="override a unit parameter (repeatable)")
    s.add_argument("--stop-time", type=float, metavar="T", help="[s]")
    s.add_argument("--algorithm", choices=["jacobi", "gauss-seidel"])
    s.add_argument("--backend", choices=["native", "fmu"], default="native",
                   help="run the native units, or each as its FMU")
    s.add_argument("--execution", choices=["python", "compiled", "auto"],
                   help="replace the scenario's system.execution (default auto: compiled "
                   "when every unit has a kernel step)")
    s.add_argument("--csv", metavar="FILE", help="write the recorded signals")
    s.add_argument("--json", action="store_true", help="print a JSON summary")
    s.set_defaults(func=cmd_simulate)

    s = sub.add_parser("inspect", help="list the variables of an FMU, a scenario or a unit type")
    s.add_argument("target", metavar="FMU_OR_SCENARIO")
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=cmd_inspect)

    for mod in COMMAND_MODULES:
        try:
            m = importlib.import_module(mod)
        except ModuleNotFoundError as exc:
            if exc.name and (mod == exc.name or mod.startswith(exc.name + ".")):
                continue
            log.warning("commands of %s unavailable: %s", mod, exc)
            continue
        except Exception as exc:  # a broken layer must not take the whole CLI down
            log.warning("commands of %s unavailable: %s: %s", mod, type(exc).__name__, exc)
            continue
        m.add_commands(sub)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv
    logging.basicConfig(level=logging.DEBUG if debug else (
        logging.INFO if ("-v" in argv or "--verbose" in argv) else logging.WARNING),
        format="%(levelname)s %(name)s: %(message)s")
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        if not getattr(args, "func", None):
            parser.print_help()
            return 2
        return int(args.func(args) or 0)
    except ConfigError as exc:
        if debug:
            traceback.print_exc()
        sys.stderr.write(f"oisi-verif: error: {exc}\n")
        return 2
    except SimulationError as exc:
        if debug:
            traceback.print_exc()
        sys.stderr.write(f"oisi-verif: simulation failed: {exc}\n")
        return 3
    except OisiError as exc:
        if debug:
            traceback.print_exc()
        sys.stderr.write(f"oisi-verif: error: {exc}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("oisi-verif: interrupted\n")
        return 130
    except BrokenPipeError:  # output piped into `head` and the like
        import os
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
