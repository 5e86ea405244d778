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
    import xarray as xr

    from .optimize import LoadOptimum
    from .physics.simulator import SimulationResult

__all__ = ["plot_history", "plot_sweep", "plot_time_series"]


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


if TYPE_CHECKING:
    from .benchmark.results import BenchmarkResult


def plot_ratio_to_oracle(result: BenchmarkResult, path: str | Path) -> Path:
    """Bars of the ratio to the oracle per sea state and controller; saved as PNG.

    One group of bars per sea state, one bar per controller (mean over the seeds, the
    standard deviation over the seeds as error bar), the oracle's 1 dashed; the axis is
    zoomed on the bars' tops. Drawn on its own Agg canvas: the user's matplotlib backend
    and pyplot state are left alone.

    Parameters
    ----------
    result : BenchmarkResult
        A benchmark run (:func:`wec_gym.benchmark.run_benchmark`).
    path : str or Path
        Output PNG file.

    Returns
    -------
    Path
        The written file.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    path = Path(path)
    seas = result.sea_state_names
    names = result.controller_names
    width = 0.8 / len(names)
    fig = Figure(figsize=(max(7.0, 1.3 * len(seas) + 3.0), 4.5), layout="constrained")
    canvas = FigureCanvasAgg(fig)
    ax = fig.subplots()
    x = np.arange(len(seas))
    everything = [result.row(sea, name).summary() for sea in seas for name in names]
    for k, name in enumerate(names):
        summaries = [result.row(sea, name).summary() for sea in seas]
        ax.bar(
            x + (k - (len(names) - 1) / 2) * width,
            [s["ratio_to_oracle"] for s in summaries],
            width,
            yerr=[s["ratio_std"] for s in summaries],
            capsize=2,
            label=name,
        )
    ax.axhline(1.0, color="k", lw=0.8, ls="--")
    # the differences that matter are a few per cent: zoom on the bars' tops
    low = min(s["ratio_to_oracle"] - s["ratio_std"] for s in everything)
    high = max(s["ratio_to_oracle"] + s["ratio_std"] for s in everything)
    span = max(high - low, 0.01)
    ax.set_ylim(max(0.0, low - 0.15 * span), high + 0.35 * span)
    ax.set_xticks(x, seas, rotation=20, ha="right")
    ax.set_ylabel("load power / oracle's, same seed [-]")
    ax.set_title(f"Suite {result.suite.name!r}: ratio to the golden-section oracle (mean ± std)")
    ax.legend(fontsize=7, ncols=3, loc="upper center")
    canvas.print_png(str(path))
    return path


def plot_benchmark_traces(result: BenchmarkResult, path: str | Path) -> Path:
    """Resistance [ohm], heave velocity [m/s] and load power [kW] of the recorded traces.

    One panel each against time [s], one line per trace of ``result.traces`` (at least
    one); saved as PNG. Drawn on its own Agg canvas: the user's matplotlib backend and
    pyplot state are left alone.

    Parameters
    ----------
    result : BenchmarkResult
        A benchmark run with traces (:func:`wec_gym.benchmark.run_benchmark`).
    path : str or Path
        Output PNG file.

    Returns
    -------
    Path
        The written file.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    path = Path(path)
    fig = Figure(figsize=(8, 7), layout="constrained")
    canvas = FigureCanvasAgg(fig)
    axes = fig.subplots(3, 1, sharex=True)
    for trace in result.traces:
        axes[0].step(trace.time, trace.resistance, where="pre", label=trace.controller)
        axes[1].plot(trace.time, trace.velocity, label=trace.controller)
        axes[2].plot(trace.time, trace.load_power / 1e3, label=trace.controller)
    axes[0].set_ylabel("resistance R [Ω]")
    axes[1].set_ylabel("heave velocity [m/s]")
    axes[2].set_ylabel("load power [kW]")
    axes[2].set_xlabel("time [s]")
    axes[0].legend(fontsize=8)
    first = result.traces[0]
    axes[0].set_title(f"{first.sea_state}, seed {first.seed}")
    canvas.print_png(str(path))
    return path


def plot_history(optimum: LoadOptimum, path: str | Path, title: str = "") -> Path:
    """Power and resistance per evaluation, as the seed study's Fig. 11; saved as PNG.

    Drawn on its own :class:`matplotlib.figure.Figure`: the user's matplotlib backend
    and pyplot state are left alone.

    Parameters
    ----------
    optimum : LoadOptimum
        A finished search.
    path : str or Path
        Output PNG file.
    title : str
        Figure title; default the optimum.

    Returns
    -------
    Path
        The written file.
    """
    from matplotlib.figure import Figure

    r = np.array([h[0] for h in optimum.history])
    p = np.array([h[1] for h in optimum.history])
    it = np.arange(1, r.size + 1)
    fig = Figure(figsize=(7, 5), layout="constrained")
    axes = fig.subplots(2, 1, sharex=True)
    axes[0].plot(it, p / 1e3, "o-")
    axes[0].axhline(optimum.power / 1e3, color="k", ls="--", lw=1)
    axes[0].set_ylabel("mean load power [kW]")
    axes[1].semilogy(it, r, "s-", color="tab:green")
    axes[1].axhline(optimum.R, color="k", ls="--", lw=1)
    axes[1].set_ylabel("resistance R [Ω]")
    axes[1].set_xlabel("evaluation")
    axes[0].set_title(title or f"R_opt = {optimum.R:.3g} Ω, P = {optimum.power / 1e3:.3g} kW")
    path = Path(path)
    fig.savefig(path, dpi=110)
    return path


def plot_sweep(ds: xr.Dataset, path: str | Path) -> Path:
    """Heat maps of R_opt, P_opt and the efficiency over (Hs, Tp); saved as PNG.

    Drawn on its own :class:`matplotlib.figure.Figure`: the user's matplotlib backend
    and pyplot state are left alone.

    Parameters
    ----------
    ds : xarray.Dataset
        Result of :func:`wec_gym.sweeps.sweep_sea_states`.
    path : str or Path
        Output PNG file.

    Returns
    -------
    Path
        The written file.
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=(13, 4), layout="constrained")
    axes = fig.subplots(1, 3)
    for ax, name, scale, label, cmap in [
        (axes[0], "R_opt", 1.0, "R_opt [Ω]", "viridis"),
        (axes[1], "P_opt", 1e-3, "P_opt [kW]", "magma"),
        (axes[2], "efficiency", 1.0, "load / mechanical [-]", "cividis"),
    ]:
        mesh = ax.pcolormesh(ds["Tp"], ds["Hs"], ds[name] * scale, shading="nearest", cmap=cmap)
        for i, h in enumerate(ds["Hs"].values):
            for j, t in enumerate(ds["Tp"].values):
                ax.text(
                    t,
                    h,
                    f"{float(ds[name][i, j]) * scale:.3g}",
                    ha="center",
                    va="center",
                    fontsize=7,
                    color="w",
                )
        fig.colorbar(mesh, ax=ax, label=label)
        ax.set_xlabel("Tp [s]")
        ax.set_ylabel("Hs [m]")
    fig.suptitle(f"Optimal constant load per sea state ({ds.attrs.get('spectrum', '')})")
    path = Path(path)
    fig.savefig(path, dpi=110)
    return path
