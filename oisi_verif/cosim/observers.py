"""Observers: read-only watchers of a running system.

An observer is called by the master at the start (``start``), after every completed
communication step (``observe(tick, t)``) and at the end (``finish``). It must not
write into units: events are the only writers.

``Recorder`` keeps chosen variables in a preallocated numpy array, every
``decimation``-th communication point; ``write_csv`` exports it.
"""

from __future__ import annotations

import csv
import math
from typing import TYPE_CHECKING, Sequence

import numpy as np

from ..errors import SimulationError

if TYPE_CHECKING:  # pragma: no cover
    from .master import Master


class Observer:
    """Base class; every hook is optional."""

    def start(self, master: "Master") -> None:
        pass

    def observe(self, tick: int, t: float) -> None:
        pass

    def finish(self, master: "Master", error: BaseException | None = None) -> None:
        pass


class Recorder(Observer):
    """Records ``variables`` (``unit.variable`` names) every ``decimation`` ticks.

    ``check_finite`` turns a NaN or an infinity in a recorded real variable into a
    ``SimulationError`` (the run diverged), naming the variable.
    """

    def __init__(self, variables: Sequence[str], decimation: int = 1, check_finite: bool = True):
        if decimation < 1:
            raise ValueError("decimation must be >= 1")
        self.names = list(variables)
        self.decimation = int(decimation)
        self.check_finite = check_finite
        self._sources: list[tuple[list, int]] = []
        self._data = np.empty((0, len(self.names)))
        self._time = np.empty(0)
        self._n = 0

    def start(self, master: "Master") -> None:
        self._sources = [master.system.resolve(n, field="system.record") for n in self.names]
        self._sources = [(u.v, i) for u, i in self._sources]
        rows = master.n_ticks // self.decimation + 2
        self._data = np.full((rows, len(self.names)), np.nan)
        self._time = np.full(rows, np.nan)
        self._n = 0

    def observe(self, tick: int, t: float) -> None:
        if tick % self.decimation:
            return
        k = self._n
        if k >= len(self._time):  # a longer run than announced: grow
            self._data = np.concatenate([self._data, np.full_like(self._data, np.nan)])
            self._time = np.concatenate([self._time, np.full_like(self._time, np.nan)])
        row = [float(v[i]) for v, i in self._sources]
        self._data[k] = row
        self._time[k] = t
        self._n = k + 1
        if self.check_finite and not math.isfinite(sum(row)):
            bad = [n for n, x in zip(self.names, row) if not math.isfinite(x)]
            raise SimulationError(f"diverged: non-finite value in {', '.join(bad)}", time=t)

    @property
    def time(self) -> np.ndarray:
        return self._time[:self._n].copy()

    @property
    def signals(self) -> dict[str, np.ndarray]:
        return {n: self._data[:self._n, j].copy() for j, n in enumerate(self.names)}

    def array(self) -> np.ndarray:
        return self._data[:self._n].copy()


def write_csv(path, time: np.ndarray, signals: dict[str, np.ndarray]) -> None:
    """CSV with a ``time`` column [s] and one column per signal, named ``unit.variable``."""
    names = list(signals)
    cols = [time] + [signals[n] for n in names]
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time"] + names)
        for row in zip(*cols):
            w.writerow([repr(float(x)) for x in row])
