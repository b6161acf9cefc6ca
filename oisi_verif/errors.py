"""The one exception family of oisi-verif.

Every error a user can cause names *where* (file and field) and *what was
expected*, in one line, so that the CLI can print it without a traceback.
"""

from __future__ import annotations

from typing import Any


class OisiError(Exception):
    """Base of every error raised on purpose by oisi-verif."""


class ConfigError(OisiError):
    """A file, a field or a value given by the user is wrong.

    ``source`` is the file (or ``"<cli>"``), ``field`` the dotted path of the
    offending field inside it, ``message`` what was expected.
    """

    def __init__(self, message: str, *, source: str | None = None, field: str | None = None):
        self.source = source
        self.field = field
        self.detail = message
        where = []
        if source:
            where.append(str(source))
        if field:
            where.append(f"field '{field}'")
        prefix = ": ".join(where)
        super().__init__(f"{prefix}: {message}" if prefix else message)


class FmuError(ConfigError):
    """An FMU cannot be loaded or does not offer what the scenario needs."""


class SimulationError(OisiError):
    """A simulation failed while running: a unit raised, diverged or refused a step.

    ``time`` is the simulation time [s] at which it happened, ``unit`` the unit.
    """

    result: Any  # the partial SimulationResult, set by cosim.simulate.simulate on failure

    def __init__(self, message: str, *, unit: str | None = None, time: float | None = None):
        self.unit = unit
        self.time = time
        parts = []
        if unit:
            parts.append(f"unit '{unit}'")
        if time is not None:
            parts.append(f"t = {time:.9g} s")
        prefix = ", ".join(parts)
        super().__init__(f"{prefix}: {message}" if prefix else message)


class AlgebraicLoopError(ConfigError):
    """The direct feed-through graph of a system has a cycle."""

    def __init__(self, units: list[str], variables: list[str], *, source: str | None = None):
        self.units = units
        self.variables = variables
        super().__init__(
            "algebraic loop through units "
            + " -> ".join(units)
            + " (variables "
            + " -> ".join(variables)
            + "); break it with a unit "
            "without direct feed-through or a delay",
            source=source,
            field="system.connections",
        )
