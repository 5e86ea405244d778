"""Baseline controllers: the batching base, the sea-state estimator and table, full episodes."""

import gymnasium as gym
import numpy as np
import pytest
import xarray as xr
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.vec_env import DummyVecEnv

import wec_gym as wg
from agents import (
    BatchPredictor,
    ConstantLoadAgent,
    EstimatedSeaStateAgent,
    EstimatorMemory,
    OptimalResistanceTable,
    SeaStateOracleAgent,
    SwitchingLoadAgent,
    tune_switching_agent,
)
from wec_gym.envs import EnvConfig, SeaStateObservation, WaveToWireEnv
from wec_gym.evaluation import Predictor, evaluate
from wec_gym.physics.waves import estimate_sea_state

#: Short episodes: 10 s of warm-up, 80 control steps.
FAST = EnvConfig(warmup=10.0, episode_duration=20.0)


def small_table():
    hs, tp = [0.5, 1.5], [5.0, 9.0]
    r = np.array([[2.0, 3.0], [2.5, 4.0]])
    return OptimalResistanceTable(
        xr.Dataset({"R_opt": (("Hs", "Tp"), r)}, coords={"Hs": hs, "Tp": tp})
    )


# ---------------------------------------------------------------------------- estimator, table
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


def test_table_interpolates_in_log_r_and_clamps():
    table = small_table()
    assert table.resistance(0.5, 5.0) == pytest.approx(2.0)
    assert table.resistance(1.0, 7.0) == pytest.approx(
        np.exp(np.mean(np.log([2.0, 3.0, 2.5, 4.0])))
    )
    assert table.resistance(10.0, 100.0) == pytest.approx(4.0)


def test_shipped_table_covers_the_default_grid():
    table = OptimalResistanceTable.default()
    ds = table.dataset
    assert list(ds["Hs"].values) == [0.5, 1.0, 1.5, 2.0, 2.5, 3.0]
    assert list(ds["Tp"].values) == [4.0, 6.0, 8.0, 10.0, 12.0]
    assert np.all((ds["R_opt"].values > 0.5) & (ds["R_opt"].values < 50.0))
    assert ds["P_opt"].attrs["units"] == "W"
    # the seed study's irregular sea state lies inside the grid
    assert 1.0 < table.resistance(0.8, 2 * np.pi / 0.8) < 10.0


# ---------------------------------------------------------------------------- the base class
class StepCounter(BatchPredictor[int]):
    """Counts the observations of its episode; acts on the count."""

    def initial_memory(self) -> int:
        return 0

    def act(self, observation, memory):
        return 0.01 * (memory + 1) + 0.0 * observation[0], memory + 1


def test_base_keeps_one_memory_per_env_in_state_and_resets_on_episode_start():
    agent = StepCounter()
    obs = np.zeros((3, 3), dtype=np.float32)
    action, state = agent.predict(obs)
    assert action.shape == (3, 1) and action.dtype == np.float32
    assert state == (1, 1, 1)
    action, state = agent.predict(obs, state, episode_start=np.array([False, True, False]))
    assert state == (2, 1, 2)
    np.testing.assert_array_equal(action[:, 0], np.float32([0.02, 0.01, 0.02]))
    _, again = agent.predict(obs, state)
    assert again == (3, 2, 3) and state == (2, 1, 2)  # the old state is left as it was
    _, fresh = agent.predict(obs, None, episode_start=np.zeros(3, dtype=bool))
    assert fresh == (1, 1, 1)  # no memory on the controller itself
    assert isinstance(agent, Predictor) and not agent.observes_sea_state


def test_base_answers_single_observations_like_batch_rows():
    """A batch of n envs gives each env the actions it would get alone."""
    env = WaveToWireEnv(env_config=FAST)
    obs, _ = env.reset(seed=0)
    rows = []
    for _ in range(12):
        obs, *_ = env.step(np.array([0.0], dtype=np.float32))
        rows.append(obs)
    trajectories = np.array([rows, rows[::-1], rows[3:] + rows[:3]])  # 3 envs, 12 steps
    agent = SwitchingLoadAgent(1.0, 10.0, FAST)
    batch_state, single_states = None, [None] * 3
    for t in range(12):
        start = np.full(3, t == 0)
        batch, batch_state = agent.predict(trajectories[:, t], batch_state, start)
        for i in range(3):
            single, single_states[i] = agent.predict(
                trajectories[i, t], single_states[i], start[i : i + 1]
            )
            assert single.shape == (1,)
            assert single[0] == batch[i, 0]
    assert batch_state == tuple(s[0] for s in single_states)


