"""Residual control: a policy that corrects a law's action starts as the law, sees only
causal features, and trains and loads through the same code as the other policies."""

import json
import math

import numpy as np
import pytest

from agents import EstimatedWaveByWaveAgent, WaveByWaveAgent, load_policy
from agents.policies import RLPolicy
from agents.residual import ResidualLaw
from wec_gym.envs import EnvConfig, SeaState
from wec_gym.envs.sb3_vec_env import WaveToWireVecEnv
from wec_gym.evaluation import evaluate

OBSERVED = ("eta", "velocity", "dc_voltage", "position", "resistance")
CFG = EnvConfig(
    sea_state=SeaState(Hs=1.0, Tp=7.0), ctrl_dt=0.5, sim_dt=0.004, observations=OBSERVED,
    warmup=10.0, episode_duration=60.0,
)  # fmt: skip
LAW = {"base": "wave-by-wave", "scale": 0.5, "R0": 3.0, "k": 0.9, "phi": -2.4}
BLIND = {"base": "wave-by-wave-estimated", "scale": 0.5, "min_window": 10.0,
         "update_every": 5.0}  # fmt: skip
FORECAST = {**LAW, "forecast": {"steps": 4, "order": 8, "window": 60.0, "refit_every": 5.0}}


class _Constant:
    """A stand-in model with the policy's interface: one correction for every input."""

    def __init__(self, size, value):
        from gymnasium import spaces

        self.observation_space = spaces.Box(-np.inf, np.inf, (size,), np.float32)
        self.value = value
        self.seen = []

    def predict(self, obs, deterministic=True, **_):
        self.seen.append(np.array(obs))
        return np.full((np.atleast_2d(obs).shape[0], 1), self.value, np.float32), None


def _policy(spec, value):
    law = ResidualLaw.from_dict(spec, CFG)
    size = CFG.observation_layout.size + law.n_features
    return RLPolicy(_Constant(size, value), CFG, algo="ppo", name="r", residual=law), law


@pytest.mark.parametrize("spec", [LAW, BLIND], ids=["told", "blind"])
def test_a_zero_correction_is_the_law_to_the_last_joule(spec):
    """Same waves, same actions: the residual policy that corrects nothing delivers the
    law's energy exactly (relative difference below 1e-12)."""
    policy, law = _policy(spec, 0.0)
    base = law.base
    a = evaluate(policy, CFG, (3, 4)).mean_load_power
    b = evaluate(base, CFG, (3, 4)).mean_load_power
    np.testing.assert_allclose(a, b, rtol=1e-12)


def test_a_full_correction_moves_the_action_by_the_scale_and_is_clipped():
    law = ResidualLaw.from_dict(LAW, CFG)
    out = law.compose(np.array([0.0, 0.8, -0.9]), np.array([[1.0], [1.0], [-5.0]]))
    np.testing.assert_allclose(out.ravel(), [0.5, 1.0, -1.0])
    with pytest.raises(ValueError, match="correction must be finite"):
        law.compose(np.array([0.0]), np.array([[np.nan]]))
    with pytest.raises(ValueError, match="one action per env"):
        law.compose(np.array([0.0, 0.1]), np.array([[0.1]]))


def test_the_residual_policy_changes_the_energy_when_it_corrects():
    """A constant correction of +0.5 (a larger resistance throughout) is not the law."""
    policy, law = _policy(LAW, 1.0)
    a = evaluate(policy, CFG, (3,)).mean_load_power[0]
    b = evaluate(law.base, CFG, (3,)).mean_load_power[0]
    assert abs(a - b) > 1e-3 * b


@pytest.mark.parametrize("spec", [LAW, BLIND, FORECAST], ids=["told", "blind", "forecast"])
def test_the_features_are_causal(spec):
    """The features of the first k observations do not move when later ones change."""
    law = ResidualLaw.from_dict(spec, CFG)
    env = WaveToWireVecEnv(num_envs=1, env_config=CFG)
    env.seed(5)
    obs = [env.reset()]
    for _ in range(60):
        obs.append(env.step(np.zeros((1, 1), np.float32))[0])
    rows = np.concatenate(obs)
    other = rows.copy()
    other[40:] = np.random.default_rng(0).normal(size=other[40:].shape)

    def features(series):
        memory, out = None, []
        for i, row in enumerate(series):
            aug, _, memory = law.observe(row[None], memory, np.array([i == 0]))
            out.append(aug[0, -law.n_features :])
        return np.array(out)

    f, g = features(rows), features(other)
    np.testing.assert_array_equal(f[:40], g[:40])
    assert not np.array_equal(f[40:], g[40:])  # the later ones do depend on the data


