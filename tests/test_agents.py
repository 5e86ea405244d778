"""Baseline controllers: the sea-state estimator and full episodes under evaluate_policy."""

import numpy as np
import pytest
import xarray as xr
from stable_baselines3.common.evaluation import evaluate_policy

import wec_gym as wg
from agents import (
    ConstantLoadAgent,
    EstimatedSeaStateAgent,
    OptimalResistanceTable,
    SeaStateOracleAgent,
    SwitchingLoadAgent,
    tune_switching_agent,
)
from wec_gym.physics.waves import estimate_sea_state

FAST = dict(warmup=20.0, episode_duration=40.0)


@pytest.mark.parametrize("spectrum", ["pierson-moskowitz", "jonswap"])
@pytest.mark.parametrize(("Hs", "Tp"), [(0.8, 2 * np.pi / 0.8), (2.0, 6.0), (1.5, 10.0)])
def test_estimator_recovers_hs_and_tp_from_ten_minutes(spectrum, Hs, Tp):
    """Hs and Tp within 10 % from 600 s of elevation sampled every 0.25 s (seeds 0-4).

    10 minutes hold only 60-150 waves: the record's own variance scatters by a few per
    cent around Hs^2 / 16, which bounds any estimator of Hs.
    """
    t = np.arange(0.0, 600.0, 0.25)
    for seed in range(5):
        eta = (
            wg.IrregularWave(Hs=Hs, Tp=Tp, spectrum=spectrum, seed=seed).components().elevation(t)
        )
        hs, tp = estimate_sea_state(eta, 0.25, spectrum=spectrum)
        assert hs == pytest.approx(Hs, rel=0.10)
        assert tp == pytest.approx(Tp, rel=0.10)


def small_table():
    hs, tp = [0.5, 1.5], [5.0, 9.0]
    r = np.array([[2.0, 3.0], [2.5, 4.0]])
    return OptimalResistanceTable(
        xr.Dataset({"R_opt": (("Hs", "Tp"), r)}, coords={"Hs": hs, "Tp": tp})
    )


def test_table_interpolates_in_log_r_and_clamps():
    table = small_table()
    assert table.resistance(0.5, 5.0) == pytest.approx(2.0)
    assert table.resistance(1.0, 7.0) == pytest.approx(
        np.exp(np.mean(np.log([2.0, 3.0, 2.5, 4.0])))
    )
    assert table.resistance(10.0, 100.0) == pytest.approx(4.0)


def run_full_episode(agent, env):
    mean, _ = evaluate_policy(agent, env, n_eval_episodes=1, deterministic=True, warn=False)
    return mean


def test_constant_agent_full_episode():
    env = wg.WaveToWireEnv(**FAST)
    env = __import__("gymnasium").wrappers.TimeLimit(env, max_episode_steps=160)
    assert run_full_episode(ConstantLoadAgent(3.0), env) > 0


def test_oracle_agent_full_episode_with_table_and_on_demand():
    import gymnasium as gym

    env = gym.wrappers.TimeLimit(wg.WaveToWireEnv(**FAST), max_episode_steps=160)
    oracle = SeaStateOracleAgent(env, table=small_table())
    assert run_full_episode(oracle, env) > 0
    on_demand = SeaStateOracleAgent(env, duration=60.0)
    assert run_full_episode(on_demand, env) > 0
    assert len(on_demand._cache) == 1


def test_estimated_agent_full_episode_updates_its_estimate():
    import gymnasium as gym

    env = gym.wrappers.TimeLimit(
        wg.WaveToWireEnv(warmup=20.0, episode_duration=200.0), max_episode_steps=800
    )
    agent = EstimatedSeaStateAgent(small_table(), min_window=60.0, update_every=20.0)
    assert run_full_episode(agent, env) > 0
    assert len(agent.estimates) > 3
    hs, tp = agent.estimates[-1]
    assert hs == pytest.approx(0.8, rel=0.3) and tp == pytest.approx(7.85, rel=0.3)


def test_switching_agent_full_episode_and_tuning():
    import gymnasium as gym

    env = gym.wrappers.TimeLimit(wg.WaveToWireEnv(**FAST), max_episode_steps=160)
    assert run_full_episode(SwitchingLoadAgent(1.0, 10.0), env) > 0
    agent, history = tune_switching_agent(lambda: wg.WaveToWireEnv(warmup=20.0, episode_duration=20.0),
                                          rounds=1, tol=0.2)  # fmt: skip
    assert len(history) >= 8
    powers = {(round(a, 9), round(d, 9)): p for a, d, p in history}
    mid = round(np.sqrt(0.5 * 50.0), 9)
    tuned = powers[(round(agent.r_accelerating, 9), round(agent.r_decelerating, 9))]
    assert tuned >= powers[(mid, mid)]  # the search never ends worse than where it started


def test_agents_answer_batches():
    obs = np.zeros((3, 3), dtype=np.float32)
    action, _ = ConstantLoadAgent(5.0).predict(obs)
    assert action.shape == (3, 1)
    action, _ = SwitchingLoadAgent(1.0, 10.0).predict(obs, episode_start=np.ones(3, dtype=bool))
    assert action.shape == (3, 1)
    single, _ = ConstantLoadAgent(5.0).predict(obs[0])
    assert single.shape == (1,)


def test_estimated_agent_updates_on_schedule():
    """One estimate every update_every seconds once min_window is filled, window full or not."""
    rng = np.random.default_rng(0)
    for window in (500.0, 600.0):
        agent = EstimatedSeaStateAgent(
            small_table(), window=window, min_window=100.0, update_every=30.0
        )
        for _ in range(4000):  # 1000 s at 0.25 s
            agent.predict(np.array([rng.normal(0, 0.2), 0.0, 0.0], dtype=np.float32))
        assert len(agent.estimates) == pytest.approx((1000 - 100) / 30, abs=4)


def test_shipped_table_covers_the_default_grid():
    table = OptimalResistanceTable.default()
    ds = table.dataset
    assert list(ds["Hs"].values) == [0.5, 1.0, 1.5, 2.0, 2.5, 3.0]
    assert list(ds["Tp"].values) == [4.0, 6.0, 8.0, 10.0, 12.0]
    assert np.all((ds["R_opt"].values > 0.5) & (ds["R_opt"].values < 50.0))
    assert ds["P_opt"].attrs["units"] == "W"
    # the seed study's irregular sea state lies inside the grid
    assert 1.0 < table.resistance(0.8, 2 * np.pi / 0.8) < 10.0
