"""Finite but unphysical runs are caught: stiff steps before the run, runaway motion during it."""

import numpy as np
import pytest

import wec_gym as wg
from wec_gym.physics.assembly import plant_model
from wec_gym.physics.kernel_interface import PlantState
from wec_gym.physics.stability import DAMPING_LIMIT, MotionGuard, step_rates

WAVE = wg.IrregularWave(Hs=0.8, Tp=7.85, seed=1)


def _generator(**kwargs):
    return wg.WECConfig.paper().with_pto(wg.GeneratorPTO(generator=wg.LinearGenerator(**kwargs)))


def test_seed_converter_is_far_from_the_stability_limits():
    rates = step_rates(wg.WECConfig.paper(), plant_model(wg.WECConfig.paper()))
    assert max(rates.values()) * 1e-3 < 0.05  # dt x rate at 1 ms: a 40x margin or more


def test_stiff_generator_is_refused_before_running_with_the_cause():
    with pytest.raises(
        ValueError, match=r"dt = 0.001 s is too long.*generator damping.*coil_turns"
    ):
        wg.simulate(_generator(coil_turns=1000), WAVE, 10.0)
    with pytest.raises(ValueError, match="generator damping"):
        wg.WaveToWireEnv(config=_generator(coil_turns=1000)).reset(seed=0)


def test_stiff_damper_is_refused_and_a_shorter_step_is_accepted():
    config = wg.WECConfig.paper().with_pto(wg.LinearDamperPTO(c=1e8))
    with pytest.raises(ValueError, match="PTO damping"):
        wg.simulate(config, WAVE, 1.0, dt=1e-3)
    rate = step_rates(config, plant_model(config))["PTO damping"]
    dt = 1.0 / np.ceil(2 * rate / DAMPING_LIMIT)  # half the bound, dividing 1 s
    res = wg.simulate(config, WAVE, 1.0, dt=dt)
    assert np.all(np.isfinite(res.position))


def test_strong_but_stable_generator_runs_and_closes_its_ledger():
    """20 times the seed's coil turns: dt x damping rate = 1.9 at 1 ms, still accepted and
    stable (the bound is not too strict)."""
    config = _generator(coil_turns=200)
    rate = step_rates(config, plant_model(config))["generator damping"]
    assert 1.0 < rate * 1e-3 < DAMPING_LIMIT
    res = wg.simulate(config, WAVE, 60.0, record_dt=0.01)
    ledger = res.energy_ledger(t_start=20.0)
    assert abs(ledger["residual"]) <= 1e-3 * max(ledger["pto_work"], 1.0)


def test_negative_extra_damping_runs_away_and_is_named():
    config = wg.WECConfig(extra_force=wg.ExtraForce(damping=-5e4))
    with pytest.raises(FloatingPointError, match=r"beyond the water depth.*ExtraForce damping"):
        wg.simulate(config, WAVE, 300.0)


def test_energy_no_force_supplied_is_caught():
    """The guard against an unstable step: mechanical energy that the work integrals do not
    explain (here put in by hand) raises."""
    config = wg.WECConfig.paper()
    model = plant_model(config)
    state = PlantState.at_rest(model.radiation.bands.shape[1])
    guard = MotionGuard(config, model, state)
    guard.check(state, 0.0)  # at rest: consistent
    state.mechanical[1] = 2.0  # 2 m/s out of nothing
    with pytest.raises(FloatingPointError, match="unstable"):
        guard.check(state, 1.0)
    state.work[0] = 0.5 * model.mechanics.inertia * 4.0  # the excitation did that work
    guard.check(state, 1.0)
