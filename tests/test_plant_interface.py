"""The plant's public boundary: named kernel interface, stepping, snapshots, schedules."""

import numpy as np
import pytest

import wec_gym as wg
from wec_gym.physics import kernel_interface as ki
from wec_gym.physics.assembly import plant_model
from wec_gym.physics.kernel import control_interval
from wec_gym.physics.kernel_reference import control_interval_reference


def test_named_columns_are_derived_from_the_series_and_work_terms():
    for name, column in [
        ("position", ki.POSITION), ("velocity", ki.VELOCITY), ("pto_force", ki.PTO_FORCE),
        ("phase_current_0", ki.PHASE_CURRENT), ("phase_emf_0", ki.PHASE_EMF),
        ("dc_voltage", ki.DC_VOLTAGE), ("dc_current", ki.DC_CURRENT),
        ("load_resistance", ki.LOAD_RESISTANCE), ("load_power", ki.LOAD_POWER),
    ]:  # fmt: skip
        assert ki.SERIES[column] == name
    for name, column in [
        ("excitation_work", ki.EXCITATION_WORK), ("pto_work", ki.PTO_WORK),
        ("emf_work", ki.EMF_WORK), ("diode_loss", ki.DIODE_LOSS),
        ("load_energy", ki.LOAD_ENERGY), ("stator_copper_loss", ki.STATOR_COPPER_LOSS),
        ("cable_copper_loss", ki.CABLE_COPPER_LOSS), ("radiated_energy", ki.RADIATED_ENERGY),
        ("extra_work", ki.EXTRA_WORK),
    ]:  # fmt: skip
        assert ki.WORK_TERMS[column] == name


@pytest.mark.parametrize(
    "load, kind",
    [
        (wg.ResistiveLoad(R=3.0), ki.LOAD_RESISTIVE),
        (wg.RCLoad(R=3.0, C=0.06), ki.LOAD_RC),
        (wg.BatteryLoad(R=3.0, C=0.06, E=80.0), ki.LOAD_BATTERY),
        (wg.ACResistiveLoad(R=2.2), ki.LOAD_AC),
    ],
)
def test_each_load_packs_its_own_kernel_parameters(load, kind):
    model = plant_model(wg.WECConfig.paper().with_load(load))
    assert model.pto.has_generator and model.pto.load.kind == kind
    assert model.pto.load.capacitance == getattr(load, "C", 0.0)
    assert model.pto.load.source_voltage == getattr(load, "E", 0.0)
    star = model.pto.load.star_factor
    assert star == (pytest.approx(1 / 3) if kind == ki.LOAD_AC else 0.0)


def test_damper_model_has_no_generator():
    model = plant_model(wg.WECConfig.paper().with_pto(wg.LinearDamperPTO(c=4e4)))
    assert not model.pto.has_generator and model.pto.damping == 4e4


def _interval_arguments(sim, n_steps, resistance):
    return (
        sim.plant_state, sim.model, sim.excitation.kernel_table(), sim.elevation.kernel_table(),
        sim.step_index, sim.dt, n_steps, np.array([resistance]), ki.Recording.rows(1, 1),
        np.zeros(ki.N_WORK),
    )  # fmt: skip


def test_control_interval_and_its_twin_agree():
    """The fused compiled interval against its plain-Python twin, tolerance 1e-10."""
    config = wg.WECConfig.paper().with_load(wg.RCLoad(R=3.0, C=0.06))
    wave = wg.IrregularWave(Hs=1.5, Tp=7.0, seed=3)
    fast = wg.Simulator(config, wave, horizon=30.0)
    slow = wg.Simulator(config, wave, horizon=30.0, backend="python")
    for sim in (fast, slow):
        sim.advance(5000, np.array([2.0]))  # into the sea, so that the diodes switch
    a, b = _interval_arguments(fast, 300, 7.0), _interval_arguments(slow, 300, 7.0)
    eta_a = control_interval(*a)
    eta_b = control_interval_reference(*b)
    assert eta_a == pytest.approx(eta_b, rel=0, abs=1e-12)
    np.testing.assert_allclose(a[-1], b[-1], rtol=1e-10, atol=1e-10 * np.abs(b[-1]).max())
    np.testing.assert_allclose(a[-2].series, b[-2].series, rtol=1e-10, atol=1e-9)
    assert np.abs(b[-1]).max() > 1.0  # the interval did work


