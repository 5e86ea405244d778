"""The evaluation loop: per-seed figures, vector envs, the controller protocol, bad input."""

import json
import subprocess
import sys

import numpy as np
import pytest

from agents import ConstantLoadAgent, SwitchingLoadAgent
from wec_gym.envs import EnvConfig, WaveToWireEnv
from wec_gym.evaluation import EvaluationResult, Predictor, evaluate, observes_sea_state

#: Short episodes: 10 s of warm-up, 80 control steps.
FAST = EnvConfig(warmup=10.0, episode_duration=20.0)
FIGURES = (
    "mean_load_power",
    "mean_mechanical_power",
    "efficiency",
    "peak_to_mean",
    "max_stroke",
)


def hand_loop(env_config, seed, action):
    """One episode by hand: the figures from the env's info, summed step by step."""
    env = WaveToWireEnv(env_config=env_config)
    env.reset(seed=seed)
    load, pto, peak, stroke = 0.0, 0.0, 0.0, 0.0
    for _ in range(env_config.episode_steps):
        *_, info = env.step(np.array([action], dtype=np.float32))
        load += info["load_energy"]
        pto += info["pto_work"]
        peak = max(peak, info["mean_load_power"])
        stroke = max(stroke, info["peak_heave"])
        assert info["peak_heave"] >= abs(info["position"])  # the end is one of the steps
    duration = env_config.episode_steps * env_config.ctrl_dt
    return {
        "mean_load_power": load / duration,
        "mean_mechanical_power": pto / duration,
        "efficiency": load / pto,
        "peak_to_mean": peak / (load / duration),
        "max_stroke": stroke,
    }


def test_figures_match_a_hand_loop_over_env_step():
    agent = ConstantLoadAgent(3.0, FAST)
    result = evaluate(agent, FAST, [4, 1])
    assert result.seeds == (4, 1)
    assert result.episode_duration == pytest.approx(20.0)
    for k, seed in enumerate((4, 1)):
        expected = hand_loop(FAST, seed, agent.action)
        for name in FIGURES:
            assert getattr(result, name)[k] == pytest.approx(expected[name], rel=1e-12), name
    assert np.all(result.decisions_per_second > 0)
    assert np.all((result.efficiency > 0) & (result.efficiency < 1))
    assert np.all(result.peak_to_mean > 1)


class RecordingPolicy:
    """An SB3-style recurrent controller: its state is an array of (n_envs, 1) step
    counters, zeroed where an episode starts; it records every call."""

    def __init__(self):
        self.calls = []

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        obs = np.asarray(observation)
        n = 1 if obs.ndim == 1 else obs.shape[0]
        counter = np.zeros((n, 1)) if state is None else state[0].copy()
        counter[np.asarray(episode_start, dtype=bool).reshape(-1)] = 0.0
        self.calls.append((obs.shape, episode_start.copy(), deterministic))
        counter += 1.0
        action = np.clip(0.02 * counter - 1.0, -1.0, 1.0).astype(np.float32)
        return (action[0] if obs.ndim == 1 else action), (counter,)


@pytest.mark.parametrize("n_envs", [1, 2])
def test_state_and_episode_start_follow_the_sb3_convention(n_envs):
    policy = RecordingPolicy()
    result = evaluate(policy, FAST, [0, 1, 2, 3], n_envs=n_envs, deterministic=False)
    steps = FAST.episode_steps
    per_env = 4 // n_envs
    assert len(policy.calls) == per_env * steps
    starts = np.array([c[1].reshape(-1) for c in policy.calls])
    assert starts.shape == (per_env * steps, n_envs)
    assert np.all(starts[::steps]) and not np.any(np.delete(starts, slice(None, None, steps), 0))
    assert all(c[2] is False for c in policy.calls)
    shape = (FAST.observation_layout.size,) if n_envs == 1 else (n_envs, 3)
    assert all(c[0] == shape for c in policy.calls)
    if n_envs == 2:
        sequential = evaluate(RecordingPolicy(), FAST, [0, 1, 2, 3])
        np.testing.assert_array_equal(result.mean_load_power, sequential.mean_load_power)


