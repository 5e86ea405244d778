"""One job of a sweep: the optimal constant load of one sea state, and the row it gives.

A :class:`SeaStateJob` holds everything its worker needs (it is pickled to a worker
process or a Ray task); :func:`optimize_sea_state` runs it and returns its row, the
numbers of :data:`SWEEP_VARIABLES` with the sea state's ``Hs`` and ``Tp``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..optimize import optimize_load
from ..physics.config import WECConfig
from ..physics.waves import IrregularWave, wave_power

__all__ = [
    "SWEEP_N_GRID",
    "SWEEP_ROW_FIELDS",
    "SWEEP_VARIABLES",
    "SeaStateJob",
    "note_sea_state",
    "optimize_sea_state",
]

#: Points of the coarse bracketing pass of every sweep search.
SWEEP_N_GRID = 7

#: The variables of a sweep's rows and dataset, each with its ``(units, long_name)``.
SWEEP_VARIABLES = {
    "R_opt": ("ohm", "optimal constant load resistance"),
    "P_opt": ("W", "mean load power at R_opt"),
    "mechanical_power": ("W", "mean PTO power at R_opt"),
    "efficiency": ("1", "load power / mechanical power"),
    "capture_width": ("m", "mechanical power / incident wave power per metre of crest"),
    "wave_power": ("W/m", "incident wave power per metre of crest"),
    "n_simulations": ("1", "simulations of the search"),
}
#: The numeric fields of every row of a sweep (and of its journal).
SWEEP_ROW_FIELDS = ("Hs", "Tp", *SWEEP_VARIABLES)


@dataclass(frozen=True)
class SeaStateJob:
    """The optimum of the constant load in one sea state, as a sweep hands it to a worker.

    Attributes
    ----------
    config : WECConfig
        The converter (a GeneratorPTO with a DC load; its resistance is optimised).
    Hs : float
        Significant wave height [m].
    Tp : float
        Peak period [s].
    spectrum : str
        Spectrum of the sea state.
    seeds : tuple of int
        Wave realisations averaged over [-].
    duration : float
        Simulated time per evaluation [s].
    bounds : (float, float)
        Resistance interval ``(R_min, R_max)`` [ohm].
    tol : float
        Relative tolerance on R [-].
    dt : float
        Time step [s].
    n_grid : int
        Points of the coarse bracketing pass [-].
    """

    config: WECConfig
    Hs: float
    Tp: float
    spectrum: str
    seeds: tuple[int, ...]
    duration: float
    bounds: tuple[float, float]
    tol: float
    dt: float
    n_grid: int = SWEEP_N_GRID

    @property
    def sea_state(self) -> tuple[float, float]:
        """``(Hs [m], Tp [s])``: the key of the job's row."""
        return (self.Hs, self.Tp)


def optimize_sea_state(job: SeaStateJob) -> dict[str, Any]:
    """Run one job: the golden-section optimum of the constant load in its sea state.

    Parameters
    ----------
    job : SeaStateJob
        The sea state and the search settings.

    Returns
    -------
    dict
        ``Hs`` [m] and ``Tp`` [s], then the numbers of :data:`SWEEP_VARIABLES` (in their
        units; ``efficiency`` is NaN if the mechanical power is not > 0).
    """
    wave = IrregularWave(Hs=job.Hs, Tp=job.Tp, spectrum=job.spectrum, seed=job.seeds[0])  # type: ignore[arg-type]
    opt = optimize_load(
        job.config,
        wave,
        job.duration,
        bounds=job.bounds,
        tol=job.tol,
        seeds=job.seeds,
        dt=job.dt,
        n_grid=job.n_grid,
    )
    buoy = job.config.buoy
    j = float(wave_power(wave, buoy.water_depth, buoy.rho, buoy.g))
    return {
        "Hs": job.Hs,
        "Tp": job.Tp,
        "R_opt": float(opt.R),
        "P_opt": float(opt.power),
        "mechanical_power": float(opt.mechanical_power),
        "efficiency": float(opt.power / opt.mechanical_power)
        if opt.mechanical_power > 0
        else float("nan"),
        "capture_width": float(opt.mechanical_power / j),
        "wave_power": j,
        "n_simulations": int(opt.n_simulations),
    }


def note_sea_state(error: BaseException, sea_state: tuple[float, float]) -> BaseException:
    """``error`` with a note naming the sea state whose job raised it.

    Parameters
    ----------
    error : BaseException
        What the job raised.
    sea_state : (float, float)
        The job's ``(Hs [m], Tp [s])``.

    Returns
    -------
    BaseException
        ``error`` itself, to be raised.
    """
    hs, tp = sea_state
    error.add_note(f"while optimising the load of the sea state Hs = {hs:g} m, Tp = {tp:g} s")
    return error
