"""The benchmark: every controller against the golden-section optimum, on fixed seas and seeds.

A :class:`BenchmarkSuite` fixes the sea states, the held-out evaluation seeds and the
episode settings; :data:`SUITES` holds the two standard ones (``"quick"`` and
``"full"``). :func:`run` scores controllers (anything with stable-baselines3's
``predict``, or a factory that builds one for an env config) on every sea state of a
suite with :func:`wec_gym.evaluation.evaluate`, so that every controller meets the same
wave realisations (common random numbers), and adds two reference rows per sea state:

``"oracle"``
    The seed study's method: the best constant resistance found by golden-section search
    (:func:`wec_gym.optimize.optimize_load`) on other realisations of the sea state
    (``BenchmarkSuite.oracle_seeds``), then held on the evaluation episodes. Every
    controller's load power is divided by the oracle's on the same seed; the oracle's
    ratio is exactly 1.
``"tuned-constant"``
    The best constant for the evaluation episodes themselves, found by the same
    golden-section search on their mean load power: no constant can do better on these
    waves, so its margin over the oracle shows how much of a "win" over the oracle a
    constant load could already explain.

A controller of the run may be named its *ceiling* (``run(..., ceiling=name)``): a
non-causal reference such as the clairvoyant preview of :mod:`agents.preview`. Every
row then also reads as the share of the gap between the oracle and the ceiling that it
closes (:meth:`BenchmarkResult.gap_closed`). On regular waves the report adds the linear
frequency-domain yardstick of the buoy: the mechanical power of the best passive linear
damper and of complex-conjugate control (:func:`wec_gym.physics.regular_wave_bounds`).

:func:`write_report` writes the result as Markdown (tables and a summary written from
the numbers), JSON, CSV and PNG figures. This module imports neither torch nor
stable-baselines3 (the vector envs of the latter only when ``n_envs > 1``) nor the
controllers of :mod:`agents`, which sit above it.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import json
import math
import os
import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .envs.config import EnvConfig
from .envs.sea_states import RegularSea, SeaState
from .envs.wave_to_wire import WaveToWireEnv, resistance_to_action
from .evaluation import EvaluationResult, Predictor, evaluate, wrap_for
from .optimize import golden_section_maximum, optimize_load
from .physics.checks import require_in_range, require_seeds
from .physics.frequency_domain import RegularWaveBounds, regular_wave_bounds
from .physics.waves import IrregularWave

__all__ = [
    "FULL",
    "ORACLE",
    "QUICK",
    "REFERENCES",
    "SUITES",
    "TRAINING_SEEDS",
    "TUNED_CONSTANT",
    "BenchmarkResult",
    "BenchmarkRow",
    "BenchmarkSeaState",
    "BenchmarkSuite",
    "ReferenceLoads",
    "Trace",
    "reference_loads",
    "run",
    "write_report",
    "yardstick",
]

#: Wave seeds reserved for training; evaluation seeds must lie outside them.
TRAINING_SEEDS = range(0, 100)
#: Name of the golden-section reference row.
ORACLE = "oracle"
#: Name of the row of the constant tuned on the evaluation episodes.
TUNED_CONSTANT = "tuned-constant"
#: The rows that :func:`run` adds itself; no controller may take these names.
REFERENCES = (ORACLE, TUNED_CONSTANT)
#: Length of the recorded time-series window [s].
TRACE_WINDOW = 60.0
#: Start of the recorded window after the first observation, where the episode allows [s].
TRACE_START = 120.0

_SPECTRUM_ABBREVIATIONS = {"pierson-moskowitz": "PM", "jonswap": "JONSWAP", "bretschneider": "BS"}


# ---------------------------------------------------------------------------- checks
def _name(name: str, value: Any) -> str:
    if not isinstance(value, str) or not value.strip():
        raise TypeError(f"{name} must be a non-empty string; got {value!r}")
    return value


def _same_plant(a: EnvConfig, b: EnvConfig) -> bool:
    """Whether two env configs hold the same converter (compared as plain data)."""
    try:
        return bool(a.to_dict()["config"] == b.to_dict()["config"])
    except ValueError:  # hydrodynamic data with no plain form: compare the objects
        return a.config is b.config


def _json_ready(value: Any) -> Any:
    """``value`` with non-finite floats as ``None`` (strict JSON), arrays as lists."""
    if isinstance(value, dict):
        return {str(k): _json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_ready(v) for v in value]
    if isinstance(value, np.ndarray):
        return _json_ready(value.tolist())
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    return value


# ---------------------------------------------------------------------------- the suites
@dataclass(frozen=True)
class BenchmarkSeaState:
    """One sea state of a suite.

    Parameters
    ----------
    name : str
        Short name, used in the tables and files (e.g. ``"seed-irregular"``).
    sea_state : SeaState or RegularSea
        Significant wave height [m], peak period [s], spectrum (and JONSWAP ``gamma``),
        or a regular wave's amplitude [m] and angular frequency [rad/s]. It is the sea at
        ``t = 0``; with a drift it is also the sea the oracle is tuned for.
    sea_state_drift : float
        Relative change of the wave amplitude per hour, ``(1 + drift t)`` from
        ``t = 0`` [1/h], in (-1, 10]; 0 for a stationary sea.
    description : str
        One line for the report.
    """

    name: str
    sea_state: SeaState | RegularSea
    sea_state_drift: float = 0.0
    description: str = ""

    def __post_init__(self) -> None:
        _name("name", self.name)
        if not isinstance(self.sea_state, (SeaState, RegularSea)):
            raise TypeError(
                f"sea_state must be a SeaState (Hs [m], Tp [s], spectrum) or a RegularSea; got "
                f"{type(self.sea_state).__name__}"
            )
        drift = require_in_range(
            "sea_state_drift", self.sea_state_drift, -1.0, 10.0, low_open=True, unit="1/h"
        )
        object.__setattr__(self, "sea_state_drift", drift)
        if not isinstance(self.description, str):
            raise TypeError(f"description must be a string; got {self.description!r}")

    def label(self) -> str:
        """``"PM Hs 0.8 m, Tp 7.85 s"`` (``"regular H 0.8 m, omega 0.8 rad/s"``) and the
        drift, if any."""
        sea = self.sea_state
        if isinstance(sea, RegularSea):
            text = f"regular H {sea.Hs:g} m, omega {sea.omega:g} rad/s (T {sea.Tp:.3g} s)"
            if self.sea_state_drift:
                text += f", amplitude drift {self.sea_state_drift:+g}/h"
            return text
        spectrum = _SPECTRUM_ABBREVIATIONS.get(sea.spectrum, sea.spectrum)
        if sea.spectrum == "jonswap":
            spectrum += f" (gamma {sea.gamma:g})"
        text = f"{spectrum} Hs {sea.Hs:g} m, Tp {sea.Tp:.3g} s"
        if self.sea_state_drift:
            text += f", amplitude drift {self.sea_state_drift:+g}/h"
        return text

    def to_dict(self) -> dict[str, Any]:
        """Plain data; a regular wave's ``Hs`` and ``Tp`` are its height and period."""
        sea = self.sea_state
        regular = isinstance(sea, RegularSea)
        return {
            "name": self.name,
            "Hs": sea.Hs,
            "Tp": sea.Tp,
            "spectrum": sea.spectrum,
            "gamma": None if regular else sea.gamma,  # type: ignore[union-attr]
            "amplitude": sea.amplitude if regular else None,  # type: ignore[union-attr]
            "omega": sea.omega if regular else None,  # type: ignore[union-attr]
            "sea_state_drift": self.sea_state_drift,
            "description": self.description,
        }


