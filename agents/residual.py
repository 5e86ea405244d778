"""Residual control: a learned policy corrects the action of a hand-made law.

The controller acts on

.. math::

    a = \\mathrm{clip}\\bigl(a_\\mathrm{law} + s\\, a_\\mathrm{policy},\\; -1,\\; 1\\bigr),

where ``a_law`` is the base law's action (the load resistance on the env's log scale,
:func:`~wec_gym.envs.resistance_to_action`), ``a_policy`` in [-1, 1] is the policy's
correction and ``s`` the largest correction (``scale``, in action units: 0.5 is a factor
``(R_max / R_min) ** 0.25`` on the resistance). A policy that outputs zero is the law,
so training starts from the law's score rather than from nothing.

The policy sees the env's observation with the base's features appended (all causal:
they are made from the observations up to now): the law's own action, for the blind law
its running sea-state estimate, and, if asked (``forecast_steps``), a forecast of the
wave elevation over the coming control intervals by an autoregressive model fitted on
the elevation observed so far (:class:`ElevationForecast`). :class:`ResidualLaw` holds the base and the
composition and serves both sides: :class:`training.residual_env.ResidualVecEnv` during
training and :class:`agents.policies.RLPolicy` when the policy acts, so the two cannot
drift apart. A residual policy's ``config.json`` records the base under ``"residual"``
(:meth:`ResidualLaw.to_dict`), and :func:`agents.policies.load_policy` rebuilds it.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from wec_gym.control import episode_memories
from wec_gym.envs import OBSERVABLES, EnvConfig
from wec_gym.physics.checks import require_integer, require_real

from .base import BatchPredictor, observed_index, require_env_config
from .predictive import fit_autoregression, forecast_autoregression
from .wave_by_wave import EstimatedLawMemory, EstimatedWaveByWaveAgent, WaveByWaveAgent

__all__ = [
    "RESIDUAL_BASES",
    "ElevationForecast",
    "ForecastMemory",
    "ResidualLaw",
    "ResidualMemory",
]

#: The laws a policy can correct, by the name ``config.json`` records.
RESIDUAL_BASES = ("wave-by-wave", "wave-by-wave-estimated")
#: Scales of the estimate features: Hs [m] and Tp [s] are divided by these.
_HS_SCALE, _TP_SCALE = 2.0, 10.0


class ResidualMemory(NamedTuple):
    """What a residual law remembers of one env's episode.

    Attributes
    ----------
    law : object
        The base law's memory.
    forecast : ForecastMemory or None
        The elevation forecast's memory (``None`` without a forecast).
    """

    law: Any
    forecast: ForecastMemory | None


class ForecastMemory(NamedTuple):
    """What :class:`ElevationForecast` remembers of one env's episode.

    Attributes
    ----------
    record : tuple of float
        The elevation samples of the fitting window, oldest first [m].
    coefficients : tuple of float
        The AR model in force (empty before the first fit).
    since_fit : int
        Samples taken since the last fit [-].
    """

    record: tuple[float, ...]
    coefficients: tuple[float, ...]
    since_fit: int


class ElevationForecast:
    """Causal forecast of the wave elevation over the coming control intervals.

    The newest elevation sample of each observation (one per control interval) joins a
    record of at most ``window`` seconds; once it holds more than ``2 * order + 1``
    samples, an AR(``order``) model is fitted to it by least squares
    (:func:`agents.predictive.fit_autoregression`) and refitted every ``refit_every``
    seconds; every observation then gets the model's forecast of the elevation 1 to
    ``steps`` control intervals ahead (:func:`agents.predictive.forecast_autoregression`)
    and a flag, 1 once a model is in force. Before the first fit the forecasts are 0.

    Parameters
    ----------
    env_config : EnvConfig
        The env; it must observe ``"eta"``; its ``ctrl_dt`` spaces the samples [s].
    steps : int
        Control intervals forecast [-], 1 to 20.
    order : int
        Lags of the AR model [-].
    window : float
        Length of the fitting record [s].
    refit_every : float
        Time between fits [s].
    """

    def __init__(
        self,
        env_config: EnvConfig,
        steps: int = 6,
        order: int = 40,
        window: float = 300.0,
        refit_every: float = 30.0,
    ) -> None:
        cfg = require_env_config(env_config, "ElevationForecast")
        self.eta_index = observed_index(cfg, "eta", "ElevationForecast")
        self.eta_scale = OBSERVABLES["eta"].scale
        self.ctrl_dt = cfg.ctrl_dt
        self.steps = require_integer("steps", steps, 1, 20)
        self.order = require_integer("order", order, 1, 200)
        window = require_real("window", window, 1.0, 3600.0, "s")
        self.window = max(round(window / cfg.ctrl_dt), 2 * self.order + 2)
        refit = require_real("refit_every", refit_every, 0.0, 3600.0, "s")
        self.refit_every = max(1, round(refit / cfg.ctrl_dt))

    @property
    def n_features(self) -> int:
        """The forecasts and the flag."""
        return self.steps + 1

    def bounds(self) -> tuple[list[float], list[float]]:
        """Bounds of the features (forecasts in the elevation's scale, the flag)."""
        low, high = OBSERVABLES["eta"].low, OBSERVABLES["eta"].high
        return [low] * self.steps + [0.0], [high] * self.steps + [1.0]

    def to_dict(self) -> dict[str, Any]:
        """The settings, in seconds: JSON-ready."""
        return {
            "steps": self.steps, "order": self.order, "window": self.window * self.ctrl_dt,
            "refit_every": self.refit_every * self.ctrl_dt,
        }  # fmt: skip

    def initial_memory(self) -> ForecastMemory:
        """An empty record and no model."""
        return ForecastMemory((), (), 0)

    def observe(
        self, observation: NDArray[np.float64], memory: ForecastMemory
    ) -> tuple[list[float], ForecastMemory]:
        """Take the elevation sample; the features and the memory after it."""
        sample = float(observation[self.eta_index]) * self.eta_scale
        record = (*memory.record, sample)[-self.window :]
        coefficients, since = memory.coefficients, memory.since_fit + 1
        if len(record) > 2 * self.order + 1 and (not coefficients or since >= self.refit_every):
            fitted = fit_autoregression(np.array(record), self.order)
            if np.all(np.isfinite(fitted)):
                coefficients, since = tuple(float(a) for a in fitted), 0
        if not coefficients:
            return [0.0] * self.steps + [0.0], ForecastMemory(record, coefficients, since)
        # the model reads only its last `order` samples
        latest = np.array(record[-self.order :])
        future = forecast_autoregression(latest, np.array(coefficients), self.steps)
        low, high = OBSERVABLES["eta"].low, OBSERVABLES["eta"].high
        values = [min(max(v / self.eta_scale, low), high) for v in future]
        return [*values, 1.0], ForecastMemory(record, coefficients, since)


class ResidualLaw:
    """A base law and the correction a policy adds to its action.

    Build one with :meth:`from_dict` (``{"base": name, "scale": s, ...}``, the form
    ``config.json`` and the training YAML hold).

    Parameters
    ----------
    base : WaveByWaveAgent or EstimatedWaveByWaveAgent
        The law corrected (the told wave-by-wave law tuned for one sea state, or the
        blind law that estimates the sea state).
    scale : float
        Largest correction, in (0, 2] action units [-].
    forecast : ElevationForecast, optional
        Forecast features appended after the law's.

    Attributes
    ----------
    n_features : int
        Entries appended to the env's observation: the law's action, then for the blind
        law its estimate ``Hs_e / 2 m``, ``Tp_e / 10 s`` and whether an estimate is in
        force (0 or 1; before the first, the estimate entries are 0), then the
        forecast's features if there is one.
    """

    def __init__(
        self,
        base: WaveByWaveAgent | EstimatedWaveByWaveAgent,
        scale: float = 0.5,
        forecast: ElevationForecast | None = None,
    ):
        if not isinstance(base, (WaveByWaveAgent, EstimatedWaveByWaveAgent)):
            raise TypeError(
                "base must be a WaveByWaveAgent or an EstimatedWaveByWaveAgent; got "
                f"{type(base).__name__}"
            )
        self.base: BatchPredictor[Any] = base
        if isinstance(scale, (str, bytes, bool, np.bool_)):
            raise TypeError(f"scale must be a real number in (0, 2] action units; got {scale!r}")
        self.scale = require_real("scale", scale, 1e-6, 2.0, "[-] (action units)")
        self.env_config: EnvConfig = base.env_config
        self.estimates = isinstance(base, EstimatedWaveByWaveAgent)
        if forecast is not None and not isinstance(forecast, ElevationForecast):
            raise TypeError(f"forecast must be an ElevationForecast or None; got {forecast!r}")
        self.forecast = forecast
        self.n_law_features = 4 if self.estimates else 1
        self.n_features = self.n_law_features + (0 if forecast is None else forecast.n_features)

    def __repr__(self) -> str:
        return f"ResidualLaw(base={self.base!r}, scale={self.scale:g})"

    # ------------------------------------------------------------------ plain data
    def to_dict(self) -> dict[str, Any]:
        """``{"base": name, "scale": s, ...the base's settings, "forecast": {...}}``:
        JSON-ready (``forecast`` only when the features hold one)."""
        out = self._law_dict()
        if self.forecast is not None:
            out["forecast"] = self.forecast.to_dict()
        return out

    def _law_dict(self) -> dict[str, Any]:
        base = self.base
        if isinstance(base, WaveByWaveAgent):
            return {
                "base": "wave-by-wave", "scale": self.scale, "R0": base.R0, "k": base.k,
                "phi": base.phi, "peak_frequency": base.peak_frequency,
            }  # fmt: skip
        assert isinstance(base, EstimatedWaveByWaveAgent)
        estimator, dt = base.estimator, base.env_config.ctrl_dt
        return {
            "base": "wave-by-wave-estimated", "scale": self.scale,
            "window": estimator.window * dt, "min_window": estimator.min_window * dt,
            "update_every": estimator.update_every * dt,
            "initial_resistance": base.initial_resistance,
        }  # fmt: skip

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], env_config: EnvConfig) -> ResidualLaw:
        """The residual law of :meth:`to_dict`'s output, on ``env_config``.

        Parameters
        ----------
        data : mapping
            ``base`` (one of :data:`RESIDUAL_BASES`), ``scale`` [-], and the base's
            arguments: ``R0`` [ohm], ``k`` [-], ``phi`` [rad] and optionally
            ``peak_frequency`` [rad/s] for ``"wave-by-wave"``; optionally ``window``,
            ``min_window``, ``update_every`` [s] and ``initial_resistance`` [ohm] for
            ``"wave-by-wave-estimated"``; and optionally ``forecast``, the settings of
            an :class:`ElevationForecast` whose features are appended.
        env_config : EnvConfig
            The env the policy acts in.
        """
        if not isinstance(data, Mapping):
            raise TypeError(f"residual must be a mapping with 'base'; got {data!r}")
        cfg = require_env_config(env_config, "ResidualLaw")
        settings = dict(data)
        name = settings.pop("base", None)
        scale = settings.pop("scale", 0.5)
        forecast_settings = settings.pop("forecast", None)
        allowed = {
            "wave-by-wave": {"R0", "k", "phi", "peak_frequency"},
            "wave-by-wave-estimated": {"window", "min_window", "update_every",
                                       "initial_resistance"},
        }  # fmt: skip
        if name not in allowed:
            raise ValueError(f"residual base must be one of {RESIDUAL_BASES}; got {name!r}")
        unknown = sorted(set(settings) - allowed[name])
        if unknown:
            raise ValueError(
                f"residual settings {unknown} are not arguments of the {name!r} base; it takes "
                f"{sorted(allowed[name])}"
            )
        if name == "wave-by-wave":
            missing = sorted({"R0", "k", "phi"} - set(settings))
            if missing:
                raise ValueError(
                    f"residual base 'wave-by-wave' needs the tuned {missing} "
                    "(training tunes them when the YAML gives none)"
                )
            base: WaveByWaveAgent | EstimatedWaveByWaveAgent = WaveByWaveAgent(
                env_config=cfg, **settings
            )
        else:
            base = EstimatedWaveByWaveAgent(cfg, **settings)
        if forecast_settings is None:
            return cls(base, scale)
        if not isinstance(forecast_settings, Mapping):
            raise TypeError(
                f"residual forecast must be a mapping of ElevationForecast settings; got "
                f"{forecast_settings!r}"
            )
        return cls(base, scale, ElevationForecast(cfg, **forecast_settings))

    # ------------------------------------------------------------------ features
    def feature_bounds(self) -> tuple[NDArray[np.float32], NDArray[np.float32]]:
        """Lower and upper bounds of the appended features."""
        if self.estimates:
            low, high = [-1.0, 0.0, 0.0, 0.0], [1.0, 10.0, 10.0, 1.0]
        else:
            low, high = [-1.0], [1.0]
        if self.forecast is not None:
            f_low, f_high = self.forecast.bounds()
            low, high = low + f_low, high + f_high
        return np.array(low, dtype=np.float32), np.array(high, dtype=np.float32)

    def _law_features(self, base_action: float, memory: Any) -> list[float]:
        if not self.estimates:
            return [base_action]
        assert isinstance(memory, EstimatedLawMemory)
        if not memory.estimates:
            return [base_action, 0.0, 0.0, 0.0]
        hs, tp = memory.estimates[-1]
        return [base_action, min(hs / _HS_SCALE, 10.0), min(tp / _TP_SCALE, 10.0), 1.0]

    def initial_memory(self) -> ResidualMemory:
        """The law's memory and the forecast's at the start of an episode."""
        forecast = None if self.forecast is None else self.forecast.initial_memory()
        return ResidualMemory(self.base.initial_memory(), forecast)

    def _one(
        self, observation: NDArray[np.float64], memory: ResidualMemory
    ) -> tuple[float, list[float], ResidualMemory]:
        action, law = self.base.act(observation, memory.law)
        features = self._law_features(action, law)
        forecast = memory.forecast
        if self.forecast is not None:
            assert forecast is not None
            values, forecast = self.forecast.observe(observation, forecast)
            features.extend(values)
        return action, features, ResidualMemory(law, forecast)

    def observe(
        self,
        observation: NDArray[Any],
        memories: tuple[ResidualMemory, ...] | None,
        episode_start: NDArray[np.bool_] | None,
    ) -> tuple[NDArray[np.float32], NDArray[np.float32], tuple[ResidualMemory, ...]]:
        """The law on a batch of observations, and what the policy sees.

        Parameters
        ----------
        observation : ndarray, shape (n_envs, n_obs)
            The env's observations.
        memories : tuple of ResidualMemory, or None
            The memory of each env from the previous call (``None``: all start afresh).
        episode_start : ndarray of bool, shape (n_envs,), optional
            Where an episode starts (that env's memory starts afresh).

        Returns
        -------
        augmented : ndarray of float32, shape (n_envs, n_obs + n_features)
            The observation with the features appended.
        base_action : ndarray of float32, shape (n_envs,)
            The law's action [-].
        memories : tuple of ResidualMemory
            The memory of each env, for the next call.
        """
        obs = np.asarray(observation, dtype=np.float32)
        if obs.ndim != 2:
            raise ValueError(f"observation must be a batch (2-D); got shape {obs.shape}")
        n = obs.shape[0]
        memories_now = episode_memories(memories, episode_start, n, self.initial_memory)
        rows = obs.astype(np.float64)
        out = np.empty((n, obs.shape[1] + self.n_features), dtype=np.float32)
        out[:, : obs.shape[1]] = obs
        base_action = np.empty(n, dtype=np.float32)
        new: list[ResidualMemory] = []
        for i in range(n):
            base_action[i], features, memory = self._one(rows[i], memories_now[i])
            out[i, obs.shape[1] :] = features
            new.append(memory)
        return out, base_action, tuple(new)

    def augment_one(
        self, observation: NDArray[Any], memory: ResidualMemory
    ) -> NDArray[np.float32]:
        """What the policy would see of one observation, the memory left as it was (the
        last observation of an episode, for bootstrapping)."""
        obs = np.asarray(observation, dtype=np.float32).reshape(-1)
        _, features, _ = self._one(obs.astype(np.float64), memory)
        return np.concatenate([obs, np.array(features, np.float32)])

    def compose(self, base_action: NDArray[Any], correction: NDArray[Any]) -> NDArray[np.float32]:
        """``clip(base_action + scale * clip(correction, -1, 1), -1, 1)``, shape (n, 1).

        A non-finite correction is refused (it would become a NaN resistance).
        """
        base = np.asarray(base_action, dtype=np.float64).reshape(-1, 1)
        fix = np.asarray(correction, dtype=np.float64).reshape(-1, 1)
        if fix.shape != base.shape:
            raise ValueError(
                f"correction must hold one action per env ({base.shape[0]}); got shape "
                f"{np.shape(correction)}"
            )
        if not np.all(np.isfinite(fix)):
            raise ValueError(f"correction must be finite; got {fix.ravel()!r}")
        out = np.clip(base + self.scale * np.clip(fix, -1.0, 1.0), -1.0, 1.0)
        return out.astype(np.float32)
