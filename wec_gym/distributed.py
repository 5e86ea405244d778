"""Sea-state sweeps on a Ray cluster, and the connection to Ray that every command shares.

Ray is the optional ``distributed`` extra (``pip install "wec-gym[distributed]"``). It is
imported inside the functions of this module only, so that ``import wec_gym`` and every
command run without ``--ray`` never import it.

Addresses (the ``--ray ADDRESS`` option of ``wec-gym sweep``, ``train`` and ``tune``):

- ``"local"``: start a Ray instance inside this process, on this machine's cores;
- ``"auto"``: connect to the cluster already running on this machine (``ray start
  --head`` here, or a node that joined one);
- ``"HOST:PORT"`` or ``"ray://HOST:PORT"``: connect to the head node of a cluster.

A sweep on Ray sends each sea state as one Ray task (:func:`run_sweep_jobs`); the rows
come back to the sweeping process, which writes them to the same journal and netCDF
file as a sweep with the local process pool.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from types import ModuleType
from typing import Any

__all__ = [
    "INSTALL_HINT",
    "SWEEP_MAX_RETRIES",
    "RayNotInstalledError",
    "check_address",
    "init_ray",
    "require_ray",
    "run_sweep_jobs",
]

#: What to install for the ``--ray`` option and ``wec-gym tune``.
INSTALL_HINT = 'pip install "wec-gym[distributed]"'
#: Times a sea-state task is run again when its worker process or node dies [-].
SWEEP_MAX_RETRIES = 3

_ADDRESS = re.compile(r"^(ray://)?[A-Za-z0-9_.\-\[\]:]+:[0-9]{1,5}$")


class RayNotInstalledError(ImportError):
    """Ray (the ``distributed`` extra) is needed and not installed."""


def require_ray() -> ModuleType:
    """Import Ray, or say what to install.

    Returns
    -------
    module
        The ``ray`` module.

    Raises
    ------
    RayNotInstalledError
        If Ray is not installed; the message names :data:`INSTALL_HINT`.
    """
    try:
        import ray
    except ImportError:
        raise RayNotInstalledError(
            f"--ray needs Ray, which is not installed: {INSTALL_HINT}"
        ) from None
    return ray


def check_address(address: object) -> str:
    """``address`` if it names a Ray cluster to use, else ValueError.

    Parameters
    ----------
    address : str
        ``"local"``, ``"auto"``, ``"HOST:PORT"`` or ``"ray://HOST:PORT"``.

    Returns
    -------
    str
        The address.
    """
    if not isinstance(address, str) or not (
        address in ("local", "auto") or _ADDRESS.match(address)
    ):
        raise ValueError(
            "the Ray address must be 'local' (start Ray in this process), 'auto' (the "
            "cluster running on this machine), 'HOST:PORT' or 'ray://HOST:PORT' (a cluster's "
            f"head node); got {address!r}"
        )
    return address


def init_ray(address: str, num_cpus: int | None = None) -> bool:
    """Connect this process to Ray, unless it is connected already.

    Parameters
    ----------
    address : str
        ``"local"`` starts a Ray instance in this process (no dashboard); ``"auto"``
        connects to the cluster running on this machine; ``"HOST:PORT"`` or
        ``"ray://HOST:PORT"`` to a cluster's head node.
    num_cpus : int, optional
        Cores of a ``"local"`` instance, >= 1; default all of this machine's. Only for
        ``"local"`` (a running cluster has its own).

    Returns
    -------
    bool
        True if this call connected (so the caller may ``ray.shutdown()`` when done);
        False if this process was connected already, to whatever cluster.

    Raises
    ------
    RayNotInstalledError
        Without the ``distributed`` extra.
    ValueError
        For a malformed address, or ``num_cpus`` given with another address than
        ``"local"`` or not a whole number >= 1.
    ConnectionError
        If no cluster answers at ``address``.
    """
    check_address(address)
    if num_cpus is not None:
        if address != "local":
            raise ValueError(
                f"num_cpus applies to address 'local' only (a running cluster has its own "
                f"cores); got num_cpus = {num_cpus!r} with address {address!r}"
            )
        if isinstance(num_cpus, bool) or not isinstance(num_cpus, int) or num_cpus < 1:
            raise ValueError(f"num_cpus must be a whole number >= 1; got {num_cpus!r}")
    ray = require_ray()
    if ray.is_initialized():
        return False
    kwargs: dict[str, Any] = {"log_to_driver": True}
    if address == "local":
        kwargs.update(address="local", include_dashboard=False, num_cpus=num_cpus)
    else:
        kwargs.update(address=address)
    ray.init(**kwargs)
    return True


def run_sweep_jobs(
    jobs: list[tuple],
    on_row: Callable[[dict[str, Any]], None],
    task: Callable[[tuple], dict[str, Any]],
    max_in_flight: int | None = None,
    max_retries: int = SWEEP_MAX_RETRIES,
) -> None:
    """Run each job as a Ray task and pass each finished row to ``on_row`` at once.

    The counterpart of the local pool of :func:`wec_gym.optimize.sweep_sea_states`: the
    same jobs, the same function, rows handed over in the order they finish. A task
    whose worker process or node dies is run again, up to ``max_retries`` times; an
    exception raised by the job itself is not retried. A failing sea state cancels the
    jobs not yet finished (those already finished are recorded), and its error is
    raised with the sea state noted. Any exception in this process (Ctrl-C included)
    cancels every task before it propagates.

    Parameters
    ----------
    jobs : list of tuple
        Arguments of ``task``, one tuple per sea state; ``job[1]``, ``job[2]`` are its
        ``Hs`` [m] and ``Tp`` [s].
    on_row : callable
        Called in this process with each finished row.
    task : callable
        The function of one job (importable on the workers).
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
            in_flight[remote.remote(job)] = (job[1], job[2])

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
        (hs, tp), job_error = failure
        job_error.add_note(
            f"while optimising the load of the sea state Hs = {hs:g} m, Tp = {tp:g} s"
        )
        raise job_error