@dataclass(frozen=True)
class BenchmarkSuite:
    """Sea states, held-out seeds and episode settings on which controllers are scored.

    Parameters
    ----------
    name : str
        Name of the suite (a key of :data:`SUITES` for the standard ones).
    sea_states : tuple of BenchmarkSeaState
        The sea states, names unique.
    seeds : tuple of int
        Evaluation wave seeds, one episode each per sea state and controller; outside
        :data:`TRAINING_SEEDS` (0-99) and the ``oracle_seeds``.
    episode_duration : float
        Controlled time of each episode, a whole multiple of every evaluated
        controller's ``ctrl_dt`` [s].
    warmup : float
        Simulated time before the first observation, at the env's geometric-mean
        resistance [s].
    oracle_seeds : tuple of int
        Wave seeds of the golden-section search of the oracle (other realisations of the
        same sea states than ``seeds``).
    tolerance : float
        Relative tolerance of both golden-section searches on the resistance [-].
    trace_sea_state : str
        The sea state whose time series :func:`run` records for the report.
    env_config : EnvConfig
        The env of every controller that does not bring its own (the plant, the
        observations, ``ctrl_dt``, the resistance range, ``n_components``); its sea and
        episode settings are replaced by the suite's.
    description : str
        What the suite is for, one paragraph.

    Notes
    -----
    The suite fixes the waves: a controller with its own env config (a trained policy)
    runs with the suite's sea state, drift, warm-up, episode duration and number of wave
    components substituted, so that it meets the same realisations as the baselines.
    """

    name: str
    sea_states: tuple[BenchmarkSeaState, ...]
    seeds: tuple[int, ...]
    episode_duration: float
    warmup: float = 60.0
    oracle_seeds: tuple[int, ...] = (0, 1, 2)
    tolerance: float = 0.01
    trace_sea_state: str = "seed-irregular"
    env_config: EnvConfig = field(default_factory=EnvConfig)
    description: str = ""

    def __post_init__(self) -> None:
        _name("name", self.name)
        states = self.sea_states
        if isinstance(states, BenchmarkSeaState) or not isinstance(states, Iterable):
            raise TypeError(f"sea_states must be a sequence of BenchmarkSeaState; got {states!r}")
        states = tuple(states)
        if not states:
            raise ValueError("sea_states must hold at least one BenchmarkSeaState; got none")
        for i, sea in enumerate(states):
            if not isinstance(sea, BenchmarkSeaState):
                raise TypeError(
                    f"sea_states must hold BenchmarkSeaState; got sea_states[{i}] = {sea!r}"
                )
        names = [sea.name for sea in states]
        if len(set(names)) != len(names):
            raise ValueError(f"sea_states must have unique names; got {names}")
        object.__setattr__(self, "sea_states", states)
        seeds = require_seeds("seeds", self.seeds, distinct=True)
        training = [s for s in seeds if s in TRAINING_SEEDS]
        if training:
            raise ValueError(
                f"seeds must be held out: outside the training seeds "
                f"{TRAINING_SEEDS.start}-{TRAINING_SEEDS.stop - 1}; got {training}"
            )
        oracle_seeds = require_seeds("oracle_seeds", self.oracle_seeds, distinct=True)
        shared = sorted(set(seeds) & set(oracle_seeds))
        if shared:
            raise ValueError(
                f"oracle_seeds must differ from the evaluation seeds; both hold {shared}"
            )
        object.__setattr__(self, "seeds", seeds)
        object.__setattr__(self, "oracle_seeds", oracle_seeds)
        if not isinstance(self.env_config, EnvConfig):
            raise TypeError(
                f"env_config must be an EnvConfig; got {type(self.env_config).__name__}"
            )
        tol = require_in_range("tolerance", self.tolerance, 1e-6, 0.5, low_open=False)
        object.__setattr__(self, "tolerance", tol)
        if self.trace_sea_state not in names:
            raise ValueError(
                f"trace_sea_state must be one of the suite's sea states {names}; got "
                f"{self.trace_sea_state!r}"
            )
        # every env config is made (and so validated) once, here
        for sea in states:
            self.env_config_for(sea)
        object.__setattr__(self, "warmup", float(self.warmup))
        object.__setattr__(self, "episode_duration", float(self.episode_duration))

    def sea_state(self, name: str) -> BenchmarkSeaState:
        """The sea state called ``name``."""
        for sea in self.sea_states:
            if sea.name == name:
                return sea
        raise ValueError(
            f"name must be one of the suite's sea states {[s.name for s in self.sea_states]}; "
            f"got {name!r}"
        )

    def env_config_for(
        self, sea: str | BenchmarkSeaState, base: EnvConfig | None = None
    ) -> EnvConfig:
        """The env config of one sea state: ``base`` with the suite's sea and episode.

        Parameters
        ----------
        sea : str or BenchmarkSeaState
            A sea state of the suite, or its name.
        base : EnvConfig, optional
            The controller's own env config; default the suite's ``env_config``.

        Returns
        -------
        EnvConfig
            ``base`` with ``sea_state``, ``sea_state_drift``, ``warmup``,
            ``episode_duration`` and ``n_components`` of the suite.
        """
        entry = sea if isinstance(sea, BenchmarkSeaState) else self.sea_state(sea)
        base = self.env_config if base is None else base
        if not isinstance(base, EnvConfig):
            raise TypeError(f"base must be an EnvConfig or None; got {type(base).__name__}")
        return base.replace(
            sea_state=entry.sea_state,
            sea_state_drift=entry.sea_state_drift,
            warmup=self.warmup,
            episode_duration=self.episode_duration,
            n_components=self.env_config.n_components,
        )

    def to_dict(self) -> dict[str, Any]:
        """Plain data (the env config as :meth:`EnvConfig.to_dict`)."""
        return {
            "name": self.name,
            "sea_states": [sea.to_dict() for sea in self.sea_states],
            "seeds": list(self.seeds),
            "episode_duration": self.episode_duration,
            "warmup": self.warmup,
            "oracle_seeds": list(self.oracle_seeds),
            "tolerance": self.tolerance,
            "trace_sea_state": self.trace_sea_state,
            "env_config": self.env_config.to_dict(),
            "description": self.description,
        }


_SEED_REGULAR = BenchmarkSeaState(
    "seed-regular",
    RegularSea(amplitude=0.4, omega=0.8),
    description=(
        "the seed study's regular wave (H 0.8 m, omega 0.8 rad/s); each seed draws the "
        "wave's phase"
    ),
)
_SEED_IRREGULAR = BenchmarkSeaState(
    "seed-irregular",
    SeaState(Hs=0.8, Tp=2 * np.pi / 0.8, spectrum="pierson-moskowitz"),
    description="the seed study's irregular sea (Pierson-Moskowitz, Hs 0.8 m, Tp 2 pi/0.8 s)",
)
_SMALL_SHORT = BenchmarkSeaState(
    "small-short",
    SeaState(Hs=0.5, Tp=4.0, spectrum="pierson-moskowitz"),
    description="small, short waves: the low corner of the sweep grid",
)
_MODERATE_JONSWAP = BenchmarkSeaState(
    "moderate-jonswap",
    SeaState(Hs=1.5, Tp=6.0, spectrum="jonswap", gamma=3.3),
    description="a peaked wind sea near the buoy's heave resonance",
)
_LARGE_LONG = BenchmarkSeaState(
    "large-long",
    SeaState(Hs=3.0, Tp=10.0, spectrum="pierson-moskowitz"),
    description="large, long waves: the high corner of the sweep grid",
)
_LONG_SWELL = BenchmarkSeaState(
    "long-swell-jonswap",
    SeaState(Hs=1.0, Tp=12.0, spectrum="jonswap", gamma=3.3),
    description="a narrow-banded long swell, far below resonance",
)
_DRIFTING = BenchmarkSeaState(
    "drifting",
    SeaState(Hs=1.0, Tp=7.0, spectrum="pierson-moskowitz"),
    sea_state_drift=2.0,
    description=(
        "a growing sea: the wave amplitude rises linearly, by a factor (1 + 2 t / 1 h), "
        "from Hs 1.0 m at t = 0 to about 1.37 m at the end of the episode"
    ),
)