def test_base_rejects_a_state_or_episode_start_of_another_batch():
    agent = StepCounter()
    obs = np.zeros((2, 3), dtype=np.float32)
    with pytest.raises(ValueError, match="state"):
        agent.predict(obs, state=(0, 0, 0))
    with pytest.raises(ValueError, match="episode_start"):
        agent.predict(obs, episode_start=np.ones(3, dtype=bool))
    with pytest.raises(ValueError, match="observation"):
        agent.predict(np.zeros((1, 2, 3)))


# ---------------------------------------------------------------------------- construction
def test_baselines_need_the_signals_they_read():
    no_velocity = EnvConfig(observations=("eta", "dc_voltage"))
    with pytest.raises(ValueError, match=r"SwitchingLoadAgent reads 'velocity'"):
        SwitchingLoadAgent(1.0, 10.0, no_velocity)
    with pytest.raises(ValueError, match=r"tune_switching_agent reads 'velocity'"):
        tune_switching_agent(no_velocity)
    with pytest.raises(ValueError, match=r"EstimatedSeaStateAgent reads 'eta'"):
        EstimatedSeaStateAgent(EnvConfig(observations=("velocity",)), small_table())
    oracle = SeaStateOracleAgent(FAST, table=small_table())
    with pytest.raises(ValueError, match="SeaStateObservation"):
        oracle.predict(np.zeros(3, dtype=np.float32))  # the sea state is not appended


def test_baselines_check_their_arguments():
    with pytest.raises(ValueError, match=r"r_accelerating .*\[0.5, 50\] ohm"):
        SwitchingLoadAgent(100.0, 10.0)
    with pytest.raises(ValueError, match="resistance"):
        ConstantLoadAgent(0.1)
    with pytest.raises(ValueError, match="resistance_range"):
        ConstantLoadAgent(3.0, (5.0, 1.0))
    with pytest.raises(TypeError, match=r"env_config.*env.unwrapped.env_config"):
        SeaStateOracleAgent(WaveToWireEnv(env_config=FAST))
    with pytest.raises(ValueError, match="min_window"):
        EstimatedSeaStateAgent(FAST, small_table(), window=100.0, min_window=200.0)
    with pytest.raises(ValueError, match="initial_resistance"):
        EstimatedSeaStateAgent(FAST, small_table(), initial_resistance=1e3)


def test_constant_agent_takes_the_range_of_its_env():
    narrow = FAST.replace(resistance_range=(1.0, 9.0))
    assert ConstantLoadAgent(3.0, narrow).action == pytest.approx(0.0)
    assert ConstantLoadAgent(3.0, (1.0, 9.0)).action == pytest.approx(0.0)
    assert ConstantLoadAgent(np.sqrt(0.5 * 50.0)).action == pytest.approx(0.0)


# ---------------------------------------------------------------------------- full episodes
def baselines(env_config):
    table = OptimalResistanceTable.default()
    return {
        "constant": ConstantLoadAgent(3.0, env_config),
        "switching": SwitchingLoadAgent(1.0, 10.0, env_config),
        "estimated": EstimatedSeaStateAgent(
            env_config, table, window=15.0, min_window=5.0, update_every=2.0
        ),
        "oracle": SeaStateOracleAgent(env_config, table=table),
    }


def test_baselines_give_the_same_powers_in_subprocesses_with_a_longer_history():
    """Each baseline reads the newest samples by name and keeps its memory per env in
    state: four lagged samples and two subprocesses change nothing (exactly)."""
    seeds = [0, 1, 2]
    single = FAST
    stacked = FAST.replace(history=4)
    reference = {name: evaluate(a, single, seeds) for name, a in baselines(single).items()}
    for name, agent in baselines(stacked).items():
        result = evaluate(agent, stacked, seeds, n_envs=2, vec_env="subproc")
        assert result.seeds == (0, 1, 2)
        np.testing.assert_array_equal(
            result.mean_load_power, reference[name].mean_load_power, err_msg=name
        )
        np.testing.assert_array_equal(
            result.mean_mechanical_power, reference[name].mean_mechanical_power, err_msg=name
        )
    powers = {name: r.mean_load_power for name, r in reference.items()}
    assert all(np.all(p > 0) for p in powers.values())
    assert not np.array_equal(powers["constant"], powers["switching"])


