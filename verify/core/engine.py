"""The distributed engine: ``dask.distributed``, an embedded ``LocalCluster`` by default or an existing cluster.

The claim atlas (:mod:`verify.paper.atlas`) hands the engine a list of independent tasks and takes their results as
they finish. A task whose worker dies is run again elsewhere (the scheduler's ``allowed-failures``); a task that
still fails comes back as the exception, which the caller turns into an ``error`` result, so no other result is
lost. The local cluster logs only critical messages (a worker's heartbeat to a scheduler that is shutting down is
logged as an error with a traceback otherwise). The local cluster's workers are separate processes (Dask starts them by ``spawn``, so JAX, which is not
fork-safe, is safe in them), one thread each, and may start processes of their own (``daemon = False``).
"""
from __future__ import annotations

import logging
import os
from dataclasses import dataclass
from typing import Any, Callable, Iterator, Sequence

from verify.core.procs import max_workers

__all__ = ["DaskEngine", "EngineError", "Task"]

#: one task: its unique key, the positional arguments of the task function and, optionally, the keys of the tasks
#: it runs after (their results are appended to its arguments)
Task = tuple  # (str, tuple) or (str, tuple, tuple[str, ...])


class EngineError(RuntimeError):
    """The engine cannot start or reach its scheduler; the message says which and what to do."""


@dataclass
class DaskEngine:
    """A ``distributed.Client`` and, for a local engine, the ``LocalCluster`` it owns.

    Use :meth:`local` or :meth:`connect`, then :meth:`map_unordered`; close it (or use it as a context manager).
    """

    client: Any
    cluster: Any = None
    address: str = "local"

    @classmethod
    def local(cls, workers: int = 2) -> "DaskEngine":
        """An embedded ``LocalCluster`` with ``workers`` single-threaded worker processes (one per core)."""
        if not 1 <= workers <= max_workers():
            raise EngineError(f"--workers must satisfy 1 <= N <= {max_workers()}, got {workers}")
        import dask   # lazily: only the atlas's cluster loads Dask (about a second)
        from distributed import Client, LocalCluster   # lazily: likewise distributed
        # worker processes may fork their own (the OCP batches, the HJI solver's subprocess)
        dask.config.set({"distributed.worker.daemon": False, "distributed.scheduler.allowed-failures": 3})
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0", host="127.0.0.1",
                               silence_logs=logging.CRITICAL, env={"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
                                                                "VERIFY_PROGRESS": "0"})
        return cls(Client(cluster), cluster, "local")

    @classmethod
    def connect(cls, address: str, timeout: float = 5.0) -> "DaskEngine":
        """A client of the running scheduler at ``address`` (``tcp://host:port``); fails within ``timeout`` seconds."""
        from distributed import Client   # lazily: only the atlas's cluster loads distributed
        try:
            client = Client(address, timeout=f"{timeout}s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise EngineError(f"--scheduler: cannot reach a Dask scheduler at {address!r} within {timeout:g} s "
                              f"({type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else 'no reply'}); "
                              "start one (`dask scheduler`, `dask worker ADDRESS`) or leave --scheduler out to run "
                              "on an embedded local cluster") from None
        return cls(client, None, address)

    @property
    def workers(self) -> int:
        """The number of workers the scheduler knows now."""
        return len(self.client.scheduler_info().get("workers", {}))

    def info(self) -> dict[str, Any]:
        """What ``atlas.json`` records of the engine: name, version, scheduler, workers."""
        import distributed   # lazily: only the atlas's cluster loads distributed
        return {"name": "dask.distributed", "version": distributed.__version__,
                "scheduler": "embedded LocalCluster" if self.cluster is not None else self.address,
                "workers": self.workers, "threads_per_worker": 1 if self.cluster is not None else None}

    def worker_pids(self) -> dict[str, int]:
        """Each worker's address and process id (for a test that kills one)."""
        return self.client.run(os.getpid)

    def map_unordered(self, fn: Callable[..., Any], tasks: Sequence[Task], retries: int = 1
                      ) -> Iterator[tuple[str, Any]]:
        """Run ``fn(*args)`` for every task on the workers; yield ``(key, result)`` as each finishes.

        A task with keys to run after (earlier in ``tasks``) starts once they have finished, with their results
        appended to its arguments. A task that raised, or whose workers kept dying, yields the exception as its result
        (and so does a task after it).
        """
        from distributed import as_completed   # lazily: only the atlas's cluster loads distributed
        by_key: dict[str, Any] = {}
        futures = {}
        for task in tasks:
            key, args, after = task[0], task[1], (task[2] if len(task) > 2 else ())
            fut = self.client.submit(fn, *args, *(by_key[k] for k in after), key=key, pure=False, retries=retries)
            by_key[key] = fut
            futures[fut] = key
        for fut in as_completed(list(futures)):
            key = futures[fut]
            try:
                yield key, fut.result()
            except Exception as exc:  # the task raised, or KilledWorker after its retries
                yield key, exc

    def close(self) -> None:
        """Close the client and, for a local engine, shut its cluster down."""
        try:
            self.client.close()
        finally:
            if self.cluster is not None:
                self.cluster.close()

    def __enter__(self) -> "DaskEngine":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()
