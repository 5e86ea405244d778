"""Controllers tuned per env config: the one factory base, its cache key and its episodes.

The benchmark builds each controller for the env config of the sea state it scores
(``factory(env_config) -> Predictor``). A tuned baseline (the switching heuristic, the
wave-by-wave law) tunes its parameters for that env config on training seeds, on
episodes cut to at most :data:`TUNING_DURATION`, once per env config:
:class:`TunedFactory` does the caching and the cutting, a subclass says how to tune
(:meth:`TunedFactory.tune`) and what to build from the tuned parameters
(:meth:`TunedFactory.build`).

The best constant resistance over env episodes, the first stage of the tuners, is
:func:`wec_gym.benchmark.best_constant_resistance` (also the benchmark's tuned constant).
"""

from __future__ import annotations

import json
import math
from abc import ABC, abstractmethod
from typing import Any, Generic, TypeVar

from wec_gym.control import Predictor
from wec_gym.envs import EnvConfig

__all__ = ["TUNING_DURATION", "TunedFactory", "tuning_env_config", "tuning_key"]

#: Longest tuning episode [s]: longer episodes are tuned on their first 300 s.
TUNING_DURATION = 300.0

#: The tuned parameters of one env config.
Parameters = TypeVar("Parameters")
#: The controller a factory builds.
Controller = TypeVar("Controller", bound=Predictor)


def tuning_key(env_config: EnvConfig) -> str:
    """A key of the env config for a tuning cache: its plain data as JSON, else its repr.

    Parameters
    ----------
    env_config : EnvConfig
        The env config the controller is tuned for.

    Returns
    -------
    str
        ``json.dumps(env_config.to_dict(), sort_keys=True)``, or ``repr(env_config)`` for
        an env config with no plain form (hydrodynamic data of one's own).
    """
    try:
        return json.dumps(env_config.to_dict(), sort_keys=True)
    except ValueError:
        return repr(env_config)


def tuning_env_config(env_config: EnvConfig, duration: float = TUNING_DURATION) -> EnvConfig:
    """The env config with its episode cut to at most ``duration``, in whole intervals.

    Parameters
    ----------
    env_config : EnvConfig
        The env config to tune for.
    duration : float
        Longest episode [s].

    Returns
    -------
    EnvConfig
        ``env_config`` with ``episode_duration`` the largest whole number of control
        intervals ``ctrl_dt`` within ``min(episode_duration, duration)`` (at least one).
    """
    longest = min(env_config.episode_duration, duration)
    steps = max(1, math.floor(longest / env_config.ctrl_dt + 1e-9))
    return env_config.replace(episode_duration=steps * env_config.ctrl_dt)


class TunedFactory(ABC, Generic[Parameters, Controller]):
    """Builds a controller tuned for each env config it is given, tuning each once.

    Calling the factory with an env config checks it (:meth:`check`), tunes the
    parameters on the env config with its episode cut to :attr:`tuning_duration`
    (:meth:`tune`, through :func:`tuning_env_config`) unless they are remembered under
    its :func:`tuning_key`, and builds the controller for the env config itself
    (:meth:`build`).

    Attributes
    ----------
    tuning_duration : float
        Longest tuning episode [s].
    tuned : dict of str to Parameters
        The tuned parameters by :func:`tuning_key` of the env config.
    """

    tuning_duration: float = TUNING_DURATION

    def __init__(self) -> None:
        self.tuned: dict[str, Parameters] = {}

    def check(self, env_config: Any) -> EnvConfig:
        """The env config to tune for, checked; by default ``env_config`` itself."""
        return env_config

    @abstractmethod
    def tune(self, env_config: EnvConfig) -> Parameters:
        """The tuned parameters for ``env_config`` (its episode already cut)."""

    @abstractmethod
    def build(self, parameters: Parameters, env_config: EnvConfig) -> Controller:
        """The controller with the tuned ``parameters`` for ``env_config``."""

    def __call__(self, env_config: EnvConfig) -> Controller:
        """The tuned controller for ``env_config``."""
        cfg = self.check(env_config)
        key = tuning_key(cfg)
        if key not in self.tuned:
            self.tuned[key] = self.tune(tuning_env_config(cfg, self.tuning_duration))
        return self.build(self.tuned[key], cfg)
