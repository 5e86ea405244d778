"""Learned configurations of several training seeds in the benchmark.

A configuration folder of tiny policies (untrained PPO networks of different seeds, their
action biases set apart so that they act differently) is scored through ``wec-gym
benchmark --policies`` as one row per training seed; the statistics in the result are
checked against :mod:`wec_gym.benchmark.statistics` applied to scores recomputed here
from the rows' per-seed ratios, and the report and the JSON file against their promises.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import json
import re
import sys
import textwrap

import numpy as np
import pytest

from agents import PreviewAgent, SwitchingLoadAgent
from agents.suite import QUICK_PREVIEW_SETTINGS
from training.benchmark_cli import policy_configuration
from wec_gym import benchmark
from wec_gym.benchmark import (
    DEFAULT_LAW,
    INTERVAL_FIGURE,
    ORACLE,
    STATISTICS_CONFIDENCE,
    STATISTICS_REPS,
    STATISTICS_SEED,
    BenchmarkSeaState,
    BenchmarkSuite,
    LabelledController,
    results_schema,
    write_report,
)
from wec_gym.benchmark.statistics import aggregate_scores, compare, run_scores
from wec_gym.cli import main
from wec_gym.envs import EnvConfig, SeaState

#: Two sea states, two evaluation seeds (averaged before normalising), 10 s episodes.
SUITE = BenchmarkSuite(
    "training-seeds",
    (
        BenchmarkSeaState("irregular", SeaState(0.8, 2 * np.pi / 0.8)),
        BenchmarkSeaState("short-jonswap", SeaState(1.0, 5.0, "jonswap")),
    ),
    (1000, 1001), 10.0, warmup=10.0, oracle_seeds=(0,), tolerance=0.05,
    trace_sea_state="irregular",
)  # fmt: skip
#: The env of the tiny policies: the suite's plant and control interval.
POLICY_ENV = EnvConfig(warmup=10.0, episode_duration=10.0, history=2, ctrl_dt=SUITE.ctrl_dt)
#: Training seed of each run of the configuration folder, by folder name, and the bias of
#: its action (so that the runs differ); the row names come from the seeds.
RUNS = {"run-a": (11, 0.4), "run-b": (3, -0.4), "run-c": (7, 0.0)}
CONFIGURATION = "ppo-tiny"
SINGLE = "ppo-single"
LAW = "switching-law"


def _switching(cfg: EnvConfig) -> SwitchingLoadAgent:
    return SwitchingLoadAgent(2.4, 5.6, cfg)


def _ceiling() -> LabelledController:
    preview = functools.partial(PreviewAgent, **QUICK_PREVIEW_SETTINGS)
    return LabelledController(preview, "clairvoyant", "none", "the quick look-ahead")


class Hold:
    """A Predictor that holds one action; ``training_seed`` as a trained policy has it."""

    def __init__(self, action: float, training_seed: int | None = None) -> None:
        self.action = action
        self.training_seed = training_seed

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        return np.full(1, self.action, dtype=np.float32), state


def _write_config(run_dir, seed) -> None:
    config = {
        "algo": "ppo",
        "env_id": "wec_gym/WaveToWire-v1",
        "env_config": POLICY_ENV.to_dict(),
        "hyperparams": {"n_steps": 64},
        "seed": seed,
        "total_timesteps": 0,
    }
    run_dir.mkdir(parents=True)
    (run_dir / "config.json").write_text(json.dumps(config))


def _write_policy(run_dir, seed: int, bias: float) -> None:
    """An untrained PPO of this seed, in the run-folder format of ``load_policy``."""
    from stable_baselines3 import PPO

    from wec_gym.envs import WaveToWireEnv

    model = PPO(
        "MlpPolicy", WaveToWireEnv(env_config=POLICY_ENV), n_steps=64, batch_size=32,
        seed=seed, device="cpu",
    )  # fmt: skip
    model.policy.action_net.bias.data.fill_(bias)
    _write_config(run_dir, seed)
    model.save(run_dir / "model.zip")


OUTSIDE_MODULE = "training_seed_suite_for_the_benchmark"


@pytest.fixture(scope="module")
def cli_report(tmp_path_factory):
    """``wec-gym benchmark`` on a configuration folder, a single run and an outside law."""
    pytest.importorskip("stable_baselines3")
    root = tmp_path_factory.mktemp("policies")
    for folder, (seed, bias) in RUNS.items():
        _write_policy(root / CONFIGURATION / folder, seed, bias)
    (root / CONFIGURATION / "notes").mkdir()  # not a run: passed over
    _write_policy(root / SINGLE, 5, 0.2)
    source = root / "modules"
    source.mkdir()
    (source / f"{OUTSIDE_MODULE}.py").write_text(
        textwrap.dedent(
            """
            from agents import SwitchingLoadAgent
            from test_benchmark_training_seeds import SUITE

            def law(env_config):
                return SwitchingLoadAgent(2.4, 5.6, env_config)
            """
        )
    )
    out = tmp_path_factory.mktemp("report")
    with pytest.MonkeyPatch.context() as patch:
        patch.syspath_prepend(str(source))
        status = main(
            ["benchmark", "--suite", f"{OUTSIDE_MODULE}:SUITE", "--policies",
             str(root / CONFIGURATION), str(root / SINGLE), "--no-baselines", "--no-progress",
             "--controller", f"{LAW}={OUTSIDE_MODULE}:law", "--law", LAW, "--output", str(out)]
        )  # fmt: skip
        sys.modules.pop(OUTSIDE_MODULE, None)
    assert status == 0
    return out


def _seed_rows() -> list[str]:
    return [f"{CONFIGURATION}/seed-{seed}" for seed in sorted(s for s, _ in RUNS.values())]


def _ratios(data, controller: str) -> list[list[float]]:
    """Per sea state, the per-evaluation-seed ratios to the oracle of one row of the JSON."""
    rows = {(r["sea_state"], r["controller"]): r for r in data["rows"]}
    seas = [sea["name"] for sea in data["suite"]["sea_states"]]
    return [rows[(sea, controller)]["per_seed"]["ratio_to_oracle"] for sea in seas]


def _flat(data, prefix: str = "") -> dict[str, object]:
    """A nested mapping as one level, keys joined by dots (pytest.approx compares one)."""
    out: dict[str, object] = {}
    for key, value in data.items():
        if isinstance(value, dict):
            out.update(_flat(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value
    return out


# ---------------------------------------------------------------------------- rows
def test_a_configuration_folder_is_scored_as_one_row_per_training_seed(cli_report):
    data = json.loads((cli_report / "benchmark.json").read_text())
    seeds = _seed_rows()
    assert data["configurations"] == {CONFIGURATION: seeds, SINGLE: [SINGLE]}
    assert data["law"] == LAW
    for row in [*seeds, SINGLE]:
        assert row in data["controllers"]
        assert data["controllers"][row]["kind"] == "predictor"
    assert [data["controllers"][r]["training_seed"] for r in seeds] == [3, 7, 11]
    assert data["controllers"][SINGLE]["training_seed"] == 5
    assert data["controllers"][LAW]["training_seed"] is None
    assert data["controllers"][ORACLE]["training_seed"] is None
    # the same waves for every row; the seeds' policies act differently
    rows = [r for r in data["rows"] if r["sea_state"] == "irregular"]
    assert {tuple(r["per_seed"]["seeds"]) for r in rows} == {SUITE.seeds}
    powers = {r["controller"]: r["per_seed"]["mean_load_power"] for r in rows}
    assert len({tuple(powers[r]) for r in seeds}) == len(seeds)


def test_policy_configuration_names_rows_by_the_recorded_seed(tmp_path):
    for folder, (seed, _) in RUNS.items():
        _write_config(tmp_path / "cfg" / folder, seed)
    name, runs = policy_configuration(tmp_path / "cfg")
    assert name == "cfg"
    assert list(runs) == ["cfg/seed-3", "cfg/seed-7", "cfg/seed-11"]  # by seed, as numbers
    assert runs["cfg/seed-11"] == tmp_path / "cfg" / "run-a"
    assert policy_configuration(tmp_path / "cfg" / "run-b") == ("run-b", {
        "run-b": tmp_path / "cfg" / "run-b"
    })  # fmt: skip
    _write_config(tmp_path / "twice" / "a", 4)
    _write_config(tmp_path / "twice" / "b", 4)
    with pytest.raises(
        ValueError,
        match=r"--policies: '.*/a' and '.*/b' of configuration 'twice' both record training seed 4",
    ):
        policy_configuration(tmp_path / "twice")
    _write_config(tmp_path / "unseeded" / "a", None)
    with pytest.raises(ValueError, match=r"training seed as an integer >= 0 under \"seed\".*None"):
        policy_configuration(tmp_path / "unseeded")
    (tmp_path / "empty" / "notes").mkdir(parents=True)
    with pytest.raises(ValueError, match=r"neither a run directory .* nor a configuration folder"):
        policy_configuration(tmp_path / "empty")


# ---------------------------------------------------------------------------- statistics
def test_the_statistics_are_those_of_the_run_scores_recomputed_from_the_rows(cli_report):
    data = json.loads((cli_report / "benchmark.json").read_text())
    stats = data["statistics"]
    assert (stats["reps"], stats["confidence"], stats["seed"]) == (
        STATISTICS_REPS, STATISTICS_CONFIDENCE, STATISTICS_SEED,
    )  # fmt: skip
    ceiling = _ratios(data, data["ceiling"])
    seeds = _seed_rows()
    scores = run_scores([_ratios(data, row) for row in seeds], ceiling)
    law = run_scores([_ratios(data, LAW)], ceiling)
    # the evaluation seeds are averaged before normalising: the table's gap closed
    for k, row in enumerate(seeds):
        for m, sea in enumerate(stats["sea_states"]):
            assert data["gap_closed"][sea][row] == pytest.approx(scores[k, m], rel=1e-12)
    config = stats["configurations"][CONFIGURATION]
    assert [run["controller"] for run in config["runs"]] == seeds
    assert [run["training_seed"] for run in config["runs"]] == [3, 7, 11]
    table = [[run["scores"][sea] for sea in stats["sea_states"]] for run in config["runs"]]
    np.testing.assert_allclose(table, scores, rtol=1e-12)
    assert [stats["law_scores"][sea] for sea in stats["sea_states"]] == pytest.approx(law[0])
    options = {"reps": STATISTICS_REPS, "confidence": STATISTICS_CONFIDENCE}
    expected = aggregate_scores(scores, **options, seed=STATISTICS_SEED).to_dict()
    assert _flat(config["aggregate"]) == pytest.approx(_flat(expected), rel=1e-12)
    assert (config["n_runs"], config["n_sea_states"]) == (3, 2)
    assert config["iqm"] == pytest.approx(expected["iqm"]["estimate"], rel=1e-12)
    comparison = compare(scores, law, **options, seed=STATISTICS_SEED, y_fixed=True).to_dict()
    assert _flat(config["comparison"]) == pytest.approx(_flat(comparison), rel=1e-12)
    # P(X > law): the share of runs above the law on each sea state, averaged
    share = float(np.mean((scores > law).mean(axis=0)))
    assert config["comparison"]["improvement"]["estimate"] == pytest.approx(share, rel=1e-12)
    assert config["note"] is None
    # the only configuration with an interval: no ranking, so no "best"
    assert stats["best"] is None and "none to rank it against" in stats["best_note"]


def test_a_single_run_configuration_gives_no_interval_and_the_report_says_why(cli_report):
    data = json.loads((cli_report / "benchmark.json").read_text())
    single = data["statistics"]["configurations"][SINGLE]
    assert single["n_runs"] == 1 and single["aggregate"] is None and single["comparison"] is None
    assert "1 training seed" in single["note"] and "at least 2" in single["note"]
    ceiling = _ratios(data, data["ceiling"])
    score = run_scores([_ratios(data, SINGLE)], ceiling)
    assert single["mean"] == pytest.approx(float(score.mean()), rel=1e-12)
    text = (cli_report / "benchmark.md").read_text()
    line = next(x for x in text.splitlines() if x.startswith(f"| {SINGLE} | 1 |"))
    assert "none: 1 training seed" in line and "[" not in line  # no interval printed
    assert f"- {SINGLE}: 1 training seed: an interval over training seeds needs at least 2" in text


def test_the_report_has_the_statistics_table_and_the_interval_figure(cli_report):
    data = json.loads((cli_report / "benchmark.json").read_text())
    config = data["statistics"]["configurations"][CONFIGURATION]
    text = (cli_report / "benchmark.md").read_text()
    section = text.split("## Statistics over training seeds", 1)[1].split("\n## ", 1)[0]
    assert "| configuration | runs | IQM [-] | IQM 95 % interval | mean [-] |" in section
    line = next(x for x in section.splitlines() if x.startswith(f"| {CONFIGURATION} | 3 |"))
    iqm = config["aggregate"]["iqm"]
    assert f"| {iqm['estimate']:.3f} | [{iqm['low']:.3f}, {iqm['high']:.3f}] |" in line
    comparison = config["comparison"]
    verdict = (
        f"clear win over {LAW}" if comparison["x_wins"]
        else f"clear win of {LAW}" if comparison["y_wins"] else "no clear winner"
    )  # fmt: skip
    assert line.endswith(f"| {verdict} |")
    assert f"| {LAW} (the law) | no training seeds |" in section
    assert f"- {CONFIGURATION} against {LAW}: {verdict}" in section
    for row in _seed_rows():
        assert re.search(rf"\| {CONFIGURATION} \| {re.escape(row)} \| \d+ \|", section)
    figure = cli_report / INTERVAL_FIGURE
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"]({INTERVAL_FIGURE})" in section
    # the summary's raw-mean leader is not called "best"; a seed row points to its statistics
    summary = text.split("## Summary", 1)[1].split("\n## ", 1)[0]
    assert "best blind" not in summary and "The highest mean ratio" in summary


# ---------------------------------------------------------------------------- JSON
def test_the_results_file_round_trips_and_validates_against_the_schema(cli_report):
    jsonschema = pytest.importorskip("jsonschema")
    validator = jsonschema.Draft202012Validator(results_schema())
    text = (cli_report / "benchmark.json").read_text()
    data = json.loads(text)
    assert json.loads(json.dumps(data, allow_nan=False)) == data
    validator.validate(data)
    assert data["schema_version"] == benchmark.RESULTS_SCHEMA_VERSION == 2

    def broken(change):
        copied = copy.deepcopy(data)
        change(copied)
        return copied

    config = CONFIGURATION
    breakages = {
        "no statistics": lambda d: d.pop("statistics"),
        "no configurations": lambda d: d.pop("configurations"),
        "an empty configuration": lambda d: d["configurations"].update({config: []}),
        "a run without its seed": lambda d: d["statistics"]["configurations"][config]["runs"][
            0
        ].pop("training_seed"),
        "a score as text": lambda d: d["statistics"]["configurations"][config]["runs"][0][
            "scores"
        ].update(irregular="0.5"),
        "an interval of one run": lambda d: d["statistics"]["configurations"][config][
            "aggregate"
        ].update(n_runs=1),
        "a probability as text": lambda d: d["statistics"]["configurations"][config]["comparison"][
            "improvement"
        ].update(estimate="high"),
        "a negative training seed": lambda d: d["controllers"][_seed_rows()[0]].update(
            training_seed=-1
        ),
    }
    for what, change in breakages.items():
        assert not validator.is_valid(broken(change)), what


def test_a_library_result_round_trips_through_json():
    controllers = {
        "preview": _ceiling(),
        "hold/seed-0": Hold(-0.3, 0),
        "hold/seed-1": Hold(0.3, 1),
        DEFAULT_LAW: LabelledController(_switching, "blind", "none", "stands in for the law"),
    }
    result = benchmark.run(
        controllers, SUITE, progress=False, trace=False, ceiling="preview",
        configurations={"hold": ("hold/seed-0", "hold/seed-1")},
    )  # fmt: skip
    assert result.law == DEFAULT_LAW  # the default law, present in the run
    assert result.configurations == {"hold": ("hold/seed-0", "hold/seed-1")}
    assert result.training_seed("hold/seed-1") == 1 and result.configuration_of(ORACLE) is None
    stats = result.training_seed_statistics()
    assert stats is not None and stats.law == DEFAULT_LAW
    assert json.loads(result.to_json()) == result.to_dict()
    assert (
        result.to_dict()["statistics"]["configurations"]["hold"]["runs"][1]["training_seed"] == 1
    )
    again = result.training_seed_statistics()
    assert again is not None
    assert again.configurations["hold"].aggregate == stats.configurations["hold"].aggregate


# ---------------------------------------------------------------------------- groupings
def test_bad_groupings_are_refused_before_anything_runs():
    rows = {"preview": _ceiling(), "a/seed-0": Hold(0.0, 0), "a/seed-1": Hold(0.1, 1)}
    rows["law"] = Hold(0.2)

    def run(**kwargs):
        return benchmark.run(rows, SUITE, progress=False, trace=False, ceiling="preview", **kwargs)

    bad = [
        ({"configurations": {"a": ["a/seed-0", "nope"]}},
         ValueError, r"configurations\['a'\] names 'nope', which is not a row of the run"),
        ({"configurations": {"a": ["a/seed-0"], "b": ["a/seed-0"]}},
         ValueError, r"configurations\['a'\] and configurations\['b'\] both name the row 'a/seed-0'"),
        ({"configurations": {"a": ["a/seed-0", "a/seed-0"]}},
         ValueError, r"configurations\['a'\] names the row 'a/seed-0' twice"),
        ({"configurations": {"a": []}}, ValueError, r"configurations\['a'\] must name at least one"),
        ({"configurations": {"a": "a/seed-0"}}, TypeError, r"configurations\['a'\] must be a sequence"),
        ({"configurations": ["a/seed-0"]}, TypeError, r"configurations must map configuration names"),
        ({"configurations": {"": ["a/seed-0"]}}, TypeError, r"keyed by non-empty names"),
        ({"configurations": {"a": [ORACLE]}}, ValueError, r"names 'oracle', a reference"),
        ({"configurations": {"a": ["preview"]}}, ValueError, r"names 'preview', the ceiling"),
        ({"law": "nope"}, ValueError, r"law must be a row of the run.*got 'nope'"),
        ({"law": "preview"}, ValueError, r"law must not be the ceiling 'preview'"),
        ({"configurations": {"a": ["a/seed-0", "a/seed-1"]}, "law": "a/seed-1"},
         ValueError, r"law must be a row with no training seeds.*configurations\['a'\]"),
    ]  # fmt: skip
    for kwargs, error, message in bad:
        with pytest.raises(error, match=message):
            run(**kwargs)
    # a result built by hand is held to the same rules
    result = run(configurations={"a": ["a/seed-0"]}, law="law")
    with pytest.raises(ValueError, match=r"configurations\['b'\] names 'ghost'"):
        dataclasses.replace(result, configurations={"b": ("ghost",)})
    assert result.law == "law" and run().law is None  # no row wave-by-wave: no law


def test_without_intervals_or_a_ceiling_the_report_says_why(tmp_path):
    rows = {"preview": _ceiling(), "one/seed-4": Hold(0.1, 4), "other": Hold(0.0)}
    single = benchmark.run(
        rows, SUITE, progress=False, trace=False, ceiling="preview",
        configurations={"one": ["one/seed-4"], "other": ["other"]},
    )  # fmt: skip
    stats = single.training_seed_statistics()
    assert stats is not None and not stats.aggregates and stats.best is None
    assert stats.configurations["other"].training_seeds == (None,)
    files = write_report(single, tmp_path / "single")
    assert "interval_figure" not in files and not (tmp_path / "single" / INTERVAL_FIGURE).exists()
    text = files["markdown"].read_text()
    assert "No figure of intervals: no configuration has 2 training seeds or more." in text
    assert "no law to compare with" in text
    # no ceiling: no normalised score, and the report and the JSON say so
    no_ceiling = benchmark.run(
        {"one/seed-4": Hold(0.1, 4)}, SUITE, progress=False, trace=False,
        configurations={"one": ["one/seed-4"]},
    )  # fmt: skip
    assert no_ceiling.training_seed_statistics() is None
    data = no_ceiling.to_dict()
    assert data["statistics"] is None and "no ceiling" in data["statistics_unavailable"]
    text = write_report(no_ceiling, tmp_path / "none")["markdown"].read_text()
    assert "## Statistics over training seeds\n\nNone are given: the run has no ceiling" in text
