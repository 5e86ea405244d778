"""``simulate()``: run the heave model in a wave and return its time series and ledger."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np
import xarray as xr
from numpy.typing import NDArray
from tqdm.auto import tqdm

from .config import WECConfig
from .kernel import N_WORK, heave_run, heave_run_convolution, heave_run_reference
from .radiation import fit_radiation_state_space, impulse_response
from .signals import HermiteTable
from .waves import Wave, WaveComponents

__all__ = ["SimulationResult", "simulate"]

FloatArray = NDArray[np.float64]

#: Work integrals recorded by the kernel, in kernel order: name -> (sign in ledger, long name).
WORK_TERMS = ("excitation_work", "radiated_energy", "pto_work", "extra_work")

_SERIES_UNITS = {
    "eta": ("m", "wave elevation at the buoy axis"),
    "position": ("m", "heave position"),
    "velocity": ("m/s", "heave velocity"),
    "pto_force": ("N", "PTO force on the buoy"),
    "pto_power": ("W", "power absorbed by the PTO"),
    "excitation_force": ("N", "wave excitation force"),
}
_POWER_NAMES = {
    "mechanical": "pto_work",
    "pto": "pto_work",
    "excitation": "excitation_work",
    "radiated": "radiated_energy",
    "extra": "extra_work",
}


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """Recorded time series of one simulation, with cumulative work integrals.

    Attributes
    ----------
    time : ndarray
        Record times [s].
    eta : ndarray
        Wave elevation at the buoy axis [m].
    position, velocity : ndarray
        Heave position [m] and velocity [m/s].
    pto_force : ndarray
        PTO force on the buoy [N].
    excitation_force : ndarray
        Wave excitation force [N].
    work : dict of ndarray
        Cumulative ``excitation_work``, ``radiated_energy``, ``pto_work`` and
        ``extra_work`` since ``t = 0`` [J].
    inertia, stiffness : float
        ``M + A_inf`` [kg] and ``K_h`` [N/m], for the mechanical energy.
    attrs : dict
        Run settings (dt [s], radiation model and its fit error, wave description).
    """

    time: FloatArray
    eta: FloatArray
    position: FloatArray
    velocity: FloatArray
    pto_force: FloatArray
    excitation_force: FloatArray
    work: dict[str, FloatArray]
    inertia: float
    stiffness: float
    attrs: dict[str, object] = field(default_factory=dict)

    @property
    def pto_power(self) -> FloatArray:
        """Instantaneous power absorbed by the PTO ``-F_pto z'`` [W]."""
        return -self.pto_force * self.velocity

    @property
    def mechanical_energy(self) -> FloatArray:
        """``(M + A_inf) z'^2 / 2 + K_h z^2 / 2`` [J]."""
        return 0.5 * self.inertia * self.velocity**2 + 0.5 * self.stiffness * self.position**2

    def _window(self, t_start: float, t_end: float | None) -> tuple[int, int]:
        t_last = float(self.time[-1])
        t_end = t_last if t_end is None else t_end
        if not (self.time[0] <= t_start < t_end <= t_last + 1e-12):
            raise ValueError(
                f"window must satisfy {self.time[0]:g} <= t_start < t_end <= {t_last:g} s; "
                f"got t_start={t_start!r}, t_end={t_end!r}"
            )
        i0 = int(np.searchsorted(self.time, t_start - 1e-9))
        i1 = int(np.searchsorted(self.time, t_end - 1e-9))
        return i0, min(i1, self.time.size - 1)

    def mean_power(
        self, kind: str = "mechanical", t_start: float = 0.0, t_end: float | None = None
    ) -> float:
        """Time-averaged power over ``[t_start, t_end]`` from the work integrals [W].

        Parameters
        ----------
        kind : {"mechanical", "pto", "excitation", "radiated", "extra"}
            ``"mechanical"`` (= ``"pto"``) is the power absorbed by the PTO.
        t_start, t_end : float
            Averaging window [s]; snapped to the record times.
        """
        if kind not in _POWER_NAMES:
            raise ValueError(f"kind must be one of {sorted(_POWER_NAMES)}; got {kind!r}")
        i0, i1 = self._window(t_start, t_end)
        w = self.work[_POWER_NAMES[kind]]
        return float((w[i1] - w[i0]) / (self.time[i1] - self.time[i0]))

    def energy_ledger(self, t_start: float = 0.0, t_end: float | None = None) -> dict[str, float]:
        """Energy balance over ``[t_start, t_end]`` [J].

        ``residual = excitation_work + extra_work - radiated_energy - pto_work
        - mechanical_energy_change``; it is zero up to the integration error.
        """
        i0, i1 = self._window(t_start, t_end)
        ledger = {name: float(w[i1] - w[i0]) for name, w in self.work.items()}
        e = self.mechanical_energy
        ledger["mechanical_energy_change"] = float(e[i1] - e[i0])
        ledger["residual"] = (
            ledger["excitation_work"]
            + ledger["extra_work"]
            - ledger["radiated_energy"]
            - ledger["pto_work"]
            - ledger["mechanical_energy_change"]
        )
        return ledger

    def to_xarray(self) -> xr.Dataset:
        """The time series as a dataset with ``units`` and ``long_name`` attributes."""
        data = {name: ("time", getattr(self, name)) for name in _SERIES_UNITS}
        data.update({name: ("time", w) for name, w in self.work.items()})
        ds = xr.Dataset(data, coords={"time": ("time", self.time)})
        ds["time"].attrs.update(units="s", long_name="time")
        for name, (units, long_name) in _SERIES_UNITS.items():
            ds[name].attrs.update(units=units, long_name=long_name)
        for name in self.work:
            ds[name].attrs.update(units="J", long_name=f"cumulative {name.replace('_', ' ')}")
        ds.attrs.update(
            {k: v if isinstance(v, (int, float, str)) else str(v) for k, v in self.attrs.items()}
        )
        return ds

    def save(self, path: str | Path) -> Path:
        """Write to netCDF (``.nc``) or CSV (``.csv``, units in the header)."""
        path = Path(path)
        ds = self.to_xarray()
        if path.suffix == ".nc":
            ds.to_netcdf(path, engine="scipy")
        elif path.suffix == ".csv":
            names = ["time", *ds.data_vars]
            header = ",".join(f"{n} [{ds[n].attrs['units']}]" for n in names)
            table = np.column_stack([ds[n].values for n in names])
            np.savetxt(path, table, delimiter=",", header=header, comments="", fmt="%.9g")
        else:
            raise ValueError(f"path must end in .nc or .csv; got {str(path)!r}")
        return path


