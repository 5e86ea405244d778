"""WaveToWireEnv: API conformance, determinism, conservation, vectorisation."""

import warnings

import gymnasium as gym
import numpy as np
import pytest

import wec_gym as wg
from wec_gym.envs import ENV_ID, SCATTER_ENV_ID, WaveToWireEnv

FAST = dict(warmup=20.0, episode_duration=30.0)


def test_registration_is_idempotent_and_v0_names_v1():
    wg.envs.register()
    wg.envs.register()
    spec = gym.spec(ENV_ID)
    assert spec.version == 1 and spec.max_episode_steps is None  # the env truncates itself
    env = gym.make(ENV_ID, ctrl_dt=0.5, history=3, **FAST)
    assert env.unwrapped.n_substeps == 500
    assert env.observation_space.shape == (9,)
    env.close()
    for old, new in ((ENV_ID, ENV_ID), (SCATTER_ENV_ID, SCATTER_ENV_ID)):
        with pytest.raises(gym.error.DeprecatedEnv, match=new):
            gym.make(old.replace("-v1", "-v0"))


def test_gymnasium_and_sb3_env_checkers_pass_without_warnings():
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    env = WaveToWireEnv(**FAST)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env, skip_render_check=True)
        sb3_check_env(env, warn=True)


def rollout(env, seed, actions):
    obs, _ = env.reset(seed=seed)
    observations, rewards, infos = [obs], [], []
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(np.array([a], dtype=np.float32))
        assert not terminated and not truncated
        observations.append(obs)
        rewards.append(reward)
        infos.append(info)
    return np.array(observations), np.array(rewards), infos


def test_same_seed_same_trajectory_other_seed_other_waves():
    env = WaveToWireEnv(**FAST)
    actions = np.random.default_rng(1).uniform(-1, 1, 40)
    obs_a, rew_a, _ = rollout(env, 7, actions)
    obs_b, rew_b, _ = rollout(env, 7, actions)
    np.testing.assert_array_equal(obs_a, obs_b)
    np.testing.assert_array_equal(rew_a, rew_b)
    obs_c, _, _ = rollout(env, 8, actions)
    assert not np.allclose(obs_a[:, 0], obs_c[:, 0])


def test_rewards_sum_to_the_load_energy_of_a_plain_simulation():
    """sum(reward) / reward_scale equals simulate()'s load energy for the same waves and
    resistance schedule (warm-up at the geometric-mean resistance), within 1e-9."""
    env = WaveToWireEnv(**FAST)
    actions = np.random.default_rng(2).uniform(-1, 1, 60)
    _, rewards, infos = rollout(env, 3, actions)
    sim = env.simulator
    n_sub = env.n_substeps
    n_warm = round(env.warmup / env.sim_dt)
    schedule = np.concatenate(
        [
            np.full(n_warm, np.sqrt(env.r_min * env.r_max)),
            np.repeat([i["resistance"] for i in infos], n_sub),
        ]
    )
    wave = wg.RealisedWave(sim.components, env.current_sea_state.Tp)
    duration = schedule.size * env.sim_dt
    res = wg.simulate(
        env.config,
        wave,
        duration,
        env.sim_dt,
        resistance=schedule,
        ramp_duration=sim.ramp_duration,
    )
    load = res.work["load_energy"]
    expected = load[-1] - load[n_warm]
    assert np.sum(rewards) / env.reward_scale == pytest.approx(expected, rel=1e-9)
    assert sum(i["load_energy"] for i in infos) == pytest.approx(expected, rel=1e-9)


def test_info_keys_and_units():
    env = WaveToWireEnv(**FAST)
    _, reset_info = env.reset(seed=0)
    _, reward, _, _, info = env.step(np.array([0.0], dtype=np.float32))
    for key in ("load_energy", "pto_work", "excitation_work", "radiated_energy", "diode_loss",
                "mean_load_power", "mean_mechanical_power", "resistance", "time", "Hs", "Tp"):  # fmt: skip
        assert key in info
    assert info["resistance"] == pytest.approx(np.sqrt(0.5 * 50.0))
    assert reward == pytest.approx(info["load_energy"] * 1e-3)
    assert info["mean_load_power"] == pytest.approx(info["load_energy"] / 0.25)
    # the same keys at reset and step, numbers only (Minari, Gymnasium's vector envs)
    assert list(reset_info) == list(info)
    for value in (*reset_info.values(), *info.values()):
        assert type(value) is float, value
    assert reset_info["load_energy"] == reset_info["mean_load_power"] == 0.0
    assert reset_info["resistance"] == pytest.approx(np.sqrt(0.5 * 50.0))  # the warm-up's
    assert reset_info["time"] == pytest.approx(FAST["warmup"])
    assert info["time"] == pytest.approx(FAST["warmup"] + 0.25)


