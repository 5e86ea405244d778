"""WaveToWireVectorEnv and its stable-baselines3 adapter: bit for bit the single envs."""

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import wec_gym
from wec_gym.envs import ENV_ID, SCATTER_ENV_ID, WaveToWireVectorEnv
from wec_gym.envs.actions import (
    action_to_resistance,
    compiled_action_to_resistance,
    compiled_resistance_to_action,
    resistance_to_action,
)
from wec_gym.physics.batch import PlantBatch

# tiny episodes of 14 steps of 50 substeps; the fixture simulator_calls shortens the
# wave tables so that they run out at the 4th step, and the intervals after it take the
# path through the plants' own simulators
STEPS = 14
TINY = dict(ctrl_dt=0.05, warmup=0.5, episode_duration=STEPS * 0.05, n_components=10)
ALL_SIGNALS = ("eta", "velocity", "dc_voltage", "position", "resistance", "dc_current")


def same(a, b):
    """Equal bit for bit (arrays: dtype and bytes; floats: value and type)."""
    if isinstance(a, np.ndarray):
        return isinstance(b, np.ndarray) and a.dtype == b.dtype and a.tobytes() == b.tobytes()
    return type(a) is type(b) and a == b


def action_sequence(n_envs, n_steps, seed=0):
    rng = np.random.default_rng(seed)
    actions = rng.uniform(-1.3, 1.3, (n_steps, n_envs, 1)).astype(np.float32)
    actions[3, 0, 0] = 5.0  # clipped
    return actions


@pytest.fixture
def simulator_calls(monkeypatch):
    """Counts the intervals that went through a plant's own simulator, with the wave
    tables of every env made 1 s shorter than the episode needs."""
    from wec_gym.envs import wave_to_wire

    simulator = wave_to_wire.Simulator

    def short_tables(*args, horizon, **kwargs):
        return simulator(*args, horizon=horizon - 1.0, **kwargs)

    monkeypatch.setattr(wave_to_wire, "Simulator", short_tables)
    calls = []
    original = PlantBatch.run_on_simulator

    def counted(self, i, n_steps, resistance):
        calls.append(i)
        return original(self, i, n_steps, resistance)

    monkeypatch.setattr(PlantBatch, "run_on_simulator", counted)
    return calls


def test_make_vec_returns_the_batched_env_for_both_ids():
    for env_id in (ENV_ID, SCATTER_ENV_ID):
        envs = gym.make_vec(env_id, num_envs=2, vectorization_mode="vector_entry_point", **TINY)
        assert isinstance(envs.unwrapped, WaveToWireVectorEnv)
        assert envs.metadata["autoreset_mode"] is AutoresetMode.NEXT_STEP
        assert envs.unwrapped.max_episode_steps is None  # it truncates itself
        assert envs.unwrapped.episode_steps == STEPS
        single = gym.make(env_id, **TINY)
        assert envs.single_observation_space == single.observation_space
        assert envs.single_action_space == single.action_space
        assert envs.observation_space.shape == (2, *single.observation_space.shape)
        assert envs.action_space.shape == (2, 1)
    scatter = gym.make_vec(SCATTER_ENV_ID, num_envs=2, vectorization_mode="vector_entry_point")
    assert scatter.unwrapped.env_config.sea_state == wec_gym.envs.TRAINING_SCATTER