def test_the_same_seeds_give_the_same_waves_whatever_the_vector_env():
    """Seeds map to waves, not to sub-envs: 3 seeds over 2 sub-envs, or more sub-envs than
    seeds, give the sequential figures in the order of the seeds."""
    agent = SwitchingLoadAgent(1.0, 10.0, FAST)
    sequential = evaluate(agent, FAST, [5, 0, 5])
    np.testing.assert_array_equal(sequential.mean_load_power[0], sequential.mean_load_power[2])
    for n_envs in (2, 5):
        vector = evaluate(agent, FAST, [5, 0, 5], n_envs=n_envs, vec_env="dummy")
        for name in FIGURES:
            np.testing.assert_array_equal(getattr(vector, name), getattr(sequential, name))
    other = evaluate(ConstantLoadAgent(3.0, FAST), FAST, [5, 0, 5])
    assert not np.array_equal(other.mean_load_power, sequential.mean_load_power)


class SeaStateReader:
    observes_sea_state = True

    def __init__(self):
        self.seen = []

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        self.seen.append(np.array(observation[..., -2:]))
        return np.zeros((*np.shape(observation)[:-1], 1), dtype=np.float32), state


def test_controllers_that_observe_the_sea_state_get_it_appended():
    reader = SeaStateReader()
    assert observes_sea_state(reader) and not observes_sea_state(ConstantLoadAgent(3.0))
    evaluate(reader, FAST, [0])
    sea = FAST.sea_state
    np.testing.assert_array_equal(reader.seen[0], np.float32([sea.Hs, sea.Tp]))


def test_an_sb3_policy_is_a_predictor():
    from stable_baselines3 import PPO

    env = WaveToWireEnv(env_config=FAST)
    model = PPO("MlpPolicy", env, n_steps=64, batch_size=64, seed=0, device="cpu")
    assert isinstance(model, Predictor)
    single = evaluate(model, FAST, [0, 1])
    batched = evaluate(model, FAST, [0, 1], n_envs=2)
    # a batch through the network rounds its float32 actions a little differently
    np.testing.assert_allclose(batched.mean_load_power, single.mean_load_power, rtol=1e-6)


def test_result_summaries_carry_units():
    result = evaluate(ConstantLoadAgent(3.0, FAST), FAST, [0, 1], progress=True)
    mean = result.mean()
    assert mean["mean_load_power"] == pytest.approx(np.mean(result.mean_load_power))
    data = json.loads(json.dumps(result.to_dict()))
    assert data["seeds"] == [0, 1] and len(data["max_stroke"]) == 2
    ds = result.to_xarray()
    assert ds["mean_load_power"].attrs["units"] == "W"
    assert ds["max_stroke"].attrs["units"] == "m"
    assert list(ds["seed"].values) == [0, 1]
    with pytest.raises(ValueError, match="read-only"):
        result.mean_load_power[0] = 0.0
    with pytest.raises(ValueError, match="efficiency"):
        EvaluationResult((0,), 1.0, [1.0], [1.0], [1.0, 2.0], [1.0], [1.0], [1.0])


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"seeds": []}, ValueError, "seeds"),
        ({"seeds": [0, -1]}, ValueError, r"seeds\[1\] = -1"),
        ({"seeds": [0, 1.5]}, TypeError, r"seeds\[1\] = 1.5"),
        ({"seeds": 3}, TypeError, "seeds"),
        ({"n_envs": 0}, ValueError, "n_envs .* got 0"),
        ({"n_envs": 1.5}, TypeError, "n_envs"),
        ({"vec_env": "ray"}, ValueError, "vec_env .* 'ray'"),
        ({"controller": object()}, TypeError, "controller must have a method predict"),
        ({"env_config": WaveToWireEnv}, TypeError, "env_config"),
    ],
)
def test_bad_input_names_the_parameter(kwargs, error, match):
    arguments = {"controller": ConstantLoadAgent(3.0), "env_config": FAST, "seeds": [0]}
    arguments.update(kwargs)
    controller, env_config, seeds = (
        arguments.pop(k) for k in ("controller", "env_config", "seeds")
    )
    with pytest.raises(error, match=match):
        evaluate(controller, env_config, seeds, **arguments)


def test_import_wec_gym_imports_no_rl_library():
    code = (
        "import sys, wec_gym, wec_gym.evaluation; "
        "assert 'torch' not in sys.modules and 'stable_baselines3' not in sys.modules"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
