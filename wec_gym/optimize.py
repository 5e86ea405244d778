"""Best constant load resistance per sea state: golden-section search and sea-state sweeps.

The seed study's method: the time-averaged load power of a constant resistor is
maximised by golden-section search. Here the search runs on ``log R`` after a coarse
log-spaced bracketing pass, so that a curve with more than one maximum is detected and
reported instead of silently mis-searched; every evaluation uses the same wave
realisations (common random numbers), averaged over the given seeds.
"""

from __future__ import annotations

import ctypes
import dataclasses
import hashlib
import json
import math
import multiprocessing
import os
import signal
import threading
import time
import warnings
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr
from tqdm.auto import tqdm

from .physics.checks import require_seeds, require_time_step
from .physics.config import GeneratorPTO, WECConfig
from .physics.constants import DEFAULT_RESISTANCE_RANGE
from .physics.hydro import HydroData
from .physics.serialization import to_dict
from .physics.simulator import simulate
from .physics.waves import IrregularWave, RealisedWave, Wave, wave_power
from .search import NonUnimodalWarning, SearchResult, golden_section_maximum

__all__ = [
    "LoadOptimum",
    "NonUnimodalWarning",
    "SeaStateJournal",
    "SearchResult",
    "TruncatedJournalWarning",
    "golden_section_maximum",
    "journaled_output_paths",
    "optimize_load",
    "plot_history",
    "plot_sweep",
    "sweep_sea_states",
    "sweep_settings",
    "wave_power",
    "write_netcdf_atomically",
]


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
    if not isinstance(config, WECConfig):
        raise TypeError(f"config must be a WECConfig; got {type(config).__name__}")
    if not isinstance(config.pto, GeneratorPTO) or not hasattr(config.pto.load, "R"):
        raise ValueError("config.pto must be a GeneratorPTO with a load resistance")
    if not isinstance(wave, Wave):
        raise TypeError(f"wave must be a Wave (RegularWave, IrregularWave, ...); got {wave!r}")
    r_min, r_max = _search_interval(bounds, tol)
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


#: Finest relative tolerance of the golden-section search on R: about 45 evaluations
#: over the widest allowed bracket, inside its budget of 60.
MIN_TOLERANCE = 1e-6


def _search_interval(bounds: tuple[float, float], tol: float) -> tuple[float, float]:
    """``(R_min, R_max)`` [ohm] as floats; ValueError unless the bounds and ``tol`` fit."""
    try:
        r_min, r_max = (float(r) for r in bounds)
    except (TypeError, ValueError):
        raise ValueError(
            f"bounds must be two resistances (R_min, R_max) with 0 < R_min < R_max < inf "
            f"ohm; got {bounds!r}"
        ) from None
    if not (np.isfinite(r_min) and np.isfinite(r_max) and 0 < r_min < r_max):
        raise ValueError(f"bounds must satisfy 0 < R_min < R_max < inf ohm; got {bounds!r}")
    if isinstance(tol, bool) or not (
        isinstance(tol, (int, float, np.integer, np.floating))
        and np.isfinite(tol)
        and MIN_TOLERANCE <= tol < 1
    ):
        raise ValueError(
            f"tol must be a relative tolerance in [{MIN_TOLERANCE:g}, 1) (finer cannot be "
            f"reached within the search's evaluation budget); got {tol!r}"
        )
    return r_min, r_max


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

#: Layout version of the sweep journal (``<output>.jsonl``) that this module writes.
JOURNAL_FORMAT = 1
#: Value of the ``"journal"`` field of a sweep journal's header record.
JOURNAL_KIND = "wec-gym sea-state sweep"
#: Points of the coarse bracketing pass of every sweep search.
SWEEP_N_GRID = 7
#: How often a sweep worker checks that the sweeping process is still alive [s].
PARENT_WATCH_INTERVAL = 0.2