def test_run_interval_matches_advance():
    """run_interval is one interval of advance(): same state, same work [J], exactly."""
    config = wg.WECConfig.paper()
    wave = wg.IrregularWave(Hs=1.0, Tp=8.0, seed=2)
    a, b = wg.Simulator(config, wave, horizon=20.0), wg.Simulator(config, wave, horizon=20.0)
    for r in (3.0, 0.7, 40.0, 5.0):
        before = b.plant_state.work.copy()
        interval = a.run_interval(250, r)
        b.advance(250, np.array([r]))
        np.testing.assert_array_equal(a.plant_state.mechanical, b.plant_state.mechanical)
        np.testing.assert_array_equal(interval.work, b.plant_state.work - before)
        np.testing.assert_array_equal(interval.series, b.last_series)
        assert interval.eta == pytest.approx(float(b.elevation(b.time)), abs=1e-12)


def test_snapshot_restore_is_bit_identical_for_100_env_intervals():
    env = wg.WaveToWireEnv(warmup=10.0, episode_duration=30.0, history=3)
    env.reset(seed=5)
    sim = env.simulator
    snapshot = sim.snapshot()
    history = env._history.copy()  # the env's own observation memory
    actions = np.random.default_rng(0).uniform(-1, 1, 100).astype(np.float32)

    def run():
        out = [env.step(np.array([a])) for a in actions]
        return np.array([o[0] for o in out]), np.array([o[1] for o in out])

    obs_a, rew_a = run()  # runs past the tabulated horizon: the wave table is extended
    sim.restore(snapshot)
    env._history[:] = history
    obs_b, rew_b = run()
    np.testing.assert_array_equal(obs_a, obs_b)
    np.testing.assert_array_equal(rew_a, rew_b)
    assert sim.time == pytest.approx(10.0 + 100 * 0.25)


def test_snapshot_survives_later_steps_and_refuses_other_plants():
    config = wg.WECConfig.paper()
    sim = wg.Simulator(config, wg.RegularWave(0.4, 0.8), horizon=5.0)
    sim.advance(1000, np.array([3.0]))
    snapshot = sim.snapshot()
    state = sim.state()
    sim.advance(3000, np.array([9.0]))
    sim.restore(snapshot)
    assert sim.state() == state and sim.step_index == 1000
    with pytest.raises(TypeError, match="snapshot"):
        sim.restore(state)  # type: ignore[arg-type]


def test_scalar_only_schedule_equals_its_vectorised_form():
    config = wg.WECConfig.paper()
    wave = wg.RegularWave(0.4, 0.8)
    scalar = wg.simulate(config, wave, 8.0, resistance=lambda t: 0.5 if t > 3 else 50.0)
    vector = wg.simulate(config, wave, 8.0, resistance=lambda t: np.where(t > 3, 0.5, 50.0))
    np.testing.assert_array_equal(scalar.load_resistance, vector.load_resistance)
    np.testing.assert_array_equal(scalar.work["load_energy"], vector.work["load_energy"])
    assert scalar.load_resistance[-1] == 0.5 and scalar.load_resistance[1] == 50.0


@pytest.mark.parametrize(
    "schedule, error",
    [
        ("3 ohm", TypeError),
        (True, TypeError),
        ([1.0, 2.0, 3.0], ValueError),
        (np.ones((2, 2)), ValueError),
        (lambda t: "high", TypeError),
        (lambda t: [1.0, 2.0], TypeError),
        (lambda t: -1.0, ValueError),
        (lambda t: np.nan, ValueError),
        (0.0, ValueError),
    ],
)
def test_bad_schedules_name_the_parameter(schedule, error):
    with pytest.raises(error, match="resistance"):
        wg.simulate(wg.WECConfig.paper(), wg.RegularWave(0.4, 0.8), 1.0, resistance=schedule)


def test_result_kind_is_typed():
    from wec_gym.physics.results import Drive, PTOKind

    config = wg.WECConfig.paper()
    res = wg.simulate(config.with_pto(wg.LinearDamperPTO(c=4e4)), None, 1.0, initial_position=0.1)
    assert res.pto_kind is PTOKind.DAMPER and res.drive is Drive.CALM
    res = wg.simulate(config, wg.PrescribedMotion.constant_velocity(0.5), 1.0)
    assert res.pto_kind is PTOKind.DC_LOAD and res.drive is Drive.PRESCRIBED_MOTION
    assert set(res.energy_ledger()) >= {"residual", "load_energy", "pto_work"}


def test_simulator_rejects_bad_stepping_input():
    sim = wg.Simulator(wg.WECConfig.paper(), wg.RegularWave(0.4, 0.8), horizon=5.0)
    with pytest.raises(ValueError, match="n_steps"):
        sim.advance(0, np.ones(1))
    with pytest.raises(ValueError, match="resistance"):
        sim.advance(10, np.ones(3))
    with pytest.raises(ValueError, match="resistance"):
        sim.run_interval(10, float("nan"))
    with pytest.raises(TypeError, match="wave"):
        wg.Simulator(wg.WECConfig.paper(), "regular")  # type: ignore[arg-type]
