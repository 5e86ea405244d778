"""Best constant load resistance per sea state: golden-section search and sea-state sweeps.

The seed study's method: the time-averaged load power of a constant resistor is
maximised by golden-section search. Here the search runs on ``log R`` after a coarse
log-spaced bracketing pass, so that a curve with more than one maximum is detected and
reported instead of silently mis-searched; every evaluation uses the same wave
realisations (common random numbers), averaged over the given seeds.
"""

from __future__ import annotations

import json
import math
import os
import warnings
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import xarray as xr
from tqdm.auto import tqdm

from .physics.config import GeneratorPTO, WECConfig
from .physics.constants import DEFAULT_RESISTANCE_RANGE
from .physics.simulator import simulate
from .physics.waves import IrregularWave, RealisedWave, Wave, wave_power

__all__ = [
    "LoadOptimum",
    "NonUnimodalWarning",
    "SearchResult",
    "golden_section_maximum",
    "optimize_load",
    "plot_history",
    "plot_sweep",
    "sweep_sea_states",
    "wave_power",
]

INV_PHI = (math.sqrt(5.0) - 1.0) / 2.0  # 0.618...


class NonUnimodalWarning(RuntimeWarning):
    """The coarse pass found more than one local maximum of the power curve."""


@dataclass(frozen=True)
class SearchResult:
    """Maximum of a one-dimensional function found by :func:`golden_section_maximum`.

    Attributes
    ----------
    x : float
        Location of the maximum (in the searched coordinate).
    value : float
        Function value there.
    history : list of (float, float)
        Every evaluation ``(x, value)`` in order.
    unimodal : bool
        False if the coarse grid had more than one local maximum.
    """

    x: float
    value: float
    history: list[tuple[float, float]]
    unimodal: bool


def golden_section_maximum(
    f: Callable[[float], float],
    low: float,
    high: float,
    tol: float,
    n_grid: int = 7,
    max_evaluations: int = 60,
) -> SearchResult:
    """Maximise ``f`` on ``[low, high]``: coarse grid, then golden-section in the bracket.

    Parameters
    ----------
    f : callable
        The function to maximise.
    low, high : float
        Search interval.
    tol : float
        Final bracket width (same unit as ``x``).
    n_grid : int
        Points of the coarse pass (ends included), at least 3.
    max_evaluations : int
        Safety limit on the evaluations.

    Returns
    -------
    SearchResult
        ``unimodal`` is False (and a :class:`NonUnimodalWarning` is issued) when the grid
        values rise and fall more than once by more than 0.1 % of their range; the search
        then refines the highest grid point.
    """
    if not (low < high and tol > 0 and n_grid >= 3):
        raise ValueError(
            f"need low < high, tol > 0 and n_grid >= 3; got {low}, {high}, {tol}, {n_grid}"
        )
    cache: dict[float, float] = {}
    history: list[tuple[float, float]] = []

    def evaluate(x: float) -> float:
        if x not in cache:
            if len(history) >= max_evaluations:
                raise RuntimeError(f"golden-section search exceeded {max_evaluations} evaluations")
            cache[x] = float(f(x))
            history.append((x, cache[x]))
        return cache[x]

    grid = np.linspace(low, high, n_grid)
    values = np.array([evaluate(float(x)) for x in grid])
    span = float(np.ptp(values)) or 1.0
    # local maxima of the grid, ignoring wiggles below 0.1 % of the range
    rises = np.sign(np.where(np.abs(np.diff(values)) > 1e-3 * span, np.diff(values), 0.0))
    rises = rises[rises != 0]
    peaks = int(np.sum((rises[:-1] > 0) & (rises[1:] < 0)))  # rise followed by a fall
    unimodal = peaks <= 1
    if not unimodal:
        warnings.warn(
            f"the coarse pass found {peaks} local maxima on [{low:g}, {high:g}]; "
            "refining the highest one",
            NonUnimodalWarning,
            stacklevel=2,
        )
    best = int(np.argmax(values))
    a = float(grid[max(best - 1, 0)])
    b = float(grid[min(best + 1, n_grid - 1)])
    c = b - INV_PHI * (b - a)
    d = a + INV_PHI * (b - a)
    while b - a > tol:
        if evaluate(c) >= evaluate(d):
            b, d = d, c
            c = b - INV_PHI * (b - a)
        else:
            a, c = c, d
            d = a + INV_PHI * (b - a)
    x_best, v_best = max(cache.items(), key=lambda item: item[1])
    return SearchResult(x=x_best, value=v_best, history=history, unimodal=unimodal)