_ROW_KEYS = ("Hs", "Tp", *_SWEEP_UNITS)


class TruncatedJournalWarning(RuntimeWarning):
    """The last line of a sweep journal was cut off (a killed run); it is dropped."""


def _sweep_one(args: tuple) -> dict[str, float]:
    config, hs, tp, spectrum, seeds, duration, bounds, tol, dt, n_grid = args
    wave = IrregularWave(Hs=hs, Tp=tp, spectrum=spectrum, seed=seeds[0])
    opt = optimize_load(
        config, wave, duration, bounds=bounds, tol=tol, seeds=seeds, dt=dt, n_grid=n_grid
    )
    j = float(wave_power(wave, config.buoy.water_depth, config.buoy.rho, config.buoy.g))
    return {
        "Hs": hs,
        "Tp": tp,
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


def _load_description(config: WECConfig) -> str:
    """The load with its fixed parameters; R is what the sweep optimises."""
    load = getattr(config.pto, "load", None)
    fixed = {k: v for k, v in vars(load).items() if k != "R"} if load is not None else {}
    extra = "".join(f", {k}={v:g}" for k, v in fixed.items() if isinstance(v, float))
    return f"{type(load).__name__}(R optimised{extra})"


# ---------------------------------------------------------------- sweep inputs
def _is_real(value: object) -> bool:
    """A real number that is not a bool."""
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(
        value, (bool, np.bool_)
    )


def _sea_state_axis(name: str, values: object, quantity: str, unit: str) -> list[float]:
    """The grid values of one axis as floats: non-empty, finite, > 0 and distinct."""
    if isinstance(values, (str, bytes)) or not isinstance(values, Iterable):
        raise TypeError(f"{name} must be a sequence of {quantity}s > 0 {unit}; got {values!r}")
    items = list(values)
    if not items:
        raise ValueError(
            f"{name} must hold at least one {quantity} > 0 {unit}; got an empty grid {values!r}"
        )
    axis: list[float] = []
    for i, value in enumerate(items):
        if not _is_real(value):
            raise TypeError(
                f"{name}[{i}] = {value!r} is not a {quantity}: every value of {name} must be "
                f"a real number, finite and > 0 {unit}"
            )
        if not (math.isfinite(value) and value > 0):
            raise ValueError(
                f"{name}[{i}] = {value!r} is not a {quantity}: every value of {name} must be "
                f"finite and > 0 {unit}"
            )
        if float(value) in axis:
            raise ValueError(
                f"{name}[{i}] = {value!r} repeats {name}[{axis.index(float(value))}]; the "
                f"values of {name} must be distinct"
            )
        axis.append(float(value))
    return axis


def _check_workers(workers: object) -> None:
    whole = isinstance(workers, (int, np.integer)) and not isinstance(workers, (bool, np.bool_))
    if workers is not None and not (whole and workers >= 1):  # type: ignore[operator]
        error = ValueError if whole else TypeError
        raise error(
            f"workers must be a whole number >= 1 (or None for all {os.cpu_count()} cores); "
            f"got {workers!r}"
        )


def _check_sweep_config(config: WECConfig) -> None:
    if not isinstance(config.pto, GeneratorPTO) or not hasattr(config.pto.load, "R"):
        raise ValueError(
            "config.pto must be a GeneratorPTO with a load resistance (R is what the sweep "
            f"optimises); got {type(config.pto).__name__}"
        )


def journaled_output_paths(output: str | os.PathLike[str]) -> tuple[Path, Path]:
    """The netCDF file and its journal, after checking that both can be written.

    Nothing is computed before this check: the folder must exist, neither path may be a
    folder, and both files must open for appending (a probe that leaves an existing file
    unchanged and removes a netCDF file it had to create).
    """
    if not isinstance(output, (str, os.PathLike)):
        raise TypeError(f"output must be a file path (str or Path) or None; got {output!r}")
    path = Path(output)
    journal = Path(f"{path}.jsonl")
    if path.name in ("", ".", "..") or not path.parent.is_dir():
        raise ValueError(
            f"output = {str(output)!r} cannot be written: its folder {str(path.parent)!r} does "
            "not exist or is not a folder (create it first)"
        )
    for role, target in (("the result", path), ("its journal", journal)):
        if target.is_dir():
            raise ValueError(
                f"output = {str(output)!r} cannot be written: {role} {str(target)!r} is a "
                "folder; output must name a netCDF file"
            )
    for role, target in (("the result", path), ("its journal", journal)):
        existed = target.exists()
        try:
            with target.open("ab"):
                pass
        except OSError as error:
            raise ValueError(
                f"output = {str(output)!r} cannot be written: {role} {str(target)!r} does not "
                f"open for writing ({error.strerror or error})"
            ) from None
        if not existed and target == path:
            target.unlink()
    return path, journal


# --------------------------------------------------------------- sweep journal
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
    from . import __version__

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


def _settings_differences(recorded: object, current: object, path: str = "") -> list[str]:
    """Human-readable differences between two settings trees, by dotted field name."""
    if isinstance(recorded, dict) and isinstance(current, dict):
        found: list[str] = []
        for key in sorted(set(recorded) | set(current), key=str):
            name = f"{path}.{key}" if path else str(key)
            if key not in recorded:
                found.append(f"{name}: absent in the journal, {current[key]!r} now")
            elif key not in current:
                found.append(f"{name}: {recorded[key]!r} in the journal, absent now")
            else:
                found.extend(_settings_differences(recorded[key], current[key], name))
        return found
    if recorded == current:
        return []
    return [f"{path or 'settings'}: {recorded!r} in the journal, {current!r} now"]


def _row_error(record: object, fields: tuple[str, ...] = _ROW_KEYS) -> str | None:
    """Why ``record`` is not a finished sea state with ``fields``, or None if it is one."""
    if not isinstance(record, dict):
        return f"a {type(record).__name__}, not a JSON object"
    missing = [key for key in fields if key not in record]
    if missing:
        return f"fields {missing} are missing"
    bad = [key for key in fields if not _is_real(record[key])]
    if bad:
        return f"fields {bad} are not numbers"
    if not all(math.isfinite(record[k]) and record[k] > 0 for k in ("Hs", "Tp")):
        return f"the sea state Hs = {record['Hs']!r}, Tp = {record['Tp']!r} is not finite and > 0"
    return None


class SeaStateJournal:
    """The append-only record of work over a grid of sea states: a header line, then one
    line per finished sea state.

    The header ``{"journal": kind, "format": JOURNAL_FORMAT, "settings": ...}`` holds the
    settings that determine a row; each following line is one finished sea state with
    its ``Hs`` [m] and ``Tp`` [s] and the numbers ``fields``. Lines are written whole,
    each ending with a newline, by one process only. The sweep's journal
    (:func:`sweep_sea_states`) is one; the wave-by-wave law's table
    (``agents.wave_by_wave``) keeps another.

    Parameters
    ----------
    path : Path
        The journal file.
    settings : dict
        JSON-ready settings that the header must record for rows to be reused.
    kind : str
        What the journal records (its header's ``"journal"``).
    fields : tuple of str
        Numeric fields every row holds (``"Hs"`` and ``"Tp"`` among them).
    """

    def __init__(
        self,
        path: Path,
        settings: dict[str, Any],
        kind: str = JOURNAL_KIND,
        fields: tuple[str, ...] = _ROW_KEYS,
    ) -> None:
        self.path = path
        self.settings = settings
        self.kind = kind
        self.fields = tuple(fields)
        self._ends_with_newline = True

    def resume(self) -> dict[tuple[float, float], dict[str, Any]]:
        """The finished sea states, after checking the header against the settings.

        A journal that does not exist yet (or is empty) gets its header. A last line
        without its newline that does not parse (a killed run) is removed with a
        :class:`TruncatedJournalWarning`, so its sea state is computed again.

        Raises
        ------
        ValueError
            If the header records other settings, the first record is no header, or a
            line other than a cut last one is not a journal record; the message names
            the file and the line.
        """
        raw = self.path.read_bytes() if self.path.exists() else b""
        self._ends_with_newline = raw.endswith(b"\n") or not raw
        lines = raw.split(b"\n")
        if lines[-1] == b"":
            lines.pop()
        header_seen = False
        rows: dict[tuple[float, float], dict[str, Any]] = {}
        start = 0
        for number, line in enumerate(lines, start=1):
            line_start, start = start, start + len(line) + 1
            if not line.strip():
                continue
            try:
                record = json.loads(line)
                reason = (
                    self._header_error(record)
                    if not header_seen
                    else _row_error(record, self.fields)
                )
            except ValueError as error:  # JSONDecodeError and UnicodeDecodeError
                record, reason = None, f"not JSON ({error})"
            cut = number == len(lines) and not self._ends_with_newline
            if reason is not None and cut:
                warnings.warn(
                    f"{self.path}, line {number}: the last line is cut off (the run writing "
                    "it was killed); it is removed and its sea state computed again",
                    TruncatedJournalWarning,
                    stacklevel=3,
                )
                os.truncate(self.path, line_start)
                self._ends_with_newline = True
                break
            if reason is not None:
                raise ValueError(
                    f"{self.path}, line {number} is not a record of a {self.kind!r} journal: "
                    f"{reason}. Repair or delete the journal, or pass another output"
                )
            if not header_seen:
                self._compare_settings(record["settings"], number)
                header_seen = True
            else:
                rows.setdefault((float(record["Hs"]), float(record["Tp"])), record)
        if not header_seen:
            self._append(
                {"journal": self.kind, "format": JOURNAL_FORMAT, "settings": self.settings}
            )
        elif not self._ends_with_newline:
            self._write(b"\n")
        return rows

    def _header_error(self, record: object) -> str | None:
        if isinstance(record, dict) and record.get("journal") == self.kind:
            if record.get("format") != JOURNAL_FORMAT:
                return (
                    f"journal format {record.get('format')!r}, but this version of wec-gym "
                    f"reads format {JOURNAL_FORMAT}"
                )
            if not isinstance(record.get("settings"), dict):
                return "the header holds no settings"
            return None
        if _row_error(record, self.fields) is None:
            return (
                "the first record is a sea state, not the settings header (the journal was "
                "written by an earlier version of wec-gym, whose rows cannot be matched to "
                "their settings)"
            )
        return "the first record is not the settings header"

    def _compare_settings(self, recorded: dict[str, Any], number: int) -> None:
        differences = _settings_differences(recorded, self.settings)
        if differences:
            raise ValueError(
                f"the journal {self.path} (header on line {number}) was written with other "
                "settings, so its rows cannot be reused: "
                + "; ".join(differences)
                + ". Pass another output, or delete the journal to start afresh"
            )

    def append(self, row: dict[str, Any]) -> None:
        """Write one finished sea state as a line of its own."""
        self._append(row)

    def _append(self, record: dict[str, Any]) -> None:
        line = json.dumps(record).encode() + b"\n"
        self._write(line if self._ends_with_newline else b"\n" + line)

    def _write(self, data: bytes) -> None:
        fd = os.open(self.path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o666)
        try:
            view = memoryview(data)
            while view:
                view = view[os.write(fd, view) :]
            os.fsync(fd)
        finally:
            os.close(fd)
        self._ends_with_newline = True


# ----------------------------------------------------------------- sweep pool
def _process_alive(pid: int) -> bool:
    """Whether ``pid`` is a live process (a zombie counts as gone where /proc tells)."""
    if os.name != "posix":
        return True  # os.kill would end the process there; the parent-id watch suffices
    try:
        with open(f"/proc/{pid}/stat", "rb") as fh:
            stat = fh.read()
    except FileNotFoundError:
        if os.path.isdir("/proc/self"):
            return False
    except OSError:
        pass
    else:
        return stat[stat.rfind(b")") + 2 : stat.rfind(b")") + 3] not in (b"Z", b"X")
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _init_sweep_worker(sweep_pid: int, stop: Any) -> None:
    """Initializer of a sweep worker: ignore Ctrl-C, and exit once the sweep has gone.

    The sweeping process handles Ctrl-C itself (and then sets ``stop``). A daemon thread
    ends this worker with :func:`os._exit` within about :data:`PARENT_WATCH_INTERVAL`
    (or one running simulation) once ``stop`` is set, this worker's parent process
    changes (the parent died and the worker was re-parented), or ``sweep_pid`` is gone,
    so that a killed sweep leaves no workers waiting for jobs forever.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    parent = os.getppid()

    def watch() -> None:
        while not (stop.value or os.getppid() != parent or not _process_alive(sweep_pid)):
            time.sleep(PARENT_WATCH_INTERVAL)
        os._exit(1)

    threading.Thread(target=watch, name="sweep parent watch", daemon=True).start()


def _run_sweep_jobs(
    jobs: list[tuple], n_workers: int, on_row: Callable[[dict[str, Any]], None]
) -> None:
    """Run the jobs in a process pool and pass each finished row to ``on_row`` at once.

    A failing sea state stops the jobs not yet started; those running are still finished
    and recorded, then the error is raised with the sea state noted. Any exception in
    this process (Ctrl-C included) stops the workers and shuts the pool down before it
    propagates.
    """
    context = multiprocessing.get_context()
    stop = context.RawValue(ctypes.c_bool, False)
    pool = ProcessPoolExecutor(
        max_workers=n_workers,
        mp_context=context,
        initializer=_init_sweep_worker,
        initargs=(os.getpid(), stop),
    )
    failure: tuple[tuple[float, float], Exception] | None = None
    try:
        futures = {pool.submit(_sweep_one, job): (job[1], job[2]) for job in jobs}
        for future in as_completed(futures):
            if future.cancelled():
                continue
            try:
                row = future.result()
            except Exception as error:
                if failure is None:
                    failure = (futures[future], error)
                    for pending in futures:
                        pending.cancel()
                continue
            on_row(row)
    except BaseException:
        stop.value = True
        pool.shutdown(wait=True, cancel_futures=True)
        raise
    pool.shutdown(wait=True)
    if failure is not None:
        (hs, tp), job_error = failure
        job_error.add_note(
            f"while optimising the load of the sea state Hs = {hs:g} m, Tp = {tp:g} s"
        )
        raise job_error


#: Where the sea states of a sweep run: a local process pool, or Ray tasks.
SWEEP_BACKENDS = ("pool", "ray")


def _check_backend(backend: object, ray_address: object) -> None:
    if backend not in SWEEP_BACKENDS:
        raise ValueError(f"backend must be one of {SWEEP_BACKENDS}; got {backend!r}")
    if backend == "ray":
        from .distributed import require_ray

        require_ray()  # before anything is written
    if ray_address is not None:
        if backend != "ray":
            raise ValueError(
                f"ray_address applies to backend 'ray' only; got ray_address = "
                f"{ray_address!r} with backend {backend!r}"
            )
        from .distributed import check_address

        check_address(ray_address)


def _run_sweep_jobs_on_ray(
    jobs: list[tuple],
    workers: int | None,
    ray_address: str | None,
    on_row: Callable[[dict[str, Any]], None],
) -> None:
    """:func:`_run_sweep_jobs` with each job a Ray task, connecting to Ray if need be."""
    from .distributed import init_ray, require_ray, run_sweep_jobs

    ray = require_ray()
    connected = init_ray(ray_address or "auto")
    try:
        run_sweep_jobs(jobs, on_row, _sweep_one, max_in_flight=workers)
    finally:
        if connected:
            ray.shutdown()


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
    dt: float = 1e-3,
    backend: str = "pool",
    ray_address: str | None = None,
) -> xr.Dataset:
    """Optimal constant resistance over a grid of sea states, in parallel, resumable.

    Each finished sea state is appended at once to the journal ``<output>.jsonl``; the
    result is written to ``output`` (netCDF) when all are done. All arguments are checked,
    and ``output`` and its journal found writable, before anything is computed.

    Resuming: a sweep started again with the same ``output`` reuses the sea states of
    the journal and computes only the others. The journal's first line records the
    settings that determine a row (:func:`sweep_settings`: the converter, ``spectrum``,
    ``seeds``, ``duration``, ``bounds``, ``tol``, ``dt`` and the package version); a sweep
    with other settings refuses to reuse it. The grid may change: a row is reused only
    for the sea state with exactly its ``Hs`` and ``Tp``, and rows of sea states outside
    the new grid stay in the journal unused. A last line cut off by a killed run is
    removed with a :class:`TruncatedJournalWarning` and its sea state computed again.

    Workers exit when the sweeping process dies, and Ctrl-C stops them, leaves the
    journal holding whole lines only and raises :class:`KeyboardInterrupt`.

    With ``backend="ray"`` each sea state is a Ray task on a cluster
    (:func:`wec_gym.distributed.run_sweep_jobs`; a task whose worker dies is run again);
    the rows come back to this process and go through the same journal, so that the
    dataset equals the local pool's and a killed sweep resumes the same way.

    Parameters
    ----------
    config : WECConfig
        The converter (a GeneratorPTO with a DC load; its resistance is optimised).
    Hs, Tp : sequence of float
        Significant wave heights [m] and peak periods [s] of the grid: non-empty,
        finite, > 0 and distinct.
    spectrum : str
        Spectrum of every sea state.
    seeds : sequence of int
        Wave realisations averaged per sea state: whole numbers >= 0.
    duration : float
        Simulated time per evaluation, more than four times the largest ``Tp`` (the
        averaging starts after four peak periods) [s].
    bounds : (float, float)
        Resistance interval ``(R_min, R_max)`` [ohm]; default
        :data:`~wec_gym.physics.constants.DEFAULT_RESISTANCE_RANGE`.
    tol : float
        Relative tolerance on R, in (0, 1) [-].
    output : str or Path, optional
        netCDF file of the result; its folder must exist. The journal is
        ``<output>.jsonl``. None: nothing is written and nothing resumed.
    workers : int, optional
        Worker processes, >= 1; default ``os.cpu_count()``.
    progress : bool
        Show a progress bar.
    dt : float
        Time step of the simulations, 1e-5 to 0.1 [s].
    backend : {"pool", "ray"}
        ``"pool"``: worker processes on this machine; ``"ray"``: Ray tasks (needs the
        ``distributed`` extra), at most ``workers`` at a time if given.
    ray_address : str, optional
        With ``backend="ray"``: the cluster to connect to when this process is not
        connected to Ray yet (``"local"``, ``"auto"``, ``"HOST:PORT"``, see
        :func:`wec_gym.distributed.init_ray`); default ``"auto"``. A connection this call
        makes is closed when it returns.

    Returns
    -------
    xarray.Dataset
        ``R_opt``, ``P_opt``, ``mechanical_power``, ``efficiency``, ``capture_width``,
        ``wave_power``, ``n_simulations`` over ``(Hs, Tp)``, with units.

    Raises
    ------
    ValueError
        For a bad argument (named with its value and allowed range), an unwritable
        ``output``, or a journal written with other settings or holding a corrupt line
        (named with the file and line).
    """
    _check_sweep_config(config)
    hs_values = _sea_state_axis("Hs", Hs, "significant wave height", "m")
    tp_values = _sea_state_axis("Tp", Tp, "peak period", "s")
    for h in hs_values:  # every sea state of the grid, before any is computed
        for t in tp_values:
            try:
                wave = IrregularWave(Hs=h, Tp=t, spectrum=spectrum)  # type: ignore[arg-type]
                wave.check_depth(config.buoy.water_depth)
            except ValueError as error:
                raise ValueError(
                    f"sea state (Hs={h:g} m, Tp={t:g} s) of the grid: {error}"
                ) from None
    seed_values = list(require_seeds("seeds", seeds))
    shortest = 4.0 * max(tp_values)
    if not _is_real(duration):
        raise TypeError(f"duration must be a real number > 4 * max(Tp) s; got {duration!r}")
    if not (math.isfinite(duration) and duration > shortest):
        raise ValueError(
            f"duration must be finite and > 4 * max(Tp) = {shortest:g} s (the averaging "
            f"starts after four peak periods); got {duration!r}"
        )
    r_min, r_max = _search_interval(bounds, tol)
    if not _is_real(dt):
        raise TypeError(f"dt must be a time step in [1e-5, 0.1] s; got {dt!r}")
    require_time_step("dt", dt)
    _check_workers(workers)
    _check_backend(backend, ray_address)
    done: dict[tuple[float, float], dict[str, Any]] = {}
    journal: SeaStateJournal | None = None
    if output is not None:
        try:
            settings = sweep_settings(
                config, spectrum, seed_values, duration, (r_min, r_max), tol, dt
            )
        except ValueError as error:
            raise ValueError(
                f"config cannot be recorded in the journal of output = {str(output)!r}: {error}"
            ) from None
        path, journal_path = journaled_output_paths(output)
        journal = SeaStateJournal(journal_path, settings)
        done = journal.resume()
    grid = [(h, t) for h in hs_values for t in tp_values]
    todo = [point for point in grid if point not in done]
    jobs = [
        (config, h, t, spectrum, tuple(seed_values), float(duration), (r_min, r_max),
         float(tol), float(dt), SWEEP_N_GRID)
        for h, t in todo
    ]  # fmt: skip
    with tqdm(total=len(grid), initial=len(grid) - len(todo), disable=not progress,
              desc="sea states", unit="state") as bar:  # fmt: skip

        def record(row: dict[str, Any]) -> None:
            done[(row["Hs"], row["Tp"])] = row
            if journal is not None:
                journal.append(row)
            bar.update()

        if jobs and backend == "ray":
            _run_sweep_jobs_on_ray(jobs, workers, ray_address, record)
        elif jobs:
            n_workers = min(int(workers or os.cpu_count() or 1), len(jobs))
            _run_sweep_jobs(jobs, n_workers, record)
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
        attrs={"spectrum": spectrum, "seeds": str(seed_values), "duration": float(duration),
               "bounds": str((r_min, r_max)), "tol": float(tol), "dt": float(dt),
               "load": _load_description(config)},
    )  # fmt: skip
    ds["Hs"].attrs.update(units="m", long_name="significant wave height")
    ds["Tp"].attrs.update(units="s", long_name="peak period")
    for name, (units, long_name) in _SWEEP_UNITS.items():
        ds[name].attrs.update(units=units, long_name=long_name)
    if output is not None:
        write_netcdf_atomically(ds, path)
    return ds


def write_netcdf_atomically(ds: xr.Dataset, path: Path) -> None:
    """Write ``ds`` beside ``path`` and move it into place: never a half-written file."""
    partial = path.with_name(f".{path.name}.{os.getpid()}.partial")
    try:
        ds.to_netcdf(partial, engine="scipy")
        os.replace(partial, path)
    finally:
        partial.unlink(missing_ok=True)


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
