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

from .checks import require_time_step, steps_per_interval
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
from .signals import HermiteTable, cosine_ramp
from .waves import Wave, WaveComponents

__all__ = ["PrescribedMotion", "SimulationResult", "Simulator", "simulate"]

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
        i1 = min(int(np.searchsorted(self.time, t_end - 1e-9)), self.time.size - 1)
        if i1 <= i0:
            raise ValueError(
                f"window [{t_start:g}, {t_end:g}] s holds no full record interval "
                f"(records every {self.time[1] - self.time[0]:g} s)"
            )
        return i0, i1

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
        ``emf_work`` (electrical at the EMF) are reported for the generator too. Under a
        :class:`PrescribedMotion` the input is ``pto_work`` (the bench drive) and the
        buoy's mechanical energy does not enter.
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
        if self.attrs.get("prescribed_motion"):
            # a test bench: the drive's work on the translator is the input
            ledger["mechanical_energy_change"] = 0.0
            ledger["residual"] = ledger["pto_work"] - sinks
            return ledger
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
    require_time_step("dt", dt)
    if not (np.isfinite(duration) and dt <= duration <= 1e6):
        raise ValueError(f"duration must be in [dt, 1e6] s; got {duration!r}")
    return 1 if record_dt is None else steps_per_interval("record_dt", record_dt, "dt", dt)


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


