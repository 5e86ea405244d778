"""Teacher and student: the dataset holds the teacher's corrections, behaviour cloning
fits them, and a tiny run clones, evaluates and loads back as a residual policy."""

import json
from pathlib import Path

import numpy as np
import pytest

from agents import load_policy
from agents.residual import ResidualLaw
from training.imitation import Imitation, behaviour_clone, teacher_dataset
from wec_gym.envs import EnvConfig, SeaState

OBSERVED = ("eta", "velocity", "dc_voltage", "position", "resistance")
CFG = EnvConfig(
    sea_state=SeaState(Hs=1.0, Tp=7.0), ctrl_dt=0.5, sim_dt=0.004, observations=OBSERVED,
    warmup=10.0, episode_duration=20.0,
)  # fmt: skip
LAW = {"base": "wave-by-wave", "scale": 2.0, "R0": 3.0, "k": 0.9, "phi": -2.4,
       "forecast": {"steps": 2, "order": 4, "window": 30.0}}  # fmt: skip
TEACHER = {"horizon": 1.0, "candidates": 4}


def test_the_dataset_holds_the_teachers_corrections_and_the_teacher_drives():
    """Driven by the teacher, each correction is the teacher's action less the law's,
    over the scale: composing it with the law gives the action the teacher applied."""
    from agents import PreviewAgent
    from wec_gym.evaluation import evaluate

    law = ResidualLaw.from_dict(LAW, CFG)
    data = teacher_dataset(CFG, law, TEACHER, [3])
    assert data.observations.shape == (40, len(OBSERVED) + law.n_features)
    assert np.all(np.abs(data.corrections) <= 1.0)
    base = data.observations[:, len(OBSERVED)]  # the law's action, the first feature
    rebuilt = law.compose(base, data.corrections)
    distance = np.abs(rebuilt - np.linspace(-1.0, 1.0, 4)[None, :]).min(axis=1)
    assert np.all(distance < 1e-5)  # every action rebuilt is one of the candidates
    teacher = evaluate(PreviewAgent(CFG, **TEACHER), CFG, (3,)).mean_load_power[0]
    np.testing.assert_allclose(data.load_energy / data.duration, teacher, rtol=1e-9)


def test_behaviour_cloning_fits_a_known_mapping():
    """A policy cloned on a linear map of its input reproduces it (error < 0.05 on a
    target of spread 0.5), and the loss falls."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env

    model = PPO("MlpPolicy", make_vec_env("Pendulum-v1", n_envs=1), seed=0, device="cpu")
    rng = np.random.default_rng(0)
    obs = rng.uniform(-1, 1, size=(4000, 3)).astype(np.float32)
    target = (0.5 * obs[:, :1] - 0.2 * obs[:, 1:2]).astype(np.float32)
    losses = behaviour_clone(model.policy, obs, target, 30, 128, 3e-3, seed=0)
    assert losses[-1] < losses[0]
    predicted, _ = model.predict(obs[:200], deterministic=True)
    assert np.sqrt(np.mean((np.clip(predicted, -2, 2) - target[:200]) ** 2)) < 0.05


@pytest.mark.parametrize(
    ("settings", "match"),
    [({"episodes": 0}, "episodes"), ({"bogus": 1}, "unknown"), ({"teacher": 3}, "teacher")],
)
def test_bad_imitation_settings_are_named(settings, match):
    with pytest.raises((ValueError, TypeError), match=match):
        Imitation.from_dict(settings)


def test_a_tiny_student_run_clones_evaluates_and_loads(tmp_path):
    from training.train import train

    conf = Path(__file__).parents[1] / "training" / "hyperparams" / "ppo-student.yml"
    run = train(
        "ppo", run_dir=tmp_path / "run", hyperparams_file=conf,
        overrides={"n_envs": 2, "n_steps": 64, "batch_size": 64, "n_epochs": 1,
                   "residual": LAW,
                   "imitation": {"teacher": TEACHER, "episodes": 1, "dagger_rounds": 1,
                                 "epochs": 2}},
        env_kwargs={"warmup": 10.0, "episode_duration": 20.0}, total_timesteps=128,
        eval_seeds=(900,), eval_freq=128, checkpoint_freq=128, progress=False,
    )  # fmt: skip
    rounds = json.loads((run / "imitation.json").read_text())
    assert [r["samples"] for r in rounds] == [40.0, 80.0]
    config = json.loads((run / "config.json").read_text())
    assert config["imitation"]["episodes"] == 1 and config["residual"]["forecast"]["steps"] == 2
    curve = (run / "learning_curve.csv").read_text().splitlines()
    assert curve[1].startswith("0.0,")  # the cloned student is evaluated before any RL
    policy = load_policy(run)
    assert policy.residual is not None and policy.residual.forecast is not None
    with pytest.raises(ValueError, match="imitation needs a residual"):
        train(
            "ppo", run_dir=tmp_path / "other", overrides={"imitation": {"episodes": 1}},
            env_kwargs={"warmup": 10.0, "episode_duration": 20.0}, total_timesteps=64,
            progress=False,
        )  # fmt: skip
