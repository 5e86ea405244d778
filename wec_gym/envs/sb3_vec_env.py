"""``WaveToWireVecEnv``: the batched env behind stable-baselines3's ``VecEnv`` API.

Imported on its own (``from wec_gym.envs.sb3_vec_env import WaveToWireVecEnv``) so that
``import wec_gym`` does not import stable-baselines3 and torch.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from numpy.typing import NDArray
from stable_baselines3.common.vec_env.base_vec_env import (
    VecEnv,
    VecEnvIndices,
    VecEnvObs,
    VecEnvStepReturn,
)

from .vector import WaveToWireVectorEnv

__all__ = ["WaveToWireVecEnv"]


class WaveToWireVecEnv(VecEnv):
    """stable-baselines3's ``VecEnv`` over a :class:`~wec_gym.envs.WaveToWireVectorEnv`.

    Behaves as ``DummyVecEnv`` of ``num_envs`` ``gymnasium.make`` envs, bit for bit: a
    sub-env whose episode ends is reset in the same step, its last observation in
    ``infos[i]["terminal_observation"]`` and the first of the next episode returned;
    ``infos[i]["TimeLimit.truncated"]`` says whether the time limit ended it; rewards are
    float32; ``reset_infos`` holds the resets' ``info``; seeds (:meth:`seed`) and options
    (:meth:`set_options`) apply at the next :meth:`reset`. ``get_attr``, ``set_attr`` and
    ``env_method`` reach the ``WaveToWireEnv`` sub-envs (see the vector env's notes).

    Parameters
    ----------
    vector_env : WaveToWireVectorEnv, optional
        The batched env; default one made from ``num_envs`` and ``kwargs``.
    num_envs : int
        Sub-envs when ``vector_env`` is not given.
    **kwargs
        Arguments of :class:`~wec_gym.envs.WaveToWireVectorEnv` (``env_config``, its
        fields, ``max_episode_steps``, ``num_threads``).
    """

    def __init__(
        self,
        vector_env: WaveToWireVectorEnv | None = None,
        num_envs: int = 8,
        **kwargs: Any,
    ) -> None:
        if vector_env is None:
            vector_env = WaveToWireVectorEnv(num_envs, **kwargs)
        elif kwargs:
            raise TypeError("give either vector_env or the arguments to make one, not both")
        if not isinstance(vector_env, WaveToWireVectorEnv):
            raise TypeError(
                f"vector_env must be a WaveToWireVectorEnv; got {type(vector_env).__name__}"
            )
        self.vector_env = vector_env
        self._everyone = np.ones(vector_env.num_envs, dtype=np.bool_)
        self._actions: NDArray[Any] | None = None
        super().__init__(
            vector_env.num_envs,
            vector_env.single_observation_space,
            vector_env.single_action_space,
        )

    def reset(self) -> VecEnvObs:
        """Reset every sub-env with the pending seeds and options; the first observations."""
        for i in range(self.num_envs):
            options = self._options[i] or None
            _, self.reset_infos[i] = self.vector_env.reset_env(i, self._seeds[i], options)
        self._reset_seeds()
        self._reset_options()
        return self.vector_env.observations

    def step_async(self, actions: np.ndarray) -> None:
        """Hold the actions for :meth:`step_wait`."""
        self._actions = actions

    def step_wait(self) -> VecEnvStepReturn:
        """Step every sub-env, resetting those whose episode ends."""
        if self._actions is None:
            raise RuntimeError("call step_async() before step_wait()")
        venv = self.vector_env
        rewards, truncations, info = venv.step_envs(self._actions, self._everyone)
        self._actions = None
        observations = venv.observations
        columns = [value.tolist() for value in info.values()]
        infos: list[dict[str, Any]] = [
            dict(zip(info, values, strict=True)) for values in zip(*columns, strict=True)
        ]
        dones = truncations.copy()  # no termination
        for i, done in enumerate(dones.tolist()):
            infos[i]["TimeLimit.truncated"] = done
        for i in np.flatnonzero(dones).tolist():
            infos[i]["terminal_observation"] = observations[i].copy()
            observations[i], self.reset_infos[i] = venv.reset_env(i)
        return observations, rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        """Close the sub-envs."""
        self.vector_env.close()

    def _sub_envs(self, indices: VecEnvIndices) -> list[gym.Env[Any, Any]]:
        return [self.vector_env.envs[i] for i in self._get_indices(indices)]

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """Attribute ``attr_name`` of the sub-envs."""
        return [getattr(env, attr_name) for env in self._sub_envs(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        """Set attribute ``attr_name`` of the sub-envs."""
        for env in self._sub_envs(indices):
            setattr(env, attr_name, value)

    def env_method(
        self,
        method_name: str,
        *method_args: Any,
        indices: VecEnvIndices = None,
        **method_kwargs: Any,
    ) -> list[Any]:
        """Call method ``method_name`` of the sub-envs."""
        return [
            getattr(env, method_name)(*method_args, **method_kwargs)
            for env in self._sub_envs(indices)
        ]

    def env_is_wrapped(
        self, wrapper_class: type[gym.Wrapper[Any, Any, Any, Any]], indices: VecEnvIndices = None
    ) -> list[bool]:
        """Whether the sub-envs are wrapped in ``wrapper_class`` (they are bare envs)."""
        from stable_baselines3.common.env_util import is_wrapped

        return [is_wrapped(env, wrapper_class) for env in self._sub_envs(indices)]

    def get_images(self) -> Sequence[np.ndarray | None]:
        """No frames: the batched env does not render."""
        return [None] * self.num_envs
