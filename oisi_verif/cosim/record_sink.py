"""Values recorded by the compiled execution itself (in the tick's last block).

A recorder (:mod:`.observers`) hands the compiled execution a :class:`RecordSink`; the
generated block writes each sampled row into its buffers (:mod:`.compiled`)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["RecordSink"]


class RecordSink:
    """Values recorded by the compiled execution itself: after tick n -> n + 1, when
    n + 1 is a multiple of ``decimation``, the time t_{n+1} = (t0_ns + (n + 1) h_ns) / 1e9
    [s] (as the master computes it) and the values at the (array, index) pairs
    ``sources``, into buffers that grow by doubling. ``names`` name the sources (for the
    divergence error)."""

    def __init__(
        self,
        sources,
        names,
        decimation: int,
        t0_ns: int,
        h_ns: int,
        check_finite: bool = True,
        rows: int = 4096,
    ):
        self.sources = [(x, int(i)) for x, i in sources]
        self.names = list(names)
        self.decimation = int(decimation)
        self.t0_ns, self.h_ns = int(t0_ns), int(h_ns)
        self.check_finite = bool(check_finite)
        self.buf = np.zeros((rows, len(self.sources)))
        self.tbuf = np.zeros(rows)
        self.k = np.zeros(1, dtype=np.int64)
        #: (index of buf, index of tbuf) in the block's addresses, set by the block's code
        self.slots: tuple[tuple[int, int], ...] = ()

    def grow(self) -> None:
        k = int(self.k[0])
        if k < self.tbuf.shape[0]:
            return
        buf, tbuf = np.zeros((2 * k, self.buf.shape[1])), np.zeros(2 * k)
        buf[:k] = self.buf[:k]
        tbuf[:k] = self.tbuf[:k]
        self.buf, self.tbuf = buf, tbuf

    def rows(self) -> tuple[np.ndarray, np.ndarray]:
        """(times [s], values: one row per time) recorded so far."""
        k = int(self.k[0])
        return self.tbuf[:k], self.buf[:k]

    def diverged(self) -> None:
        from ..errors import SimulationError

        t, rows = self.rows()
        bad = [n for n, v in zip(self.names, rows[-1]) if not math.isfinite(v)]
        raise SimulationError(f"diverged: non-finite value in {', '.join(bad)}", time=float(t[-1]))
