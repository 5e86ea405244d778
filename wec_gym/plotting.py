"""Figures of simulation results.

Each figure is a :class:`matplotlib.figure.Figure` of its own, saved with the Agg
renderer: no screen is needed, and neither the user's backend nor pyplot's state is
touched.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .physics.simulator import SimulationResult

__all__ = ["plot_time_series"]


def plot_time_series(result: SimulationResult, path: str | Path, title: str = "") -> Path:
    """Plot elevation, heave, velocity, power (and DC voltage) against time; save as PNG.

    Parameters
    ----------
    result : SimulationResult
        A finished simulation.
    path : str or Path
        Output PNG file.
    title : str
        Figure title.

    Returns
    -------
    Path
        The written file.
    """
    from matplotlib.figure import Figure

    t = result.time
    electrical = bool(np.any(result.dc_voltage != 0.0) or np.any(result.load_power != 0.0))
    n = 5 if electrical else 4
    fig = Figure(figsize=(9, 2 * n), layout="constrained")
    axes = fig.subplots(n, 1, sharex=True)
    axes[0].plot(t, result.eta, color="tab:blue", lw=0.8)
    axes[0].set_ylabel("elevation η [m]")
    axes[1].plot(t, result.position, color="tab:green", lw=0.8)
    axes[1].set_ylabel("heave z [m]")
    axes[2].plot(t, result.velocity, color="tab:orange", lw=0.8)
    axes[2].set_ylabel("velocity ż [m/s]")
    axes[3].plot(t, result.pto_power / 1e3, color="tab:red", lw=0.8, label="mechanical (PTO)")
    if electrical:
        axes[3].plot(t, result.load_power / 1e3, color="k", lw=0.6, alpha=0.7, label="load")
        axes[3].legend(loc="upper right", fontsize=8)
        axes[4].plot(t, result.dc_voltage, color="tab:purple", lw=0.8)
        axes[4].set_ylabel("DC voltage [V]")
    axes[3].set_ylabel("power [kW]")
    axes[-1].set_xlabel("time t [s]")
    for ax in axes:
        ax.grid(alpha=0.3)
    if title:
        fig.suptitle(title)
    path = Path(path)
    fig.savefig(path, dpi=110)
    return path
