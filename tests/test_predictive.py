"""The predictive controller: an AR forecast of the excitation force, never its future."""

import numpy as np
import pytest

from agents import PredictiveAgent, PreviewAgent
from agents.predictive import (
    ForecastObservation,
    fit_autoregression,
    forecast_autoregression,
)
from wec_gym.envs import EnvConfig, SeaState, WaveToWireEnv
from wec_gym.evaluation import evaluate

CFG = EnvConfig(
    sea_state=SeaState(Hs=1.0, Tp=7.0), ctrl_dt=0.5, sim_dt=0.004, warmup=60.0,
    episode_duration=20.0,
)  # fmt: skip


def test_an_ar2_model_of_a_sine_is_found_and_forecasts_it():
    """x[t] = 2 cos(w dt) x[t-1] - x[t-2] holds exactly for a sampled sine (to 1e-9)."""
    dt, w = 0.25, 0.9
    x = np.sin(w * dt * np.arange(200) + 0.3)
    a = fit_autoregression(x, 2)
    np.testing.assert_allclose(a, [2 * np.cos(w * dt), -1.0], atol=1e-9)
    future = forecast_autoregression(x, a, 12)
    np.testing.assert_allclose(future, np.sin(w * dt * np.arange(200, 212) + 0.3), atol=1e-8)


def test_ar_fit_refuses_too_short_or_non_finite_records():
    with pytest.raises(ValueError, match="more than 2 \\* order"):
        fit_autoregression(np.ones(10), 5)
    with pytest.raises(ValueError, match="finite"):
        fit_autoregression(np.r_[np.ones(30), np.nan], 2)


def _planning_table(env, seed, steps=30):
    env.reset(seed=seed)
    for _ in range(steps):
        env.step(np.array([0.0], np.float32))
    sim = env.plant.simulator
    return sim, env.planning_excitation(sim.time, 3.0)


def test_the_forecast_keeps_the_past_and_is_causal():
    """Up to now the planning table is the true force; after now it does not depend on the
    future wave: the same past with another future gives the same forecast."""
    env = ForecastObservation(WaveToWireEnv(env_config=CFG), noise=0.0)
    sim, _ = _planning_table(env, 3)
    env._coefficients = None  # a fit at this moment, as below
    table = env.planning_excitation(sim.time, 3.0)
    nodes = table.t0 + table.h * np.arange(table.value.size)
    past = nodes <= sim.time
    np.testing.assert_allclose(table.value[past], sim.excitation(nodes[past]), rtol=1e-12)
    # change the force after now, keep it up to now: the forecast must not move (the
    # table's interval that holds now is the present force, and stays)
    true = sim.excitation
    k = int(np.searchsorted(true.t0 + true.h * np.arange(true.value.size), sim.time, "right"))
    k += 1
    true.value[k:] *= -3.0
    true.slope[k:] *= -3.0
    env._coefficients = None  # refit on the (unchanged) past
    again = env.planning_excitation(sim.time, 3.0)
    np.testing.assert_array_equal(again.value, table.value)


def test_the_noiseless_forecast_of_a_synthetic_sea_is_close_and_noise_makes_it_worse():
    """The forecast 2 s ahead: within 1 % of the force's standard deviation without
    observer error (a finite sum of harmonics is nearly linear-predictable), worse with
    5 % error, and never the truth itself."""
    errors = []
    for noise in (0.0, 0.05):
        env = ForecastObservation(WaveToWireEnv(env_config=CFG), noise=noise)
        sim, table = _planning_table(env, 4)
        nodes = table.t0 + table.h * np.arange(table.value.size)
        ahead = (nodes > sim.time) & (nodes <= sim.time + 2.0)
        scale = np.std(sim.excitation(sim.time - np.arange(0.0, 60.0, 0.25)))
        error = table.value[ahead] - sim.excitation(nodes[ahead])
        errors.append(float(np.sqrt(np.mean(error**2)) / scale))
    assert 0.0 < errors[0] < 0.01
    assert errors[1] > 2 * errors[0]


def test_the_predictive_controller_sits_between_the_law_and_the_clairvoyant_preview():
    """On the same wave: a valid controller that gains over a constant resistance and
    does not exceed the preview that knows the future (the same plan search)."""
    from agents import ConstantLoadAgent

    cfg = CFG.replace(episode_duration=30.0)
    predictive = evaluate(PredictiveAgent(cfg, horizon=2.0), cfg, (5,)).mean_load_power[0]
    preview = evaluate(PreviewAgent(cfg, horizon=2.0), cfg, (5,)).mean_load_power[0]
    constant = evaluate(ConstantLoadAgent(3.0, cfg), cfg, (5,)).mean_load_power[0]
    assert constant < predictive <= preview * (1 + 1e-9)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [({"order": 0}, "order"), ({"noise": -0.1}, "noise"), ({"fit_window": 5.0}, "fit_window"),
     ({"sample_dt": 0.0}, "sample_dt")],
)  # fmt: skip
def test_bad_forecast_settings_are_named(kwargs, match):
    with pytest.raises((ValueError, TypeError), match=match):
        PredictiveAgent(CFG, **kwargs)


def test_the_benchmark_row_is_on_the_observer_track():
    from agents.suite import PREDICTIVE, default_controllers

    rows = default_controllers(baselines=False, predictive={"horizon": 2.0})
    assert rows[PREDICTIVE].track == "observer" and rows[PREDICTIVE].tuning == "none"
    assert PREDICTIVE not in default_controllers(baselines=False)
