"""The benchmark's protocol: one control interval for every row, track and tuning labels,
one name per controller, the results schema."""

from __future__ import annotations

import copy
import functools
import json
from importlib import resources

import numpy as np
import pytest

from agents import PreviewAgent
from agents.suite import (
    PREVIEW,
    PREVIEW_SETTINGS,
    QUICK_PREVIEW,
    QUICK_PREVIEW_SETTINGS,
    SWITCHING_FIXED,
    SWITCHING_TUNED,
    default_controllers,
    preview_name,
)
from training.benchmark_cli import shipped_policy_dirs
from wec_gym import benchmark
from wec_gym.benchmark import (
    CONTROL_INTERVAL,
    FULL,
    ORACLE,
    QUICK,
    TRACKS,
    TUNED_CONSTANT,
    TUNINGS,
    BenchmarkSeaState,
    BenchmarkSuite,
    LabelledController,
    inferred_labels,
    results_schema,
    write_report,
)
from wec_gym.envs import EnvConfig, RegularSea, SeaState

#: One sea state, one held-out seed, 10 s episodes: the cheapest suite that runs.
SUITE = BenchmarkSuite(
    "protocol", (BenchmarkSeaState("irregular", SeaState(0.8, 2 * np.pi / 0.8)),), (1000,),
    10.0, warmup=10.0, oracle_seeds=(0,), tolerance=0.05, trace_sea_state="irregular",
)  # fmt: skip


class DecisionCounter:
    """A Predictor that holds the middle of the range and counts its decisions per episode."""

    def __init__(self, env_config: EnvConfig | None = None) -> None:
        if env_config is not None:
            self.env_config = env_config
        self.episodes: list[int] = []

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        if episode_start is not None and bool(np.asarray(episode_start).reshape(-1)[0]):
            self.episodes.append(0)
        self.episodes[-1] += 1
        return np.zeros(1, dtype=np.float32), state


# ---------------------------------------------------------------------------- control interval
def test_the_standard_suites_act_at_the_shipped_policies_interval():
    assert QUICK.ctrl_dt == FULL.ctrl_dt == CONTROL_INTERVAL == SUITE.ctrl_dt
    dirs = shipped_policy_dirs()
    assert dirs
    for run_dir in dirs:
        config = json.loads((run_dir / "config.json").read_text())
        trained = EnvConfig.from_dict(config["env_config"])
        assert trained.ctrl_dt == QUICK.ctrl_dt, run_dir.name
        for suite in (QUICK, FULL):  # accepted: no refusal
            assert suite.env_config_for(suite.sea_states[0], trained).ctrl_dt == suite.ctrl_dt
    assert QUICK.to_dict()["ctrl_dt"] == CONTROL_INTERVAL


def test_every_row_decides_once_per_control_interval():
    counter, built = DecisionCounter(), []

    def factory(cfg: EnvConfig) -> DecisionCounter:
        built.append(DecisionCounter(cfg))
        return built[-1]

    out = benchmark.run({"plain": counter, "built": factory}, SUITE, progress=False, trace=False)
    steps = round(SUITE.episode_duration / SUITE.ctrl_dt)
    assert counter.episodes == [steps] * len(SUITE.seeds)
    assert [n for b in built for n in b.episodes] == [steps] * len(SUITE.seeds)
    assert {row.ctrl_dt for row in out.rows} == {SUITE.ctrl_dt} and out.ctrl_dt == SUITE.ctrl_dt
    assert out.to_dict()["ctrl_dt"] == SUITE.ctrl_dt
    assert f"every controller acting every {SUITE.ctrl_dt:g} s" in out.table()


