"""What determines every row of a sweep: the settings its journal's header records.

:func:`sweep_settings` turns the converter and the search settings into canonical plain
data; a resumed sweep must record the same (:class:`~wec_gym.sweeps.SeaStateJournal`).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..physics.config import WECConfig
from ..physics.hydro import HydroData
from ..physics.serialization import to_dict
from ..version import __version__
from .jobs import SWEEP_N_GRID

__all__ = ["sweep_settings"]


def _config_record(config: WECConfig) -> dict[str, Any]:
    """The converter as plain data, without the load resistance that the sweep optimises.

    The shipped hydrodynamic data are ``"default"``; other data are their SHA-256 digest.
    """
    record: dict[str, Any] = {"type": type(config).__name__}
    for f in dataclasses.fields(config):
        if not f.init or f.name.startswith("_"):
            continue
        value = getattr(config, f.name)
        if isinstance(value, HydroData) and value is not HydroData.default():
            record[f.name] = {"sha256": _hydro_digest(value)}
        else:
            record[f.name] = to_dict(value, f"config.{f.name}")
    load = record.get("pto", {}).get("load")
    if isinstance(load, dict):
        load.pop("R", None)
    return record


def _hydro_digest(hydro: HydroData) -> str:
    digest = hashlib.sha256()
    for name in ("omega", "added_mass", "radiation_damping", "excitation"):
        digest.update(np.ascontiguousarray(getattr(hydro, name)).tobytes())
    for name in ("added_mass_inf", "hydrostatic_stiffness", "displaced_mass"):
        digest.update(repr(float(getattr(hydro, name))).encode())
    return digest.hexdigest()


def sweep_settings(
    config: WECConfig,
    spectrum: str,
    seeds: Sequence[int],
    duration: float,
    bounds: tuple[float, float],
    tol: float,
    dt: float,
) -> dict[str, Any]:
    """The settings that determine every row of a sweep, as canonical plain data.

    This is what a sweep journal's header records and what a resumed sweep must match:
    the converter (:func:`wec_gym.physics.serialization.to_dict`, without the load
    resistance, which is optimised), the search settings and the package version. The
    grid is not part of it: every row carries its own sea state.

    Parameters
    ----------
    config : WECConfig
        The converter.
    spectrum : str
        Spectrum of every sea state.
    seeds : sequence of int
        Wave realisations averaged per sea state.
    duration : float
        Simulated time per evaluation [s].
    bounds : (float, float)
        Resistance interval ``(R_min, R_max)`` [ohm].
    tol : float
        Relative tolerance on R [-].
    dt : float
        Time step [s].

    Returns
    -------
    dict
        JSON-ready: reading it back from JSON gives an equal dict.
    """
    settings = {
        "config": _config_record(config),
        "spectrum": spectrum,
        "seeds": [int(s) for s in seeds],
        "duration": float(duration),
        "bounds": [float(r) for r in bounds],
        "tol": float(tol),
        "dt": float(dt),
        "n_grid": SWEEP_N_GRID,
        "wec_gym_version": __version__,
    }
    canonical: dict[str, Any] = json.loads(json.dumps(settings))
    return canonical
