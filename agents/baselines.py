"""Baseline load controllers with the stable-baselines3 ``predict`` interface.

Every controller answers ``predict(observation, state=None, episode_start=None,
deterministic=True) -> (action, state)`` for one observation or a batch, so that
``stable_baselines3.common.evaluation.evaluate_policy`` and the benchmarks treat RL
policies and baselines alike. Actions are the env's log-mapped resistance in [-1, 1].
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr
from numpy.typing import NDArray
from scipy.interpolate import RegularGridInterpolator

from wec_gym.envs import WaveToWireEnv, resistance_to_action
from wec_gym.optimize import golden_section_maximum, optimize_load
from wec_gym.physics.waves import IrregularWave, estimate_sea_state

__all__ = [
    "ConstantLoadAgent",
    "EstimatedSeaStateAgent",
    "OptimalResistanceTable",
    "SeaStateOracleAgent",
    "SwitchingLoadAgent",
    "tune_switching_agent",
]

Observation = NDArray[np.float32]

#: File name of the shipped optimal-load table (in ``wec_gym/data``).
DEFAULT_TABLE = "optimal_load_pierson-moskowitz.nc"


def _batch(observation: Observation) -> tuple[NDArray[np.float64], bool]:
    obs = np.asarray(observation, dtype=np.float64)
    return (obs[None, :], True) if obs.ndim == 1 else (obs, False)


def _actions(values: Sequence[float], single: bool) -> NDArray[np.float32]:
    out = np.asarray(values, dtype=np.float32).reshape(-1, 1)
    return out[0] if single else out


@dataclass(frozen=True)
class OptimalResistanceTable:
    """Optimal constant resistance over a grid of sea states (a sweep's result).

    Interpolates ``log R_opt`` bilinearly in ``(Hs, Tp)``; sea states outside the grid
    take the nearest edge.

    Parameters
    ----------
    dataset : xarray.Dataset
        With ``R_opt`` [ohm] over coordinates ``Hs`` [m] and ``Tp`` [s], as written by
        ``wec-gym sweep``.
    """

    dataset: xr.Dataset
    _interp: RegularGridInterpolator = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if "R_opt" not in self.dataset or set(self.dataset["R_opt"].dims) != {"Hs", "Tp"}:
            raise ValueError("dataset must hold R_opt over the dimensions (Hs, Tp)")
        r = self.dataset["R_opt"].transpose("Hs", "Tp").values
        if not np.all(np.isfinite(r) & (r > 0)):
            raise ValueError("R_opt must be finite and > 0 everywhere in the table")
        hs, tp = self.dataset["Hs"].values, self.dataset["Tp"].values
        grid_hs = hs if hs.size > 1 else np.array([hs[0], hs[0] + 1.0])
        grid_tp = tp if tp.size > 1 else np.array([tp[0], tp[0] + 1.0])
        values = np.log(r)
        values = np.repeat(values, 2, axis=0) if hs.size == 1 else values
        values = np.repeat(values, 2, axis=1) if tp.size == 1 else values
        object.__setattr__(self, "_interp", RegularGridInterpolator((grid_hs, grid_tp), values))

    @classmethod
    def from_netcdf(cls, path: str | Path) -> OptimalResistanceTable:
        """Read a sweep result."""
        with xr.open_dataset(path) as ds:
            return cls(ds.load())

    @classmethod
    def default(cls) -> OptimalResistanceTable:
        """The shipped sweep of the seed study's converter with Load A.

        Pierson-Moskowitz seas, Hs 0.5-3 m and Tp 4-12 s, two seeds of 600 s per sea
        state, written by ``wec-gym sweep --seeds 0 1``.
        """
        path = resources.files("wec_gym") / "data" / DEFAULT_TABLE
        with resources.as_file(path) as p:
            return cls.from_netcdf(p)

    def resistance(self, Hs: float, Tp: float) -> float:
        """Optimal constant resistance [ohm] for a sea state (Hs [m], Tp [s])."""
        grid = self._interp.grid
        h = float(np.clip(Hs, grid[0][0], grid[0][-1]))
        t = float(np.clip(Tp, grid[1][0], grid[1][-1]))
        return float(np.exp(self._interp([[h, t]])[0]))


class ConstantLoadAgent:
    """Holds one resistance: the seed study's passive operating mode.

    Parameters
    ----------
    resistance : float
        Load resistance [ohm].
    resistance_range : (float, float)
        The env's ``(R_min, R_max)`` [ohm].
    """

    def __init__(
        self, resistance: float, resistance_range: tuple[float, float] = (0.5, 50.0)
    ) -> None:
        self.resistance = float(resistance)
        self.action = resistance_to_action(self.resistance, *resistance_range)

    def predict(
        self,
        observation: Observation,
        state: Any = None,
        episode_start: NDArray[np.bool_] | None = None,
        deterministic: bool = True,
    ) -> tuple[NDArray[np.float32], Any]:
        """The constant action for each observation of the batch."""
        obs, single = _batch(observation)
        return _actions([self.action] * obs.shape[0], single), state


class SeaStateOracleAgent:
    """Told the episode's true sea state, holds the golden-section optimum for it.

    The upper bound of what the seed study's sea-state-by-sea-state method can give.

    Parameters
    ----------
    env : WaveToWireEnv or gymnasium.Env wrapping one
        The environment whose ``current_sea_state`` the oracle reads.
    table : OptimalResistanceTable, optional
        Sweep results; without one the optimum is computed on demand (and cached) by
        :func:`wec_gym.optimize.optimize_load`.
    duration : float
        Simulated time per evaluation of an on-demand search [s].
    seeds : sequence of int
        Wave seeds of an on-demand search.
    """

    def __init__(
        self,
        env: Any,
        table: OptimalResistanceTable | None = None,
        duration: float = 600.0,
        seeds: Sequence[int] = (0,),
    ) -> None:
        self.env: WaveToWireEnv = env.unwrapped
        self.table = table
        self.duration = float(duration)
        self.seeds = tuple(seeds)
        self._cache: dict[tuple[float, float, str], float] = {}

    def optimal_resistance(self, Hs: float, Tp: float, spectrum: str) -> float:
        """Golden-section optimum for a sea state [ohm]."""
        key = (Hs, Tp, spectrum)
        if key not in self._cache:
            if self.table is not None:
                r = self.table.resistance(Hs, Tp)
            else:
                wave = IrregularWave(Hs=Hs, Tp=Tp, spectrum=spectrum)  # type: ignore[arg-type]
                r = optimize_load(
                    self.env.config, wave, self.duration, bounds=(self.env.r_min, self.env.r_max),
                    seeds=self.seeds,
                ).R  # fmt: skip
            self._cache[key] = min(max(r, self.env.r_min), self.env.r_max)
        return self._cache[key]

    def predict(
        self,
        observation: Observation,
        state: Any = None,
        episode_start: NDArray[np.bool_] | None = None,
        deterministic: bool = True,
    ) -> tuple[NDArray[np.float32], Any]:
        """The optimum's action for the env's current sea state."""
        obs, single = _batch(observation)
        sea = self.env.current_sea_state
        if sea is None:
            raise RuntimeError("the environment has not been reset")
        action = self.env.action_of(self.optimal_resistance(sea.Hs, sea.Tp, sea.spectrum))
        return _actions([action] * obs.shape[0], single), state


class EstimatedSeaStateAgent:
    """Estimates Hs and Tp from the observed elevation and looks the optimum up.

    What a deployment of the seed study's method would do: no oracle, only the
    elevation signal over a sliding window (spectral moments, see
    :func:`wec_gym.physics.waves.estimate_sea_state`), then the sweep table. Until
    ``min_window`` seconds have been seen it holds ``initial_resistance``.

    Parameters
    ----------
    table : OptimalResistanceTable, optional
        Sweep results for the site; default the shipped table
        (:meth:`OptimalResistanceTable.default`).
    ctrl_dt : float
        The env's control interval (the spacing of the observed samples) [s].
    resistance_range : (float, float)
        The env's ``(R_min, R_max)`` [ohm].
    window : float
        Length of the sliding window [s].
    min_window : float
        Record length needed before the first estimate [s].
    update_every : float
        Time between estimates [s].
    elevation_index : int
        Position of the elevation in the observation (scaled by 1 m).
    spectrum : str
        Assumed spectrum shape of the site.
    initial_resistance : float, optional
        Resistance before the first estimate [ohm]; default the table's middle.
    """

    def __init__(
        self,
        table: OptimalResistanceTable | None = None,
        ctrl_dt: float = 0.25,
        resistance_range: tuple[float, float] = (0.5, 50.0),
        window: float = 600.0,
        min_window: float = 120.0,
        update_every: float = 30.0,
        elevation_index: int = 0,
        spectrum: str = "pierson-moskowitz",
        initial_resistance: float | None = None,
    ) -> None:
        self.table = OptimalResistanceTable.default() if table is None else table
        self.ctrl_dt = float(ctrl_dt)
        self.resistance_range = resistance_range
        self.window = round(window / ctrl_dt)
        self.min_window = round(min_window / ctrl_dt)
        self.update_every = max(1, round(update_every / ctrl_dt))
        self.elevation_index = int(elevation_index)
        self.spectrum = spectrum
        ds = self.table.dataset
        middle = float(np.exp(np.log(ds["R_opt"].values).mean()))
        self.initial_resistance = (
            middle if initial_resistance is None else float(initial_resistance)
        )
        self._records: list[list[float]] = []
        self._steps: list[int] = []
        self._resistance: list[float] = []
        self.estimates: list[tuple[float, float]] = []

    def _reset(self, n: int, index: int | None = None) -> None:
        while len(self._records) < n:
            self._records.append([])
            self._steps.append(0)
            self._resistance.append(self.initial_resistance)
        if index is not None:
            self._records[index] = []
            self._steps[index] = 0
            self._resistance[index] = self.initial_resistance

    def predict(
        self,
        observation: Observation,
        state: Any = None,
        episode_start: NDArray[np.bool_] | None = None,
        deterministic: bool = True,
    ) -> tuple[NDArray[np.float32], Any]:
        """Append the elevation sample, re-estimate when due, act on the table's optimum."""
        obs, single = _batch(observation)
        self._reset(obs.shape[0])
        actions = []
        for i, row in enumerate(obs):
            if episode_start is not None and bool(np.asarray(episode_start).reshape(-1)[i]):
                self._reset(obs.shape[0], i)
            record = self._records[i]
            record.append(float(row[self.elevation_index]))
            del record[: max(0, len(record) - self.window)]
            self._steps[i] += 1
            if len(record) >= self.min_window and self._steps[i] % self.update_every == 0:
                try:
                    hs, tp = estimate_sea_state(
                        np.array(record), self.ctrl_dt, spectrum=self.spectrum
                    )
                except ValueError:  # a flat record (calm water): keep the last resistance
                    pass
                else:
                    self.estimates.append((hs, tp))
                    self._resistance[i] = self.table.resistance(hs, tp)
            r = min(max(self._resistance[i], self.resistance_range[0]), self.resistance_range[1])
            actions.append(resistance_to_action(r, *self.resistance_range))
        return _actions(actions, single), state


class SwitchingLoadAgent:
    """Wave-by-wave heuristic: one resistance while the buoy speeds up, another as it slows.

    The sign of ``v a`` (velocity times acceleration, from two successive velocity
    samples) says whether the buoy's kinetic energy grows; a low resistance (strong
    electrical damping) in one phase and a high one in the other is the simplest
    phase-aware policy, and a physical benchmark for what an RL policy might learn.

    Parameters
    ----------
    r_accelerating : float
        Resistance while ``v a > 0`` [ohm].
    r_decelerating : float
        Resistance while ``v a <= 0`` [ohm].
    resistance_range : (float, float)
        The env's ``(R_min, R_max)`` [ohm].
    velocity_index : int
        Position of the velocity in the observation.
    """

    def __init__(
        self,
        r_accelerating: float,
        r_decelerating: float,
        resistance_range: tuple[float, float] = (0.5, 50.0),
        velocity_index: int = 1,
    ) -> None:
        self.r_accelerating = float(r_accelerating)
        self.r_decelerating = float(r_decelerating)
        self._actions = (
            resistance_to_action(self.r_decelerating, *resistance_range),
            resistance_to_action(self.r_accelerating, *resistance_range),
        )
        self.velocity_index = int(velocity_index)
        self._previous: list[float | None] = []

    def predict(
        self,
        observation: Observation,
        state: Any = None,
        episode_start: NDArray[np.bool_] | None = None,
        deterministic: bool = True,
    ) -> tuple[NDArray[np.float32], Any]:
        """Low or high resistance by the sign of velocity times acceleration."""
        obs, single = _batch(observation)
        while len(self._previous) < obs.shape[0]:
            self._previous.append(None)
        actions = []
        for i, row in enumerate(obs):
            if episode_start is not None and bool(np.asarray(episode_start).reshape(-1)[i]):
                self._previous[i] = None
            v = float(row[self.velocity_index])
            previous = self._previous[i]
            accelerating = previous is not None and v * (v - previous) > 0.0
            self._previous[i] = v
            actions.append(self._actions[int(accelerating)])
        return _actions(actions, single), state


def _episode_energy(env: WaveToWireEnv, agent: Any, seed: int) -> float:
    obs, _ = env.reset(seed=seed)
    energy = 0.0
    start = np.array([True])
    for _ in range(round(env.episode_duration / env.ctrl_dt)):
        action, _ = agent.predict(obs, episode_start=start)
        start = np.array([False])
        obs, _, _, _, info = env.step(action)
        energy += info["load_energy"]
    return energy


def tune_switching_agent(
    make_env: Callable[[], WaveToWireEnv],
    seeds: Sequence[int] = (0,),
    rounds: int = 2,
    tol: float = 0.05,
) -> tuple[SwitchingLoadAgent, list[tuple[float, float, float]]]:
    """Tune the two resistances of :class:`SwitchingLoadAgent` by golden-section search.

    Coordinate search: the same coarse-grid-plus-golden-section search as the constant
    load, on ``log R`` of one resistance at a time with the other held, for ``rounds``
    rounds; the objective is the mean load energy of full episodes on ``seeds`` (common
    random numbers).

    Returns
    -------
    (SwitchingLoadAgent, list of (R_accelerating, R_decelerating, mean power [W]))
    """
    env = make_env()
    lo, hi = math.log(env.r_min), math.log(env.r_max)
    params = [math.log(math.sqrt(env.r_min * env.r_max))] * 2
    history: list[tuple[float, float, float]] = []
    episode = env.episode_duration

    def mean_power(r_acc: float, r_dec: float) -> float:
        agent = SwitchingLoadAgent(r_acc, r_dec, (env.r_min, env.r_max))
        power = float(np.mean([_episode_energy(env, agent, s) for s in seeds])) / episode
        history.append((r_acc, r_dec, power))
        return power

    for _ in range(rounds):
        for k in range(2):

            def objective(log_r: float, k: int = k) -> float:
                trial = list(params)
                trial[k] = log_r
                return mean_power(math.exp(trial[0]), math.exp(trial[1]))

            params[k] = golden_section_maximum(objective, lo, hi, math.log1p(tol), n_grid=5).x
    return SwitchingLoadAgent(
        math.exp(params[0]), math.exp(params[1]), (env.r_min, env.r_max)
    ), history