def test_a_controller_made_for_another_interval_is_refused():
    faster = EnvConfig(ctrl_dt=0.25)
    with pytest.raises(ValueError, match=r"controllers\['fast'\] acts every 0.25 s.*every 0.5 s"):
        benchmark.run({"fast": DecisionCounter(faster)}, SUITE, progress=False)
    with pytest.raises(ValueError, match=r"base acts every 0.25 s"):
        SUITE.env_config_for("irregular", faster)

    def factory(cfg: EnvConfig) -> DecisionCounter:
        return DecisionCounter(cfg.replace(ctrl_dt=0.25))

    with pytest.raises(ValueError, match=r"controller that controllers\['f'\] built acts every"):
        benchmark.run({"f": factory}, SUITE, progress=False, trace=False)


# ---------------------------------------------------------------------------- labels
def test_labels_are_checked_and_inferred_from_what_the_benchmark_gives():
    with pytest.raises(ValueError, match="track must be one of"):
        LabelledController(DecisionCounter(), "seeing", "none")
    with pytest.raises(ValueError, match="tuning must be one of"):
        LabelledController(DecisionCounter(), "blind", "sometimes")
    with pytest.raises(TypeError, match="description"):
        LabelledController(DecisionCounter(), "blind", "none", 3)  # type: ignore[arg-type]

    class ToldPredictor(DecisionCounter):
        observes_sea_state = True

    assert inferred_labels(DecisionCounter()) == ("blind", "none")
    assert inferred_labels(ToldPredictor()) == ("told-sea-state", "none")
    assert inferred_labels(DecisionCounter(EnvConfig())) == ("blind", "per-scatter")
    assert inferred_labels(DecisionCounter) == ("told-sea-state", "per-sea-state")  # a factory
    assert inferred_labels(DecisionCounter, ceiling=True)[0] == "clairvoyant"
    declared = LabelledController(DecisionCounter, "blind", "none")
    with pytest.raises(ValueError, match=r"controllers\['c'\] is the ceiling.*'clairvoyant'"):
        benchmark.run({"c": declared}, SUITE, progress=False, ceiling="c")


def test_rows_carry_their_labels_and_are_grouped_by_track():
    controllers = {
        "inferred": DecisionCounter(),
        "declared": LabelledController(
            DecisionCounter, "told-sea-state", "per-sea-state", "holds the middle"
        ),
    }
    out = benchmark.run(controllers, SUITE, progress=False, trace=False)
    assert (out.track("inferred"), out.tuning("inferred")) == ("blind", "none")
    assert (out.track("declared"), out.tuning("declared")) == ("told-sea-state", "per-sea-state")
    assert not out.controllers["inferred"]["labels_declared"]
    assert out.controllers["declared"]["labels_declared"]
    assert out.controllers["declared"]["description"] == "holds the middle"
    assert (out.track(ORACLE), out.track(TUNED_CONSTANT)) == ("told-sea-state", "clairvoyant")
    for row in out.rows:
        assert (row.track, row.tuning) == (out.track(row.controller), out.tuning(row.controller))
    assert out.controllers_by_track() == {
        "blind": ["inferred"],
        "told-sea-state": [ORACLE, "declared"],
        "clairvoyant": [TUNED_CONSTANT],
    }
    assert out.grouped_controller_names() == ["inferred", ORACLE, "declared", TUNED_CONSTANT]
    assert out.best_controller("blind") == "inferred"
    assert out.best_controller("clairvoyant") is None  # the references are never "best"
    with pytest.raises(ValueError, match="track"):
        out.best_controller("psychic")
    assert set(out.to_dict()["tracks"]) <= set(TRACKS)