@pytest.mark.parametrize("make", ["make", "class", "make_vec", "sb3"])
def test_the_env_truncates_itself_after_the_episode_duration(make):
    """Episodes last episode_duration / ctrl_dt steps through every entry point."""
    kwargs = dict(ctrl_dt=0.5, warmup=2.0, episode_duration=3.0)  # 6 steps
    zero = np.zeros(1, dtype=np.float32)
    if make in ("make", "class"):
        env = gym.make(ENV_ID, **kwargs) if make == "make" else WaveToWireEnv(**kwargs)
        env.reset(seed=0)
        ends = [env.step(zero)[3] for _ in range(6)]
        assert ends == [False] * 5 + [True]
    elif make == "make_vec":
        envs = gym.make_vec(ENV_ID, num_envs=2, vectorization_mode="vector_entry_point", **kwargs)
        envs.reset(seed=0)
        ends = [envs.step(np.zeros((2, 1), dtype=np.float32))[3].tolist() for _ in range(7)]
        assert ends == [[False, False]] * 5 + [[True, True], [False, False]]
    else:
        from wec_gym.envs.sb3_vec_env import WaveToWireVecEnv

        venv = WaveToWireVecEnv(num_envs=2, **kwargs)
        venv.reset()
        ends = [venv.step(np.zeros((2, 1), dtype=np.float32))[2].tolist() for _ in range(12)]
        assert ends == ([[False, False]] * 5 + [[True, True]]) * 2


def test_reset_options_choose_the_episode_sea_state():
    scatter = wg.SeaStateDistribution.scatter(Hs=(0.5, 2.0), Tp=(5.0, 9.0))
    env = WaveToWireEnv(sea_state=scatter, **FAST)
    chosen = wg.SeaState(Hs=1.2, Tp=6.5, spectrum="jonswap")
    from wec_gym.physics.serialization import to_dict

    for options in ({"sea_state": chosen}, {"sea_state": to_dict(chosen)}):
        obs, info = env.reset(seed=4, options=options)
        assert env.current_sea_state == chosen and (info["Hs"], info["Tp"]) == (1.2, 6.5)
        assert env.step(np.zeros(1, dtype=np.float32))[4]["Hs"] == 1.2
    same = WaveToWireEnv(sea_state=chosen, **FAST)
    np.testing.assert_array_equal(same.reset(seed=4)[0], obs)  # as if it were the env's own
    assert env.reset(seed=4)[1]["Hs"] in (0.5, 2.0)  # no options: drawn again
    with pytest.raises(ValueError, match=r"unknown keys \['Hs'\]"):
        env.reset(options={"Hs": 1.0})
    with pytest.raises(TypeError, match=r"options\['sea_state'\] must be a SeaState"):
        env.reset(options={"sea_state": 1.0})
    with pytest.raises(ValueError, match="Tp"):
        env.reset(options={"sea_state": wg.SeaState(Hs=0.5, Tp=1.0)})  # outside the BEM data


#: Sum of rewards [kJ] of 40 steps (ctrl_dt 0.25 s) after the 20 s warm-up, for wave
#: seeds 0 and 7 and the action sequences below, computed with the v1 env when it was
#: released (v0 as last released gives the same numbers to the last digit). A change of
#: the dynamics changes them: it needs a new env version. The tolerance, 1e-9 relative,
#: admits only the reordering of floating-point sums across CPUs and compilers.
PINNED_RETURNS = {0: 3.621065406433145, 7: 1.7877632854491161}


def pinned_actions(seed):
    return np.random.default_rng(100 + seed).uniform(-1.0, 1.0, (40, 1)).astype(np.float32)


@pytest.mark.parametrize("seed", sorted(PINNED_RETURNS))
def test_returns_of_fixed_seeds_and_actions_are_pinned(seed):
    env = gym.make(ENV_ID, **FAST)
    env.reset(seed=seed)
    total = sum(env.step(a)[1] for a in pinned_actions(seed))
    assert total == pytest.approx(PINNED_RETURNS[seed], rel=1e-9)


