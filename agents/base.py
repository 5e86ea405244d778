"""``BatchPredictor``: a controller written for one observation, run on batches.

A subclass says what the controller remembers at the start of an episode
(:meth:`BatchPredictor.initial_memory`) and what it does with one observation
(:meth:`BatchPredictor.act`); the base class gives it stable-baselines3's ``predict``
for one observation or a batch, with one memory per env carried in the returned
``state`` (never on the controller itself), so that one controller object can serve
any number of envs, in a vector env or one after another.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Generic, TypeVar

import numpy as np
from numpy.typing import NDArray

from wec_gym.control import require_env_config
from wec_gym.envs import EnvConfig, resistance_to_action
from wec_gym.evaluation import Predictor

__all__ = [
    "BatchPredictor",
    "Memory",
    "Predictor",
    "checked_action",
    "observed_index",
    "observed_sea_state",
    "require_env_config",
]

#: What a controller remembers of one env's episode.
Memory = TypeVar("Memory")


def checked_action(name: str, resistance: float, resistance_range: tuple[float, float]) -> float:
    """Action in [-1, 1] of a resistance, or a ``ValueError`` naming the parameter.

    Parameters
    ----------
    name : str
        The parameter the resistance came from.
    resistance : float
        Load resistance [ohm].
    resistance_range : (float, float)
        The env's ``(R_min, R_max)`` [ohm].
    """
    r_min, r_max = resistance_range
    try:
        r = float(resistance)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a resistance [ohm]; got {resistance!r}") from None
    if not (np.isfinite(r) and r_min * (1 - 1e-12) <= r <= r_max * (1 + 1e-12)):
        raise ValueError(
            f"{name} must be in the env's resistance range [{r_min:g}, {r_max:g}] ohm; "
            f"got {resistance!r}"
        )
    return resistance_to_action(r, r_min, r_max)


def observed_index(env_config: EnvConfig, name: str, owner: str) -> int:
    """Position in the observation of the newest sample of the signal ``name``.

    Parameters
    ----------
    env_config : EnvConfig
        The env config whose observation layout is read.
    name : str
        The observed signal, e.g. ``"velocity"``.
    owner : str
        The controller that reads it, for the message.

    Raises
    ------
    ValueError
        If ``env_config.observations`` does not hold ``name``.
    """
    if name not in env_config.observations:
        raise ValueError(
            f"{owner} reads {name!r} from the observation, but env_config.observations is "
            f"{env_config.observations}; add {name!r} to the observations"
        )
    return env_config.observation_layout.index(name, 0)


def observed_sea_state(
    observation: NDArray[np.float64], size: int, owner: str
) -> tuple[float, float]:
    """``(Hs [m], Tp [s])`` that :class:`~wec_gym.envs.SeaStateObservation` appends.

    Parameters
    ----------
    observation : ndarray
        One observation.
    size : int
        Its length with the sea state appended (the env config's layout size + 2).
    owner : str
        The controller, for the message.

    Raises
    ------
    ValueError
        If the observation is not ``size`` long (the wrapper is missing).
    """
    if observation.shape != (size,):
        raise ValueError(
            f"{owner} needs the observation with SeaStateObservation appended: {size} "
            f"entries for this env config; got {observation.shape[0]}"
        )
    return float(observation[-2]), float(observation[-1])


class BatchPredictor(ABC, Generic[Memory]):
    """Base of controllers that act on one observation at a time.

    Subclasses implement :meth:`initial_memory` and :meth:`act`; :meth:`predict`
    applies them to each row of a batch. The ``state`` that :meth:`predict` returns is
    a tuple with one memory per env; an env's memory starts afresh where
    ``episode_start`` is ``True`` and wherever ``state`` is ``None``.

    Attributes
    ----------
    observes_sea_state : bool
        Whether the controller must see the observation with
        :class:`~wec_gym.envs.SeaStateObservation` appended (see
        :class:`~wec_gym.evaluation.Predictor`).
    """

    observes_sea_state: bool = False

    @abstractmethod
    def initial_memory(self) -> Memory:
        """What the controller remembers at the start of an episode."""

    @abstractmethod
    def act(self, observation: NDArray[np.float64], memory: Memory) -> tuple[float, Memory]:
        """The action for one observation.

        Parameters
        ----------
        observation : ndarray of float64
            One observation, shape ``(n_obs,)``, in the env's layout (scaled signals).
        memory : Memory
            This env's memory from the previous call (or :meth:`initial_memory`). Return
            a new one rather than changing it in place.

        Returns
        -------
        action : float
            The load resistance on the env's log scale, in [-1, 1] [-].
        memory : Memory
            The memory for the next call.
        """

    def predict(
        self,
        observation: NDArray[np.float32],
        state: tuple[Memory, ...] | None = None,
        episode_start: NDArray[np.bool_] | None = None,
        deterministic: bool = True,
    ) -> tuple[NDArray[np.float32], tuple[Memory, ...]]:
        """Actions for one observation or a batch (stable-baselines3's signature).

        Parameters
        ----------
        observation : ndarray
            One observation, shape ``(n_obs,)``, or a batch, shape ``(n_envs, n_obs)``.
        state : tuple, optional
            The ``state`` returned by the previous call: one memory per env. ``None``
            starts every env afresh.
        episode_start : ndarray of bool, optional
            Shape ``(n_envs,)``: ``True`` where an episode starts (that env's memory
            starts afresh).
        deterministic : bool
            Unused: the baselines are deterministic.

        Returns
        -------
        action : ndarray of float32
            Shape ``(1,)`` for one observation, ``(n_envs, 1)`` for a batch, in [-1, 1].
        state : tuple
            One memory per env, for the next call.
        """
        obs = np.asarray(observation, dtype=np.float64)
        if obs.ndim not in (1, 2):
            raise ValueError(
                "observation must be one observation (1-D) or a batch (2-D); got shape "
                f"{obs.shape}"
            )
        rows = obs[None, :] if obs.ndim == 1 else obs
        n = rows.shape[0]
        if state is None:
            memories = [self.initial_memory() for _ in range(n)]
        elif isinstance(state, (tuple, list)) and len(state) == n:
            memories = list(state)
        else:
            size = len(state) if isinstance(state, (tuple, list)) else type(state).__name__
            raise ValueError(
                f"state must be None or the state of the previous predict call, one memory "
                f"per env ({n}); got {size}"
            )
        if episode_start is None:
            starts = np.zeros(n, dtype=bool)
        else:
            starts = np.asarray(episode_start, dtype=bool).reshape(-1)
            if starts.shape != (n,):
                raise ValueError(
                    f"episode_start must hold one flag per env ({n}); got shape "
                    f"{np.shape(episode_start)}"
                )
        actions = np.empty((n, 1), dtype=np.float32)
        for i in range(n):
            memory = self.initial_memory() if starts[i] else memories[i]
            actions[i, 0], memories[i] = self.act(rows[i], memory)
        return (actions[0] if obs.ndim == 1 else actions), tuple(memories)