def _check_step(duration: float, dt: float, record_dt: float | None) -> int:
    if not (np.isfinite(dt) and 1e-5 <= dt <= 0.1):
        raise ValueError(f"dt must be a time step in [1e-5, 0.1] s; got {dt!r}")
    if not (np.isfinite(duration) and dt <= duration <= 1e6):
        raise ValueError(f"duration must be in [dt, 1e6] s; got {duration!r}")
    if record_dt is None:
        return 1
    ratio = record_dt / dt
    if not (np.isfinite(ratio) and ratio >= 1 and abs(ratio - round(ratio)) < 1e-9):
        raise ValueError(f"record_dt must be a whole multiple of dt = {dt:g} s; got {record_dt!r}")
    return round(ratio)


def simulate(
    config: WECConfig,
    wave: Wave | None,
    duration: float,
    dt: float = 1e-3,
    *,
    ramp_duration: float | None = None,
    record_dt: float | None = None,
    initial_position: float = 0.0,
    initial_velocity: float = 0.0,
    rng: np.random.Generator | None = None,
    radiation: Literal["state-space", "convolution"] = "state-space",
    backend: Literal["numba", "python"] = "numba",
    progress: bool = False,
) -> SimulationResult:
    """Simulate the buoy in heave, from rest at ``t = 0``, for ``duration`` seconds.

    Parameters
    ----------
    config : WECConfig
        The converter.
    wave : Wave or None
        Incident wave; ``None`` for calm water (free decay from ``initial_position``).
    duration : float
        Simulated time [s].
    dt : float
        Fixed integration step [s].
    ramp_duration : float, optional
        Cosine ramp of the wave at the start [s]; default two peak periods.
    record_dt : float, optional
        Spacing of the recorded samples [s], a whole multiple of ``dt``; default ``dt``.
    initial_position, initial_velocity : float
        State at ``t = 0`` [m, m/s].
    rng : numpy.random.Generator, optional
        Source of the wave's random phases (overrides the wave's seed).
    radiation : {"state-space", "convolution"}
        Radiation memory model; the convolution is the slow validation path.
    backend : {"numba", "python"}
        Compiled kernel or its plain-Python twin (state space only).
    progress : bool
        Show a progress bar.

    Returns
    -------
    SimulationResult
    """
    record_every = _check_step(duration, dt, record_dt)
    if radiation not in ("state-space", "convolution"):
        raise ValueError(f"radiation must be 'state-space' or 'convolution'; got {radiation!r}")
    if backend not in ("numba", "python"):
        raise ValueError(f"backend must be 'numba' or 'python'; got {backend!r}")
    for name, value in (
        ("initial_position", initial_position),
        ("initial_velocity", initial_velocity),
    ):
        if not np.isfinite(value):
            raise ValueError(f"{name} must be finite; got {value!r}")
    n_steps = round(duration / dt)
    hydro = config.hydro
    if wave is None:
        components = WaveComponents(np.array([1.0]), np.array([0.0]), np.array([0.0]))
        ramp = 0.0
    else:
        components = wave.components(rng)
        ramp = 2.0 * wave.peak_period if ramp_duration is None else float(ramp_duration)
        if not (np.isfinite(ramp) and ramp >= 0.0):
            raise ValueError(f"ramp_duration must be >= 0 s; got {ramp_duration!r}")
    t_end = n_steps * dt
    force_amplitude = (
        hydro.excitation_at(components.omega) * components.complex_amplitude
        if wave is not None
        else np.zeros(1, dtype=complex)
    )
    excitation = HermiteTable.from_harmonics(components.omega, force_amplitude, t_end + dt, ramp)
    elevation = HermiteTable.from_harmonics(
        components.omega, components.complex_amplitude, t_end + dt, ramp
    )

    buoy, pto = config.buoy, config.pto
    inertia = config.inertia
    stiffness = buoy.hydrostatic_stiffness
    extra = config.extra_force
    extra_coeffs = np.array(
        [0.0, 0.0, 0.0]
        if extra is None
        else [extra.stiffness, extra.damping, extra.quadratic_drag]
    )
    n_rec = n_steps // record_every + 1
    out_state = np.zeros((n_rec, 3))
    out_work = np.zeros((n_rec, N_WORK))
    attrs: dict[str, object] = {
        "dt": dt,
        "duration": t_end,
        "radiation": radiation,
        "ramp_duration": ramp,
    }
    if wave is not None:
        attrs["wave"] = repr(wave)

    if radiation == "convolution":
        if record_every != 1:
            raise ValueError("record_dt must equal dt for the convolution path")
        irf = impulse_response(hydro, dt * np.arange(round(30.0 / dt)))
        heave_run_convolution(
            initial_position, initial_velocity, dt, n_steps, inertia, stiffness, irf,
            pto.c, extra_coeffs, excitation.t0, excitation.h, excitation.value,
            excitation.slope, out_state, out_work,
        )  # fmt: skip
    else:
        ss = (
            hydro.radiation_state_space
            if config.radiation == type(config.radiation)()
            else fit_radiation_state_space(
                hydro, config.radiation.fit_tolerance, config.radiation.max_order
            )
        )
        attrs.update(radiation_order=ss.order, radiation_fit_error=ss.fit_error)
        y = np.zeros(2 + ss.order)
        y[0], y[1] = initial_position, initial_velocity
        work = np.zeros(N_WORK)
        out_state[0] = initial_position, initial_velocity, -pto.c * initial_velocity
        run = heave_run if backend == "numba" else heave_run_reference
        n_chunks = min(100, max(1, n_steps // 200_000)) if progress else 1
        chunk = math.ceil(n_steps / n_chunks / record_every) * record_every
        done = 0
        with tqdm(total=n_steps, disable=not progress, unit="step", unit_scale=True) as bar:
            while done < n_steps:
                steps = min(chunk, n_steps - done)
                run(
                    y, work, done * dt, dt, steps, record_every, 1 + done // record_every,
                    inertia, stiffness, ss.bands, ss.B, ss.C, pto.c, extra_coeffs,
                    excitation.t0, excitation.h, excitation.value, excitation.slope,
                    out_state, out_work,
                )  # fmt: skip
                done += steps
                bar.update(steps)

    time: FloatArray = np.arange(n_rec, dtype=np.float64) * (dt * record_every)
    return SimulationResult(
        time=time,
        eta=elevation(time),
        position=out_state[:, 0].copy(),
        velocity=out_state[:, 1].copy(),
        pto_force=out_state[:, 2].copy(),
        excitation_force=excitation(time),
        work={name: out_work[:, k].copy() for k, name in enumerate(WORK_TERMS)},
        inertia=inertia,
        stiffness=stiffness,
        attrs=attrs,
    )
