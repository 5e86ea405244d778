"""Old home of the Ray helpers and of the sweep's Ray tasks, kept for one release.

The connection to Ray (:data:`INSTALL_HINT`, :class:`RayNotInstalledError`,
:func:`require_ray`, :func:`check_address`, :func:`init_ray`) now lives in
:mod:`wec_gym.ray_cluster`; the sweep's Ray tasks (:func:`run_sweep_jobs`,
:data:`SWEEP_MAX_RETRIES`) in :mod:`wec_gym.sweeps.ray_tasks`. This module re-exports
those names unchanged so that code importing them from here keeps working for one
release; import them from their new homes. Ray itself is still imported only inside
the functions.
"""

from __future__ import annotations

from .ray_cluster import INSTALL_HINT, RayNotInstalledError, check_address, init_ray, require_ray
from .sweeps.ray_tasks import SWEEP_MAX_RETRIES, run_sweep_jobs

__all__ = [
    "INSTALL_HINT",
    "SWEEP_MAX_RETRIES",
    "RayNotInstalledError",
    "check_address",
    "init_ray",
    "require_ray",
    "run_sweep_jobs",
]