@pytest.mark.parametrize(
    ("env_id", "options"),
    [
        (ENV_ID, {}),
        (ENV_ID, dict(observations=ALL_SIGNALS, history=3)),
        (SCATTER_ENV_ID, dict(observations=("velocity", "resistance"), history=2)),
    ],
)
def test_gymnasium_api_equals_single_envs_bit_for_bit(env_id, options, simulator_calls):
    n_envs, n_steps = 3, 2 * STEPS + 3
    kwargs = dict(TINY, **options)
    envs = gym.make_vec(env_id, num_envs=n_envs, vectorization_mode="vector_entry_point", **kwargs)
    singles = [gym.make(env_id, **kwargs) for _ in range(n_envs)]
    obs, info = envs.reset(seed=11)
    for i, env in enumerate(singles):
        o, single_info = env.reset(seed=11 + i)
        assert same(obs[i], o)
        assert info["_time"][i] and same(info["time"][i].item(), single_info["time"])
        assert same(info["Hs"][i].item(), single_info["Hs"])
    autoreset = [False] * n_envs
    episode_ends = 0
    for actions in action_sequence(n_envs, n_steps):
        obs, rewards, terminations, truncations, info = envs.step(actions)
        assert obs.dtype == np.float32 and rewards.dtype == np.float64
        for i, env in enumerate(singles):
            if autoreset[i]:
                o, single_info = env.reset()
                r, terminated, truncated = 0.0, False, False
            else:
                o, r, terminated, truncated, single_info = env.step(actions[i])
            assert same(obs[i], o)
            assert same(rewards[i].item(), r)
            assert (terminations[i], truncations[i]) == (terminated, truncated)
            single_info.pop("TimeLimit.truncated", None)  # rl_zoo3's TimeLimit patch adds it
            for key, value in single_info.items():
                assert info[f"_{key}"][i], key
                got = info[key][i]
                assert same(got.item(), value), key
            for key in info:
                if not key.startswith("_") and key not in single_info:
                    assert not info[f"_{key}"][i]
            autoreset[i] = terminated or truncated
            episode_ends += truncated
    assert episode_ends == 2 * n_envs
    assert len(simulator_calls) == 2 * n_envs  # one table extension per episode and env


def test_sb3_api_equals_dummy_vec_env_bit_for_bit(simulator_calls):
    from stable_baselines3.common.vec_env import DummyVecEnv

    from wec_gym.envs.sb3_vec_env import WaveToWireVecEnv

    n_envs, n_steps = 2, 2 * STEPS + 2
    kwargs = dict(TINY, observations=ALL_SIGNALS, history=2)
    dummy = DummyVecEnv([lambda: gym.make(SCATTER_ENV_ID, **kwargs)] * n_envs)
    batched = WaveToWireVecEnv(
        num_envs=n_envs,
        sea_state=wec_gym.envs.TRAINING_SCATTER,
        **kwargs,
    )
    assert batched.seed(7) == dummy.seed(7)
    assert same(batched.reset(), dummy.reset())
    assert batched.reset_infos == dummy.reset_infos
    for actions in action_sequence(n_envs, n_steps, seed=1):
        batched.step_async(actions)
        dummy.step_async(actions)
        obs, rewards, dones, infos = batched.step_wait()
        obs_d, rewards_d, dones_d, infos_d = dummy.step_wait()
        assert same(obs, obs_d) and same(rewards, rewards_d) and same(dones, dones_d)
        for info, info_d in zip(infos, infos_d, strict=True):
            assert info.keys() == info_d.keys()
            for key, value in info_d.items():
                assert same(info[key], value), key
        assert batched.reset_infos == dummy.reset_infos
    assert len(simulator_calls) == 2 * n_envs


def test_sb3_vec_env_contract():
    from stable_baselines3.common.monitor import Monitor

    from wec_gym.envs.sb3_vec_env import WaveToWireVecEnv

    venv = WaveToWireVecEnv(num_envs=3, max_episode_steps=2, **TINY)
    assert venv.num_envs == 3 and venv.render_mode is None
    assert venv.get_attr("n_substeps") == [50, 50, 50]
    assert venv.env_method("observation_index", "velocity", indices=[1]) == [1]
    assert venv.env_method("resistance_of", 1.0, indices=2) == [50.0]
    venv.set_attr("marker", 4, indices=[0, 2])
    assert venv.get_attr("marker", [0, 2]) == [4, 4]
    assert venv.env_is_wrapped(Monitor) == [False] * 3
    venv.seed(3)
    first = venv.reset()
    venv.seed(3)
    assert same(venv.reset(), first)
    assert first.shape == (3, 3) and first.dtype == np.float32
    venv.step(np.zeros((3, 1), dtype=np.float32))
    _, rewards, dones, infos = venv.step(np.zeros((3, 1), dtype=np.float32))
    assert rewards.dtype == np.float32 and dones.all()
    assert all(info["TimeLimit.truncated"] for info in infos)
    assert all(info["terminal_observation"].shape == (3,) for info in infos)
    venv.close()