def test_the_blind_features_hold_the_running_estimate():
    law = ResidualLaw.from_dict(BLIND, CFG)
    assert law.n_features == 4
    env = WaveToWireVecEnv(num_envs=1, env_config=CFG)
    env.seed(1)
    obs, memory, rows = env.reset(), None, []
    for i in range(40):
        aug, _, memory = law.observe(obs, memory, np.array([i == 0]))
        rows.append(aug[0, -4:])
        obs = env.step(np.zeros((1, 1), np.float32))[0]
    rows = np.array(rows)
    assert np.all(rows[:19, 1:] == 0.0)  # no estimate in the first 10 s
    hs, tp, flag = rows[-1, 1] * 2.0, rows[-1, 2] * 10.0, rows[-1, 3]
    assert flag == 1.0 and 0.4 < hs < 2.0 and 4.0 < tp < 11.0  # Hs 1 m, Tp 7 s, 20 s seen


def test_the_elevation_forecast_predicts_the_coming_wave():
    """AR(40) on the elevation sampled every 0.5 s, over a 600 s episode: the goodness of
    fit of the forecast one interval ahead is above 0.98 and two intervals ahead above
    0.9 (measured 0.996 and 0.985 on this sea and seed), against the elevation that came."""
    cfg = CFG.replace(episode_duration=600.0)
    law = ResidualLaw.from_dict({**LAW, "forecast": {"steps": 2}}, cfg)
    assert law.n_features == 1 + 3
    env = WaveToWireVecEnv(num_envs=1, env_config=cfg)
    env.seed(11)
    obs, memory, forecasts, eta = env.reset(), None, [], []
    for i in range(1200):
        aug, _, memory = law.observe(obs, memory, np.array([i == 0]))
        forecasts.append(aug[0, -3:-1])
        eta.append(obs[0, 0])
        obs = env.step(np.zeros((1, 1), np.float32))[0]
    forecasts, eta = np.array(forecasts), np.array(eta)
    for lead, floor in ((1, 0.98), (2, 0.9)):
        predicted, came = forecasts[200:-lead, lead - 1], eta[200 + lead :]
        fit = 1.0 - np.sum((predicted - came) ** 2) / np.sum((came - came.mean()) ** 2)
        assert fit > floor, (lead, fit)


def test_the_residual_law_round_trips_through_plain_data():
    for spec in (LAW, BLIND, FORECAST):
        law = ResidualLaw.from_dict(spec, CFG)
        again = ResidualLaw.from_dict(json.loads(json.dumps(law.to_dict())), CFG)
        assert again.to_dict() == law.to_dict()
    blind = ResidualLaw.from_dict(BLIND, CFG).to_dict()
    assert blind["min_window"] == 10.0 and blind["update_every"] == 5.0


@pytest.mark.parametrize(
    ("spec", "match"),
    [
        ({"base": "switching"}, "residual base must be one of"),
        ({"base": "wave-by-wave", "R0": 3.0}, "needs the tuned"),
        ({**LAW, "window": 60.0}, r"not arguments of the 'wave-by-wave' base"),
        ({**LAW, "scale": 3.0}, "scale"),
        ({**LAW, "scale": "0.5"}, "scale"),
        ("wave-by-wave", "must be a mapping"),
    ],
)
def test_a_bad_residual_spec_names_what_is_wrong(spec, match):
    with pytest.raises((ValueError, TypeError), match=match):
        ResidualLaw.from_dict(spec, CFG)


def test_a_residual_base_needs_the_signals_it_reads():
    cfg = CFG.replace(observations=("eta", "velocity"))
    with pytest.raises(ValueError, match="position"):
        ResidualLaw.from_dict(LAW, cfg)