def test_actions_are_clipped_and_mapped_log_uniformly():
    env = WaveToWireEnv(**FAST)
    env.reset(seed=0)
    assert env.step(np.array([5.0]))[4]["resistance"] == pytest.approx(50.0)
    assert env.step(np.array([-5.0]))[4]["resistance"] == pytest.approx(0.5)
    assert env.resistance_of(0.0) == pytest.approx(5.0)
    assert env.action_of(5.0) == pytest.approx(0.0)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_nan_or_inf_action_raises(bad):
    env = WaveToWireEnv(**FAST)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(np.array([bad]))


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"resistance_range": (-1.0, 10.0)}, "resistance_range"),
        ({"resistance_range": (10.0, 10.0)}, "resistance_range"),
        ({"resistance_range": (20.0, 5.0)}, "resistance_range"),
        ({"ctrl_dt": 0.2505}, "ctrl_dt"),
        ({"observations": ("eta", "wind")}, "observations"),
        ({"history": 0}, "history"),
        ({"reward_scale": 0.0}, "reward_scale"),
        ({"config": wg.WECConfig.paper().with_pto(wg.LinearDamperPTO(c=1e4))}, "GeneratorPTO"),
    ],
)
def test_bad_arguments_raise(kwargs, match):
    with pytest.raises(ValueError, match=match):
        WaveToWireEnv(**kwargs)


def test_unknown_spectrum_raises():
    with pytest.raises(ValueError, match="spectrum"):
        WaveToWireEnv(sea_state=wg.SeaState(Hs=1.0, Tp=6.0, spectrum="unknown"))
    with pytest.raises(TypeError, match="sea_state"):
        WaveToWireEnv(sea_state=(1.0, 6.0))


def test_more_observations_and_history():
    env = WaveToWireEnv(observations=("eta", "velocity", "dc_voltage", "position", "resistance", "dc_current"),
                        history=4, **FAST)  # fmt: skip
    obs, _ = env.reset(seed=0)
    assert obs.shape == (24,) and obs.dtype == np.float32
    obs2, *_ = env.step(np.array([1.0]))
    # the history shifts by one sample per step, and the resistance is in action units
    np.testing.assert_array_equal(obs2[:18], obs[6:])
    assert obs2[-2] == pytest.approx(1.0)


def test_sea_state_distribution_and_drift():
    dist = wg.SeaStateDistribution.scatter(Hs=(0.5, 2.0), Tp=(5.0, 9.0))
    env = WaveToWireEnv(sea_state=dist, sea_state_drift=1.0, **FAST)
    drawn = {(info["Hs"], info["Tp"]) for info in (env.reset(seed=s)[1] for s in range(20))}
    assert drawn == {(0.5, 5.0), (0.5, 9.0), (2.0, 5.0), (2.0, 9.0)}
    with pytest.raises(ValueError, match="weights"):
        wg.SeaStateDistribution(dist.sea_states, weights=(1.0, -1.0, 1.0, 1.0))


def test_render_rgb_array():
    env = WaveToWireEnv(render_mode="rgb_array", **FAST)
    env.reset(seed=0)
    for _ in range(8):
        env.step(env.action_space.sample())
    frame = env.render()
    assert frame.ndim == 3 and frame.shape[2] == 3 and frame.dtype == np.uint8
    assert frame.std() > 0


def test_vector_envs():
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    def make():
        import wec_gym  # noqa: F401  (registers the id in worker processes)

        return gym.make(ENV_ID, **FAST)

    sync = gym.vector.SyncVectorEnv([make, make])
    obs, _ = sync.reset(seed=0)
    assert obs.shape == (2, 3)
    sync.step(np.zeros((2, 1), dtype=np.float32))
    sync.close()
    async_env = gym.vector.AsyncVectorEnv([make, make])
    obs, _ = async_env.reset(seed=0)
    async_env.step(np.zeros((2, 1), dtype=np.float32))
    async_env.close()
    for vec_cls in (DummyVecEnv, SubprocVecEnv):
        vec = vec_cls([make, make])
        vec.seed(0)
        vec.reset()
        vec.step(np.zeros((2, 1), dtype=np.float32))
        vec.close()


def test_ppo_learns_for_256_steps():
    from stable_baselines3 import PPO

    env = WaveToWireEnv(**FAST)
    model = PPO("MlpPolicy", env, n_steps=128, batch_size=64, n_epochs=1, seed=0, device="cpu")
    model.learn(256)
    action, _ = model.predict(env.reset(seed=0)[0], deterministic=True)
    assert action.shape == (1,)


def test_warmup_is_not_rounded_up_and_components_are_checked():
    env = WaveToWireEnv(warmup=20.2, episode_duration=30.0)
    _, info = env.reset(seed=0)
    assert info["time"] == pytest.approx(20.2)
    with pytest.raises(ValueError, match="n_components"):
        WaveToWireEnv(n_components=3)