def test_vec_normalize_save_load_round_trip(tmp_path):
    from stable_baselines3.common.vec_env import VecNormalize

    from wec_gym.envs.sb3_vec_env import WaveToWireVecEnv

    venv = VecNormalize(WaveToWireVecEnv(num_envs=2, max_episode_steps=3, **TINY))
    venv.seed(0)
    venv.reset()
    for _ in range(4):
        venv.step(np.full((2, 1), 0.3, dtype=np.float32))
    path = tmp_path / "vec_normalize.pkl"
    venv.save(path)
    loaded = VecNormalize.load(path, WaveToWireVecEnv(num_envs=2, max_episode_steps=3, **TINY))
    assert np.array_equal(loaded.obs_rms.mean, venv.obs_rms.mean)
    assert np.array_equal(loaded.obs_rms.var, venv.obs_rms.var)
    assert np.array_equal(loaded.ret_rms.var, venv.ret_rms.var)
    raw = venv.get_original_obs()
    assert np.array_equal(loaded.normalize_obs(raw), venv.normalize_obs(raw))
    loaded.seed(0)
    assert loaded.reset().shape == (2, 3)


def test_threads_give_the_same_steps():
    kwargs = dict(TINY, max_episode_steps=STEPS)
    runs = []
    for threads in (1, 2):
        envs = WaveToWireVectorEnv(2, num_threads=threads, **kwargs)
        obs, _ = envs.reset(seed=2)
        record = [obs]
        for actions in action_sequence(2, 4):
            record.extend(envs.step(actions)[:2])
        runs.append(record)
    assert all(same(a, b) for a, b in zip(*runs, strict=True))


def test_reset_mask_resets_only_the_masked_envs():
    envs = WaveToWireVectorEnv(2, **TINY)
    obs, _ = envs.reset(seed=0)
    envs.step(np.zeros((2, 1), dtype=np.float32))
    stepped = envs.observations
    again, info = envs.reset(seed=[0, None], options={"reset_mask": np.array([True, False])})
    assert same(again[0], obs[0]) and same(again[1], stepped[1])
    assert info["_Hs"].tolist() == [True, False]


def test_bad_actions_and_arguments_raise():
    envs = WaveToWireVectorEnv(2, **TINY)
    with pytest.raises(RuntimeError, match="reset"):
        envs.step(np.zeros((2, 1), dtype=np.float32))
    envs.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        envs.step(np.array([[0.0], [np.nan]], dtype=np.float32))
    with pytest.raises(ValueError, match="one value"):
        envs.step(np.zeros((3, 1), dtype=np.float32))
    for bad in (dict(num_envs=0), dict(num_threads=0), dict(max_episode_steps=0)):
        with pytest.raises(ValueError, match=next(iter(bad))):
            WaveToWireVectorEnv(**{"num_envs": 2, **bad})
    with pytest.raises(TypeError, match="unknown"):
        WaveToWireVectorEnv(2, ctrl_dtt=0.1)


def test_compiled_action_map_equals_the_python_one():
    rng = np.random.default_rng(0)
    for action in rng.uniform(-1.5, 1.5, 500).astype(np.float32).tolist():
        for r_min, r_max in ((0.5, 50.0), (0.1, 300.0)):
            resistance = action_to_resistance(action, r_min, r_max)
            assert compiled_action_to_resistance(action, r_min, r_max) == resistance
            back = resistance_to_action(resistance, r_min, r_max)
            assert compiled_resistance_to_action(resistance, r_min, r_max) == back
            assert math.isfinite(back)


def test_gymnasium_vector_wrappers_and_the_env_checker_accept_it():
    """Gymnasium's own vector wrappers run on it, and its sub-envs pass check_env."""
    from gymnasium.utils.env_checker import check_env
    from gymnasium.wrappers.vector import NormalizeObservation, RecordEpisodeStatistics

    envs = gym.make_vec(
        ENV_ID, num_envs=2, vectorization_mode="vector_entry_point", max_episode_steps=3, **TINY
    )
    envs = NormalizeObservation(RecordEpisodeStatistics(envs))
    envs.reset(seed=5)
    lengths = []
    for _ in range(4):
        _, _, _, truncations, info = envs.step(np.zeros((2, 1), dtype=np.float32))
        if truncations.any():
            lengths = info["episode"]["l"][info["_episode"]].tolist()
    assert lengths == [3, 3]
    check_env(envs.unwrapped.envs[0], skip_render_check=True)
    envs.close()