#: The full suite: seven sea states, five held-out seeds, 600 s episodes.
FULL = BenchmarkSuite(
    name="full",
    sea_states=(
        _SEED_REGULAR,
        _SEED_IRREGULAR,
        _SMALL_SHORT,
        _MODERATE_JONSWAP,
        _LARGE_LONG,
        _LONG_SWELL,
        _DRIFTING,
    ),
    seeds=(1000, 1001, 1002, 1003, 1004),
    episode_duration=600.0,
    warmup=60.0,
    description=(
        "The seed study's regular wave (H 0.8 m, omega 0.8 rad/s) and irregular sea "
        "(Pierson-Moskowitz, Hs 0.8 m, Tp 2 pi/0.8 s), four sea states from the corners and "
        "the middle of the sweep grid (Hs 0.5-3 m, Tp 4-12 s, Pierson-Moskowitz and "
        "JONSWAP) and one whose sea grows during the episode; five held-out seeds "
        "(1000-1004), 600 s episodes after 60 s of warm-up. The oracle is tuned on seeds "
        "0-2 (on the wave at phase 0 for the regular wave)."
    ),
)

#: The quick suite: three sea states, three held-out seeds, 300 s episodes.
QUICK = BenchmarkSuite(
    name="quick",
    sea_states=(_SEED_IRREGULAR, _SMALL_SHORT, _LARGE_LONG),
    seeds=(1000, 1001, 1002),
    episode_duration=300.0,
    warmup=60.0,
    description=(
        "A reduced suite for a first look: the seed study's irregular sea and the small-short "
        "and large-long corners of the sweep grid (Pierson-Moskowitz), three held-out seeds "
        "(1000-1002), 300 s episodes after 60 s of warm-up; the oracle is tuned on seeds 0-2."
    ),
)

#: The standard suites by name.
SUITES: dict[str, BenchmarkSuite] = {"quick": QUICK, "full": FULL}


def _resolve_suite(suite: Any) -> BenchmarkSuite:
    if isinstance(suite, BenchmarkSuite):
        return suite
    if isinstance(suite, str):
        if suite not in SUITES:
            raise ValueError(
                f"suite must be one of {sorted(SUITES)} or a BenchmarkSuite; got {suite!r}"
            )
        return SUITES[suite]
    raise TypeError(
        f"suite must be a name in {sorted(SUITES)} or a BenchmarkSuite; got {type(suite).__name__}"
    )


# ---------------------------------------------------------------------------- references
class _ConstantResistance:
    """Holds one resistance: the controller of the reference rows (a :class:`Predictor`)."""

    def __init__(self, resistance: float, resistance_range: tuple[float, float]) -> None:
        self.resistance = float(resistance)
        self.action = np.float32(resistance_to_action(self.resistance, *resistance_range))

    def predict(
        self,
        observation: NDArray[np.float32],
        state: Any = None,
        episode_start: NDArray[np.bool_] | None = None,
        deterministic: bool = True,
    ) -> tuple[NDArray[np.float32], Any]:
        """The constant action, shape ``(1,)`` or ``(n_envs, 1)``."""
        obs = np.asarray(observation)
        shape = (1,) if obs.ndim == 1 else (obs.shape[0], 1)
        return np.full(shape, self.action, dtype=np.float32), state


@dataclass(frozen=True)
class ReferenceLoads:
    """The two reference resistances of one sea state of a suite.

    Parameters
    ----------
    oracle_resistance : float
        Golden-section optimum on the oracle seeds [ohm].
    oracle_power : float
        Mean load power there, over the oracle seeds, from ``optimize_load`` [W].
    tuned_resistance : float
        Golden-section optimum on the evaluation episodes themselves [ohm].
    tuned_power : float
        Mean load power there, over the evaluation episodes [W].
    oracle_seeds : tuple of int
        The seeds the oracle was tuned on; empty for a regular wave (one realisation,
        phase 0).
    """

    oracle_resistance: float
    oracle_power: float
    tuned_resistance: float
    tuned_power: float
    oracle_seeds: tuple[int, ...]

    def to_dict(self) -> dict[str, Any]:
        """Plain data."""
        out = dataclasses.asdict(self)
        out["oracle_seeds"] = list(self.oracle_seeds)
        return out


_REFERENCE_CACHE: dict[str, ReferenceLoads] = {}


def _cache_key(suite: BenchmarkSuite, sea: BenchmarkSeaState) -> str | None:
    try:
        data = suite.to_dict()
    except ValueError:  # a plant that has no plain form: not cached
        return None
    data.pop("description")
    data.pop("trace_sea_state")
    data["sea_states"] = [sea.to_dict() | {"description": ""}]
    return json.dumps(data, sort_keys=True)


def reference_loads(
    suite: BenchmarkSuite | str, sea: str | BenchmarkSeaState, *, n_envs: int = 1
) -> ReferenceLoads:
    """The oracle's and the tuned constant's resistances for one sea state of a suite.

    The oracle: :func:`~wec_gym.optimize.optimize_load` on the suite's plant, for the sea
    state (at ``t = 0``, without drift), with ``suite.env_config.n_components`` wave
    components, on the ``oracle_seeds``, simulating ``warmup + episode_duration`` and
    averaging after ``warmup`` (the episode's window; its warm-up holds the trial
    resistance). The tuned constant: the same golden-section search
    (:func:`~wec_gym.optimize.golden_section_maximum` on ``log R``, seven-point coarse
    pass, ``suite.tolerance``) of the mean load power of the evaluation episodes
    themselves, run by :func:`~wec_gym.evaluation.evaluate`. Both are remembered per
    suite and sea state for the life of the process.

    Parameters
    ----------
    suite : BenchmarkSuite or str
        The suite or its name in :data:`SUITES`.
    sea : str or BenchmarkSeaState
        One of its sea states, or the name of one.
    n_envs : int
        Sub-envs of the evaluations of the tuned constant (see ``evaluate``).

    Returns
    -------
    ReferenceLoads
    """
    suite = _resolve_suite(suite)
    entry = sea if isinstance(sea, BenchmarkSeaState) else suite.sea_state(sea)
    key = _cache_key(suite, entry)
    if key is not None and key in _REFERENCE_CACHE:
        return _REFERENCE_CACHE[key]
    cfg = suite.env_config_for(entry)
    r_min, r_max = cfg.resistance_range
    # a regular wave has one realisation (phase 0): the oracle seeds do not apply
    wave = entry.sea_state.wave(cfg.n_components)
    oracle_seeds = suite.oracle_seeds if isinstance(wave, IrregularWave) else ()
    oracle = optimize_load(
        cfg.config, wave, cfg.warmup + cfg.episode_duration, bounds=(r_min, r_max),
        tol=suite.tolerance, seeds=oracle_seeds or None, t_start=cfg.warmup, dt=cfg.sim_dt,
    )  # fmt: skip

    def episode_power(log_r: float) -> float:
        r = min(max(math.exp(log_r), r_min), r_max)
        controller = _ConstantResistance(r, (r_min, r_max))
        result = evaluate(controller, cfg, suite.seeds, n_envs=n_envs)
        return float(np.mean(result.mean_load_power))

    tuned = golden_section_maximum(
        episode_power, math.log(r_min), math.log(r_max), math.log1p(suite.tolerance), n_grid=7
    )
    loads = ReferenceLoads(
        oracle_resistance=min(max(oracle.R, r_min), r_max),
        oracle_power=float(oracle.power),
        tuned_resistance=min(max(math.exp(tuned.x), r_min), r_max),
        tuned_power=float(tuned.value),
        oracle_seeds=oracle_seeds,
    )
    if key is not None:
        _REFERENCE_CACHE[key] = loads
    return loads


