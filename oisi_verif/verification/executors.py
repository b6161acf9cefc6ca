"""Executors: where campaign runs execute. Results come back in task order, so a
campaign's outcome does not depend on the executor or the number of workers.

- ``SerialExecutor``: in this process (``--jobs 1``);
- ``ProcessExecutor``: a local process pool (``--jobs N``, the embedded default);
- ``DaskExecutor``: an existing Dask distributed cluster (``--scheduler tcp://host:port``).
"""

from __future__ import annotations

import logging
import multiprocessing as mp
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor

from ..errors import ConfigError

log = logging.getLogger(__name__)


class SerialExecutor:
    name = "serial"
    workers = 1

    def map(
        self, fn: Callable, tasks: Sequence, progress: Callable[[int], None] | None = None
    ) -> list:
        out = []
        for t in tasks:
            out.append(fn(t))
            if progress:
                progress(1)
        return out

    def close(self) -> None:
        pass


class ProcessExecutor:
    """A pool of ``jobs`` worker processes, created once per campaign."""

    name = "process"

    def __init__(self, jobs: int):
        self.workers = jobs
        ctx = mp.get_context("fork") if "fork" in mp.get_all_start_methods() else None
        self._pool = ProcessPoolExecutor(max_workers=jobs, mp_context=ctx)

    def map(self, fn, tasks, progress=None):
        futures = [self._pool.submit(fn, t) for t in tasks]
        out = []
        for f in futures:
            out.append(f.result())
            if progress:
                progress(1)
        return out

    def close(self) -> None:
        self._pool.shutdown(wait=True, cancel_futures=True)


class DaskExecutor:
    """Runs tasks on a Dask distributed scheduler at ``address``."""

    name = "dask"

    def __init__(self, address: str):
        try:
            from distributed import Client
        except ImportError:
            raise ConfigError(
                "the Dask executor needs the 'dask' extra (pip install 'oisi-verif[dask]')",
                source="<cli>",
                field="--scheduler",
            ) from None
        try:
            self._client = Client(address, timeout="10s")
        except Exception as exc:
            raise ConfigError(
                f"cannot connect to the Dask scheduler {address}: {exc}",
                source="<cli>",
                field="--scheduler",
            ) from None
        self.workers = max(1, len(self._client.scheduler_info().get("workers", {})))

    def map(self, fn, tasks, progress=None):
        if not tasks:
            return []
        futures = self._client.map(fn, list(tasks), pure=False)
        out = []
        for f in futures:
            out.append(f.result())
            if progress:
                progress(1)
        return out

    def close(self) -> None:
        self._client.close()


def make_executor(jobs: int | None, scheduler: str | None):
    if scheduler:
        return DaskExecutor(scheduler)
    if jobs is None:
        jobs = 2
    if jobs < 1:
        raise ConfigError("expected a positive number of jobs", source="<cli>", field="--jobs")
    return SerialExecutor() if jobs == 1 else ProcessExecutor(jobs)
