"""Wrappers of the environment."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

__all__ = ["SeaStateObservation"]

#: Bounds of the appended sea-state entries: Hs [m], Tp [s].
_SEA_STATE_LOW = np.array([0.0, 0.0], dtype=np.float32)
_SEA_STATE_HIGH = np.array([100.0, 100.0], dtype=np.float32)


class SeaStateObservation(gym.ObservationWrapper[NDArray[np.float32], Any, NDArray[np.float32]]):
    """Appends the episode's true sea state ``[Hs [m], Tp [s]]`` to the observation.

    For reference controllers that are told the sea state (the golden-section oracle),
    so that they run like any other policy, also in a vector env of subprocesses. The
    wrapped env must put the episode's ``"Hs"`` [m] and ``"Tp"`` [s] in ``info`` at
    reset and every step, as :class:`~wec_gym.envs.WaveToWireEnv` does.
    """

    def __init__(self, env: gym.Env[Any, Any]) -> None:
        super().__init__(env)
        space = env.observation_space
        assert isinstance(space, spaces.Box) and space.shape is not None
        self.observation_space = spaces.Box(
            np.concatenate([space.low, _SEA_STATE_LOW]),
            np.concatenate([space.high, _SEA_STATE_HIGH]),
            dtype=np.float32,
        )
        self._sea = np.zeros(2, dtype=np.float32)

    def reset(self, **kwargs: Any) -> tuple[NDArray[np.float32], dict[str, Any]]:
        obs, info = self.env.reset(**kwargs)
        self._remember(info)
        return self.observation(obs), info

    def step(self, action: Any) -> tuple[NDArray[np.float32], Any, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated, info = self.env.step(action)
        self._remember(info)
        return self.observation(obs), reward, terminated, truncated, info

    def _remember(self, info: dict[str, Any]) -> None:
        if "Hs" not in info or "Tp" not in info:
            raise KeyError(
                "SeaStateObservation needs info['Hs'] and info['Tp'] from the wrapped env"
            )
        self._sea = np.array([info["Hs"], info["Tp"]], dtype=np.float32)

    def observation(self, observation: NDArray[np.float32]) -> NDArray[np.float32]:
        return np.concatenate([observation, self._sea])
