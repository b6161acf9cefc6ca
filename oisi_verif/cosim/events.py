"""Scenario events (the only writers into a running system) and stop conditions.

An event acts at the start of the communication step that begins at its time, so
its effect is seen by every unit stepping from that instant on:

- ``set``: force a variable to a value (an input forced this way is no longer fed
  by its connection; a tunable parameter takes the new value);
- ``bias``: add a persistent offset to an input (added to its connection's offset,
  or once to an unconnected input's value);
- ``reset``: remove any forcing and bias from an input and restore its start value
  if it is not connected.

A stop condition ends the run after the first communication point at which its
signal is ``above``/``below`` a threshold or ``equals`` a value (within ``tol``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

EVENT_KINDS = ("set", "bias", "reset")


@dataclass(frozen=True)
class Event:
    """One scheduled write: ``kind`` on ``target`` (``unit.variable``) at tick ``tick``."""

    tick: int
    kind: str
    target: str
    value: Any = None
    field: str = ""


@dataclass(frozen=True)
class StopCondition:
    """Stop when ``signal`` crosses ``threshold`` (``relation`` above | below | equals)."""

    signal: str
    relation: str
    threshold: float
    tol: float = 1e-12
    field: str = ""

    def holds(self, value: float) -> bool:
        if self.relation == "above":
            return value > self.threshold
        if self.relation == "below":
            return value < self.threshold
        return abs(value - self.threshold) <= self.tol

    def describe(self) -> str:
        return f"{self.signal} {self.relation} {self.threshold:g}"


def time_to_tick(t: float, step: float, *, what: str = "time") -> int:
    """Integer tick of time ``t`` [s] on the base-step grid; ``ValueError`` off the grid."""
    n = round(t / step)
    if abs(n * step - t) > 1e-9 * max(1.0, abs(t)):
        raise ValueError(f"{what} {t!r} s is not a multiple of the base step {step!r} s")
    return int(n)