def yardstick(suite: BenchmarkSuite, sea: BenchmarkSeaState) -> RegularWaveBounds | None:
    """The linear frequency-domain power bounds of the suite's buoy in a regular sea state.

    From the suite's plant (its hydrodynamics, moving mass and hydrostatic plus extra
    linear stiffness): the best passive linear damper's and complex-conjugate control's
    mean mechanical power [W]
    (:func:`~wec_gym.physics.frequency_domain.regular_wave_bounds`). ``None`` for
    irregular or drifting seas, and for plants with extra damping or drag (no single
    linear bound).
    """
    if not isinstance(sea.sea_state, RegularSea) or sea.sea_state_drift != 0.0:
        return None
    config = suite.env_config.config
    extra = config.extra_force
    stiffness = config.buoy.hydrostatic_stiffness
    if extra is not None:
        if extra.damping != 0.0 or extra.quadratic_drag != 0.0:
            return None
        stiffness += extra.stiffness
    return regular_wave_bounds(
        config.hydro, sea.sea_state.omega, sea.sea_state.amplitude, config.buoy.moving_mass,
        stiffness,
    )  # fmt: skip


# ---------------------------------------------------------------------------- results
#: Columns of the tables: (key, header, unit, format).
_COLUMNS = (
    ("mean_load_power_kw", "P_load", "kW", "{:.3f}"),
    ("std_load_power_kw", "std", "kW", "{:.3f}"),
    ("ratio_to_oracle", "ratio", "-", "{:.4f}"),
    ("ratio_std", "ratio std", "-", "{:.4f}"),
    ("mean_mechanical_power_kw", "P_mech", "kW", "{:.3f}"),
    ("efficiency", "efficiency", "-", "{:.3f}"),
    ("peak_to_mean", "peak/mean", "-", "{:.2f}"),
    ("max_stroke_m", "max stroke", "m", "{:.3f}"),
    ("decisions_per_second", "decisions/s", "1/s", "{:.3g}"),
)
#: The column of the share of the oracle-to-ceiling gap a controller closes.
_GAP_COLUMN = ("gap_closed", "gap closed", "-", "{:.3f}")


@dataclass(frozen=True, eq=False)
class BenchmarkRow:
    """One controller on one sea state: per-seed figures and the ratio to the oracle.

    Parameters
    ----------
    sea_state : str
        Name of the sea state.
    controller : str
        Name of the controller.
    evaluation : EvaluationResult
        Per-seed figures from :func:`~wec_gym.evaluation.evaluate`.
    ratio : ndarray
        Per-seed load power divided by the oracle's on the same seed [-].
    wall_time : float
        Wall-clock time of building and evaluating the controller [s].
    resistance : float or None
        The held resistance of a reference row [ohm]; ``None`` for controllers.
    """

    sea_state: str
    controller: str
    evaluation: EvaluationResult
    ratio: NDArray[np.float64]
    wall_time: float
    resistance: float | None = None

    def summary(self) -> dict[str, float]:
        """Means over the seeds (and spreads), in the units of the column keys."""
        ev = self.evaluation
        ddof = 1 if len(ev.seeds) > 1 else 0
        return {
            "mean_load_power_kw": float(np.mean(ev.mean_load_power)) / 1e3,
            "std_load_power_kw": float(np.std(ev.mean_load_power, ddof=ddof)) / 1e3,
            "ratio_to_oracle": float(np.mean(self.ratio)),
            "ratio_std": float(np.std(self.ratio, ddof=ddof)),
            "mean_mechanical_power_kw": float(np.mean(ev.mean_mechanical_power)) / 1e3,
            "efficiency": float(np.mean(ev.efficiency)),
            "peak_to_mean": float(np.mean(ev.peak_to_mean)),
            "max_stroke_m": float(np.max(ev.max_stroke)),
            "decisions_per_second": float(np.mean(ev.decisions_per_second)),
        }

    def to_dict(self) -> dict[str, Any]:
        """Plain data: names, summary, per-seed figures and ratios."""
        return {
            "sea_state": self.sea_state,
            "controller": self.controller,
            "resistance": self.resistance,
            "wall_time": self.wall_time,
            "summary": self.summary(),
            "per_seed": self.evaluation.to_dict() | {"ratio_to_oracle": self.ratio.tolist()},
        }


@dataclass(frozen=True, eq=False)
class Trace:
    """A recorded window of one episode of one controller.

    Parameters
    ----------
    controller : str
        Name of the controller.
    sea_state : str
        Name of the sea state.
    seed : int
        Wave seed of the episode.
    time : ndarray
        Simulated time at the end of each control interval [s].
    resistance : ndarray
        Load resistance held during the interval [ohm].
    velocity : ndarray
        Heave velocity at the end of the interval [m/s].
    load_power : ndarray
        Mean load power of the interval [W].
    eta : ndarray
        Wave elevation at the end of the interval [m].
    """

    controller: str
    sea_state: str
    seed: int
    time: NDArray[np.float64]
    resistance: NDArray[np.float64]
    velocity: NDArray[np.float64]
    load_power: NDArray[np.float64]
    eta: NDArray[np.float64]

    def to_dict(self) -> dict[str, Any]:
        """Plain data."""
        out: dict[str, Any] = {
            "controller": self.controller,
            "sea_state": self.sea_state,
            "seed": self.seed,
        }
        for name in ("time", "resistance", "velocity", "load_power", "eta"):
            out[name] = getattr(self, name).tolist()
        return out


