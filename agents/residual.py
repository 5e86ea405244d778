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
they are made from the observations up to now): the law's own action and, for the blind
law, its running sea-state estimate. :class:`ResidualLaw` holds the base and the
composition and serves both sides: :class:`training.residual_env.ResidualVecEnv` during
training and :class:`agents.policies.RLPolicy` when the policy acts, so the two cannot
drift apart. A residual policy's ``config.json`` records the base under ``"residual"``
(:meth:`ResidualLaw.to_dict`), and :func:`agents.policies.load_policy` rebuilds it.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from wec_gym.envs import EnvConfig
from wec_gym.physics.checks import require_real

from .base import BatchPredictor, require_env_config
from .wave_by_wave import EstimatedLawMemory, EstimatedWaveByWaveAgent, WaveByWaveAgent

__all__ = ["RESIDUAL_BASES", "ResidualLaw"]

#: The laws a policy can correct, by the name ``config.json`` records.
RESIDUAL_BASES = ("wave-by-wave", "wave-by-wave-estimated")
#: Scales of the estimate features: Hs [m] and Tp [s] are divided by these.
_HS_SCALE, _TP_SCALE = 2.0, 10.0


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

    Attributes
    ----------
    n_features : int
        Entries appended to the env's observation: the law's action, then for the blind
        law its estimate ``Hs_e / 2 m``, ``Tp_e / 10 s`` and whether an estimate is in
        force (0 or 1; before the first, the estimate entries are 0).
    """

    def __init__(self, base: WaveByWaveAgent | EstimatedWaveByWaveAgent, scale: float = 0.5):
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
        self.n_features = 4 if self.estimates else 1

    def __repr__(self) -> str:
        return f"ResidualLaw(base={self.base!r}, scale={self.scale:g})"

    # ------------------------------------------------------------------ plain data
    def to_dict(self) -> dict[str, Any]:
        """``{"base": name, "scale": s, ...the base's settings}``: JSON-ready."""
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
            ``"wave-by-wave-estimated"``.
        env_config : EnvConfig
            The env the policy acts in.
        """
        if not isinstance(data, Mapping):
            raise TypeError(f"residual must be a mapping with 'base'; got {data!r}")
        cfg = require_env_config(env_config, "ResidualLaw")
        settings = dict(data)
        name = settings.pop("base", None)
        scale = settings.pop("scale", 0.5)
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
        return cls(base, scale)

    # ------------------------------------------------------------------ features
    def feature_bounds(self) -> tuple[NDArray[np.float32], NDArray[np.float32]]:
        """Lower and upper bounds of the appended features."""
        if self.estimates:
            return (
                np.array([-1.0, 0.0, 0.0, 0.0], dtype=np.float32),
                np.array([1.0, 10.0, 10.0, 1.0], dtype=np.float32),
            )
        return np.array([-1.0], dtype=np.float32), np.array([1.0], dtype=np.float32)

    def _features(self, base_action: float, memory: Any) -> list[float]:
        if not self.estimates:
            return [base_action]
        assert isinstance(memory, EstimatedLawMemory)
        if not memory.estimates:
            return [base_action, 0.0, 0.0, 0.0]
        hs, tp = memory.estimates[-1]
        return [base_action, min(hs / _HS_SCALE, 10.0), min(tp / _TP_SCALE, 10.0), 1.0]

    def observe(
        self,
        observation: NDArray[Any],
        memories: tuple[Any, ...] | None,
        episode_start: NDArray[np.bool_] | None,
    ) -> tuple[NDArray[np.float32], NDArray[np.float32], tuple[Any, ...]]:
        """The law on a batch of observations, and what the policy sees.

        Parameters
        ----------
        observation : ndarray, shape (n_envs, n_obs)
            The env's observations.
        memories : tuple or None
            The law's memory of each env (``None``: all start afresh).
        episode_start : ndarray of bool, shape (n_envs,), optional
            Where an episode starts (that env's law memory starts afresh).

        Returns
        -------
        augmented : ndarray of float32, shape (n_envs, n_obs + n_features)
            The observation with the features appended.
        base_action : ndarray of float32, shape (n_envs,)
            The law's action [-].
        memories : tuple
            The law's memory of each env, for the next call.
        """
        obs = np.asarray(observation, dtype=np.float32)
        if obs.ndim != 2:
            raise ValueError(f"observation must be a batch (2-D); got shape {obs.shape}")
        actions, memories = self.base.predict(obs, memories, episode_start)
        base_action = np.asarray(actions, dtype=np.float32).reshape(-1)
        features = np.array(
            [self._features(float(a), m) for a, m in zip(base_action, memories, strict=True)],
            dtype=np.float32,
        )
        return np.concatenate([obs, features], axis=1), base_action, memories

    def augment_one(self, observation: NDArray[Any], memory: Any) -> NDArray[np.float32]:
        """What the policy would see of one observation, the memory left as it was (the
        last observation of an episode, for bootstrapping)."""
        obs = np.asarray(observation, dtype=np.float32).reshape(-1)
        action, after = self.base.act(obs.astype(np.float64), memory)
        return np.concatenate([obs, np.array(self._features(action, after), np.float32)])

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
