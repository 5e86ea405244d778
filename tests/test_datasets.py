"""``wec-gym dataset``: Minari datasets of the benchmark's controllers.

A round trip through Minari (written by the command, read by ``minari.load_dataset``),
rewards checked by replaying the recorded actions in a fresh env, the metadata, and the
refusal of bad input. Episodes are 10 s after a 5 s warm-up to keep the file quick.
"""

from __future__ import annotations

import json
import re
import sys

import gymnasium as gym
import minari
import numpy as np
import pytest

from agents.datasets import (
    DATASET_OBSERVATIONS,
    FIRST_HELD_OUT_SEED,
    collect_dataset,
    dataset_env_config,
    load_dataset,
)
from agents.datasets import main as dataset_main
from wec_gym.cli import main
from wec_gym.envs import SCATTER_ENV_ID, TRAINING_SCATTER, EnvConfig

SHORT = ["--duration", "10", "--warmup", "5", "--no-progress"]
MINARI_METADATA = {"author": "wec-gym tests", "author_email": "tests@example.org",
                   "code_permalink": "https://example.org/wec-gym"}  # fmt: skip
MINARI_FLAGS = ["--author", MINARI_METADATA["author"],
                "--author-email", MINARI_METADATA["author_email"],
                "--code-permalink", MINARI_METADATA["code_permalink"]]  # fmt: skip


@pytest.fixture(scope="module")
def oracle_dataset(tmp_path_factory):
    """Two oracle episodes (seeds 3 and 5) written by ``wec-gym dataset``."""
    output = tmp_path_factory.mktemp("minari")
    argv = ["dataset", "--controller", "oracle", "--output", str(output),
            "--dataset-id", "tests/scatter/oracle-v0", "--seeds", "3", "5",
            *SHORT, *MINARI_FLAGS]  # fmt: skip
    assert main(argv) == 0
    return output, "tests/scatter/oracle-v0"


def test_round_trip_through_minari(oracle_dataset, monkeypatch):
    output, dataset_id = oracle_dataset
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(output))
    dataset = minari.load_dataset(dataset_id)
    assert dataset.total_episodes == 2 and dataset.total_steps == 2 * 20
    steps = dataset_env_config(10.0, 5.0).episode_steps
    for episode in dataset.iterate_episodes():
        # the env's own observation: no sea state appended for the oracle
        assert episode.observations.shape == (steps + 1, len(DATASET_OBSERVATIONS))
        assert episode.observations.dtype == np.float32
        assert episode.actions.shape == (steps, 1) and episode.actions.dtype == np.float32
        assert episode.rewards.shape == (steps,)
        assert np.all(np.abs(episode.actions) <= 1.0)
        assert set(episode.infos) >= {"Hs", "Tp", "load_energy", "resistance", "time"}
        assert episode.infos["Hs"].shape == (steps + 1,)
        assert episode.truncations[-1] and not episode.terminations.any()
    assert dataset.observation_space.shape == (len(DATASET_OBSERVATIONS),)
    assert dataset.spec.env_spec.id == SCATTER_ENV_ID
    assert "DataCollector" not in dataset.storage.metadata["eval_env_spec"]


def test_rewards_are_the_env_rewards_of_the_recorded_actions(oracle_dataset):
    output, dataset_id = oracle_dataset
    dataset = load_dataset(output, dataset_id)
    (metadata,) = dataset.storage.get_episode_metadata([1])
    assert metadata["seed"] == 5
    episode = dataset[1]
    # a fresh env from the dataset's own spec, and one from the recorded env config
    recorded = EnvConfig.from_dict(dataset.storage.metadata["wec_gym"]["env_config"])
    assert recorded == dataset_env_config(10.0, 5.0)
    for env in (dataset.recover_environment(), gym.make(SCATTER_ENV_ID, env_config=recorded)):
        obs, info = env.reset(seed=metadata["seed"])
        np.testing.assert_array_equal(obs, episode.observations[0])
        assert (info["Hs"], info["Tp"]) == (metadata["Hs"], metadata["Tp"])
        rewards = []
        for action in episode.actions:
            obs, reward, _, truncated, _ = env.step(action)
            rewards.append(reward)
        np.testing.assert_array_equal(rewards, episode.rewards)
        np.testing.assert_array_equal(obs, episode.observations[-1])
        assert truncated
        env.close()


