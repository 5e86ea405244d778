"""A predictive controller: the preview's plan search on a forecast of the coming wave.

:class:`PredictiveAgent` plans like the clairvoyant preview (:mod:`agents.preview`: the
best resistance plan over a horizon, found by coordinate descent on copies of the
coupled plant), but never reads the future. The excitation force of the coming
seconds comes from an autoregressive forecast of its past:

- the excitation force is sampled every ``sample_dt`` seconds over the last
  ``fit_window`` seconds (at least the ``order`` samples of the model, and never before
  the sea's start-up ramp is over);
- an AR(``order``) model, ``f[t] = sum_i a_i f[t - i]``, is fitted to it by least
  squares every ``refit_every`` seconds (:func:`fit_autoregression`);
- at every control interval the model is run forward over the plan's horizon
  (:func:`forecast_autoregression`), and a cubic spline through the newest samples
  and the forecast gives the force at the table's nodes after ``now``; the nodes up to
  ``now`` keep the past.

What it is told, honestly: the plant's full state (the radiation memory and the
circuit currents as well as the measured heave and velocity) and the excitation force
up to now, as an ideal state and excitation-force observer would estimate them from the
device's sensors. Its benchmark track is ``"observer"`` for that reason, between the
blind controllers (their own observation only) and those told the sea state. It is not
told the sea state, nor any future sample.
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import CubicSpline

from wec_gym.envs import EnvConfig
from wec_gym.physics.checks import require_in_range, require_integer
from wec_gym.physics.kernel_interface import SignalTable

from .preview import (
    DEFAULT_CANDIDATES,
    DEFAULT_INITIAL_SWEEPS,
    DEFAULT_SWEEPS,
    PlanningAgent,
    PreviewObservation,
)

__all__ = [
    "ForecastObservation",
    "PredictiveAgent",
    "fit_autoregression",
    "forecast_autoregression",
]

#: Default forecast settings: a 3 s horizon (the preview gains most of its margin within
#: 2-3 s), AR(40) on samples 0.25 s apart (10 s of memory), fitted on the last 300 s, refitted every
#: 30 s.
DEFAULT_HORIZON = 3.0
DEFAULT_ORDER = 40
DEFAULT_SAMPLE_DT = 0.25
DEFAULT_FIT_WINDOW = 300.0
DEFAULT_REFIT_EVERY = 30.0
#: Default error of the observed excitation force: white noise of 2 % of its standard
#: deviation (an assumption; without it the forecast of a sea made of a finite sum of
#: harmonics is all but exact, which no measured sea allows).
DEFAULT_NOISE = 0.02


def fit_autoregression(samples: NDArray[np.float64], order: int) -> NDArray[np.float64]:
    """Least-squares coefficients ``a`` of ``x[t] = sum_{i=1..order} a_i x[t - i]``.

    Parameters
    ----------
    samples : ndarray, shape (n,)
        Equally spaced samples, oldest first; ``n`` must exceed ``2 * order``.
    order : int
        Number of lags [-].

    Returns
    -------
    ndarray, shape (order,)
        ``a_1 .. a_order`` (``a_1`` weighs the newest sample).
    """
    x = np.asarray(samples, dtype=np.float64).reshape(-1)
    order = require_integer("order", order, 1, 1000)
    if x.size <= 2 * order:
        raise ValueError(
            f"samples must hold more than 2 * order = {2 * order} values; got {x.size}"
        )
    if not np.all(np.isfinite(x)):
        raise ValueError("samples must be finite")
    lags = np.lib.stride_tricks.sliding_window_view(x[:-1], order)[:, ::-1]
    coefficients, *_ = np.linalg.lstsq(lags, x[order:], rcond=None)
    return np.asarray(coefficients, dtype=np.float64)


def forecast_autoregression(
    samples: NDArray[np.float64], coefficients: NDArray[np.float64], steps: int
) -> NDArray[np.float64]:
    """The next ``steps`` samples of the AR model, each forecast fed back as a lag.

    Parameters
    ----------
    samples : ndarray
        The series so far, oldest first; at least ``len(coefficients)`` samples.
    coefficients : ndarray
        ``a_1 .. a_p`` of :func:`fit_autoregression`.
    steps : int
        Samples to forecast [-].

    Returns
    -------
    ndarray, shape (steps,)
    """
    a = np.asarray(coefficients, dtype=np.float64)
    history = list(np.asarray(samples, dtype=np.float64)[-a.size :][::-1])
    if len(history) < a.size:
        raise ValueError(f"samples must hold at least {a.size} values; got {len(history)}")
    out = np.empty(int(steps))
    for k in range(out.size):
        out[k] = float(np.dot(a, history[: a.size]))
        history.insert(0, out[k])
    return out


class ForecastObservation(PreviewObservation):
    """The preview's look-ahead, judged on a forecast of the excitation force.

    Everything is :class:`~agents.preview.PreviewObservation`'s except the force the
    plans are judged on after ``now`` (:meth:`planning_excitation`), which is forecast
    from its past (see the module docstring).

    Parameters
    ----------
    env : gymnasium.Env
        A :class:`~wec_gym.envs.WaveToWireEnv` (possibly wrapped).
    horizon : float
        Look-ahead [s].
    candidates, sweeps, initial_sweeps, lookahead_dt
        As for :class:`~agents.preview.PreviewObservation`.
    order : int
        Lags of the AR model [-].
    sample_dt : float
        Spacing of the force samples the model is fitted to [s].
    fit_window : float
        Length of the past the model is fitted on [s].
    refit_every : float
        Time between fits [s].
    noise : float
        Error of the observed excitation force, as a fraction of its standard deviation
        (white, one draw per sample, seeded by the episode's reset seed) [-].
    """

    def __init__(
        self,
        env: gym.Env[Any, Any],
        horizon: float = DEFAULT_HORIZON,
        candidates: Any = DEFAULT_CANDIDATES,
        sweeps: int = DEFAULT_SWEEPS,
        initial_sweeps: int = DEFAULT_INITIAL_SWEEPS,
        lookahead_dt: float | None = None,
        order: int = DEFAULT_ORDER,
        sample_dt: float = DEFAULT_SAMPLE_DT,
        fit_window: float = DEFAULT_FIT_WINDOW,
        refit_every: float = DEFAULT_REFIT_EVERY,
        noise: float = DEFAULT_NOISE,
    ) -> None:
        super().__init__(env, horizon, candidates, sweeps, initial_sweeps, lookahead_dt)
        self.noise = require_in_range("noise", noise, 0.0, 1.0, low_open=False, unit="[-]")
        self._rng = np.random.default_rng()
        self._noise: dict[int, float] = {}
        self.order = require_integer("order", order, 1, 200)
        self.sample_dt = require_in_range("sample_dt", sample_dt, 1e-3, 5.0, unit="s")
        self.fit_window = require_in_range("fit_window", fit_window, 1.0, 3600.0, unit="s")
        if self.fit_window < 2 * self.order * self.sample_dt:
            raise ValueError(
                f"fit_window must be at least 2 * order * sample_dt = "
                f"{2 * self.order * self.sample_dt:g} s; got {fit_window!r}"
            )
        self.refit_every = require_in_range(
            "refit_every", refit_every, 0.0, 3600.0, low_open=False, unit="s"
        )
        self._coefficients: NDArray[np.float64] | None = None
        self._fitted_at = -math.inf

    def reset(self, **kwargs: Any) -> tuple[NDArray[np.float32], dict[str, Any]]:
        self._coefficients, self._fitted_at = None, -math.inf
        seed = kwargs.get("seed")
        # the observer's error: one draw per sample time, fixed for the episode
        self._rng = np.random.default_rng(None if seed is None else [int(seed), 7])
        self._noise = {}
        return super().reset(**kwargs)

    def _observed(self, table: Any, times: NDArray[Any]) -> NDArray[np.float64]:
        """The excitation force an observer reports at ``times`` [N]: the true force plus
        white noise of ``noise`` times the force's standard deviation over the samples."""
        force = np.asarray(table(times), dtype=np.float64)
        if self.noise == 0.0:
            return force
        keys = np.round(times / self.sample_dt).astype(np.int64)
        for key in keys:
            if int(key) not in self._noise:
                self._noise[int(key)] = float(self._rng.standard_normal())
        draws = np.array([self._noise[int(key)] for key in keys])
        return force + self.noise * float(np.std(force)) * draws

    def planning_excitation(self, now: float, horizon: float) -> SignalTable:
        """The past excitation force up to ``now`` and its forecast over ``horizon`` [s]."""
        sim = self.plant.simulator
        assert sim is not None
        table = sim.excitation
        # the past the model sees: after the start-up ramp, at most fit_window long
        start = max(table.t0, now - self.fit_window, getattr(sim, "ramp_duration", 0.0))
        n_past = math.floor((now - start) / self.sample_dt + 1e-9) + 1
        if n_past <= 2 * self.order + 1:  # too little past yet: hold a forecast of zero
            past = np.zeros(2 * self.order + 2)
            coefficients = np.zeros(self.order)
        else:
            times = now - self.sample_dt * np.arange(n_past)[::-1]
            past = self._observed(table, times)
            if self._coefficients is None or now - self._fitted_at >= self.refit_every - 1e-9:
                self._coefficients = fit_autoregression(past, self.order)
                self._fitted_at = now
            coefficients = self._coefficients
        steps = math.ceil(horizon / self.sample_dt) + 2
        future = forecast_autoregression(past, coefficients, steps)
        keep = min(past.size, self.order)
        knots = self.sample_dt * np.arange(-keep + 1, steps + 1)
        spline = CubicSpline(knots, np.concatenate([past[-keep:], future]))
        h = table.h
        first = math.floor((now - table.t0) / h) - 1  # a node before now
        last = math.ceil((now + horizon - table.t0) / h) + 2
        nodes = table.t0 + h * np.arange(first, last + 1)
        past_nodes = nodes <= now + 1e-12
        value = np.where(past_nodes, 0.0, spline(nodes - now))
        slope = np.where(past_nodes, 0.0, spline(nodes - now, 1))
        inside = np.clip(np.arange(first, last + 1), 0, table.value.shape[0] - 1)
        value[past_nodes] = table.value[inside[past_nodes]]
        slope[past_nodes] = table.slope[inside[past_nodes]]
        return SignalTable(float(nodes[0]), float(h), value, slope)


class PredictiveAgent(PlanningAgent):
    """Plans on an autoregressive forecast of the excitation force (see the module).

    Runs in envs wrapped by :class:`ForecastObservation` (its ``env_wrapper``, which
    :func:`wec_gym.evaluation.evaluate` applies) and returns the planned action the
    wrapper appends to each observation.

    Parameters
    ----------
    env_config : EnvConfig, optional
        The env; default ``EnvConfig()``. Checked against the settings.
    horizon, candidates, sweeps, initial_sweeps, lookahead_dt, order, sample_dt, fit_window, \
refit_every, noise
        The settings of :class:`ForecastObservation`.
    """

    wrapper = ForecastObservation

    def __init__(
        self,
        env_config: EnvConfig | None = None,
        horizon: float = DEFAULT_HORIZON,
        candidates: Any = DEFAULT_CANDIDATES,
        sweeps: int = DEFAULT_SWEEPS,
        initial_sweeps: int = DEFAULT_INITIAL_SWEEPS,
        lookahead_dt: float | None = None,
        order: int = DEFAULT_ORDER,
        sample_dt: float = DEFAULT_SAMPLE_DT,
        fit_window: float = DEFAULT_FIT_WINDOW,
        refit_every: float = DEFAULT_REFIT_EVERY,
        noise: float = DEFAULT_NOISE,
    ) -> None:
        self._use_settings(
            env_config, horizon=horizon, candidates=candidates, sweeps=sweeps,
            initial_sweeps=initial_sweeps, lookahead_dt=lookahead_dt, order=order,
            sample_dt=sample_dt, fit_window=fit_window, refit_every=refit_every, noise=noise,
        )  # fmt: skip