def test_oracle_with_a_table_holds_the_table_optimum_of_the_true_sea_state():
    table = small_table()
    cfg = FAST.replace(sea_state=wg.SeaState(Hs=1.0, Tp=7.0))
    oracle = SeaStateOracleAgent(cfg, table=table)
    assert oracle.observes_sea_state
    env = SeaStateObservation(WaveToWireEnv(env_config=cfg))
    obs, _ = env.reset(seed=0)
    action, state = oracle.predict(obs)
    _, _, _, _, info = env.step(action)
    assert info["resistance"] == pytest.approx(
        table.resistance(1.0, 7.0), rel=1e-6
    )  # float32 action
    assert state == (None,)


def test_oracle_on_demand_searches_once_per_sea_state():
    oracle = SeaStateOracleAgent(FAST, duration=60.0)
    result = evaluate(oracle, FAST, [0, 1])
    assert np.all(result.mean_load_power > 0)
    assert len(oracle._cache) == 1
    (r,) = oracle._cache.values()
    assert 0.5 <= r <= 50.0


def test_estimated_agent_full_episode_updates_its_estimate():
    cfg = EnvConfig(warmup=20.0, episode_duration=200.0)
    agent = EstimatedSeaStateAgent(cfg, small_table(), min_window=60.0, update_every=20.0)
    env = WaveToWireEnv(env_config=cfg)
    obs, _ = env.reset(seed=0)
    state, start = None, np.array([True])
    for _ in range(cfg.episode_steps):
        action, state = agent.predict(obs, state, start)
        start = np.array([False])
        obs, *_ = env.step(action)
    (memory,) = state
    assert isinstance(memory, EstimatorMemory)
    assert len(memory.estimates) > 3
    hs, tp = memory.estimates[-1]
    assert hs == pytest.approx(0.8, rel=0.3) and tp == pytest.approx(7.85, rel=0.3)
    assert memory.resistance == pytest.approx(small_table().resistance(hs, tp))


def test_estimated_agent_updates_on_schedule():
    """One estimate every update_every seconds once min_window is filled, window full or not."""
    rng = np.random.default_rng(0)
    for window in (500.0, 600.0):
        agent = EstimatedSeaStateAgent(
            EnvConfig(), small_table(), window=window, min_window=100.0, update_every=30.0
        )
        state = None
        for _ in range(4000):  # 1000 s at 0.25 s
            obs = np.array([rng.normal(0, 0.2), 0.0, 0.0], dtype=np.float32)
            _, state = agent.predict(obs, state)
        (memory,) = state
        assert len(memory.record) == round(window / 0.25)
        assert len(memory.estimates) == pytest.approx((1000 - 100) / 30, abs=4)


def test_baselines_run_under_evaluate_policy():
    """SB3's own loop gives each baseline the episode reward that evaluate reports."""
    cfg = FAST.replace(history=2)
    for name, agent in baselines(cfg).items():
        ours = evaluate(agent, cfg, [3])

        def make(cfg=cfg, agent=agent):
            env = gym.wrappers.TimeLimit(WaveToWireEnv(env_config=cfg), cfg.episode_steps)
            return SeaStateObservation(env) if agent.observes_sea_state else env

        vec = DummyVecEnv([make])
        vec.seed(3)
        reward, _ = evaluate_policy(agent, vec, n_eval_episodes=1, warn=False)
        expected = ours.mean_load_power[0] * ours.episode_duration * cfg.reward_scale
        assert reward == pytest.approx(expected, rel=1e-5), name


def test_switching_agent_tuning():
    cfg = EnvConfig(warmup=20.0, episode_duration=20.0)
    agent, history = tune_switching_agent(cfg, rounds=1, tol=0.2)
    assert len(history) >= 8
    powers = {(round(a, 9), round(d, 9)): p for a, d, p in history}
    mid = round(np.sqrt(0.5 * 50.0), 9)
    tuned = powers[(round(agent.r_accelerating, 9), round(agent.r_decelerating, 9))]
    assert tuned >= powers[(mid, mid)]  # the search never ends worse than where it started
    # an env factory works too, and gives the same search
    again, history_again = tune_switching_agent(
        lambda: WaveToWireEnv(env_config=cfg), rounds=1, tol=0.2
    )
    assert history_again == history
    assert again.r_accelerating == agent.r_accelerating