@dataclass(frozen=True, eq=False)
class BenchmarkResult:
    """Every controller on every sea state of a suite.

    Parameters
    ----------
    suite : BenchmarkSuite
        The suite that was run.
    rows : tuple of BenchmarkRow
        One row per sea state and controller, the references first.
    references : dict of str to ReferenceLoads
        The reference resistances per sea state.
    controllers : dict of str to dict
        Per controller: ``kind`` (``"reference"``, ``"predictor"`` or ``"factory"``),
        ``type`` (class name), ``run_dir`` (a trained policy's run directory, or
        ``None``) and ``own_env_config`` (whether it ran on its own env config).
    traces : tuple of Trace
        Recorded windows for the report (the best trained policy, the best controller,
        the ceiling and the oracle).
    ceiling : str or None
        The controller that is the ceiling of the gap-closed column (``None``: no such
        column).
    wall_time : float
        Wall-clock time of the whole run [s].
    package_version : str
        ``wec_gym.__version__``.
    """

    suite: BenchmarkSuite
    rows: tuple[BenchmarkRow, ...]
    references: dict[str, ReferenceLoads]
    controllers: dict[str, dict[str, Any]]
    traces: tuple[Trace, ...] = ()
    ceiling: str | None = None
    wall_time: float = 0.0
    package_version: str = ""

    # ------------------------------------------------------------------ lookup
    @property
    def controller_names(self) -> list[str]:
        """The rows' controllers, references first, in the order of the run."""
        return list(self.controllers)

    @property
    def sea_state_names(self) -> list[str]:
        """The suite's sea states, in order."""
        return [sea.name for sea in self.suite.sea_states]

    def row(self, sea_state: str, controller: str) -> BenchmarkRow:
        """The row of one sea state and controller."""
        for row in self.rows:
            if row.sea_state == sea_state and row.controller == controller:
                return row
        raise KeyError(f"no row for sea_state={sea_state!r}, controller={controller!r}")

    def mean_ratio(self, controller: str) -> float:
        """Ratio to the oracle averaged over the seeds, then over the sea states [-]."""
        return float(
            np.mean(
                [
                    self.row(sea, controller).summary()["ratio_to_oracle"]
                    for sea in self.sea_state_names
                ]
            )
        )

    def best_controller(self) -> str | None:
        """The controller, neither a reference nor the ceiling, with the highest
        :meth:`mean_ratio` (``None`` if none)."""
        names = [n for n in self.controller_names if n not in REFERENCES and n != self.ceiling]
        if not names:
            return None
        return max(names, key=self.mean_ratio)

    def gap_closed(self, sea_state: str, controller: str) -> float:
        """Share of the gap between the oracle and the ceiling that a controller closes [-].

        ``(r - 1) / (r_ceiling - 1)`` with ``r`` the controller's ratio to the oracle
        (mean over the seeds) and ``r_ceiling`` the ceiling's: 0 at the oracle, 1 at
        the ceiling, negative below the oracle. NaN without a ceiling, or where the
        ceiling is not above the oracle.
        """
        if self.ceiling is None:
            return math.nan
        top = self.row(sea_state, self.ceiling).summary()["ratio_to_oracle"] - 1.0
        if not top > 0.0:
            return math.nan
        return (self.row(sea_state, controller).summary()["ratio_to_oracle"] - 1.0) / top

    def _figures(self, sea_state: str, controller: str) -> dict[str, float]:
        """A row's summary with its gap closed (when there is a ceiling)."""
        summary = self.row(sea_state, controller).summary()
        if self.ceiling is not None:
            summary["gap_closed"] = self.gap_closed(sea_state, controller)
        return summary

    def _columns(self) -> tuple[tuple[str, str, str, str], ...]:
        if self.ceiling is None:
            return _COLUMNS
        return (*_COLUMNS[:4], _GAP_COLUMN, *_COLUMNS[4:])

    # ------------------------------------------------------------------ output
    def table(self) -> str:
        """The rows as fixed-width text, one block per sea state."""
        columns = self._columns()
        headers = ["controller"] + [f"{h} [{u}]" for _, h, u, _ in columns]
        lines = [
            f"Benchmark suite {self.suite.name!r}: seeds {list(self.suite.seeds)}, "
            f"{self.suite.episode_duration:g} s episodes after {self.suite.warmup:g} s warm-up"
        ]
        for sea in self.suite.sea_states:
            ref = self.references[sea.name]
            lines.append("")
            lines.append(
                f"{sea.name}: {sea.label()}; oracle R = {ref.oracle_resistance:.4g} ohm "
                f"({_oracle_waves(ref)}), tuned constant R = "
                f"{ref.tuned_resistance:.4g} ohm"
            )
            cells = [
                [name]
                + [fmt.format(self._figures(sea.name, name)[key]) for key, _, _, fmt in columns]
                for name in self.controller_names
            ]
            widths = [max(len(h), *(len(c[i]) for c in cells)) for i, h in enumerate(headers)]
            lines.append(
                "  ".join(
                    h.ljust(w) if i == 0 else h.rjust(w)
                    for i, (h, w) in enumerate(zip(headers, widths, strict=True))
                )
            )
            lines.append("  ".join("-" * w for w in widths))
            for c in cells:
                lines.append(
                    "  ".join(
                        v.ljust(w) if i == 0 else v.rjust(w)
                        for i, (v, w) in enumerate(zip(c, widths, strict=True))
                    )
                )
        return "\n".join(lines)

    def to_dict(self) -> dict[str, Any]:
        """Plain data (strict-JSON-ready: non-finite numbers become ``None``)."""
        return _json_ready(
            {
                "suite": self.suite.to_dict(),
                "package_version": self.package_version,
                "wall_time": self.wall_time,
                "controllers": self.controllers,
                "references": {k: v.to_dict() for k, v in self.references.items()},
                "mean_ratio": {n: self.mean_ratio(n) for n in self.controller_names},
                "ceiling": self.ceiling,
                "gap_closed": {
                    sea: {n: self.gap_closed(sea, n) for n in self.controller_names}
                    for sea in self.sea_state_names
                },
                "yardsticks": {
                    sea.name: dataclasses.asdict(bounds)
                    for sea in self.suite.sea_states
                    if (bounds := yardstick(self.suite, sea)) is not None
                },
                "rows": [row.to_dict() for row in self.rows],
                "traces": [trace.to_dict() for trace in self.traces],
            }
        )

    def to_json(self, path: str | Path | None = None) -> str:
        """:meth:`to_dict` as JSON text; also written to ``path`` if given."""
        text = json.dumps(self.to_dict(), indent=1, allow_nan=False)
        if path is not None:
            Path(path).write_text(text + "\n", encoding="utf-8")
        return text

    def to_csv(self, path: str | Path | None = None) -> str:
        """One line per sea state and controller (means over the seeds) as CSV text.

        Columns: sea state and its Hs [m], Tp [s], spectrum and drift [1/h], the
        controller, the number of seeds, the summary figures (units in the column names)
        and the held resistance of the reference rows [ohm]. Also written to ``path`` if
        given.
        """
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        keys = [key for key, _, _, _ in self._columns()]
        writer.writerow(
            [
                "sea_state",
                "Hs_m",
                "Tp_s",
                "spectrum",
                "sea_state_drift_per_h",
                "controller",
                "n_seeds",
                *keys,
                "resistance_ohm",
            ]
        )
        for row in self.rows:
            sea = self.suite.sea_state(row.sea_state)
            summary = self._figures(row.sea_state, row.controller)
            writer.writerow(
                [
                    sea.name, sea.sea_state.Hs, sea.sea_state.Tp, sea.sea_state.spectrum,
                    sea.sea_state_drift, row.controller, len(row.evaluation.seeds),
                    *(repr(summary[k]) for k in keys),
                    "" if row.resistance is None else repr(row.resistance),
                ]
            )  # fmt: skip
        text = buffer.getvalue()
        if path is not None:
            Path(path).write_text(text, encoding="utf-8")
        return text