class Simulator:
    """The wave-to-wire model held at one instant and advanced step by step.

    ``simulate()`` runs one of these from start to end; the Gymnasium environment holds
    one per episode and advances it one control interval at a time. Wave signals are
    tabulated ahead (``horizon``) and extended when the simulation runs past them.

    Parameters
    ----------
    config : WECConfig
        The converter.
    wave : Wave, PrescribedMotion or None
        Incident wave, prescribed translator motion, or ``None`` for calm water.
    dt : float
        Fixed integration step [s].
    horizon : float
        Time up to which the wave is tabulated at first [s].
    ramp_duration : float, optional
        Cosine ramp of the wave at the start [s]; default two peak periods.
    rng : numpy.random.Generator, optional
        Source of the wave's random phases (overrides the wave's seed).
    amplitude_rate : float
        Relative change of the wave amplitude per second [1/s]: the sea state drifts as
        ``(1 + amplitude_rate t)`` times the drawn realisation (clipped at 0).
    initial_position, initial_velocity : float
        State at ``t = 0`` [m, m/s].
    backend : {"numba", "python"}
        Compiled kernel or its plain-Python twin.
    """

    def __init__(
        self,
        config: WECConfig,
        wave: Wave | PrescribedMotion | None,
        dt: float = 1e-3,
        *,
        horizon: float = 600.0,
        ramp_duration: float | None = None,
        rng: np.random.Generator | None = None,
        amplitude_rate: float = 0.0,
        initial_position: float = 0.0,
        initial_velocity: float = 0.0,
        backend: Literal["numba", "python"] = "numba",
    ) -> None:
        _check_step(max(horizon, dt), dt, None)
        if backend not in ("numba", "python"):
            raise ValueError(f"backend must be 'numba' or 'python'; got {backend!r}")
        for name, value in (
            ("initial_position", initial_position),
            ("initial_velocity", initial_velocity),
            ("amplitude_rate", amplitude_rate),
        ):
            if not np.isfinite(value):
                raise ValueError(f"{name} must be finite; got {value!r}")
        self.config = config
        self.dt = float(dt)
        self.motion = wave if isinstance(wave, PrescribedMotion) else None
        if isinstance(wave, Wave):
            components = wave.components(rng)
            ramp = 2.0 * wave.peak_period if ramp_duration is None else float(ramp_duration)
            if not (np.isfinite(ramp) and ramp >= 0.0):
                raise ValueError(f"ramp_duration must be >= 0 s; got {ramp_duration!r}")
            force = config.hydro.excitation_at(components.omega) * components.complex_amplitude
        else:
            components = WaveComponents(np.array([1.0]), np.array([0.0]), np.array([0.0]))
            ramp, force = 0.0, np.zeros(1, dtype=complex)
        self.components = components
        self.ramp_duration = ramp
        self.amplitude_rate = float(amplitude_rate)
        self._force_amplitude = force
        self._tabulate(0.0, max(horizon, dt) + dt)
        self.pto = _KernelPTO.from_config(config)
        self.mech = _mechanical_parameters(config, self.pto.damping)
        self.radiation = _radiation_model(config)
        self._pack_arguments()
        self.kernel = wave_to_wire_run if backend == "numba" else wave_to_wire_run_reference
        self.step_index = 0
        self.y = np.zeros(2 + self.radiation.order)
        self.elec = np.zeros(N_ELEC)
        self.elec[3] = self.pto.initial_dc_voltage  # a battery load starts charged to E
        self.work = np.zeros(N_WORK)
        self._last_state = np.zeros((1, N_SERIES))
        self._last_work = np.zeros((1, N_WORK))
        self._state_current = True
        if self.motion is not None:
            initial_position = float(self.motion.position(np.zeros(1))[0])
            initial_velocity = float(self.motion.velocity(np.zeros(1))[0])
        self.y[0], self.y[1] = initial_position, initial_velocity
        self._last_state[0, :2] = initial_position, initial_velocity
        self._last_state[0, 2] = -self.pto.damping * initial_velocity
        self._last_state[0, 9] = self.pto.initial_dc_voltage

    # ---------------------------------------------------------------- wave tables
    def _envelope(self, t: FloatArray) -> tuple[FloatArray, FloatArray]:
        ramp, rate = cosine_ramp(t, self.ramp_duration)
        drift = np.maximum(1.0 + self.amplitude_rate * t, 0.0)
        drift_rate = np.where(drift > 0.0, self.amplitude_rate, 0.0)
        return ramp * drift, rate * drift + ramp * drift_rate

    def _tabulate(self, t0: float, t_end: float) -> None:
        omega = self.components.omega
        self.excitation = HermiteTable.from_harmonics(
            omega, self._force_amplitude, t_end, envelope=self._envelope, t0=t0
        )
        self.elevation = HermiteTable.from_harmonics(
            omega, self.components.complex_amplitude, t_end, envelope=self._envelope, t0=t0
        )

    def _pack_arguments(self) -> None:
        """The kernel arguments that change only with the wave table."""
        ss, exc, pto = self.radiation, self.excitation, self.pto
        self.model_arguments = (
            self.mech,
            ss.bands,
            ss.B,
            ss.C,
            exc.t0,
            exc.h,
            exc.value,
            exc.slope,
        )
        self.pto_arguments = (pto.pto_kind, pto.gen, pto.circ, pto.load_kind, pto.load)

    @property
    def time(self) -> float:
        """Current time [s]."""
        return self.step_index * self.dt

    def state(self) -> dict[str, float]:
        """The last recorded values of :data:`SERIES` and the current wave elevation."""
        if not self._state_current:
            raise RuntimeError(
                "the last advance() did not record its final step (n_steps was not a "
                "multiple of record_every)"
            )
        values = {name: float(self._last_state[0, k]) for k, name in enumerate(SERIES)}
        values["eta"] = float(self.elevation(self.time))
        return values

    # ---------------------------------------------------------------- stepping
    def prepare(self, n_steps: int) -> None:
        """Make sure the wave tables cover the next ``n_steps`` steps."""
        t_end = (self.step_index + n_steps) * self.dt
        if t_end + self.dt > self.excitation.t_end:
            self._tabulate(self.time, t_end + max(600.0, 10 * n_steps * self.dt))
            self._pack_arguments()

    def commit(self, n_steps: int) -> None:
        """Account for ``n_steps`` steps taken by the kernel; raise if the state diverged."""
        self.step_index += n_steps
        if not (
            math.isfinite(self.y[1])
            and math.isfinite(self.elec[3])
            and math.isfinite(self.work[2])
        ):
            raise FloatingPointError(f"the simulation diverged before t = {self.time:g} s")

    def advance(
        self,
        n_steps: int,
        resistance: FloatArray,
        *,
        record_every: int | None = None,
        out_state: FloatArray | None = None,
        out_work: FloatArray | None = None,
        record_start: int = 0,
    ) -> None:
        """Advance ``n_steps`` steps of ``dt`` holding or scheduling the load resistance.

        Parameters
        ----------
        n_steps : int
            Steps to take.
        resistance : ndarray, shape (1,) or (n_steps,)
            Load resistance [ohm], one value or one per step (validated by the caller).
        record_every, out_state, out_work, record_start
            Where to record (see :func:`wave_to_wire_run`); by default only the state after
            the last step is kept (:meth:`state`, :attr:`work`).
        """
        self.prepare(n_steps)
        if out_state is None or out_work is None:
            record_every, out_state, out_work, record_start = (
                n_steps, self._last_state, self._last_work, 0
            )  # fmt: skip
        elif record_every is None:
            raise ValueError("record_every is needed with out_state and out_work")
        if self.motion is not None:
            half = self.dt * (self.step_index + 0.5 * np.arange(2 * n_steps + 1, dtype=float))
            motion_z = np.ascontiguousarray(self.motion.position(half), dtype=float)
            motion_v = np.ascontiguousarray(self.motion.velocity(half), dtype=float)
            if not (np.all(np.isfinite(motion_z)) and np.all(np.isfinite(motion_v))):
                raise ValueError("the prescribed motion returned non-finite values")
        else:
            motion_z = motion_v = _EMPTY
        self.kernel(
            self.y, self.elec, self.work, self.step_index, self.dt, n_steps, record_every,
            record_start, *self.model_arguments, motion_z, motion_v, *self.pto_arguments,
            resistance, out_state, out_work,
        )  # fmt: skip
        self.commit(n_steps)
        if out_state is not self._last_state:
            if n_steps % record_every == 0:
                self._last_state[0] = out_state[record_start + n_steps // record_every - 1]
                self._state_current = True
            else:
                self._state_current = False  # the last steps were not recorded
        else:
            self._state_current = True


_EMPTY = np.zeros(0)


def _mechanical_parameters(config: WECConfig, damping: float) -> FloatArray:
    """The kernel's ``mech`` array (see :data:`N_MECH`)."""
    extra = config.extra_force
    stop, stop_stiffness = np.inf, 0.0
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
            damping,
        ]
    )
    assert mech.size == N_MECH
    return mech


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
    n_steps = round(duration / dt)
    t_end = n_steps * dt
    r_schedule = _resistance_schedule(resistance, config, n_steps, dt)
    sim = Simulator(
        config, wave, dt, horizon=t_end + dt, ramp_duration=ramp_duration, rng=rng,
        initial_position=initial_position, initial_velocity=initial_velocity, backend=backend,
    )  # fmt: skip
    attrs: dict[str, object] = {
        "dt": dt,
        "duration": t_end,
        "radiation": radiation,
        "ramp_duration": sim.ramp_duration,
        "pto": repr(config.pto.load) if isinstance(config.pto, GeneratorPTO) else "damper",
        "input": repr(wave) if sim.motion is None else sim.motion.description,
        "prescribed_motion": int(sim.motion is not None),
    }
    n_rec = n_steps // record_every + 1
    out_state = np.zeros((n_rec, N_SERIES))
    out_work = np.zeros((n_rec, N_WORK))
    out_state[0] = sim._last_state[0]
    out_state[0, 11] = r_schedule[0]
    if radiation == "convolution":
        if record_every != 1 or sim.pto.pto_kind != PTO_DAMPER or sim.motion is not None:
            raise ValueError("the convolution path takes a damper PTO, waves and record_dt = dt")
        irf = impulse_response(config.hydro, dt * np.arange(round(30.0 / dt)))
        exc = sim.excitation
        heave_run_convolution(
            initial_position, initial_velocity, dt, n_steps, sim.mech[0], sim.mech[1], irf,
            sim.pto.damping, sim.mech[2:5].copy(), exc.t0, exc.h, exc.value, exc.slope,
            out_state, out_work,
        )  # fmt: skip
    else:
        attrs.update(
            radiation_order=sim.radiation.order, radiation_fit_error=sim.radiation.fit_error
        )
        n_chunks = min(100, max(1, n_steps // 200_000)) if progress else 1
        chunk = math.ceil(n_steps / n_chunks / record_every) * record_every
        done = 0
        with tqdm(total=n_steps, disable=not progress, unit="step", unit_scale=True) as bar:
            while done < n_steps:
                steps = min(chunk, n_steps - done)
                sim.advance(
                    steps,
                    r_schedule[done : done + steps] if r_schedule.size > 1 else r_schedule,
                    record_every=record_every,
                    out_state=out_state,
                    out_work=out_work,
                    record_start=1 + done // record_every,
                )
                done += steps
                bar.update(steps)

    time: FloatArray = np.arange(n_rec, dtype=np.float64) * (dt * record_every)
    series = {"eta": sim.elevation(time), "excitation_force": sim.excitation(time)}
    series.update({name: out_state[:, k].copy() for k, name in enumerate(SERIES)})
    return SimulationResult(
        time=time,
        series=series,
        work={name: out_work[:, k].copy() for k, name in enumerate(WORK_TERMS)},
        inertia=config.inertia,
        stiffness=config.buoy.hydrostatic_stiffness,
        phase_inductance=sim.pto.inductance,
        capacitance=sim.pto.capacitance,
        attrs=attrs,
    )
