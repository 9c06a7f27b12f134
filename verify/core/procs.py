"""Worker processes that do not outlive the run: a pool whose workers exit when their parent goes away.

A SIGTERM to ``python -m verify`` ends the main process at once; without this its forked workers
(and theirs, and the HJI solver) would be orphaned and keep computing. Each worker polls its
parent's pid and exits when it changes (reparented to init).
"""
from __future__ import annotations

import multiprocessing as mp
import os
import threading
import time
from concurrent.futures import ProcessPoolExecutor

__all__ = ["die_with_parent", "fork_pool", "max_workers"]


def max_workers() -> int:
    """The most worker processes a run may ask for (``--jobs``, ``--workers``): 4 x the cores (at least 2); beyond
    that, workers only compete for the cores."""
    return max(2, 4 * (os.cpu_count() or 1))


def die_with_parent(poll: float = 0.5) -> None:
    """Start a daemon thread that ends this process (``os._exit(1)``) once its parent process is gone."""
    parent = os.getppid()

    def watch() -> None:
        while True:
            time.sleep(poll)
            if os.getppid() != parent:
                os._exit(1)

    threading.Thread(target=watch, daemon=True, name="die-with-parent").start()


def fork_pool(jobs: int) -> ProcessPoolExecutor:
    """A process pool of ``jobs`` workers (fork where available) that die with this process."""
    ctx = mp.get_context("fork") if "fork" in mp.get_all_start_methods() else mp.get_context("spawn")
    return ProcessPoolExecutor(max_workers=jobs, mp_context=ctx, initializer=die_with_parent)