# ---------------------------------------------------------------------------- run
def _check_controllers(controllers: Any) -> dict[str, Any]:
    if not isinstance(controllers, Mapping):
        raise TypeError(
            "controllers must map names to Predictors or to factories "
            f"callable(env_config) -> Predictor; got {type(controllers).__name__}"
        )
    if not controllers:
        raise ValueError("controllers must hold at least one controller; got an empty mapping")
    out: dict[str, Any] = {}
    for name, controller in controllers.items():
        if not isinstance(name, str) or not name.strip():
            raise TypeError(f"controllers must be keyed by non-empty names; got {name!r}")
        if name in REFERENCES:
            raise ValueError(
                f"controllers must not use the reference names {list(REFERENCES)}, which "
                f"run() adds itself; got {name!r}"
            )
        predict = getattr(controller, "predict", None)
        if not callable(predict) and not callable(controller):
            raise TypeError(
                f"controllers[{name!r}] must have a method predict(observation, state=None, "
                "episode_start=None, deterministic=True) -> (action, state), or be a factory "
                f"callable(env_config) -> Predictor; got {type(controller).__name__}"
            )
        out[name] = controller
    return out


def _own_env_config(name: str, controller: Any) -> EnvConfig | None:
    own = (
        getattr(controller, "env_config", None)
        if callable(getattr(controller, "predict", None))
        else None
    )
    if own is None:
        return None
    if isinstance(own, dict):
        own = EnvConfig.from_dict(own)
    if not isinstance(own, EnvConfig):
        raise TypeError(
            f"controllers[{name!r}].env_config must be an EnvConfig; got {type(own).__name__}"
        )
    return own


def _build(name: str, controller: Any, cfg: EnvConfig) -> Predictor:
    if callable(getattr(controller, "predict", None)):
        return controller
    built = controller(cfg)
    if not callable(getattr(built, "predict", None)):
        raise TypeError(
            f"controllers[{name!r}] is a factory, so it must return a Predictor (an object "
            f"with predict); it returned {type(built).__name__}"
        )
    return built


def _progress(total: int, enabled: bool) -> Any:
    from tqdm.auto import tqdm

    return tqdm(total=total, unit="run", desc="benchmark", disable=not enabled)


def run(
    controllers: Mapping[str, Predictor | Callable[[EnvConfig], Predictor]],
    suite: str | BenchmarkSuite = "quick",
    *,
    progress: bool = True,
    n_envs: int = 1,
    trace: bool = True,
    ceiling: str | None = None,
) -> BenchmarkResult:
    """Score controllers on every sea state of a suite against the golden-section oracle.

    For each sea state, the references (:func:`reference_loads`) are found (or taken from
    the cache), then the oracle, the tuned constant and every controller run one episode
    per evaluation seed with :func:`~wec_gym.evaluation.evaluate`: the same seeds, so the
    same waves, for all. A controller's ratio to the oracle is its load power divided by
    the oracle's on the same seed, averaged over the seeds.

    Parameters
    ----------
    controllers : mapping of str to Predictor or callable
        Name to controller. A :class:`~wec_gym.evaluation.Predictor` runs as it is; a
        callable without ``predict`` is a factory, called with the env config of each sea
        state (``factory(env_config) -> Predictor``), so that a baseline can build (and
        tune) itself for it; if what it builds has an ``env_config`` of its own (more
        observations), it runs on that, with the suite's sea and episode settings. A Predictor with an ``env_config`` attribute (a trained
        policy, see :func:`agents.policies.load_policy`) runs on its own env config
        (observations, history, ``ctrl_dt``) with the suite's sea state and episode
        settings substituted (:meth:`BenchmarkSuite.env_config_for`); its plant must be
        the suite's. The names ``"oracle"`` and ``"tuned-constant"`` are taken.
    suite : str or BenchmarkSuite
        ``"quick"``, ``"full"`` (:data:`SUITES`) or a suite of one's own.
    progress : bool
        Show a progress bar of the (sea state, controller) runs.
    n_envs : int
        Sub-envs of each evaluation (see :func:`~wec_gym.evaluation.evaluate`).
    trace : bool
        Record a 60 s window of the best trained policy, the best controller, the
        ceiling and the oracle on the suite's ``trace_sea_state`` (for
        :func:`write_report`).
    ceiling : str, optional
        The name, among ``controllers``, of a non-causal reference (the clairvoyant
        preview of :mod:`agents.preview`): every row then also reports the share of the
        oracle-to-ceiling gap it closes (:meth:`BenchmarkResult.gap_closed`), and the
        ceiling is never the "best controller".

    Returns
    -------
    BenchmarkResult

    Raises
    ------
    ValueError
        If ``suite`` is an unknown name, ``controllers`` is empty or uses a reference
        name, ``ceiling`` is not one of them, or a controller's plant differs from the
        suite's.
    TypeError
        If ``controllers`` is not a mapping, or a controller has no ``predict`` and is not
        a factory (or its factory returns no Predictor).
    """
    from . import __version__

    suite = _resolve_suite(suite)
    checked = _check_controllers(controllers)
    if ceiling is not None and ceiling not in checked:
        raise ValueError(
            f"ceiling must be the name of one of the controllers {list(checked)}; got {ceiling!r}"
        )
    own = {name: _own_env_config(name, c) for name, c in checked.items()}
    for name, cfg in own.items():
        if cfg is not None and not _same_plant(cfg, suite.env_config):
            raise ValueError(
                f"controllers[{name!r}] was made for another converter (env_config.config) "
                f"than the suite's; the oracle of suite {suite.name!r} is computed for the "
                "suite's env_config.config"
            )
    meta: dict[str, dict[str, Any]] = {
        ref: {"kind": "reference", "type": "constant", "run_dir": None, "own_env_config": False}
        for ref in REFERENCES
    }
    for name, c in checked.items():
        run_dir = getattr(c, "run_dir", None)
        meta[name] = {
            "kind": "predictor" if callable(getattr(c, "predict", None)) else "factory",
            "type": type(c).__name__,
            "run_dir": None if run_dir is None else str(run_dir),
            "own_env_config": own[name] is not None,
        }
    t_start = time.perf_counter()
    rows: list[BenchmarkRow] = []
    references: dict[str, ReferenceLoads] = {}
    built: dict[tuple[str, str], tuple[Predictor, EnvConfig]] = {}
    bar = _progress(len(suite.sea_states) * (len(checked) + len(REFERENCES)), progress)
    try:
        for sea in suite.sea_states:
            bar.set_postfix_str(f"{sea.name}: references")
            t0 = time.perf_counter()
            ref = references[sea.name] = reference_loads(suite, sea, n_envs=n_envs)
            cfg = suite.env_config_for(sea)
            oracle_power: NDArray[np.float64] | None = None
            for ref_name, r in (
                (ORACLE, ref.oracle_resistance),
                (TUNED_CONSTANT, ref.tuned_resistance),
            ):
                controller = _ConstantResistance(r, cfg.resistance_range)
                built[(sea.name, ref_name)] = (controller, cfg)
                evaluation = evaluate(controller, cfg, suite.seeds, n_envs=n_envs)
                if oracle_power is None:
                    oracle_power = _oracle_power(evaluation, sea.name)
                rows.append(
                    BenchmarkRow(
                        sea.name, ref_name, evaluation,
                        _ratio(evaluation, oracle_power), time.perf_counter() - t0, r,
                    )
                )  # fmt: skip
                t0 = time.perf_counter()
                bar.update(1)
            assert oracle_power is not None
            for name, c in checked.items():
                bar.set_postfix_str(f"{sea.name}: {name}")
                t0 = time.perf_counter()
                run_cfg = suite.env_config_for(sea, own[name])
                predictor = _build(name, c, run_cfg)
                made_for = _own_env_config(name, predictor)
                if made_for is not None and made_for != run_cfg:
                    # a factory's controller observing more: its env, the suite's waves
                    if not _same_plant(made_for, suite.env_config):
                        raise ValueError(
                            f"controllers[{name!r}] built a controller for another converter "
                            "(env_config.config) than the suite's"
                        )
                    run_cfg = suite.env_config_for(sea, made_for)
                built[(sea.name, name)] = (predictor, run_cfg)
                evaluation = evaluate(predictor, run_cfg, suite.seeds, n_envs=n_envs)
                rows.append(
                    BenchmarkRow(
                        sea.name, name, evaluation, _ratio(evaluation, oracle_power),
                        time.perf_counter() - t0,
                    )
                )  # fmt: skip
                bar.update(1)
    finally:
        bar.close()
    result = BenchmarkResult(
        suite=suite,
        rows=tuple(rows),
        references=references,
        controllers=meta,
        ceiling=ceiling,
        wall_time=0.0,
        package_version=__version__,
    )
    traces: list[Trace] = []
    if trace:
        # the best trained policy on the traced sea, the best controller overall, the oracle
        sea_name = suite.trace_sea_state
        policies = [n for n, cfg in own.items() if cfg is not None]
        best_policy = max(
            policies, key=lambda n: result.row(sea_name, n).summary()["ratio_to_oracle"],
            default=None,
        )  # fmt: skip
        names = list(
            dict.fromkeys(n for n in (best_policy, result.best_controller(), ceiling, ORACLE) if n)
        )
        seed = suite.seeds[0]
        for name in names:
            predictor, run_cfg = built[(sea_name, name)]
            traces.append(_record_trace(name, sea_name, predictor, run_cfg, seed))
    return dataclasses.replace(
        result, traces=tuple(traces), wall_time=time.perf_counter() - t_start
    )


