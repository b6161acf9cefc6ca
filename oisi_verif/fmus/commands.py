"""CLI: ``oisi-verif fmus build`` and ``oisi-verif ssp export``."""

from __future__ import annotations

from pathlib import Path

from ..errors import ConfigError

DEFAULT_OUT = Path("fmus") / "dist"


def cmd_fmus_build(args) -> int:
    from fmpy.validation import validate_fmu

    from ..cosim.registry import REGISTRY
    from .export import build_fmus, model_units

    names = args.units or model_units()
    known = set(REGISTRY.names())
    unknown = [n for n in names if n not in known]
    if unknown:
        raise ConfigError(
            f"unknown unit type(s) {', '.join(unknown)} (registered: {', '.join(sorted(known))})",
            source="<cli>",
            field="UNIT_TYPE",
        )
    for path in build_fmus(names, args.out):
        problems = validate_fmu(str(path))
        print(f"{path}" + (f"  INVALID: {'; '.join(problems)}" if problems else ""))
        if problems:
            return 3
    return 0


def cmd_ssp_export(args) -> int:
    from .ssp import export_ssp

    out = export_ssp(args.scenario, args.output, fmu_dir=args.fmu_dir)
    print(out)
    return 0


def add_commands(subparsers) -> None:
    p = subparsers.add_parser("fmus", help="FMU packaging of the model units")
    sub = p.add_subparsers(dest="fmus_command", required=True)
    b = sub.add_parser("build", help="build FMI 2.0 co-simulation FMUs of registered units")
    b.add_argument(
        "units",
        nargs="*",
        metavar="UNIT_TYPE",
        help="registered unit types (default: every model unit, oisi.* except oisi.lib.*)",
    )
    b.add_argument(
        "--out", type=Path, default=DEFAULT_OUT, help=f"output folder (default {DEFAULT_OUT})"
    )
    b.set_defaults(func=cmd_fmus_build)

    s = subparsers.add_parser("ssp", help="SSP 1.0 packages of scenarios")
    ssub = s.add_subparsers(dest="ssp_command", required=True)
    e = ssub.add_parser("export", help="write a scenario as an SSP 1.0 package (.ssp)")
    e.add_argument("scenario", help="scenario .yml")
    e.add_argument("-o", "--output", type=Path, required=True, help="the .ssp to write")
    e.add_argument(
        "--fmu-dir",
        type=Path,
        default=None,
        help="take the FMUs from this folder (default: the FMU cache)",
    )
    e.set_defaults(func=cmd_ssp_export)
