"""Energy consistency while the load resistance switches: every step, every interval.

The circuit is driven by the step-mean EMF of the predicted motion, and the mechanics
by the circuit step's mean currents, so that PTO work and EMF work agree; where the
diodes commutate, the bridge is resolved in sub-steps and what backward Euler
dissipates there is booked as ``numerical_dissipation``.
"""

import numpy as np
import pytest

import wec_gym as wg

LOADS = {
    "A": wg.ResistiveLoad(R=3.0),
    "B": wg.RCLoad(R=3.0, C=0.06),
    "C": wg.BatteryLoad(R=3.0, C=0.06, E=100.0),
}
WAVES = {
    "regular": wg.RegularWave(amplitude=1.0, omega=0.8),
    "irregular": wg.IrregularWave(Hs=3.0, Tp=10.0, seed=1),
}
DT = 1e-3


def _jumping_resistance(n_steps, every, seed=0):
    """Log-uniform resistance in [0.5, 50] ohm, drawn anew every ``every`` steps."""
    rng = np.random.default_rng(seed)
    values = np.exp(rng.uniform(np.log(0.5), np.log(50.0), n_steps // every + 1))
    return np.repeat(values, every)[:n_steps]


@pytest.mark.parametrize("every", [250, 10, 1])
@pytest.mark.parametrize("wave", sorted(WAVES))
@pytest.mark.parametrize("load", sorted(LOADS))
def test_ledger_closes_while_the_resistance_switches(load, wave, every):
    """Residual <= 5e-4 of PTO work, EMF work = PTO work within 1e-4, and the booked
    numerical dissipation below 0.5 % of PTO work, down to a switch every step."""
    duration = 30.0
    config = wg.WECConfig.paper().with_load(LOADS[load])
    schedule = _jumping_resistance(round(duration / DT), every)
    res = wg.simulate(config, WAVES[wave], duration, DT, resistance=schedule, record_dt=0.01)
    ledger = res.energy_ledger(t_start=10.0)
    pto = ledger["pto_work"]
    assert pto > 1e4  # a real sea: tens of kJ through the PTO
    assert abs(ledger["residual"]) <= 5e-4 * pto
    assert abs(ledger["emf_work"] - pto) <= 1e-4 * pto
    assert 0.0 <= ledger["numerical_dissipation"] <= 5e-3 * pto


@pytest.mark.parametrize("load", sorted(LOADS))
def test_twin_agrees_through_bridge_substeps(load):
    """The compiled kernel and its plain-Python twin, to 1e-10, with the resistance
    jumping every step so that the sub-stepped bridge and backward Euler are used."""
    config = wg.WECConfig.paper().with_load(LOADS[load])
    wave = WAVES["irregular"]
    schedule = _jumping_resistance(3000, 1, seed=4)
    fast = wg.simulate(config, wave, 3.0, DT, resistance=schedule, ramp_duration=0.5)
    slow = wg.simulate(
        config, wave, 3.0, DT, resistance=schedule, ramp_duration=0.5, backend="python"
    )
    assert fast.work["numerical_dissipation"][-1] > 0.0
    for name in fast.work:
        scale = max(np.max(np.abs(slow.work[name])), 1.0)
        np.testing.assert_allclose(fast.work[name], slow.work[name], rtol=0, atol=1e-10 * scale)
    for name in ("position", "velocity", "phase_current_0", "dc_voltage"):
        scale = max(np.max(np.abs(slow.series[name])), 1.0)
        np.testing.assert_allclose(
            fast.series[name], slow.series[name], rtol=0, atol=1e-10 * scale
        )


def test_env_switching_every_step_books_pto_work_as_emf_work():
    """An env whose control interval is one integration step, driven by random actions:
    its interval energies keep EMF work = PTO work within 1e-4."""
    env = wg.WaveToWireEnv(
        ctrl_dt=DT, sim_dt=DT, warmup=5.0, episode_duration=10.0,
        sea_state=wg.SeaState(Hs=3.0, Tp=10.0),
    )  # fmt: skip
    env.reset(seed=0)
    rng = np.random.default_rng(1)
    totals = {"pto_work": 0.0, "emf_work": 0.0, "load_energy": 0.0}
    for _ in range(5000):
        _, _, _, _, info = env.step(rng.uniform(-1, 1, 1).astype(np.float32))
        for key in totals:
            totals[key] += info[key]
    assert totals["pto_work"] > 1e3
    assert abs(totals["emf_work"] - totals["pto_work"]) <= 1e-4 * totals["pto_work"]
    assert 0.0 < totals["load_energy"] < totals["pto_work"]
