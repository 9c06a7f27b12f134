"""The distributed engine: ``dask.distributed``, an embedded ``LocalCluster`` by default or an existing cluster.

The claim atlas (:mod:`verify.paper.atlas`) hands the engine a list of independent tasks and takes their results as
they finish. A task whose worker dies is run again elsewhere (the scheduler's ``allowed-failures``); a task that
still fails comes back as the exception, which the caller turns into an ``error`` result, so no other result is
lost. The local cluster logs only critical messages (a worker's heartbeat to a scheduler that is shutting down is
logged as an error with a traceback otherwise). The local cluster's workers are separate processes (Dask starts them by ``spawn``, so JAX, which is not
fork-safe, is safe in them), one thread each, and may start processes of their own (``daemon = False``).
"""
from __future__ import annotations

import asyncio
import logging
import os
import re
from dataclasses import dataclass
from typing import Any, Callable, Iterator, Sequence

from verify.core.procs import max_workers

__all__ = ["DaskEngine", "EngineError", "Task", "SCHEMES", "check_address"]

#: one task: its unique key, the positional arguments of the task function and, optionally, the keys of the tasks
#: it runs after (their results are appended to its arguments)
Task = tuple  # (str, tuple) or (str, tuple, tuple[str, ...])


class EngineError(RuntimeError):
    """The engine cannot start or reach its scheduler; the message says which and what to do."""


#: the address schemes of distributed's network comms (``inproc://`` reaches only a scheduler in the same process)
SCHEMES = ("tcp", "tls", "ws", "wss", "ucx")
_ADDRESS = re.compile(r"(?:(?P<scheme>[a-z]+)://)?(?P<host>\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9._-]+):(?P<port>[0-9]{1,5})")
_FORM = f"tcp://HOST:PORT (or HOST:PORT; schemes {', '.join(SCHEMES)})"


def check_address(address: str) -> str:
    """The scheduler address ``address`` without surrounding blanks, if it has the form ``SCHEME://HOST:PORT`` (or
    ``HOST:PORT``, which Dask reads as ``tcp``) with a scheme of :data:`SCHEMES` and a port in ``[1, 65535]``.

    Raises
    ------
    EngineError
        Naming ``--scheduler``, the address and the expected form (an empty address would otherwise fall back to a
        local cluster without a word).
    """
    text = address.strip() if isinstance(address, str) else ""
    if not text:
        raise EngineError(f"--scheduler: expected a Dask scheduler's address, {_FORM}, got {address!r}; leave "
                          "--scheduler out to run on an embedded local cluster")
    m = _ADDRESS.fullmatch(text)
    if m is None or (m["scheme"] or "tcp") not in SCHEMES or not 1 <= int(m["port"]) <= 65535:
        raise EngineError(f"--scheduler: {address!r} is not a scheduler address; expected {_FORM}, the port in "
                          "[1, 65535] (for example tcp://10.0.0.5:8786)")
    return text


async def _handshake(address: str, timeout: float) -> None:
    """Open one comm to ``address`` (distributed's handshake included) and close it."""
    from distributed.comm import connect   # lazily: only the atlas's cluster loads distributed
    comm = await connect(address, timeout=timeout)
    await comm.close()


def _listening(address: str) -> bool:
    """Whether a plain TCP connection to ``address``'s host and port opens within a second (something listens)."""
    import socket   # lazily: only a failed handshake asks
    m = _ADDRESS.fullmatch(address)
    try:
        with socket.create_connection((m["host"].strip("[]"), int(m["port"])), timeout=1.0):
            return True
    except OSError:
        return False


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
        """A client of the running scheduler at ``address`` (:func:`check_address`); fails within about ``timeout``
        seconds.

        A handshake with a deadline comes first: distributed bounds the TCP connect by ``timeout`` but not the
        handshake's reply, so a server that accepts and stays silent would hang the client, and one that greets with
        its own banner (sshd, a web server) is read as a Dask frame header (an exabyte allocation, a struct error).

        Raises
        ------
        EngineError
            A malformed address, nothing reachable there, or a server that is not a Dask scheduler: the message names
            ``--scheduler`` and the address.
        """
        from distributed import Client   # lazily: only the atlas's cluster loads distributed
        address = check_address(address)
        unreachable = (f"--scheduler: cannot reach a Dask scheduler at {address!r} within {timeout:g} s ({{}}); start "
                       "one (`dask scheduler`, `dask worker ADDRESS`) or leave --scheduler out to run on an embedded "
                       "local cluster")
        not_dask = (f"--scheduler: the server at {address!r} is not a Dask scheduler: it did not answer Dask's "
                    f"handshake ({{}}); check the host and port (a scheduler listens on 8786 by default)")

        def why(exc: BaseException) -> str:
            if isinstance(exc, MemoryError):   # a greeting's first 8 bytes taken for a message length
                return "its first bytes, read as the length of a Dask message, ask for more memory than there is"
            text = str(exc).splitlines()[0] if str(exc) else "no reply"
            return f"{type(exc).__name__}: {text}"[:200]
        try:
            asyncio.run(asyncio.wait_for(_handshake(address, timeout), timeout))
        except asyncio.TimeoutError:   # connected, or still trying, and no handshake by the deadline
            if not _listening(address):
                raise EngineError(unreachable.format("no reply")) from None
            raise EngineError(f"--scheduler: the server at {address!r} accepted the connection but gave no Dask "
                              f"handshake within {timeout:g} s: not a Dask scheduler, or one too busy to answer (a "
                              "longer --connect-timeout); check the host and port (a scheduler listens on 8786 by "
                              "default)") from None
        except OSError as exc:   # refused, unresolvable, closed: distributed's own timeout and retries
            raise EngineError(unreachable.format(why(exc))) from None
        except Exception as exc:  # its reply is not Dask's protocol (read as a frame header: MemoryError, struct.error, ...)
            raise EngineError(not_dask.format(why(exc))) from None
        try:
            client = Client(address, timeout=f"{timeout}s")
        except Exception as exc:  # the handshake passed but the client did not start (a scheduler that went away, TLS)
            raise EngineError(unreachable.format(why(exc))) from None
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
