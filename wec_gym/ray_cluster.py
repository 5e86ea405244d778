"""The connection to Ray that every command with ``--ray`` shares.

Ray is the optional ``distributed`` extra (``pip install "wec-gym[distributed]"``). It is
imported inside the functions of this module only, so that ``import wec_gym`` and every
command run without ``--ray`` never import it.

Addresses (the ``--ray ADDRESS`` option of ``wec-gym sweep``, ``train`` and ``tune``):

- ``"local"``: start a Ray instance inside this process, on this machine's cores;
- ``"auto"``: connect to the cluster already running on this machine (``ray start
  --head`` here, or a node that joined one);
- ``"HOST:PORT"`` or ``"ray://HOST:PORT"``: connect to the head node of a cluster.

What runs there lives with its owner: the sea-state sweep's tasks in
:mod:`wec_gym.sweeps.ray_tasks`, the training runs and the hyperparameter search in
``training.ray_runs``.
"""

from __future__ import annotations

import re
from types import ModuleType
from typing import Any

__all__ = ["INSTALL_HINT", "RayNotInstalledError", "check_address", "init_ray", "require_ray"]

#: What to install for the ``--ray`` option and ``wec-gym tune``.
INSTALL_HINT = 'pip install "wec-gym[distributed]"'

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
