"""Where runs execute: local worker threads (each drives one engine process) or Dask."""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import Future, ThreadPoolExecutor
from concurrent.futures import as_completed as local_as_completed
from contextlib import contextmanager
from typing import Any, Protocol

from ricecal.errors import RicecalError


class Executor(Protocol):
    """The two things the campaign needs from an executor."""

    def submit(self, fn: Callable[..., Any], *args: Any) -> Any: ...

    def as_completed(self, futures: Iterable[Any]) -> Iterator[Any]: ...


class LocalExecutor:
    """Threads on this machine; the engine processes they start do the real work."""

    def __init__(self, workers: int) -> None:
        self.workers = workers
        self._pool = ThreadPoolExecutor(max_workers=workers, thread_name_prefix="ricecal-run")

    def submit(self, fn: Callable[..., Any], *args: Any) -> Future:
        return self._pool.submit(fn, *args)

    def as_completed(self, futures: Iterable[Future]) -> Iterator[Future]:
        return local_as_completed(list(futures))

    def close(self) -> None:
        self._pool.shutdown(wait=True, cancel_futures=True)


class DaskExecutor:
    """A ``dask.distributed`` cluster at ``address``; run folders must be on a shared disk."""

    def __init__(self, address: str) -> None:
        from distributed import Client

        try:
            self._client = Client(address, timeout="10s")
        except (OSError, TimeoutError) as error:
            raise RicecalError(f"--scheduler {address}: cannot connect ({error})") from None
        self.workers = sum(w.get("nthreads", 1)
                           for w in self._client.scheduler_info()["workers"].values())

    def submit(self, fn: Callable[..., Any], *args: Any) -> Any:
        return self._client.submit(fn, *args, pure=False)

    def as_completed(self, futures: Iterable[Any]) -> Iterator[Any]:
        from distributed import as_completed

        return iter(as_completed(list(futures)))

    def close(self) -> None:
        self._client.close()


def default_workers() -> int:
    """All cores of this machine."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


@contextmanager
def open_executor(workers: int | None, scheduler: str | None) -> Iterator[Executor]:
    """A Dask executor when ``scheduler`` is given, else local threads (default: all cores)."""
    executor: LocalExecutor | DaskExecutor
    executor = DaskExecutor(scheduler) if scheduler else LocalExecutor(workers or default_workers())
    try:
        yield executor
    finally:
        executor.close()
