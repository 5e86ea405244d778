"""The clairvoyant preview reference: its compiled look-ahead, its plans and its episodes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from agents.baselines import ConstantLoadAgent
from agents.preview import PreviewAgent, PreviewObservation, preview_candidates
from wec_gym.envs import EnvConfig, RegularSea, SeaState, WaveToWireEnv
from wec_gym.evaluation import evaluate
from wec_gym.optimize import golden_section_maximum
from wec_gym.physics.kernel_interface import LOAD_ENERGY
from wec_gym.physics.lookahead import refine_plan, refine_plan_reference

IRREGULAR = SeaState(Hs=0.8, Tp=2 * np.pi / 0.8)
SHORT = EnvConfig(sea_state=IRREGULAR, warmup=10.0, episode_duration=10.0)


def _plant(cfg: EnvConfig = SHORT, seed: int = 3) -> WaveToWireEnv:
    env = WaveToWireEnv(env_config=cfg)
    env.reset(seed=seed)
    return env


def _search_arguments(env: WaveToWireEnv, steps: int) -> tuple:
    sim = env.simulator
    assert sim is not None
    return (
        sim.plant_state, sim.model, sim.excitation.kernel_table(), sim.step_index, sim.dt, steps,
    )  # fmt: skip


def test_compiled_look_ahead_matches_its_twin_and_leaves_the_plant_alone() -> None:
    env = _plant()
    sim = env.simulator
    assert sim is not None
    before = sim.snapshot()
    candidates = np.array([0.8, 2.0, 5.0, 20.0])
    arguments = _search_arguments(env, 25)
    plan = np.full(3, 20.0)
    energy = refine_plan(*arguments, plan, candidates, 2)
    twin_plan = np.full(3, 20.0)
    twin_energy = refine_plan_reference(*arguments, twin_plan, candidates, 2)
    # the twin's kernel agrees with the compiled one to 1e-10; so do the plans' energies
    assert energy == pytest.approx(twin_energy, rel=1e-9)
    np.testing.assert_array_equal(plan, twin_plan)
    assert not np.all(plan == 20.0)  # the search moved away from its start
    for name in ("mechanical", "electrical", "work"):
        np.testing.assert_array_equal(
            getattr(sim.plant_state, name), getattr(before.plant_state, name)
        )
    assert sim.step_index == before.step_index


def test_plan_energy_is_the_plants_and_no_single_change_improves_it() -> None:
    """The search's claim, checked by running the plant itself (snapshot and restore)."""
    env = _plant(seed=5)
    sim = env.simulator
    assert sim is not None
    n = env.n_substeps
    candidates = np.array(
        [env.resistance_of(float(a)) for a in preview_candidates(5, SHORT.resistance_range)]
    )
    plan = np.full(4, candidates[2])
    energy = refine_plan(*_search_arguments(env, n), plan, candidates, 4)
    start = sim.snapshot()

    def run(values: np.ndarray) -> float:
        sim.restore(start)
        return float(sum(sim.run_interval(n, float(r)).work[LOAD_ENERGY] for r in values))

    assert run(plan) == pytest.approx(energy, rel=1e-12)
    for j in range(plan.size):
        for r in candidates:
            trial = plan.copy()
            trial[j] = r
            assert run(trial) <= energy * (1 + 1e-12), (j, r)


def test_preview_episode_replayed_open_loop_gives_bit_identical_rewards() -> None:
    agent = PreviewAgent(SHORT, horizon=2.0, candidates=4, lookahead_dt=5e-3)
    env = agent.env_wrapper(WaveToWireEnv(env_config=SHORT))
    obs, _ = env.reset(seed=11)
    actions, rewards = [], []
    state = None
    for _ in range(SHORT.episode_steps):
        action, state = agent.predict(obs, state=state)
        obs, reward, _, _, _ = env.step(action)
        actions.append(action.copy())
        rewards.append(reward)
    replay = WaveToWireEnv(env_config=SHORT)
    replay.reset(seed=11)
    replayed = [replay.step(a)[1] for a in actions]
    assert rewards == replayed
    assert len({float(a[0]) for a in actions}) > 1  # the plan did switch


@pytest.mark.parametrize(
    "sea_state", [IRREGULAR, RegularSea(amplitude=0.4, omega=0.8)], ids=["irregular", "regular"]
)
def test_preview_beats_the_best_constant_of_each_episode(sea_state: object) -> None:
    cfg = EnvConfig(sea_state=sea_state, warmup=20.0, episode_duration=20.0)
    seeds = [1000, 1001, 1002]
    preview = evaluate(
        PreviewAgent(cfg, horizon=2.0, candidates=6, lookahead_dt=5e-3), cfg, seeds
    ).mean_load_power
    r_min, r_max = cfg.resistance_range
    for k, seed in enumerate(seeds):

        def power(log_r: float, seed: int = seed) -> float:
            agent = ConstantLoadAgent(min(max(math.exp(log_r), r_min), r_max), cfg)
            return float(evaluate(agent, cfg, [seed]).mean_load_power[0])

        best = golden_section_maximum(
            power, math.log(r_min), math.log(r_max), math.log1p(0.01), n_grid=7
        )
        assert preview[k] > best.value, (seed, preview[k], best.value)


def test_preview_runs_alike_in_subprocesses() -> None:
    agent = PreviewAgent(SHORT, horizon=1.0, candidates=3, lookahead_dt=5e-3)
    seeds = [1, 2]
    one = evaluate(agent, SHORT, seeds)
    two = evaluate(agent, SHORT, seeds, n_envs=2, vec_env="subproc")
    np.testing.assert_array_equal(one.mean_load_power, two.mean_load_power)


def test_plan_is_cut_at_the_episode_end() -> None:
    env = PreviewObservation(WaveToWireEnv(env_config=SHORT), horizon=4.0, candidates=3)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (SHORT.observation_layout.size + 1,)
    assert env.plan.size == 16
    for _ in range(SHORT.episode_steps - 3):
        obs, *_ = env.step(obs[-1:])
    assert env.plan.size == 3
    assert env.observation_space.contains(obs)


@pytest.mark.parametrize(
    ("settings", "match"),
    [
        ({"horizon": 0.0}, "horizon"),
        ({"horizon": math.nan}, "horizon"),
        ({"candidates": 1}, "candidates"),
        ({"candidates": [0.1, 5.0]}, r"candidates must lie in the env's resistance range"),
        ({"candidates": "eight"}, "candidates"),
        ({"sweeps": -1}, "sweeps"),
        ({"sweeps": 1.5}, "sweeps"),
        ({"lookahead_dt": 0.3}, "lookahead_dt"),
        ({"lookahead_dt": 0.0007}, "lookahead_dt"),
    ],
)
def test_bad_settings_are_refused_by_name(settings: dict, match: str) -> None:
    with pytest.raises((ValueError, TypeError), match=match):
        PreviewAgent(SHORT, **settings)


def test_candidates_are_exactly_what_the_env_applies() -> None:
    actions = preview_candidates([0.5, 2.0, 50.0], (0.5, 50.0))
    assert actions.dtype == np.float32
    env = WaveToWireEnv(env_config=SHORT)
    applied = [env.resistance_of(float(a)) for a in actions]
    np.testing.assert_allclose(applied, [0.5, 2.0, 50.0], rtol=1e-6)


def test_a_non_callable_env_wrapper_is_refused() -> None:
    class Odd(ConstantLoadAgent):
        env_wrapper = "preview"

    with pytest.raises(TypeError, match="env_wrapper"):
        evaluate(Odd(2.0, SHORT), SHORT, [0])
