"""The held-out episodes checkpoints are chosen on: the whole scatter, scored as ratios."""

import numpy as np
import pytest

from agents.baselines import ConstantLoadAgent
from agents.tables import OptimalResistanceTable
from training.validation import ValidationSet
from wec_gym.envs import EnvConfig, SeaState, SeaStateDistribution
from wec_gym.evaluation import evaluate

SHORT = dict(warmup=10.0, episode_duration=20.0, ctrl_dt=0.5)


def test_a_scatter_is_validated_on_every_sea_state_with_the_seeds_in_turn():
    scatter = SeaStateDistribution.scatter(Hs=(0.5, 2.0), Tp=(5.0, 9.0))
    validation = ValidationSet.for_training(EnvConfig(sea_state=scatter, **SHORT), (900, 901, 902))
    assert [cfg.sea_state for cfg in validation.env_configs] == list(scatter.sea_states)
    assert validation.seeds == ((900,), (901,), (902,), (900,))
    assert validation.n_episodes == 4
    # each reference is the table's constant resistance on that episode's wave
    table = OptimalResistanceTable.default()
    for cfg, seeds, reference in zip(
        validation.env_configs, validation.seeds, validation.reference_power, strict=True
    ):
        sea = cfg.sea_state
        agent = ConstantLoadAgent(table.resistance(sea.Hs, sea.Tp), cfg)
        np.testing.assert_array_equal(evaluate(agent, cfg, seeds).mean_load_power, reference)


def test_a_single_sea_state_uses_every_seed_and_the_ratio_is_to_the_tables_constant():
    cfg = EnvConfig(sea_state=SeaState(Hs=0.8, Tp=7.85), **SHORT)
    validation = ValidationSet.for_training(cfg, (900, 901))
    assert validation.seeds == ((900, 901),)
    table_r = OptimalResistanceTable.default().resistance(0.8, 7.85)
    powers, ratios = validation.score(ConstantLoadAgent(table_r, cfg))
    np.testing.assert_array_equal(ratios, [1.0, 1.0])
    powers, ratios = validation.score(ConstantLoadAgent(4 * table_r, cfg))
    assert np.all(ratios < 1.0) and powers.shape == (2,)
    with pytest.raises(ValueError, match="seeds"):
        ValidationSet.for_training(cfg, ())
