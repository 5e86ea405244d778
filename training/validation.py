"""The held-out episodes a training run's checkpoints are chosen on.

A run is validated on wave seeds no training episode uses (900 and up by default) and,
when it trains on a scatter of sea states, on every sea state of that scatter: each sea
state gets one episode, its wave seed taken in turn from the validation seeds, so that
the choice of checkpoint sees the whole scatter and not the few sea states a handful of
seeds would draw. Each episode is scored as its ratio of load power to the constant
resistance of the shipped optimal-load table for its sea state
(:class:`agents.tables.OptimalResistanceTable`, the golden-section optimum over a grid)
on the same wave, and the run keeps the checkpoint with the best mean ratio: large seas
do not outweigh small ones as they would in mean watts.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from wec_gym.envs import EnvConfig, SeaStateDistribution
from wec_gym.evaluation import Predictor, evaluate
from wec_gym.physics.checks import require_seeds

__all__ = ["ValidationSet"]


@dataclass(frozen=True)
class ValidationSet:
    """Validation episodes, each one sea state and one wave seed, with its yardstick.

    Parameters
    ----------
    env_configs : tuple of EnvConfig
        One env config per sea state validated on (a single sea state each).
    seeds : tuple of tuple of int
        The wave seeds of each env config's episodes.
    reference_power : tuple of ndarray
        Mean load power [W] of the table's constant resistance on each episode, in the
        order of ``seeds``.
    """

    env_configs: tuple[EnvConfig, ...]
    seeds: tuple[tuple[int, ...], ...]
    reference_power: tuple[NDArray[np.float64], ...]

    @classmethod
    def for_training(cls, env_config: EnvConfig, seeds: Sequence[int]) -> ValidationSet:
        """The validation set of a run trained on ``env_config``.

        Parameters
        ----------
        env_config : EnvConfig
            The env config the held-out evaluations run on (the validated plant).
        seeds : sequence of int
            Validation wave seeds: all of them for a single sea state; for a scatter,
            one per sea state, taken in turn.
        """
        from agents.baselines import ConstantLoadAgent
        from agents.tables import OptimalResistanceTable

        chosen = require_seeds("seeds", seeds)
        sea = env_config.sea_state
        configs: tuple[EnvConfig, ...]
        per_config: tuple[tuple[int, ...], ...]
        if isinstance(sea, SeaStateDistribution):
            configs = tuple(env_config.replace(sea_state=s) for s in sea.sea_states)
            per_config = tuple((chosen[i % len(chosen)],) for i in range(len(configs)))
        else:
            configs, per_config = (env_config,), (chosen,)
        table = OptimalResistanceTable.default()
        reference = []
        for cfg, episode_seeds in zip(configs, per_config, strict=True):
            state = cfg.sea_state
            assert not isinstance(state, SeaStateDistribution)
            agent = ConstantLoadAgent(table.resistance(state.Hs, state.Tp), cfg)
            reference.append(evaluate(agent, cfg, episode_seeds).mean_load_power)
        return cls(configs, per_config, tuple(reference))

    @property
    def n_episodes(self) -> int:
        """Validation episodes in all."""
        return sum(len(s) for s in self.seeds)

    def score(self, controller: Predictor) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Per episode: the controller's mean load power [W] and its ratio to the table's
        constant resistance on the same wave [-]."""
        powers, ratios = [], []
        for cfg, seeds, reference in zip(
            self.env_configs, self.seeds, self.reference_power, strict=True
        ):
            power = evaluate(controller, cfg, seeds).mean_load_power
            powers.append(power)
            ratios.append(power / reference)
        return np.concatenate(powers), np.concatenate(ratios)