def _oracle_power(evaluation: EvaluationResult, sea: str) -> NDArray[np.float64]:
    power = evaluation.mean_load_power
    if not np.all(power > 0.0):
        raise RuntimeError(
            f"the oracle delivered no load power on sea state {sea!r} for some seed "
            f"({power.tolist()} W): the ratio to the oracle is undefined"
        )
    return power


def _ratio(evaluation: EvaluationResult, oracle_power: NDArray[np.float64]) -> NDArray[np.float64]:
    ratio = np.asarray(evaluation.mean_load_power / oracle_power, dtype=np.float64)
    ratio.setflags(write=False)
    return ratio


def _record_trace(
    name: str, sea: str, controller: Predictor, env_config: EnvConfig, seed: int
) -> Trace:
    """Step one episode as ``evaluate`` does and keep a window of at most 60 s."""
    env: Any = wrap_for(controller, WaveToWireEnv(env_config=env_config))
    steps = env_config.episode_steps
    window = min(steps, max(1, round(TRACE_WINDOW / env_config.ctrl_dt)))
    first = min(round(TRACE_START / env_config.ctrl_dt), steps - window)
    columns: list[list[float]] = [[] for _ in range(5)]
    try:
        obs, _ = env.reset(seed=seed)
        state: Any = None
        start = np.ones(1, dtype=bool)
        for k in range(first + window):
            action, state = controller.predict(
                obs, state=state, episode_start=start, deterministic=True
            )
            start = np.zeros(1, dtype=bool)
            obs, _, _, _, info = env.step(action)
            if k >= first:
                values = env.unwrapped.simulator.state()
                for column, value in zip(
                    columns,
                    (
                        info["time"],
                        info["resistance"],
                        values["velocity"],
                        info["mean_load_power"],
                        values["eta"],
                    ),
                    strict=True,
                ):
                    column.append(float(value))
    finally:
        env.close()
    arrays = [np.array(c, dtype=np.float64) for c in columns]
    return Trace(name, sea, int(seed), *arrays)


# ---------------------------------------------------------------------------- report
def _oracle_waves(ref: ReferenceLoads) -> str:
    """What the oracle was tuned on, for the tables."""
    if not ref.oracle_seeds:
        return "the wave at phase 0"
    return "seeds " + ", ".join(str(s) for s in ref.oracle_seeds)


def _percent(x: float) -> str:
    return f"{100.0 * x:+.2f} %"


def _summary_lines(result: BenchmarkResult) -> list[str]:
    """The report's summary, written from the numbers."""
    lines: list[str] = []
    n = len(result.suite.seeds)
    names = [c for c in result.controller_names if c not in REFERENCES and c != result.ceiling]
    for sea in result.suite.sea_states:
        tuned = result.row(sea.name, TUNED_CONSTANT).summary()
        parts = [
            f"- **{sea.name}** ({sea.label()}): the best constant for these very episodes "
            f"gives {_percent(tuned['ratio_to_oracle'] - 1.0)} over the oracle (seed spread "
            f"{100 * tuned['ratio_std']:.2f} %)"
            + (", below it only by the search's tolerance" if tuned["ratio_to_oracle"] < 1 else "")
        ]
        winners, losers = [], []
        for name in names:
            row = result.row(sea.name, name)
            s = row.summary()
            above = int(np.sum(row.ratio > 1.0))
            margin = s["ratio_to_oracle"] - 1.0
            # a gain smaller than two standard errors of the seed mean is not a clear win
            clear = margin > 2.0 * s["ratio_std"] / math.sqrt(n) if n > 1 else margin > 0.0
            gap = result.gap_closed(sea.name, name)
            text = (
                f"{name} {_percent(margin)} (std {100 * s['ratio_std']:.2f} % over {n} seeds, "
                f"above the oracle on {above} of {n}"
                + ("" if math.isnan(gap) else f"; {100 * gap:.0f} % of the gap to the ceiling")
                + ")"
            )
            if margin > 0.0:
                winners.append(text + ("" if clear else ", within the seed spread"))
            else:
                losers.append(text)
        if winners:
            parts.append("; beat the oracle: " + "; ".join(winners))
        else:
            parts.append("; no controller beat the oracle")
        if losers:
            parts.append("; below it: " + "; ".join(losers))
        if result.ceiling is not None:
            top = result.row(sea.name, result.ceiling).summary()
            parts.append(
                f"; the ceiling, {result.ceiling}, reaches {_percent(top['ratio_to_oracle'] - 1)}"
            )
        lines.append("".join(parts) + ".")
    best = result.best_controller()
    if best is not None:
        ratio = result.mean_ratio(best)
        beaten = sum(
            result.row(sea, best).summary()["ratio_to_oracle"] > 1.0
            for sea in result.sea_state_names
        )
        lines.insert(
            0,
            f"Best controller by the mean ratio to the oracle over the "
            f"{len(result.sea_state_names)} sea states: **{best}**, {ratio:.4f} "
            f"({_percent(ratio - 1.0)}); it is above the oracle on {beaten} of "
            f"{len(result.sea_state_names)} sea states.\n",
        )
    return lines


def _ceiling_lines(result: BenchmarkResult) -> list[str]:
    name = result.ceiling
    return [
        f"Ceiling: **{name}** is a non-causal reference that no device can run: it knows "
        "the whole future wave and the plant's exact state, and at every control interval "
        "applies the first resistance of the best plan it finds by looking ahead on copies "
        "of the plant (`agents.preview`; `docs/preview_convergence.md` shows how its "
        "figure converges in horizon, candidate grid, sweeps and look-ahead step). "
        "**gap closed** is the share of the gap between the oracle and this "
        "ceiling that a row closes, `(r - 1) / (r_ceiling - 1)` with `r` the mean ratio to "
        "the oracle: 0 at the oracle, 1 at the ceiling. The ceiling is not a proof of "
        "optimality: a better plan may exist beyond its horizon, grid and sweeps.",
        "",
    ]