def test_one_name_is_one_controller():
    quick = default_controllers(switching="fixed", preview=QUICK_PREVIEW_SETTINGS)
    full = default_controllers(switching="tuned", preview=PREVIEW_SETTINGS)
    own = default_controllers(switching=(1.0, 10.0))
    assert SWITCHING_FIXED in quick and SWITCHING_FIXED not in full
    assert SWITCHING_TUNED in full and SWITCHING_TUNED not in quick
    assert "switching(1,10)" in own and not {SWITCHING_FIXED, SWITCHING_TUNED} & set(own)
    assert QUICK_PREVIEW in quick and PREVIEW in full and QUICK_PREVIEW != PREVIEW
    assert preview_name(PREVIEW_SETTINGS) == PREVIEW
    assert preview_name({**PREVIEW_SETTINGS, "sweeps": 2}) == "preview(sweeps=2)"
    # a name shared by two sets is the same controller, with the same labels
    for name in set(quick) & set(full):
        a, b = quick[name], full[name]
        assert (a.track, a.tuning, a.description) == (b.track, b.tuning, b.description), name
    for entry in (*quick.values(), *full.values()):
        assert entry.track in TRACKS and entry.tuning in TUNINGS and entry.description
    assert (full[SWITCHING_TUNED].tuning, quick[SWITCHING_FIXED].tuning) == (
        "per-sea-state",
        "per-scatter",
    )
    only = default_controllers(preview=QUICK_PREVIEW_SETTINGS, baselines=False)
    assert list(only) == [QUICK_PREVIEW] and only[QUICK_PREVIEW].track == "clairvoyant"


# ---------------------------------------------------------------------------- schema
def test_the_schema_ships_in_the_package_and_is_draft_2020_12():
    jsonschema = pytest.importorskip("jsonschema")
    path = resources.files("wec_gym.benchmark").joinpath("results.schema.json")
    assert path.is_file()
    schema = results_schema()
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    jsonschema.Draft202012Validator.check_schema(schema)
    assert schema["properties"]["schema_version"]["const"] == benchmark.RESULTS_SCHEMA_VERSION
    assert schema["$defs"]["track"]["enum"] == list(TRACKS)
    assert schema["$defs"]["tuning"]["enum"] == list(TUNINGS)


def _broken(data, change):
    broken = copy.deepcopy(data)
    change(broken)
    return broken


#: Both kinds of sea state (the regular one has a yardstick), one seed, 10 s episodes.
SCHEMA_SUITE = BenchmarkSuite(
    "schema", (*SUITE.sea_states, BenchmarkSeaState("regular", RegularSea(0.4, 0.8))), (1000,),
    10.0, warmup=10.0, oracle_seeds=(0,), tolerance=0.05, trace_sea_state="irregular",
)  # fmt: skip


@pytest.fixture(scope="module")
def library_report(tmp_path_factory):
    """A real report of a tiny run: a ceiling, declared and inferred labels, traces."""
    controllers = {
        "preview": LabelledController(
            functools.partial(PreviewAgent, horizon=1.0, candidates=3, lookahead_dt=0.01),
            "clairvoyant", "none", "a short look-ahead",
        ),
        "counter": DecisionCounter(),
    }  # fmt: skip
    result = benchmark.run(controllers, SCHEMA_SUITE, progress=False, ceiling="preview")
    return write_report(result, tmp_path_factory.mktemp("library-report"))["json"]


def test_a_real_results_file_validates_and_a_broken_one_does_not(library_report):
    jsonschema = pytest.importorskip("jsonschema")
    validator = jsonschema.Draft202012Validator(results_schema())
    data = json.loads(library_report.read_text())
    validator.validate(data)
    assert data["ceiling"] == "preview" and set(data["yardsticks"]) == {"regular"}
    breakages = {
        "no rows": lambda d: d.pop("rows"),
        "no control interval": lambda d: d.pop("ctrl_dt"),
        "unknown track": lambda d: d["rows"][0].update(track="seeing"),
        "unknown tuning": lambda d: d["controllers"]["counter"].update(tuning="weekly"),
        "ratio as text": lambda d: d["rows"][0]["summary"].update(ratio_to_oracle="1.0"),
        "negative interval": lambda d: d["suite"].update(ctrl_dt=-0.5),
        "unknown top-level key": lambda d: d.update(extra=1),
        "other version": lambda d: d.update(schema_version=2),
    }
    for what, change in breakages.items():
        assert not validator.is_valid(_broken(data, change)), what
