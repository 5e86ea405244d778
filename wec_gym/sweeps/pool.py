"""The local backend of a sweep: a pool of worker processes that end with their sweep.

Each worker ignores Ctrl-C (the sweeping process handles it) and watches its parent: a
worker whose sweep has gone (killed, or stopped by Ctrl-C) exits within about
:data:`PARENT_WATCH_INTERVAL`, so that no worker is left waiting for jobs forever.
"""

from __future__ import annotations

import ctypes
import multiprocessing
import os
import signal
import threading
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Any

from .jobs import SeaStateJob, note_sea_state, optimize_sea_state

__all__ = ["PARENT_WATCH_INTERVAL", "process_alive", "run_on_pool"]

#: How often a sweep worker checks that the sweeping process is still alive [s].
PARENT_WATCH_INTERVAL = 0.2


def process_alive(pid: int) -> bool:
    """Whether ``pid`` is a live process (a zombie counts as gone where /proc tells).

    Parameters
    ----------
    pid : int
        The process id.

    Returns
    -------
    bool
        False once the process has ended; True where that cannot be told (not POSIX).
    """
    if os.name != "posix":
        return True  # os.kill would end the process there; the parent-id watch suffices
    try:
        with open(f"/proc/{pid}/stat", "rb") as fh:
            stat = fh.read()
    except FileNotFoundError:
        if os.path.isdir("/proc/self"):
            return False
    except OSError:
        pass
    else:
        return stat[stat.rfind(b")") + 2 : stat.rfind(b")") + 3] not in (b"Z", b"X")
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _init_sweep_worker(sweep_pid: int, stop: Any) -> None:
    """Initializer of a sweep worker: ignore Ctrl-C, and exit once the sweep has gone.

    The sweeping process handles Ctrl-C itself (and then sets ``stop``). A daemon thread
    ends this worker with :func:`os._exit` within about :data:`PARENT_WATCH_INTERVAL`
    (or one running simulation) once ``stop`` is set, this worker's parent process
    changes (the parent died and the worker was re-parented), or ``sweep_pid`` is gone,
    so that a killed sweep leaves no workers waiting for jobs forever.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    parent = os.getppid()

    def watch() -> None:
        while not (stop.value or os.getppid() != parent or not process_alive(sweep_pid)):
            time.sleep(PARENT_WATCH_INTERVAL)
        os._exit(1)

    threading.Thread(target=watch, name="sweep parent watch", daemon=True).start()


def run_on_pool(
    jobs: Sequence[SeaStateJob], n_workers: int, on_row: Callable[[dict[str, Any]], None]
) -> None:
    """Run the jobs in a process pool and pass each finished row to ``on_row`` at once.

    A failing sea state stops the jobs not yet started; those running are still finished
    and recorded, then the error is raised with the sea state noted. Any exception in
    this process (Ctrl-C included) stops the workers and shuts the pool down before it
    propagates.

    Parameters
    ----------
    jobs : sequence of SeaStateJob
        One job per sea state.
    n_workers : int
        Worker processes, >= 1.
    on_row : callable
        Called in this process with each finished row (:func:`optimize_sea_state`).
    """
    context = multiprocessing.get_context()
    stop = context.RawValue(ctypes.c_bool, False)
    pool = ProcessPoolExecutor(
        max_workers=n_workers,
        mp_context=context,
        initializer=_init_sweep_worker,
        initargs=(os.getpid(), stop),
    )
    failure: tuple[tuple[float, float], Exception] | None = None
    try:
        futures = {pool.submit(optimize_sea_state, job): job.sea_state for job in jobs}
        for future in as_completed(futures):
            if future.cancelled():
                continue
            try:
                row = future.result()
            except Exception as error:
                if failure is None:
                    failure = (futures[future], error)
                    for pending in futures:
                        pending.cancel()
                continue
            on_row(row)
    except BaseException:
        stop.value = True
        pool.shutdown(wait=True, cancel_futures=True)
        raise
    pool.shutdown(wait=True)
    if failure is not None:
        sea_state, job_error = failure
        raise note_sea_state(job_error, sea_state)
