"""``simulate()``: run the wave-to-wire model and return its time series and energy ledger."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray
from tqdm.auto import tqdm

from .circuit import ACResistiveLoad, BatteryLoad, RCLoad, ResistiveLoad
from .config import GeneratorPTO, WECConfig
from .kernel import (
    LOAD_BATTERY,
    LOAD_RC,
    LOAD_RESISTIVE,
    N_ELEC,
    N_MECH,
    N_SERIES,
    N_WORK,
    PTO_AC,
    PTO_DAMPER,
    PTO_RECTIFIER,
    SERIES,
    WORK_TERMS,
    heave_run_convolution,
    wave_to_wire_run,
)
from .kernel_reference import wave_to_wire_run_reference
from .radiation import RadiationStateSpace, fit_radiation_state_space, impulse_response
from .signals import HermiteTable
from .waves import Wave, WaveComponents

__all__ = ["PrescribedMotion", "SimulationResult", "simulate"]

FloatArray = NDArray[np.float64]
Schedule = float | ArrayLike | Callable[[FloatArray], ArrayLike]

_UNITS = {
    "eta": ("m", "wave elevation at the buoy axis"),
    "excitation_force": ("N", "wave excitation force"),
    "position": ("m", "heave position"),
    "velocity": ("m/s", "heave velocity"),
    "pto_force": ("N", "PTO force on the buoy"),
    "phase_current_0": ("A", "current of phase a"),
    "phase_current_1": ("A", "current of phase b"),
    "phase_current_2": ("A", "current of phase c"),
    "phase_emf_0": ("V", "no-load voltage (EMF) of phase a"),
    "phase_emf_1": ("V", "no-load voltage (EMF) of phase b"),
    "phase_emf_2": ("V", "no-load voltage (EMF) of phase c"),
    "dc_voltage": ("V", "DC-side voltage"),
    "dc_current": ("A", "rectifier DC output current"),
    "load_resistance": ("ohm", "load resistance"),
    "load_power": ("W", "power delivered to the load"),
    "pto_power": ("W", "mechanical power into the PTO"),
}
#: ``mean_power`` kinds and the work integral each reads.
POWER_KINDS = {
    "mechanical": "pto_work",
    "pto": "pto_work",
    "excitation": "excitation_work",
    "radiated": "radiated_energy",
    "extra": "extra_work",
    "emf": "emf_work",
    "stator_copper_loss": "stator_copper_loss",
    "cable_copper_loss": "cable_copper_loss",
    "diode_loss": "diode_loss",
    "load": "load_energy",
}


@dataclass(frozen=True)
class PrescribedMotion:
    """Translator motion given as functions of time, as on a generator test bench.

    No hydrodynamics: the generator is driven along ``position(t)``.

    Parameters
    ----------
    position : callable
        ``position(t) -> z`` [m], vectorised over an array of times [s].
    velocity : callable
        ``velocity(t) -> z'`` [m/s], the derivative of ``position``.
    description : str
        Label for results.
    """

    position: Callable[[FloatArray], FloatArray]
    velocity: Callable[[FloatArray], FloatArray]
    description: str = "prescribed motion"

    @classmethod
    def constant_velocity(cls, velocity: float, start: float = 0.0) -> PrescribedMotion:
        """``z = start + velocity t``.

        Parameters
        ----------
        velocity : float
            Translator speed [m/s].
        start : float
            Position at ``t = 0`` [m].
        """
        if not np.isfinite(velocity):
            raise ValueError(f"velocity must be finite [m/s]; got {velocity!r}")
        return cls(
            position=lambda t: start + velocity * np.asarray(t, dtype=float),
            velocity=lambda t: np.full_like(np.asarray(t, dtype=float), velocity),
            description=f"constant velocity {velocity:g} m/s",
        )

    @classmethod
    def sinusoidal(cls, amplitude: float, omega: float, phase: float = 0.0) -> PrescribedMotion:
        """``z = amplitude sin(omega t + phase)``.

        Parameters
        ----------
        amplitude : float
            Stroke amplitude [m].
        omega : float
            Angular frequency [rad/s].
        phase : float
            Phase [rad].
        """
        if not (np.isfinite(amplitude) and amplitude >= 0):
            raise ValueError(f"amplitude must be >= 0 m; got {amplitude!r}")
        if not (np.isfinite(omega) and omega > 0):
            raise ValueError(f"omega must be > 0 rad/s; got {omega!r}")
        return cls(
            position=lambda t: amplitude * np.sin(omega * np.asarray(t, dtype=float) + phase),
            velocity=lambda t: (
                amplitude * omega * np.cos(omega * np.asarray(t, dtype=float) + phase)
            ),
            description=f"sinusoidal motion {amplitude:g} m at {omega:g} rad/s",
        )


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """Recorded time series of one simulation, with cumulative work integrals.

    Attributes
    ----------
    time : ndarray
        Record times [s].
    series : dict of ndarray
        ``eta`` [m], ``excitation_force`` [N], ``position`` [m], ``velocity`` [m/s],
        ``pto_force`` [N], ``phase_current_k`` [A], ``phase_emf_k`` [V], ``dc_voltage``
        [V], ``dc_current`` [A], ``load_resistance`` [ohm], ``load_power`` [W]; also
        readable as attributes (``result.velocity``).
    work : dict of ndarray
        Cumulative work integrals since ``t = 0`` [J] (see ``WORK_TERMS``).
    inertia, stiffness : float
        ``M + A_inf`` [kg] and ``K_h`` [N/m], for the mechanical energy.
    phase_inductance, capacitance : float
        ``L_s + L_c`` [H] and DC capacitance [F], for the stored electrical energy.
    attrs : dict
        Run settings (dt [s], PTO, radiation model and its fit error, wave).
    """

    time: FloatArray
    series: dict[str, FloatArray]
    work: dict[str, FloatArray]
    inertia: float
    stiffness: float
    phase_inductance: float = 0.0
    capacitance: float = 0.0
    attrs: dict[str, object] = field(default_factory=dict)

    def __getattr__(self, name: str) -> FloatArray:
        series = self.__dict__.get("series", {})
        if name in series:
            return series[name]
        raise AttributeError(name)

    @property
    def eta(self) -> FloatArray:
        """Wave elevation at the buoy axis [m]."""
        return self.series["eta"]

    @property
    def position(self) -> FloatArray:
        """Heave position [m]."""
        return self.series["position"]

    @property
    def velocity(self) -> FloatArray:
        """Heave velocity [m/s]."""
        return self.series["velocity"]

    @property
    def dc_voltage(self) -> FloatArray:
        """DC-side voltage [V] (0 without rectifier)."""
        return self.series["dc_voltage"]

    @property
    def phase_current(self) -> FloatArray:
        """Phase currents, shape (n, 3) [A]."""
        return np.column_stack([self.series[f"phase_current_{k}"] for k in range(3)])

    @property
    def phase_emf(self) -> FloatArray:
        """Phase EMFs (no-load voltages), shape (n, 3) [V]."""
        return np.column_stack([self.series[f"phase_emf_{k}"] for k in range(3)])

    @property
    def pto_power(self) -> FloatArray:
        """Instantaneous mechanical power into the PTO ``-F_pto z'`` [W]."""
        return -self.series["pto_force"] * self.series["velocity"]

    @property
    def load_power(self) -> FloatArray:
        """Instantaneous power into the load [W]."""
        return self.series["load_power"]

    @property
    def mechanical_energy(self) -> FloatArray:
        """``(M + A_inf) z'^2 / 2 + K_h z^2 / 2`` [J]."""
        return 0.5 * self.inertia * self.velocity**2 + 0.5 * self.stiffness * self.position**2

    @property
    def electrical_energy(self) -> FloatArray:
        """Energy in the phase inductors and the DC capacitor [J]."""
        return 0.5 * self.phase_inductance * np.sum(self.phase_current**2, axis=1) + (
            0.5 * self.capacitance * self.dc_voltage**2
        )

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
        kind : str
            One of ``POWER_KINDS``: ``"load"`` (into the load), ``"mechanical"`` (= ``"pto"``,
            absorbed by the PTO), ``"excitation"``, ``"radiated"``, ``"extra"``, ``"emf"``
            (electrical at the generator EMF), ``"stator_copper_loss"``,
            ``"cable_copper_loss"``, ``"diode_loss"``.
        t_start, t_end : float
            Averaging window [s]; snapped to the record times.
        """
        if kind not in POWER_KINDS:
            raise ValueError(f"kind must be one of {sorted(POWER_KINDS)}; got {kind!r}")
        i0, i1 = self._window(t_start, t_end)
        w = self.work[POWER_KINDS[kind]]
        return float((w[i1] - w[i0]) / (self.time[i1] - self.time[i0]))

    def energy_ledger(self, t_start: float = 0.0, t_end: float | None = None) -> dict[str, float]:
        """Energy balance over ``[t_start, t_end]`` [J].

        Input: ``excitation_work + extra_work``. Sinks: ``radiated_energy``,
        ``mechanical_energy_change`` and, for the generator, ``stator_copper_loss``,
        ``cable_copper_loss``, ``diode_loss``, ``load_energy`` and
        ``electrical_energy_change``; for a damper, ``pto_work``. ``residual`` is input
        minus sinks, zero up to the scheme's error. ``pto_work`` (mechanical) and
        ``emf_work`` (electrical at the EMF) are reported for the generator too.
        """
        i0, i1 = self._window(t_start, t_end)
        ledger = {name: float(w[i1] - w[i0]) for name, w in self.work.items()}
        e_mech = self.mechanical_energy
        e_elec = self.electrical_energy
        ledger["mechanical_energy_change"] = float(e_mech[i1] - e_mech[i0])
        ledger["electrical_energy_change"] = float(e_elec[i1] - e_elec[i0])
        if self.attrs.get("pto") == "damper":
            sinks = ledger["pto_work"]
        else:
            sinks = sum(
                ledger[name]
                for name in (
                    "stator_copper_loss",
                    "cable_copper_loss",
                    "diode_loss",
                    "load_energy",
                    "electrical_energy_change",
                )
            )
        ledger["residual"] = (
            ledger["excitation_work"]
            + ledger["extra_work"]
            - ledger["radiated_energy"]
            - ledger["mechanical_energy_change"]
            - sinks
        )
        return ledger

    def to_xarray(self) -> xr.Dataset:
        """The time series as a dataset with ``units`` and ``long_name`` attributes."""
        data = {name: ("time", values) for name, values in self.series.items()}
        data["pto_power"] = ("time", self.pto_power)
        data.update({name: ("time", w) for name, w in self.work.items()})
        ds = xr.Dataset(data, coords={"time": ("time", self.time)})
        ds["time"].attrs.update(units="s", long_name="time")
        for name in [*self.series, "pto_power"]:
            units, long_name = _UNITS[name]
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


def _resistance_schedule(
    resistance: Schedule | None, config: WECConfig, n_steps: int, dt: float
) -> FloatArray:
    """Per-step load resistance [ohm] (one value when constant)."""
    pto = config.pto
    if not isinstance(pto, GeneratorPTO):
        if resistance is not None:
            raise ValueError("resistance applies to a GeneratorPTO; this config has a damper")
        return np.ones(1)
    if resistance is None:
        values = np.array([pto.load.R], dtype=float)
    elif callable(resistance):
        t = dt * np.arange(n_steps, dtype=float)
        values = np.broadcast_to(np.asarray(resistance(t), dtype=float), t.shape).copy()
    else:
        values = np.atleast_1d(np.asarray(resistance, dtype=float)).copy()
        if values.size not in (1, n_steps):
            raise ValueError(
                f"resistance must be a number, a callable of time or an array of one value "
                f"per step ({n_steps}); got an array of {values.size}"
            )
    bad = ~(np.isfinite(values) & (values > 0) & (values <= 1e6))
    if np.any(bad):
        raise ValueError(
            f"resistance must be in (0, 1e6] ohm at every step; got {values[bad][0]!r}"
        )
    return values


@dataclass(frozen=True)
class _KernelPTO:
    """Kernel arguments describing the PTO (see :func:`wave_to_wire_run`)."""

    pto_kind: int
    gen: FloatArray
    circ: FloatArray
    load_kind: int
    load: FloatArray
    damping: float = 0.0
    inductance: float = 0.0
    capacitance: float = 0.0
    initial_dc_voltage: float = 0.0

    @classmethod
    def from_config(cls, config: WECConfig) -> _KernelPTO:
        pto = config.pto
        if not isinstance(pto, GeneratorPTO):
            return cls(PTO_DAMPER, np.zeros(5), np.zeros(5), LOAD_RESISTIVE, np.zeros(3), pto.c)
        load = pto.load
        circ = np.array(
            [
                pto.phase_inductance,
                pto.generator.stator_resistance,
                pto.cable.resistance,
                pto.rectifier.forward_voltage,
                pto.rectifier.on_resistance,
            ]
        )
        gen = pto.generator.kernel_parameters()
        if isinstance(load, ACResistiveLoad):
            factor = load.star_equivalent / load.R
            return cls(
                PTO_AC, gen, circ, LOAD_RESISTIVE, np.array([0.0, 0.0, factor]),
                inductance=pto.phase_inductance,
            )  # fmt: skip
        cap = load.C if isinstance(load, (RCLoad, BatteryLoad)) else 0.0
        source = load.E if isinstance(load, BatteryLoad) else 0.0
        load_kind = {ResistiveLoad: LOAD_RESISTIVE, RCLoad: LOAD_RC, BatteryLoad: LOAD_BATTERY}[
            type(load)
        ]
        return cls(
            PTO_RECTIFIER, gen, circ, load_kind, np.array([cap, source, 0.0]),
            inductance=pto.phase_inductance, capacitance=cap, initial_dc_voltage=source,
        )  # fmt: skip


def _radiation_model(config: WECConfig) -> RadiationStateSpace:
    if config.radiation == type(config.radiation)():
        return config.hydro.radiation_state_space
    return fit_radiation_state_space(
        config.hydro, config.radiation.fit_tolerance, config.radiation.max_order
    )


def simulate(
    config: WECConfig,
    wave: Wave | PrescribedMotion | None,
    duration: float,
    dt: float = 1e-3,
    *,
    resistance: Schedule | None = None,
    ramp_duration: float | None = None,
    record_dt: float | None = None,
    initial_position: float = 0.0,
    initial_velocity: float = 0.0,
    rng: np.random.Generator | None = None,
    radiation: Literal["state-space", "convolution"] = "state-space",
    backend: Literal["numba", "python"] = "numba",
    progress: bool = False,
) -> SimulationResult:
    """Simulate the converter from rest at ``t = 0`` for ``duration`` seconds.

    Parameters
    ----------
    config : WECConfig
        The converter.
    wave : Wave, PrescribedMotion or None
        Incident wave; a prescribed translator motion (no hydrodynamics); or ``None`` for
        calm water (free decay from ``initial_position``).
    duration : float
        Simulated time [s].
    dt : float
        Fixed integration step [s].
    resistance : float, array or callable, optional
        Load resistance [ohm]: a constant, one value per step, or a function of time
        evaluated at the start of each step (vectorised). Default: the load's ``R``.
    ramp_duration : float, optional
        Cosine ramp of the wave at the start [s]; default two peak periods.
    record_dt : float, optional
        Spacing of the recorded samples [s], a whole multiple of ``dt``; default ``dt``.
    initial_position, initial_velocity : float
        State at ``t = 0`` [m, m/s].
    rng : numpy.random.Generator, optional
        Source of the wave's random phases (overrides the wave's seed).
    radiation : {"state-space", "convolution"}
        Radiation memory model; the convolution is the slow validation path (damper only).
    backend : {"numba", "python"}
        Compiled kernel or its plain-Python twin.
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
    t_end = n_steps * dt
    hydro = config.hydro
    motion = wave if isinstance(wave, PrescribedMotion) else None
    if isinstance(wave, Wave):
        components = wave.components(rng)
        ramp = 2.0 * wave.peak_period if ramp_duration is None else float(ramp_duration)
        if not (np.isfinite(ramp) and ramp >= 0.0):
            raise ValueError(f"ramp_duration must be >= 0 s; got {ramp_duration!r}")
        force_amplitude = hydro.excitation_at(components.omega) * components.complex_amplitude
    else:
        components = WaveComponents(np.array([1.0]), np.array([0.0]), np.array([0.0]))
        ramp = 0.0
        force_amplitude = np.zeros(1, dtype=complex)
    excitation = HermiteTable.from_harmonics(components.omega, force_amplitude, t_end + dt, ramp)
    elevation = HermiteTable.from_harmonics(
        components.omega, components.complex_amplitude, t_end + dt, ramp
    )
    r_schedule = _resistance_schedule(resistance, config, n_steps, dt)
    pto = _KernelPTO.from_config(config)
    extra = config.extra_force
    stop = np.inf
    stop_stiffness = 0.0
    if isinstance(config.pto, GeneratorPTO) and config.pto.generator.end_stop_position is not None:
        stop = config.pto.generator.end_stop_position
        stop_stiffness = config.pto.generator.end_stop_stiffness
    mech = np.array(
        [
            config.inertia,
            config.buoy.hydrostatic_stiffness,
            0.0 if extra is None else extra.stiffness,
            0.0 if extra is None else extra.damping,
            0.0 if extra is None else extra.quadratic_drag,
            stop,
            stop_stiffness,
            pto.damping,
        ]
    )
    assert mech.size == N_MECH
    attrs: dict[str, object] = {
        "dt": dt,
        "duration": t_end,
        "radiation": radiation,
        "ramp_duration": ramp,
        "pto": repr(config.pto.load) if isinstance(config.pto, GeneratorPTO) else "damper",
        "input": repr(wave) if motion is None else motion.description,
    }
    n_rec = n_steps // record_every + 1
    out_state = np.zeros((n_rec, N_SERIES))
    out_work = np.zeros((n_rec, N_WORK))

    if radiation == "convolution":
        if record_every != 1 or pto.pto_kind != PTO_DAMPER or motion is not None:
            raise ValueError("the convolution path takes a damper PTO, waves and record_dt = dt")
        irf = impulse_response(hydro, dt * np.arange(round(30.0 / dt)))
        heave_run_convolution(
            initial_position, initial_velocity, dt, n_steps, mech[0], mech[1], irf,
            pto.damping, mech[2:5].copy(), excitation.t0, excitation.h, excitation.value,
            excitation.slope, out_state, out_work,
        )  # fmt: skip
    else:
        ss = _radiation_model(config)
        attrs.update(radiation_order=ss.order, radiation_fit_error=ss.fit_error)
        if motion is not None:
            half = 0.5 * dt * np.arange(2 * n_steps + 1, dtype=float)
            motion_z = np.ascontiguousarray(motion.position(half), dtype=float)
            motion_v = np.ascontiguousarray(motion.velocity(half), dtype=float)
            if not (np.all(np.isfinite(motion_z)) and np.all(np.isfinite(motion_v))):
                raise ValueError("the prescribed motion returned non-finite values")
            initial_position, initial_velocity = float(motion_z[0]), float(motion_v[0])
        else:
            motion_z = motion_v = np.zeros(0)
        y = np.zeros(2 + ss.order)
        y[0], y[1] = initial_position, initial_velocity
        elec = np.zeros(N_ELEC)
        elec[3] = pto.initial_dc_voltage  # a battery load starts with its capacitor at E
        work = np.zeros(N_WORK)
        out_state[0, :2] = initial_position, initial_velocity
        out_state[0, 2] = -pto.damping * initial_velocity
        out_state[0, 9] = pto.initial_dc_voltage
        out_state[0, 11] = r_schedule[0]
        run = wave_to_wire_run if backend == "numba" else wave_to_wire_run_reference
        n_chunks = min(100, max(1, n_steps // 200_000)) if progress else 1
        chunk = math.ceil(n_steps / n_chunks / record_every) * record_every
        done = 0
        with tqdm(total=n_steps, disable=not progress, unit="step", unit_scale=True) as bar:
            while done < n_steps:
                steps = min(chunk, n_steps - done)
                sl = slice(2 * done, 2 * (done + steps) + 1)
                run(
                    y, elec, work, done * dt, dt, steps, record_every, 1 + done // record_every,
                    mech, ss.bands, ss.B, ss.C, excitation.t0, excitation.h, excitation.value,
                    excitation.slope, motion_z[sl], motion_v[sl], pto.pto_kind, pto.gen,
                    pto.circ, pto.load_kind, pto.load,
                    r_schedule[done : done + steps] if r_schedule.size > 1 else r_schedule,
                    out_state, out_work,
                )  # fmt: skip
                if not np.all(np.isfinite(y)):
                    raise FloatingPointError(
                        f"the simulation diverged before t = {(done + steps) * dt:g} s"
                    )
                done += steps
                bar.update(steps)

    time: FloatArray = np.arange(n_rec, dtype=np.float64) * (dt * record_every)
    series = {"eta": elevation(time), "excitation_force": excitation(time)}
    series.update({name: out_state[:, k].copy() for k, name in enumerate(SERIES)})
    return SimulationResult(
        time=time,
        series=series,
        work={name: out_work[:, k].copy() for k, name in enumerate(WORK_TERMS)},
        inertia=config.inertia,
        stiffness=config.buoy.hydrostatic_stiffness,
        phase_inductance=pto.inductance,
        capacitance=pto.capacitance,
        attrs=attrs,
    )