def test_metadata_records_the_env_seeds_controller_and_sea_states(oracle_dataset):
    output, dataset_id = oracle_dataset
    dataset = load_dataset(output, dataset_id)
    metadata = dataset.storage.metadata
    for key, value in MINARI_METADATA.items():
        assert metadata[key] in (value, {value})
    assert (
        "oracle" in metadata["algorithm_name"] and "SeaStateOracleAgent" in metadata["description"]
    )
    own = metadata["wec_gym"]
    assert own["env_id"] == SCATTER_ENV_ID and own["env_version"] == 1
    assert EnvConfig.from_dict(own["env_config"]).sea_state == TRAINING_SCATTER
    assert own["env_config"]["ctrl_dt"] == 0.5
    assert own["env_config"]["observations"] == list(DATASET_OBSERVATIONS)
    assert own["wave_seeds"] == [3, 5]
    assert own["controller"]["name"] == "oracle"
    assert own["controller"]["class"] == "agents.baselines.SeaStateOracleAgent"
    assert own["controller"]["track"] == "told-sea-state"
    assert own["controller"]["settings"] == {"table": "optimal_load_pierson-moskowitz.nc"}
    assert [s["seed"] for s in own["sea_states"]] == [3, 5]
    scatter = {(s.Hs, s.Tp) for s in TRAINING_SCATTER.sea_states}
    episodes = list(dataset.storage.get_episode_metadata([0, 1]))
    for sea, episode_metadata, episode in zip(own["sea_states"], episodes, dataset, strict=True):
        assert (sea["Hs"], sea["Tp"]) in scatter
        assert (episode_metadata["Hs"], episode_metadata["Tp"]) == (sea["Hs"], sea["Tp"])
        assert np.all(episode.infos["Hs"] == sea["Hs"]) and np.all(
            episode.infos["Tp"] == sea["Tp"]
        )
    assert [e["name"] for e in own["observations"]] == list(DATASET_OBSERVATIONS)
    assert own["wec_gym_version"] and own["command"].startswith("wec-gym dataset ")
    json.dumps(own)  # plain data


def test_an_existing_dataset_is_refused_unless_overwritten(oracle_dataset, capsys, tmp_path):
    output, dataset_id = oracle_dataset
    argv = ["dataset", "--controller", "oracle", "--output", str(output), "--dataset-id",
            dataset_id, "--episodes", "1", *SHORT, *MINARI_FLAGS]  # fmt: skip
    assert main(argv) == 2
    error = capsys.readouterr().err
    assert "already exists" in error and dataset_id in error and "--overwrite" in error
    assert load_dataset(output, dataset_id).total_episodes == 2  # untouched

    # a folder that is not a Minari dataset is never deleted, --overwrite or not
    (tmp_path / "tests" / "other-v0").mkdir(parents=True)
    argv = ["dataset", "--controller", "oracle", "--output", str(tmp_path), "--dataset-id",
            "tests/other-v0", "--overwrite", *SHORT]  # fmt: skip
    assert main(argv) == 2
    assert "is not a Minari dataset" in capsys.readouterr().err
    assert (tmp_path / "tests" / "other-v0").is_dir()


