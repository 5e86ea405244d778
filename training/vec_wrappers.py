"""Wrappers of the training envs: residual control and a reward scaled per sea state.

:class:`ResidualVecEnv` wraps the training envs (before ``VecNormalize``): the policy's
action ``a_policy`` becomes ``clip(a_law + scale * a_policy, -1, 1)`` and the
observation gets the law's features, both by the one :class:`agents.residual.ResidualLaw`
that also serves the trained policy when it acts (:class:`agents.policies.RLPolicy`).

:class:`SeaStateRewardScale` divides each reward by the square of its sea state's
significant wave height, so that a scatter's small seas weigh in training as its large
ones do (the wave power, and the load power a converter takes from it, grow as
``Hs ** 2``). The env's own reward stays the load energy; evaluations score that.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper

from agents.residual import ResidualLaw
from agents.wave_by_wave import WaveByWaveFactory
from wec_gym.envs import EnvConfig

__all__ = ["ResidualVecEnv", "SeaStateRewardScale", "residual_law"]


def residual_law(
    spec: Any, env_config: EnvConfig, tuning_config: EnvConfig | None = None
) -> ResidualLaw:
    """The residual law a training YAML's ``residual`` entry names, on ``env_config``.

    A ``"wave-by-wave"`` base given without its ``R0``, ``k`` and ``phi`` is tuned as
    the benchmark tunes its told law (:class:`agents.wave_by_wave.WaveByWaveFactory`:
    the training wave seeds 0 and 1, episodes cut to 300 s) on ``tuning_config`` (the
    validated plant the held-out evaluations use; default ``env_config``), which must
    have a single sea state.

    Parameters
    ----------
    spec : mapping
        ``{"base": name, "scale": s, ...}`` (:meth:`ResidualLaw.from_dict`).
    env_config : EnvConfig
        The training env.
    tuning_config : EnvConfig, optional
        Where a told law is tuned.
    """
    if not isinstance(spec, dict):
        raise ValueError(f"hyperparameter residual must be a mapping with 'base'; got {spec!r}")
    if spec.get("base") == "wave-by-wave" and not {"R0", "k", "phi"} & set(spec):
        law = WaveByWaveFactory()(env_config if tuning_config is None else tuning_config)
        spec = {**spec, "R0": law.R0, "k": law.k, "phi": law.phi}
    return ResidualLaw.from_dict(spec, env_config)


class ResidualVecEnv(VecEnvWrapper):
    """Training envs whose actions are corrections of a law's.

    Parameters
    ----------
    venv : VecEnv
        The training envs (observations of ``residual.env_config``'s layout).
    residual : ResidualLaw
        The law and the correction's scale.
    """

    def __init__(self, venv: VecEnv, residual: ResidualLaw) -> None:
        if not isinstance(residual, ResidualLaw):
            raise TypeError(f"residual must be a ResidualLaw; got {type(residual).__name__}")
        space = venv.observation_space
        assert isinstance(space, spaces.Box)
        size = residual.env_config.observation_layout.size
        if space.shape != (size,):
            raise ValueError(
                f"venv observes shape {space.shape}, but the residual law's env config has "
                f"{size} entries"
            )
        low, high = residual.feature_bounds()
        observation_space = spaces.Box(
            np.concatenate([space.low, low]), np.concatenate([space.high, high]),
            dtype=np.float32,
        )  # fmt: skip
        super().__init__(venv, observation_space=observation_space)
        self.residual = residual
        self._memories: tuple[Any, ...] | None = None
        self._base_action = np.zeros(venv.num_envs, dtype=np.float32)

    def reset(self) -> NDArray[np.float32]:
        """Reset the envs and the law's memory of each."""
        obs = self.venv.reset()
        assert isinstance(obs, np.ndarray)
        starts = np.ones(self.num_envs, dtype=bool)
        augmented, self._base_action, self._memories = self.residual.observe(obs, None, starts)
        return augmented

    def step_async(self, actions: NDArray[Any]) -> None:
        """Send the law's actions corrected by ``actions``."""
        self.venv.step_async(self.residual.compose(self._base_action, actions))

    def step_wait(self) -> Any:
        """Step; the law reads each new observation (afresh where an episode began)."""
        obs, rewards, dones, infos = self.venv.step_wait()
        assert self._memories is not None and isinstance(obs, np.ndarray)
        for i in np.flatnonzero(dones):
            terminal = infos[i].get("terminal_observation")
            if terminal is not None:
                infos[i]["terminal_observation"] = self.residual.augment_one(
                    terminal, self._memories[i]
                )
        augmented, self._base_action, self._memories = self.residual.observe(
            obs, self._memories, np.asarray(dones, dtype=bool)
        )
        return augmented, rewards, dones, infos


class SeaStateRewardScale(VecEnvWrapper):
    """Training rewards divided by ``(Hs / 1 m) ** 2`` of each step's sea state.

    Reads ``Hs`` [m] from each step's ``info`` (the v1 env puts it there); a step whose
    ``Hs`` is missing or not positive is an error, not a silent unscaled reward.

    Parameters
    ----------
    venv : VecEnv
        The training envs.
    """

    def __init__(self, venv: VecEnv) -> None:
        super().__init__(venv)

    def reset(self) -> Any:
        """Reset the envs."""
        return self.venv.reset()

    def step_wait(self) -> Any:
        """Step; each reward divided by its sea state's ``Hs ** 2``."""
        obs, rewards, dones, infos = self.venv.step_wait()
        hs = np.array([float(info.get("Hs", np.nan)) for info in infos])
        if not np.all(hs > 0.0):
            raise ValueError(
                f"SeaStateRewardScale needs each step's info['Hs'] > 0 m; got {hs.tolist()}"
            )
        return obs, np.asarray(rewards) / hs**2, dones, infos