def _yardstick_lines(result: BenchmarkResult, sea: BenchmarkSeaState) -> list[str]:
    bounds = yardstick(result.suite, sea)
    if bounds is None:
        return []
    lines = [
        "",
        "Linear frequency-domain yardstick of this buoy in this wave (from the shipped "
        f"hydrodynamics): the best passive linear damper (c = {bounds.optimal_damping:.4g} "
        f"N s/m) absorbs **{bounds.passive_damper / 1e3:.3f} kW**; complex-conjugate "
        f"control, which needs a reactive PTO, {bounds.complex_conjugate / 1e3:.3f} kW. "
        "Each controller's mechanical power (PTO work per second) beside them:",
        "",
        "| controller | P_mech [kW] | / passive damper bound [-] | / complex-conjugate bound [-] |",
        "|---|---|---|---|",
    ]
    for name in result.controller_names:
        p = result.row(sea.name, name).summary()["mean_mechanical_power_kw"] * 1e3
        lines.append(
            f"| {name} | {p / 1e3:.3f} | {p / bounds.passive_damper:.3f} | "
            f"{p / bounds.complex_conjugate:.3f} |"
        )
    return lines


def _markdown_table(result: BenchmarkResult, sea: str) -> list[str]:
    columns = result._columns()
    headers = ["controller"] + [f"{h} [{u}]" for _, h, u, _ in columns]
    lines = ["| " + " | ".join(headers) + " |", "|" + "|".join("---" for _ in headers) + "|"]
    for name in result.controller_names:
        s = result._figures(sea, name)
        cells = [name] + [fmt.format(s[key]) for key, _, _, fmt in columns]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def _figure_ratio(result: BenchmarkResult, path: Path) -> Path:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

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


def _figure_traces(result: BenchmarkResult, path: Path) -> Path:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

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


def write_report(
    result: BenchmarkResult, output_dir: str | Path, *, reading: str | None = None
) -> dict[str, Path]:
    """Write the benchmark report: Markdown, JSON, CSV and PNG figures.

    Files (in ``output_dir``, made if missing): ``benchmark.md`` (how the references are
    made, the summary, one table per sea state, the figures and links to the learning
    curves of trained policies), ``benchmark.json`` (:meth:`BenchmarkResult.to_json`),
    ``benchmark.csv`` (:meth:`BenchmarkResult.to_csv`), ``ratio_to_oracle.png`` (bars
    of the ratio per sea state and controller) and, when the result holds traces,
    ``time_series.png`` (resistance, velocity and load power of the best trained policy
    and the best controller beside the oracle). The figures are drawn on their own Agg canvas: the user's
    matplotlib backend and pyplot state are left alone.

    Parameters
    ----------
    result : BenchmarkResult
        What :func:`run` returned.
    output_dir : str or Path
        Directory of the report.
    reading : str, optional
        A written interpretation (Markdown) placed after the summary as "Reading".

    Returns
    -------
    dict of str to Path
        The written files by kind: ``"markdown"``, ``"json"``, ``"csv"``, ``"ratio_figure"``
        and ``"time_series_figure"`` (when drawn).
    """
    if not isinstance(result, BenchmarkResult):
        raise TypeError(f"result must be a BenchmarkResult; got {type(result).__name__}")
    if not isinstance(output_dir, (str, os.PathLike)):
        raise TypeError(f"output_dir must be a path; got {type(output_dir).__name__}")
    out = Path(output_dir)
    if out.exists() and not out.is_dir():
        raise ValueError(f"output_dir must be a directory; got the file {str(out)!r}")
    out.mkdir(parents=True, exist_ok=True)
    files: dict[str, Path] = {}
    files["json"] = out / "benchmark.json"
    result.to_json(files["json"])
    files["csv"] = out / "benchmark.csv"
    result.to_csv(files["csv"])
    files["ratio_figure"] = _figure_ratio(result, out / "ratio_to_oracle.png")
    if result.traces:
        files["time_series_figure"] = _figure_traces(result, out / "time_series.png")
    files["markdown"] = out / "benchmark.md"
    files["markdown"].write_text(_markdown(result, out, files, reading), encoding="utf-8")
    return files


def _markdown(
    result: BenchmarkResult, out: Path, files: dict[str, Path], reading: str | None = None
) -> str:
    suite = result.suite
    seeds = ", ".join(str(s) for s in suite.seeds)
    oracle_seeds = ", ".join(str(s) for s in suite.oracle_seeds)
    lines = [
        f"# Benchmark: suite `{suite.name}`",
        "",
        suite.description,
        "",
        f"Evaluation seeds {seeds} (one episode each per sea state and controller: every "
        f"controller meets the same waves); {suite.episode_duration:g} s episodes after "
        f"{suite.warmup:g} s of warm-up; wec-gym {result.package_version}; run time "
        f"{result.wall_time:.1f} s.",
        "",
        "References: **oracle** is the golden-section optimum of a constant resistance "
        f"(the seed study's method) on other realisations of the sea state (seeds "
        f"{oracle_seeds}; a regular wave has one, at phase 0), held on the evaluation "
        "episodes; every ratio is a controller's "
        "load power divided by the oracle's on the same seed, then averaged over the seeds "
        "(the oracle's is exactly 1). **tuned-constant** is the same search on the "
        "evaluation episodes themselves: no constant resistance does better on these waves, "
        "so a controller's gain over the oracle is adaptive control only where it also "
        "exceeds tuned-constant. With a drifting sea the oracle is tuned for the sea at the "
        "start of the episode.",
        "",
        *(_ceiling_lines(result) if result.ceiling is not None else []),
        "## Summary",
        "",
        *_summary_lines(result),
        "",
        *(["## Reading", "", reading.strip(), ""] if reading else []),
        "## Results per sea state",
        "",
        "P_load: mean load power and its standard deviation over the seeds; ratio: to the "
        "oracle, per seed then mean (std over the seeds); P_mech: mean PTO power; "
        "efficiency: load energy / PTO work; peak/mean: largest control-interval load power "
        "over the episode mean; max stroke: largest |heave| at the control instants; "
        "decisions/s: controller calls per second of wall-clock time.",
    ]
    for sea in suite.sea_states:
        ref = result.references[sea.name]
        about = f"{sea.description[:1].upper()}{sea.description[1:]}. " if sea.description else ""
        lines += [
            "",
            f"### {sea.name}",
            "",
            f"{sea.label()}. {about}Oracle R = {ref.oracle_resistance:.4g} Ω (tuned on "
            f"{_oracle_waves(ref)}), tuned constant "
            f"R = {ref.tuned_resistance:.4g} Ω.",
            "",
            *_markdown_table(result, sea.name),
            *_yardstick_lines(result, sea),
        ]
    lines += ["", "## Figures", "", f"![ratio to the oracle]({files['ratio_figure'].name})"]
    if "time_series_figure" in files:
        names = " and ".join(f"`{t.controller}`" for t in result.traces)
        lines += [
            "",
            f"A window of {names} on `{result.traces[0].sea_state}` (seed "
            f"{result.traces[0].seed}):",
            "",
            f"![time series]({files['time_series_figure'].name})",
        ]
    curves = []
    for name, info in result.controllers.items():
        run_dir = info.get("run_dir")
        if run_dir and (Path(run_dir) / "learning_curve.png").is_file():
            target = Path(os.path.relpath(Path(run_dir) / "learning_curve.png", out))
            curves.append(f"- [{name}]({target.as_posix()})")
    if curves:
        lines += ["", "## Learning curves", "", *curves]
    return "\n".join(lines) + "\n"