@dataclass(frozen=True)
class LoadOptimum:
    """The best constant load resistance for a sea state.

    Attributes
    ----------
    R : float
        Optimal resistance [ohm].
    power : float
        Time-averaged load power at ``R``, mean over the seeds [W].
    mechanical_power : float
        Mean PTO (mechanical) power at ``R`` [W].
    history : list of (float, float)
        Every evaluation ``(R [ohm], load power [W])`` in order.
    n_simulations : int
        Simulations run (evaluations times seeds).
    unimodal : bool
        Whether the power curve had a single maximum on the coarse grid.
    """

    R: float
    power: float
    mechanical_power: float
    history: list[tuple[float, float]]
    n_simulations: int
    unimodal: bool
    attrs: dict[str, object] = field(default_factory=dict)


def optimize_load(
    config: WECConfig,
    wave: Wave,
    duration: float,
    bounds: tuple[float, float] = DEFAULT_RESISTANCE_RANGE,
    tol: float = 0.01,
    seeds: Sequence[int] | None = None,
    t_start: float | None = None,
    dt: float = 1e-3,
    n_grid: int = 7,
) -> LoadOptimum:
    """Golden-section search of the constant resistance maximising the mean load power.

    Works for every DC load (R is optimised with C and E held).

    Parameters
    ----------
    config : WECConfig
        The converter; its PTO must be a :class:`GeneratorPTO` with a DC load.
    wave : Wave
        The sea state; for an :class:`IrregularWave` each seed gives one realisation and
        every evaluation uses the same realisations.
    duration : float
        Simulated time per evaluation [s].
    bounds : (float, float)
        Resistance interval ``(R_min, R_max)`` [ohm]; default
        :data:`~wec_gym.physics.constants.DEFAULT_RESISTANCE_RANGE`.
    tol : float
        Relative tolerance on R: the final bracket spans a factor ``1 + tol`` [-].
    seeds : sequence of int, optional
        Wave seeds averaged over (irregular waves); default the wave's own seed.
    t_start : float, optional
        Start of the averaging window [s]; default ``duration / 5``, at least two peak
        periods plus the ramp.
    dt : float
        Time step [s].
    n_grid : int
        Points of the coarse bracketing pass.

    Returns
    -------
    LoadOptimum
    """
    if not isinstance(config.pto, GeneratorPTO) or not hasattr(config.pto.load, "R"):
        raise ValueError("config.pto must be a GeneratorPTO with a load resistance")
    r_min, r_max = (float(r) for r in bounds)
    if not (np.isfinite(r_min) and np.isfinite(r_max) and 0 < r_min < r_max):
        raise ValueError(f"bounds must satisfy 0 < R_min < R_max < inf ohm; got {bounds!r}")
    if not (np.isfinite(tol) and 0 < tol < 1):
        raise ValueError(f"tol must be a relative tolerance in (0, 1); got {tol!r}")
    if t_start is None:
        t_start = max(duration / 5.0, 4.0 * wave.peak_period)
    if not (0 <= t_start < duration):
        raise ValueError(f"t_start must be in [0, duration = {duration:g}) s; got {t_start!r}")
    waves = _realisations(wave, seeds)
    record_dt = dt * max(1, round(0.1 / dt))
    mechanical: dict[float, float] = {}

    def load_power(log_r: float) -> float:
        cfg = config.with_load(replace(config.pto.load, R=math.exp(log_r)))  # type: ignore[union-attr]
        results = [simulate(cfg, w, duration, dt, record_dt=record_dt) for w in waves]
        mechanical[log_r] = float(np.mean([r.mean_power("mechanical", t_start) for r in results]))
        return float(np.mean([r.mean_power("load", t_start) for r in results]))

    search = golden_section_maximum(
        load_power, math.log(r_min), math.log(r_max), math.log1p(tol), n_grid=n_grid
    )
    return LoadOptimum(
        R=math.exp(search.x),
        power=search.value,
        mechanical_power=mechanical[search.x],
        history=[(math.exp(x), p) for x, p in search.history],
        n_simulations=len(search.history) * len(waves),
        unimodal=search.unimodal,
        attrs={
            "duration": duration,
            "t_start": t_start,
            "dt": dt,
            "seeds": len(waves),
            "wave": repr(wave),
        },
    )