def test_the_residual_vec_env_steps_the_law_when_the_policy_corrects_nothing():
    """Training envs under ResidualVecEnv with zero actions: the rewards of the law."""
    from training.vec_wrappers import ResidualVecEnv

    law = ResidualLaw.from_dict(BLIND, CFG)
    venv = ResidualVecEnv(WaveToWireVecEnv(num_envs=2, env_config=CFG), law)
    venv.seed(7)
    obs = venv.reset()
    assert obs.shape == (2, CFG.observation_layout.size + 4)
    plain = WaveToWireVecEnv(num_envs=2, env_config=CFG)
    plain.seed(7)
    raw, memory, starts = plain.reset(), None, np.ones(2, bool)
    for _ in range(130):  # past one episode end (120 steps)
        obs, reward, done, info = venv.step(np.zeros((2, 1), np.float32))
        action, memory = law.base.predict(raw, memory, starts)
        raw, reward_law, starts, _ = plain.step(action)
        np.testing.assert_array_equal(reward, reward_law)
        np.testing.assert_array_equal(obs[:, : raw.shape[1]], raw)
        for i in np.flatnonzero(done):
            terminal = info[i]["terminal_observation"]
            assert terminal.shape == (CFG.observation_layout.size + 4,)


def test_reward_per_sea_state_divides_by_hs_squared():
    from training.vec_wrappers import SeaStateRewardScale

    cfg = CFG.replace(sea_state=SeaState(Hs=2.0, Tp=7.0))
    a, b = (
        WaveToWireVecEnv(num_envs=1, env_config=cfg),
        WaveToWireVecEnv(num_envs=1, env_config=cfg),
    )
    scaled = SeaStateRewardScale(b)
    a.seed(2), scaled.seed(2)
    a.reset(), scaled.reset()
    for _ in range(5):
        action = np.array([[0.1]], np.float32)
        r = a.step(action)[1]
        np.testing.assert_allclose(scaled.step(action)[1], r / 4.0, rtol=1e-12)


@pytest.mark.parametrize(
    ("env_id", "residual"),
    [("wec_gym/WaveToWire-v1", LAW), ("wec_gym/WaveToWireScatter-v1", BLIND)],
    ids=["told", "blind"],
)
def test_a_short_residual_run_loads_as_a_residual_policy(env_id, residual, tmp_path):
    """The YAML's residual configurations train a few thousand steps, record their law
    and load back as a policy that acts on it."""
    from pathlib import Path

    from training.train import train

    conf = Path(__file__).parents[1] / "training" / "hyperparams" / "ppo-residual.yml"
    run = train(
        "ppo", env_id, run_dir=tmp_path / "run", hyperparams_file=conf,
        overrides={"n_envs": 2, "n_steps": 64, "batch_size": 64, "n_epochs": 1,
                   "residual": residual},
        env_kwargs={"warmup": 10.0, "episode_duration": 30.0}, total_timesteps=256,
        eval_seeds=(900,), eval_freq=128, checkpoint_freq=128, progress=False,
    )  # fmt: skip
    config = json.loads((run / "config.json").read_text())
    assert config["residual"]["base"] == residual["base"]
    policy = load_policy(run)
    assert policy.residual is not None
    assert policy.residual.to_dict() == config["residual"]
    cfg = policy.env_config.replace(sea_state=SeaState(Hs=1.0, Tp=7.0), sim_dt=0.004)
    power = evaluate(policy, cfg, (3,)).mean_load_power[0]
    assert math.isfinite(power) and power > 0.0
    if residual is BLIND:
        assert config["reward_per_sea_state"] is True


def test_the_told_base_is_tuned_when_the_yaml_gives_no_parameters():
    from training.vec_wrappers import residual_law

    cfg = CFG.replace(episode_duration=30.0)
    law = residual_law({"base": "wave-by-wave", "scale": 0.3}, cfg)
    assert isinstance(law.base, WaveByWaveAgent) and law.scale == 0.3
    assert law.base.k >= 0.0 and law.base.R0 > 0.0
    blind = residual_law(BLIND, cfg)
    assert isinstance(blind.base, EstimatedWaveByWaveAgent)


def test_predict_without_episode_start_keeps_the_laws_memory():
    """As every controller's state does (BatchPredictor): without ``episode_start`` the
    law's memory carries over from call to call, and ``episode_start`` resets it."""
    policy, _ = _policy(BLIND, 0.0)
    obs = np.zeros(CFG.observation_layout.size, np.float32)
    state = None
    for _ in range(5):
        _, state = policy.predict(obs, state)
    assert state[0][0].law.steps == 5
    _, state = policy.predict(obs, state, episode_start=np.array([True]))
    assert state[0][0].law.steps == 1
    with pytest.raises(ValueError, match="episode_start must hold one flag per env"):
        policy.predict(obs, state, episode_start=np.array([True, False]))