def test_preview_dataset_holds_the_env_observation_and_overwrites(tmp_path):
    settings = {"horizon": 1.0, "candidates": 4, "lookahead_dt": 5e-3}
    arguments = dict(
        seeds=[7], duration=5.0, warmup=5.0, preview=settings, progress=False,
        **MINARI_METADATA,
    )  # fmt: skip
    first = collect_dataset("preview", tmp_path, "tests/preview-v0", **arguments)
    assert first.total_episodes == 1
    with pytest.raises(ValueError, match="already exists"):
        collect_dataset("preview", tmp_path, "tests/preview-v0", **arguments)
    dataset = collect_dataset(
        "preview", tmp_path, "tests/preview-v0", overwrite=True, **(arguments | {"seeds": [8]})
    )
    assert dataset.total_episodes == 1
    assert dataset.storage.metadata["wec_gym"]["wave_seeds"] == [8]
    episode = dataset[0]
    # the plan that PreviewObservation appends for the controller is not recorded
    assert episode.observations.shape == (11, len(DATASET_OBSERVATIONS))
    controller = dataset.storage.metadata["wec_gym"]["controller"]
    assert controller["track"] == "clairvoyant"
    assert controller["settings"]["horizon"] == 1.0 and controller["settings"]["candidates"] == 4
    # the observed resistance is the action in force: the previous step's action
    resistance = DATASET_OBSERVATIONS.index("resistance")
    np.testing.assert_allclose(
        episode.observations[1:, resistance], episode.actions[:, 0], atol=1e-6
    )


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (
            ["--seeds", "5", str(FIRST_HELD_OUT_SEED)],
            r"wave seeds must be in \[0, 899\]; got \[900\]",
        ),
        (["--seeds", "1000"], "benchmark's .*evaluation 1000 and above"),
        (["--episodes", "901"], r"episodes must be in \[1, 900\] without seeds .*; got 901"),
        (["--episodes", "0"], "episodes must be an integer >= 1; got 0"),
        (["--episodes", "3", "--seeds", "1", "2"], "episodes = 3 does not match the 2 seeds"),
        (["--seeds", "1", "1"], r"seeds must not repeat a seed; got \[1, 1\]"),
        (["--duration", "10.3"], "duration = 10.3 s .*whole multiple of ctrl_dt = 0.5 s"),
        (["--warmup", "0.0005"], "warmup = 0.0005 s .*whole multiple of sim_dt"),
        (["--warmup", "4000"], r"warmup = 4000.0 s .*\[0, 3600\] s"),
        (["--dataset-id", "no-version"], r"dataset_id must be \(namespace/\)name-v<version>"),
        (["--dataset-id", "a b-v0"], "dataset_id must be .*got 'a b-v0'"),
        (["--preview-horizon", "2"], "--preview-horizon would be ignored"),
    ],
)
def test_bad_options_are_refused_before_any_episode(tmp_path, capsys, options, message):
    argv = ["dataset", "--controller", "oracle", "--output", str(tmp_path / "out"),
            *options, "--no-progress"]  # fmt: skip
    assert main(argv) == 2
    assert re.search(message, capsys.readouterr().err)
    assert not (tmp_path / "out").exists()


def test_bad_arguments_of_the_function_and_the_parser(tmp_path, capsys):
    with pytest.raises(ValueError, match=r"controller must be one of \['oracle'"):
        collect_dataset("constant", tmp_path)
    with pytest.raises(ValueError, match="preview settings are for controller 'preview'"):
        collect_dataset("oracle", tmp_path, preview={"horizon": 1.0})
    with pytest.raises(ValueError, match=r"preview settings .*candidates must be"):
        collect_dataset("preview", tmp_path, preview={"candidates": 1})
    with pytest.raises(ValueError, match=r"preview settings .*unexpected keyword"):
        collect_dataset("preview", tmp_path, preview={"look": 1.0})
    with pytest.raises(TypeError, match="seeds"):
        collect_dataset("oracle", tmp_path, seeds=[1.5])
    with pytest.raises(ValueError, match="output must be a folder"):
        (tmp_path / "file").write_text("")
        collect_dataset("oracle", tmp_path / "file", episodes=1)
    with pytest.raises(SystemExit):
        dataset_main(["--controller", "nope", "--output", str(tmp_path)])
    assert "invalid choice: 'nope'" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        dataset_main(["--controller", "oracle", "--output", str(tmp_path), "--seeds", "-1"])
    assert "must be a seed, an integer >= 0; got -1" in capsys.readouterr().err
    assert not list(tmp_path.glob("tests*")) and not list(tmp_path.glob("wec_gym*"))


def test_a_missing_extra_is_reported_with_the_install_command(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "jax", None)  # as if the dataset extra were not installed
    argv = ["dataset", "--controller", "oracle", "--output", str(tmp_path), *SHORT]
    assert main(argv) == 2
    error = capsys.readouterr().err
    assert "the package jax" in error
    assert 'pip install "wec-gym[dataset]"' in error
    assert not list(tmp_path.iterdir())