def _realisations(wave: Wave, seeds: Sequence[int] | None) -> list[Wave]:
    """One fixed realisation per seed, drawn once: every evaluation sees the same seas
    (common random numbers), also when the wave has no seed or a generator as seed."""
    if not isinstance(wave, IrregularWave):
        return [wave]
    if seeds is None:
        return [RealisedWave(wave.components(), wave.Tp)]
    if len(seeds) == 0:
        raise ValueError("seeds must hold at least one seed")
    return [RealisedWave(replace(wave, seed=int(s)).components(), wave.Tp) for s in seeds]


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


# ---------------------------------------------------------------------- sweeps
_SWEEP_UNITS = {
    "R_opt": ("ohm", "optimal constant load resistance"),
    "P_opt": ("W", "mean load power at R_opt"),
    "mechanical_power": ("W", "mean PTO power at R_opt"),
    "efficiency": ("1", "load power / mechanical power"),
    "capture_width": ("m", "mechanical power / incident wave power per metre of crest"),
    "wave_power": ("W/m", "incident wave power per metre of crest"),
    "n_simulations": ("1", "simulations of the search"),
}


def _sweep_one(args: tuple) -> dict[str, float]:
    config, hs, tp, spectrum, seeds, duration, bounds, tol = args
    wave = IrregularWave(Hs=hs, Tp=tp, spectrum=spectrum, seed=seeds[0])
    opt = optimize_load(config, wave, duration, bounds=bounds, tol=tol, seeds=seeds)
    j = wave_power(wave, config.buoy.water_depth, config.buoy.rho, config.buoy.g)
    return {
        "Hs": hs,
        "Tp": tp,
        "R_opt": opt.R,
        "P_opt": opt.power,
        "mechanical_power": opt.mechanical_power,
        "efficiency": opt.power / opt.mechanical_power
        if opt.mechanical_power > 0
        else float("nan"),
        "capture_width": opt.mechanical_power / j,
        "wave_power": j,
        "n_simulations": opt.n_simulations,
    }


def _load_description(config: WECConfig) -> str:
    """The load with its fixed parameters; R is what the sweep optimises."""
    load = getattr(config.pto, "load", None)
    fixed = {k: v for k, v in vars(load).items() if k != "R"} if load is not None else {}
    extra = "".join(f", {k}={v:g}" for k, v in fixed.items() if isinstance(v, float))
    return f"{type(load).__name__}(R optimised{extra})"


