"""Generator, sea cable, diode bridge and loads against closed-form and phasor results."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import wec_gym as wg
from wec_gym.physics.circuit import PATTERN_SIGN, solve_bridge
from wec_gym.physics.generator import active_length, flux_linkage, flux_linkage_gradient

IDEAL_BRIDGE = wg.DiodeBridge(forward_voltage=0.0, on_resistance=0.0)


def bench_config(load, *, inductance=None, resistance=None, bridge=IDEAL_BRIDGE):
    generator = wg.LinearGenerator()
    cable = wg.SeaCable()
    if inductance is not None or resistance is not None:
        generator = wg.LinearGenerator(
            stator_inductance=inductance or generator.stator_inductance,
            stator_resistance=generator.stator_resistance if resistance is None else resistance,
        )
        cable = wg.SeaCable(
            inductance=cable.inductance if inductance is None else 0.0,
            resistance=cable.resistance if resistance is None else 0.0,
        )
    return wg.WECConfig(
        pto=wg.GeneratorPTO(load=load, generator=generator, cable=cable, rectifier=bridge)
    )


def test_flux_gradient_is_the_derivative_of_flux_linkage():
    gen = wg.LinearGenerator(initial_phase=0.3)
    z = np.linspace(-1.4, 1.4, 2001)
    h = 1e-6
    numeric = (flux_linkage(gen, z + h) - flux_linkage(gen, z - h)) / (2 * h)
    out = np.empty(3)
    for zi, expected in zip(z[::50], numeric[::50], strict=True):
        flux_linkage_gradient(zi, gen.kernel_parameters(), out)
        np.testing.assert_allclose(out, expected, rtol=1e-6, atol=1e-6 * 250)


def test_active_length_factor():
    gen = wg.LinearGenerator()  # stator 2 m, translator 1 m: full overlap for |z| <= 0.5 m
    p = gen.kernel_parameters()
    for z, expected in [
        (0.0, 1.0),
        (0.5, 1.0),
        (-0.5, 1.0),
        (1.0, 0.5),
        (-1.25, 0.25),
        (1.5, 0.0),
        (2.0, 0.0),
    ]:
        assert active_length(z, p[3], p[4])[0] == pytest.approx(expected, abs=1e-12)
    assert active_length(1.0, p[3], p[4])[1] == pytest.approx(-1.0)
    assert active_length(-1.0, p[3], p[4])[1] == pytest.approx(1.0)
    amplitude = np.max(np.abs(flux_linkage(gen, np.linspace(-0.5, 0.5, 10001))), axis=0)
    np.testing.assert_allclose(amplitude, gen.flux_linkage_amplitude, rtol=1e-3)


def six_pulse_mean_power(emf_amplitude, r_phase, r_load):
    """Ideal six-pulse bridge, no inductance: the two extreme phases conduct in series.

    v_dc(t) follows the line-to-line envelope sqrt(3) E cos(theta), |theta| <= pi / 6;
    mean(envelope^2) = 3 E^2 (1/2 + 3 sqrt(3) / (4 pi)).
    """
    mean_square = 3 * emf_amplitude**2 * (0.5 + 3 * np.sqrt(3) / (4 * np.pi))
    return r_load * mean_square / (2 * r_phase + r_load) ** 2


@pytest.mark.parametrize(
    ("r_phase", "r_load"), [(0.05, 2.0), (0.05, 10.0), (1.0, 10.0), (1.0, 40.0)]
)
def test_constant_velocity_bench_matches_six_pulse_rectifier(r_phase, r_load):
    """Mean DC power of Load A within 1 % of the closed form (L ~ 0, ideal diodes).

    The closed form has two phases conducting at a time. With phase resistance a third
    phase also conducts near each commutation (its EMF exceeds the loaded rail), which
    adds a few per cent of power when R_load is only a few times R_phase (measured: +6 %
    at R_phase = 1, R_load = 2 ohm), so the cases keep R_load >= 10 R_phase.
    """
    config = bench_config(wg.ResistiveLoad(R=r_load), inductance=1e-7, resistance=r_phase)
    speed = 0.5
    bench = wg.PrescribedMotion.constant_velocity(speed, start=-0.45)
    gen = config.pto.generator
    period = gen.magnetic_wavelength / speed  # electrical period [s]
    res = wg.simulate(config, bench, duration=9 * period, dt=1e-5, record_dt=1e-4)
    emf_amplitude = gen.flux_linkage_amplitude * 2 * np.pi / gen.magnetic_wavelength * speed
    expected = six_pulse_mean_power(emf_amplitude, config.pto.phase_resistance, r_load)
    assert res.mean_power("load") == pytest.approx(expected, rel=0.01)
    np.testing.assert_allclose(np.max(np.abs(res.phase_emf)), emf_amplitude, rtol=1e-3)


@pytest.mark.parametrize("connection", ["star", "delta"])
def test_ac_load_matches_phasor_solution(connection):
    """Phase current amplitude and load power within 1 % of the R-L phasor solution."""
    load = wg.ACResistiveLoad(R=2.2, connection=connection)
    config = bench_config(load)
    speed = 0.4
    gen, pto = config.pto.generator, config.pto
    omega_e = 2 * np.pi * speed / gen.magnetic_wavelength
    emf = gen.flux_linkage_amplitude * 2 * np.pi / gen.magnetic_wavelength * speed
    impedance = abs(
        pto.phase_resistance + load.star_equivalent + 1j * omega_e * pto.phase_inductance
    )
    current = emf / impedance
    power = 1.5 * load.star_equivalent * current**2
    period = 2 * np.pi / omega_e
    bench = wg.PrescribedMotion.constant_velocity(speed, start=-0.45)
    res = wg.simulate(config, bench, duration=2.2, dt=1e-4)
    steady = res.time > 10 * pto.phase_inductance / pto.phase_resistance
    t0 = res.time[steady][0]
    n_periods = int((res.time[-1] - t0) / period)
    assert res.mean_power("load", t0, t0 + n_periods * period) == pytest.approx(power, rel=0.01)
    np.testing.assert_allclose(np.max(np.abs(res.phase_current[steady])), current, rtol=0.01)
    np.testing.assert_allclose(res.phase_current.sum(axis=1), 0.0, atol=1e-9 * current)


LOADS = {
    "A": wg.ResistiveLoad(R=3.0),
    "B": wg.RCLoad(R=3.0, C=0.06),
    "C": wg.BatteryLoad(R=2.0, C=0.06, E=100.0),
    "ac": wg.ACResistiveLoad(R=2.2),
}
WAVES = {
    "regular": wg.RegularWave(amplitude=0.4, omega=0.8),
    "irregular": wg.IrregularWave(Hs=0.8, Tp=2 * np.pi / 0.8, seed=3),
}


@pytest.mark.parametrize("load", list(LOADS))
@pytest.mark.parametrize("wave", list(WAVES))
def test_energy_ledger_closes_for_every_load(load, wave):
    """Residual below 0.5 % of the PTO work over several windows."""
    config = wg.WECConfig.paper().with_load(LOADS[load])
    res = wg.simulate(config, WAVES[wave], duration=200.0, record_dt=0.01)
    for window in [(20.0, None), (40.0, 80.0), (150.0, 200.0)]:
        ledger = res.energy_ledger(*window)
        assert ledger["pto_work"] > 0
        assert abs(ledger["residual"]) < 0.005 * ledger["pto_work"], ledger
        # the generator converts what the buoy gives it
        assert ledger["emf_work"] == pytest.approx(ledger["pto_work"], rel=0.005)
    assert np.all(np.isfinite(res.load_power))
    assert np.min(res.load_power) >= 0.0


@pytest.mark.parametrize("load", ["A", "B", "C"])
def test_ledger_closes_with_a_jumping_resistance(load):
    """A schedule switching between 0.5 and 50 ohm every 2.5 s: residual below 0.5 %."""
    config = wg.WECConfig.paper().with_load(LOADS[load])

    def schedule(t):
        return np.where(np.floor(t / 2.5) % 2 == 0, 0.5, 50.0)

    res = wg.simulate(
        config, WAVES["irregular"], duration=120.0, resistance=schedule, record_dt=0.01
    )
    assert set(np.unique(res.load_resistance)) == {0.5, 50.0}
    for window in [(10.0, None), (31.0, 47.0)]:
        ledger = res.energy_ledger(*window)
        assert abs(ledger["residual"]) < 0.005 * ledger["pto_work"], ledger
    assert np.min(res.load_power) >= 0.0


def test_no_reverse_current_and_battery_blocks_below_e():
    """DC current never negative; Load C draws nothing while the EMF envelope is below E."""
    e_source = 100.0
    config = wg.WECConfig.paper().with_load(wg.BatteryLoad(R=2.0, C=0.06, E=e_source))
    res = wg.simulate(config, WAVES["irregular"], duration=120.0, record_dt=1e-3)
    assert np.min(res.dc_current) >= 0.0
    assert np.min(res.dc_voltage) >= e_source * (1 - 1e-9)
    envelope = np.ptp(res.phase_emf, axis=1)  # largest line-to-line EMF
    below = envelope < e_source
    # allow 20 ms after the envelope drops below E for the inductor current to die out
    quiet = below & (np.convolve(~below, np.ones(20), mode="full")[: below.size] == 0)
    assert quiet.sum() > 1000
    assert np.all(res.dc_current[quiet] == 0.0)
    assert np.all(res.phase_current[quiet] == 0.0)
    # and the bridge does conduct when the envelope is well above the DC voltage
    assert np.any(res.dc_current[envelope > 1.3 * e_source] > 0)


@pytest.mark.parametrize("load", list(LOADS))
def test_kernel_and_python_twin_agree_on_the_generator_chain(load):
    config = wg.WECConfig.paper().with_load(LOADS[load])
    kwargs = dict(duration=1.5, dt=1e-3, ramp_duration=0.0, initial_velocity=0.8)
    fast = wg.simulate(config, WAVES["irregular"], backend="numba", **kwargs)
    slow = wg.simulate(config, WAVES["irregular"], backend="python", **kwargs)
    for name in ("position", "velocity", "pto_force", "dc_voltage", "load_power"):
        a, b = getattr(fast, name), getattr(slow, name)
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-10 * max(np.max(np.abs(b)), 1.0))
    np.testing.assert_allclose(fast.phase_current, slow.phase_current, rtol=0, atol=1e-9)
    for name in fast.work:
        scale = max(np.max(np.abs(slow.work[name])), 1.0)
        np.testing.assert_allclose(fast.work[name], slow.work[name], rtol=0, atol=1e-10 * scale)


def test_prescribed_sinusoid_ledger():
    """On the bench the mechanical work equals the electrical work at the EMF (0.1 %),
    which equals losses, load and stored energy to 1e-4 (the backward-Euler steps at
    diode switching dissipate L (delta i)^2 / 2 each; the midpoint steps are exact)."""
    config = bench_config(wg.ResistiveLoad(R=5.0), bridge=wg.DiodeBridge())
    res = wg.simulate(config, wg.PrescribedMotion.sinusoidal(0.4, 1.0), duration=30.0)
    ledger = res.energy_ledger(5.0)
    assert ledger["emf_work"] == pytest.approx(ledger["pto_work"], rel=1e-3)
    losses = sum(ledger[k] for k in ("stator_copper_loss", "cable_copper_loss", "diode_loss"))
    assert ledger["emf_work"] == pytest.approx(
        losses + ledger["load_energy"] + ledger["electrical_energy_change"], rel=1e-4
    )
    assert abs(ledger["residual"]) < 1e-3 * ledger["pto_work"]


@pytest.mark.parametrize(
    ("factory", "match"),
    [
        (lambda: wg.ResistiveLoad(R=0.0), "R must be"),
        (lambda: wg.RCLoad(R=2.0, C=-0.06), "C must be"),
        (lambda: wg.BatteryLoad(R=2.0, C=0.06, E=-1.0), "E must be"),
        (lambda: wg.ACResistiveLoad(R=2.2, connection="zigzag"), "connection"),
        (lambda: wg.LinearGenerator(pole_width=0.0), "pole_width"),
        (lambda: wg.SeaCable(resistance=-0.5), "resistance"),
        (lambda: wg.DiodeBridge(forward_voltage=-0.7), "forward_voltage"),
        (lambda: wg.PrescribedMotion.sinusoidal(0.3, -1.0), "omega"),
    ],
)
def test_bad_electrical_configuration_raises(factory, match):
    with pytest.raises(ValueError, match=match):
        factory()


def test_bad_resistance_schedules_raise():
    config = wg.WECConfig.paper()
    wave = WAVES["regular"]
    with pytest.raises(ValueError, match="resistance must be in"):
        wg.simulate(config, wave, duration=1.0, resistance=lambda t: np.where(t > 0.5, -1.0, 2.0))
    with pytest.raises(ValueError, match="resistance must be in"):
        wg.simulate(config, wave, duration=1.0, resistance=float("nan"))
    with pytest.raises(ValueError, match="one value per step"):
        wg.simulate(config, wave, duration=1.0, resistance=np.ones(7))
    with pytest.raises(ValueError, match="damper"):
        wg.simulate(config.with_pto(wg.LinearDamperPTO(c=1.0)), wave, duration=1.0, resistance=2.0)
    with pytest.raises(TypeError, match="load"):
        wg.GeneratorPTO(load=3.0)


@pytest.mark.slow
@pytest.mark.parametrize("load", list(LOADS))
@pytest.mark.parametrize("wave", list(WAVES))
def test_time_step_convergence(load, wave):
    """Mean load power at dt = 1 ms within 1 % of the same run at dt = 0.1 ms."""
    config = wg.WECConfig.paper().with_load(LOADS[load])
    powers = [
        wg.simulate(config, WAVES[wave], duration=120.0, dt=dt, record_dt=0.01).mean_power(
            "load", 30.0
        )
        for dt in (1e-3, 1e-4)
    ]
    assert powers[0] == pytest.approx(powers[1], rel=0.01)


@settings(max_examples=300, deadline=None)
@given(
    b=st.lists(st.floats(-500.0, 500.0), min_size=3, max_size=3),
    g=st.floats(0.01, 10.0),
    v_f=st.sampled_from([0.0, 0.7, 2.0]),
    r_load=st.floats(0.5, 50.0),
    cap_term=st.floats(0.0, 200.0),
    v_cap=st.floats(0.0, 300.0),
    start=st.integers(0, 12),
)
def test_bridge_solution_obeys_kirchhoff_and_the_diodes(b, g, v_f, r_load, cap_term, v_cap, start):
    """For any phase drive, the bridge step's solution has a floating neutral, the DC
    relation, currents only in the forward direction and blocked terminals between the rails."""
    b = np.array(b)
    y_dc = 1.0 / r_load + cap_term
    j_dc = cap_term * v_cap
    out = np.empty(5)
    pattern = solve_bridge(b, g, v_f, y_dc, j_dc, start, out)
    i, v, v_n = out[:3], out[3], out[4]
    sign = PATTERN_SIGN[pattern]
    scale = 1e-9 * (np.sum(np.abs(b)) * g + 1.0)
    assert abs(i.sum()) <= scale
    assert np.all(i[sign == 1] >= -scale) and np.all(i[sign == -1] <= scale)
    assert np.all(i[sign == 0] == 0.0)
    assert i[sign == 1].sum() == pytest.approx(y_dc * v - j_dc, abs=scale * 10)
    # each phase obeys i = g (b - T + V_n); blocked terminals lie between the rails
    terminal = np.where(sign == 1, v + v_f, np.where(sign == -1, -v_f, b + v_n))
    conducting = sign != 0
    np.testing.assert_allclose(
        i[conducting], g * (b - terminal + v_n)[conducting], atol=scale * 10
    )
    blocked = terminal[~conducting]
    assert np.all(blocked >= -v_f - 1e-9 * (1 + abs(v))) and np.all(
        blocked <= v + v_f + 1e-9 * (1 + abs(v))
    )
