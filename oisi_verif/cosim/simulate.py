"""``simulate``: the one obvious entry point to run a scenario.

>>> res = simulate("scenarios/two_mass.yml", overrides={"m1.m": 2.0})
>>> res.signals["m1.x"], res.time, res.final["m1.x"]

A run that fails raises ``SimulationError``; the result recorded until then is on the
exception as ``exc.result`` (nothing computed is lost).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import SimulationError
from .master import Master, RunInfo
from .observers import Observer, Recorder
from .scenario import Scenario, apply_overrides, build_master, build_system, load_scenario


@dataclass
class SimulationResult:
    """Recorded signals of one run: ``time`` [s] and ``signals[name]`` (numpy arrays)."""

    scenario: str
    time: np.ndarray
    signals: dict[str, np.ndarray]
    info: RunInfo
    parameters: dict[str, Any] = field(default_factory=dict)
    units: dict[str, str] = field(default_factory=dict)  # signal -> its declared unit

    @property
    def final(self) -> dict[str, float]:
        """Last recorded value of every signal."""
        return {n: (float(s[-1]) if len(s) else float("nan")) for n, s in self.signals.items()}

    @property
    def sim_time_s(self) -> float:
        return self.info.t_end

    @property
    def wall_time_s(self) -> float:
        return self.info.wall_time_s

    @property
    def steps(self) -> int:
        return self.info.ticks

    def __getitem__(self, name: str) -> np.ndarray:
        return self.signals[name]


def prepare(
    scenario: str | Path | Mapping | Scenario,
    *,
    overrides: Mapping[str, Any] | None = None,
    stop_time: float | None = None,
    algorithm: str | None = None,
    record: list[str] | None = None,
    record_every: int | None = None,
    observers: list[Observer] | None = None,
    backend: str = "native",
    strict: bool = True,
    extra_record: Sequence[str] = (),
    execution: str | None = None,
) -> tuple[Scenario, Master, Recorder]:
    """Load, override, build and validate; return the scenario, master and recorder.

    ``overrides`` holds ``unit.param`` values (SI) and named scenario parameters
    (``x_error_mm``, edge units, see ``parameters.py``); ``seed`` goes to the
    scenario's ``seed_to`` targets. With ``strict`` an unknown name is an error.
    """
    scn = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
    scn = apply_overrides(scn, resolve_overrides(scn, overrides or {}, strict=strict))
    system = build_system(scn, backend=backend)
    master, rec = build_master(
        scn,
        system,
        stop_time=stop_time,
        algorithm=algorithm,
        record=record,
        record_every=record_every,
        observers=observers,
        extra_record=extra_record,
        execution=execution,
    )
    return scn, master, rec


def resolve_overrides(
    scn: Scenario, overrides: Mapping[str, Any], *, strict: bool = True
) -> dict[str, Any]:
    """Nominal scenario parameters plus overrides, as ``{unit.param: SI value}``."""
    from ..errors import ConfigError
    from .parameters import parse_parameters, split_overrides

    space = parse_parameters(scn.raw, scn.source)
    values = dict(overrides)
    seed = values.pop("seed", None)
    if strict:
        units = scn.system_spec["units"]
        for k in values:
            if "." in k and k.split(".", 1)[0] not in units:
                raise ConfigError(
                    f"unknown unit '{k.split('.', 1)[0]}' (units: {', '.join(units)})",
                    source="<cli>",
                    field=f"--set {k}",
                )
            if "." not in k and not space.knows(k):
                known = sorted(set(space.parameters) | set(space.space))
                raise ConfigError(
                    f"unknown scenario parameter '{k}' (known: "
                    f"{', '.join(known) or 'none'}; unit parameters are "
                    "written unit.parameter)",
                    source="<cli>",
                    field=f"--set {k}",
                )
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int)):
        raise ConfigError(
            f"seed must be an integer, got {seed!r}", source="<cli>", field="--set seed"
        )
    return split_overrides(scn, space, values, seed=seed)


def simulate(
    scenario: str | Path | Mapping | Scenario,
    *,
    overrides: Mapping[str, Any] | None = None,
    stop_time: float | None = None,
    algorithm: str | None = None,
    record: list[str] | None = None,
    record_every: int | None = None,
    observers: list[Observer] | None = None,
    backend: str = "native",
    strict: bool = True,
    extra_record: Sequence[str] = (),
    execution: str | None = None,
) -> SimulationResult:
    """Run one scenario (a file, a mapping or a ``Scenario``) and return its signals.

    ``record`` replaces the scenario's record list, ``extra_record`` adds to it;
    ``execution`` (python, compiled, auto) replaces the scenario's."""
    scn, master, rec = prepare(
        scenario,
        overrides=overrides,
        stop_time=stop_time,
        algorithm=algorithm,
        record=record,
        record_every=record_every,
        observers=observers,
        backend=backend,
        strict=strict,
        extra_record=extra_record,
        execution=execution,
    )
    params = {
        f"{n}.{k}": v for n, e in master.system.entries.items() for k, v in e.parameters.items()
    }
    units = {}
    for name in rec.names:
        u, i = master.system.resolve(name)
        units[name] = u.variables[i].unit
    try:
        info = master.run()
    except SimulationError as exc:
        # the partial result of a failed run: the master's RunInfo, None if it has none
        exc.result = SimulationResult(
            scn.name,
            rec.time,
            rec.signals,
            getattr(exc, "run_info", None),  # type: ignore[arg-type]
            params,
            units,
        )
        raise
    return SimulationResult(scn.name, rec.time, rec.signals, info, params, units)