def sweep_sea_states(
    config: WECConfig,
    Hs: Sequence[float] = (0.5, 1.0, 1.5, 2.0, 2.5, 3.0),
    Tp: Sequence[float] = (4.0, 6.0, 8.0, 10.0, 12.0),
    spectrum: str = "pierson-moskowitz",
    seeds: Sequence[int] = (0,),
    duration: float = 600.0,
    bounds: tuple[float, float] = DEFAULT_RESISTANCE_RANGE,
    tol: float = 0.02,
    output: str | Path | None = None,
    workers: int | None = None,
    progress: bool = True,
) -> xr.Dataset:
    """Optimal constant resistance over a grid of sea states, in parallel, resumable.

    Each finished sea state is appended at once to ``<output>.jsonl``; a sweep started
    again with the same ``output`` skips the sea states found there. The result is
    written to ``output`` (netCDF) when all are done.

    Parameters
    ----------
    config : WECConfig
        The converter (a GeneratorPTO with a DC load).
    Hs, Tp : sequence of float
        Significant wave heights [m] and peak periods [s] of the grid.
    spectrum : str
        Spectrum of every sea state.
    seeds : sequence of int
        Wave realisations averaged per sea state.
    duration : float
        Simulated time per evaluation [s].
    bounds : (float, float)
        Resistance interval ``(R_min, R_max)`` [ohm]; default
        :data:`~wec_gym.physics.constants.DEFAULT_RESISTANCE_RANGE`.
    tol : float
        Relative tolerance on R [-].
    output : str or Path, optional
        netCDF file of the result (and its ``.jsonl`` progress file).
    workers : int, optional
        Worker processes; default ``os.cpu_count()``.
    progress : bool
        Show a progress bar.

    Returns
    -------
    xarray.Dataset
        ``R_opt``, ``P_opt``, ``mechanical_power``, ``efficiency``, ``capture_width``,
        ``wave_power``, ``n_simulations`` over ``(Hs, Tp)``, with units.
    """
    hs_values = [float(h) for h in Hs]
    tp_values = [float(t) for t in Tp]
    for h in hs_values:
        IrregularWave(Hs=h, Tp=tp_values[0], spectrum=spectrum)  # type: ignore[arg-type]  # validates
    for t in tp_values:
        IrregularWave(Hs=hs_values[0], Tp=t, spectrum=spectrum)  # type: ignore[arg-type]
    journal = Path(f"{output}.jsonl") if output is not None else None
    done: dict[tuple[float, float], dict[str, float]] = {}
    if journal is not None and journal.exists():
        for line in journal.read_text().splitlines():
            if line.strip():
                row = json.loads(line)
                done[(row["Hs"], row["Tp"])] = row
    todo = [(h, t) for h in hs_values for t in tp_values if (h, t) not in done]
    jobs = [(config, h, t, spectrum, tuple(seeds), duration, bounds, tol) for h, t in todo]
    n_workers = max(1, min(workers or os.cpu_count() or 1, len(jobs) or 1))
    with tqdm(total=len(hs_values) * len(tp_values), initial=len(done), disable=not progress,
              desc="sea states", unit="state") as bar:  # fmt: skip
        if jobs:
            with ProcessPoolExecutor(max_workers=n_workers) as pool:
                futures = [pool.submit(_sweep_one, job) for job in jobs]
                for future in as_completed(futures):
                    row = future.result()
                    done[(row["Hs"], row["Tp"])] = row
                    if journal is not None:
                        with journal.open("a") as fh:
                            fh.write(json.dumps(row) + "\n")
                    bar.update()
    data = {
        name: (
            ("Hs", "Tp"),
            np.array([[done[(h, t)][name] for t in tp_values] for h in hs_values]),
        )
        for name in _SWEEP_UNITS
    }
    ds = xr.Dataset(
        data,
        coords={"Hs": ("Hs", hs_values), "Tp": ("Tp", tp_values)},
        attrs={"spectrum": spectrum, "seeds": str(list(seeds)), "duration": duration,
               "bounds": str(tuple(bounds)), "tol": tol, "load": _load_description(config)},
    )  # fmt: skip
    ds["Hs"].attrs.update(units="m", long_name="significant wave height")
    ds["Tp"].attrs.update(units="s", long_name="peak period")
    for name, (units, long_name) in _SWEEP_UNITS.items():
        ds[name].attrs.update(units=units, long_name=long_name)
    if output is not None:
        ds.to_netcdf(output, engine="scipy")
    return ds


def plot_sweep(ds: xr.Dataset, path: str | Path) -> Path:
    """Heat maps of R_opt, P_opt and the efficiency over (Hs, Tp); saved as PNG.

    Drawn on its own :class:`matplotlib.figure.Figure`: the user's matplotlib backend
    and pyplot state are left alone.

    Parameters
    ----------
    ds : xarray.Dataset
        Result of :func:`sweep_sea_states`.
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
