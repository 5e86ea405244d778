"""The Ray backend of a sweep: each sea state one Ray task on a cluster.

The rows come back to the sweeping process, which writes them to the same journal and
netCDF file as a sweep with the local pool (:mod:`wec_gym.sweeps.pool`). Ray (the
``distributed`` extra) is imported inside the functions only
(:mod:`wec_gym.ray_cluster`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from ..ray_cluster import init_ray, require_ray
from .jobs import SeaStateJob, note_sea_state, optimize_sea_state

__all__ = ["SWEEP_MAX_RETRIES", "run_on_ray", "run_sweep_jobs"]

#: Times a sea-state task is run again when its worker process or node dies [-].
SWEEP_MAX_RETRIES = 3


def run_sweep_jobs(
    jobs: Sequence[SeaStateJob],
    on_row: Callable[[dict[str, Any]], None],
    task: Callable[[SeaStateJob], dict[str, Any]] = optimize_sea_state,
    max_in_flight: int | None = None,
    max_retries: int = SWEEP_MAX_RETRIES,
) -> None:
    """Run each job as a Ray task and pass each finished row to ``on_row`` at once.

    The counterpart of the local pool (:func:`wec_gym.sweeps.pool.run_on_pool`): the
    same jobs, the same function, rows handed over in the order they finish. A task
    whose worker process or node dies is run again, up to ``max_retries`` times; an
    exception raised by the job itself is not retried. A failing sea state cancels the
    jobs not yet finished (those already finished are recorded), and its error is
    raised with the sea state noted. Any exception in this process (Ctrl-C included)
    cancels every task before it propagates.

    Parameters
    ----------
    jobs : sequence of SeaStateJob
        One job per sea state (its :attr:`~SeaStateJob.sea_state` names it in errors).
    on_row : callable
        Called in this process with each finished row.
    task : callable
        The function of one job (importable on the workers); default
        :func:`~wec_gym.sweeps.jobs.optimize_sea_state`.
    max_in_flight : int, optional
        Tasks submitted at a time, >= 1; default all (Ray runs as many as the cluster has
        cores).
    max_retries : int
        Reruns of a task whose worker died, >= 0.
    """
    ray = require_ray()
    if not ray.is_initialized():
        raise RuntimeError("Ray is not initialised: call wec_gym.distributed.init_ray first")
    remote = ray.remote(task).options(num_cpus=1, max_retries=max_retries, retry_exceptions=False)
    queue = list(jobs)
    limit = len(queue) if max_in_flight is None else max(1, int(max_in_flight))
    in_flight: dict[Any, tuple[float, float]] = {}
    failure: tuple[tuple[float, float], Exception] | None = None

    def submit() -> None:
        while queue and len(in_flight) < limit and failure is None:
            job = queue.pop(0)
            in_flight[remote.remote(job)] = job.sea_state

    try:
        submit()
        while in_flight:
            (ready,), _ = ray.wait(list(in_flight), num_returns=1)
            sea_state = in_flight.pop(ready)
            try:
                row = ray.get(ready)
            except ray.exceptions.TaskCancelledError:
                continue
            except ray.exceptions.RayTaskError as error:
                if failure is None:
                    cause = error.as_instanceof_cause()
                    failure = (sea_state, cause if isinstance(cause, Exception) else error)
                    for pending in in_flight:
                        ray.cancel(pending)
                continue
            on_row(row)
            submit()
    except BaseException:
        for pending in in_flight:
            ray.cancel(pending, force=True)
        raise
    if failure is not None:
        sea_state, job_error = failure
        raise note_sea_state(job_error, sea_state)


def run_on_ray(
    jobs: Sequence[SeaStateJob],
    workers: int | None,
    ray_address: str | None,
    on_row: Callable[[dict[str, Any]], None],
) -> None:
    """:func:`run_sweep_jobs` of the sweep's jobs, connecting to Ray if need be.

    Parameters
    ----------
    jobs : sequence of SeaStateJob
        One job per sea state.
    workers : int, optional
        Tasks in flight at a time, >= 1; default all.
    ray_address : str, optional
        The cluster to connect to when this process is not connected to Ray yet
        (:func:`wec_gym.ray_cluster.init_ray`); default ``"auto"``. A connection this
        call makes is closed when it returns.
    on_row : callable
        Called in this process with each finished row.
    """
    ray = require_ray()
    connected = init_ray(ray_address or "auto")
    try:
        run_sweep_jobs(jobs, on_row, optimize_sea_state, max_in_flight=workers)
    finally:
        if connected:
            ray.shutdown()
