"""Time-domain heave model: against the frequency domain, free decay, twin, ledger."""

import numpy as np
import pytest
from scipy.linalg import expm
from scipy.optimize import curve_fit

import wec_gym as wg
from wec_gym.physics.frequency_domain import heave_response, optimal_passive_damping
from wec_gym.physics.radiation import default_radiation_state_space

REGULAR_CASES = [(w, c) for w in (0.5, 0.8, 1.2, 2.0, 3.0) for c in (1.0e4, 4.0e4, 1.2e5)]


@pytest.mark.parametrize(("omega", "damping"), REGULAR_CASES)
def test_regular_wave_matches_frequency_domain(paper_config, omega, damping):
    """Mean absorbed power and heave amplitude within 1 % of the frequency-domain solution.

    Run 60 periods from rest (ramp of two periods), average over the last 30 exactly.
    """
    config = paper_config.with_pto(wg.LinearDamperPTO(c=damping))
    period = 2 * np.pi / omega
    res = wg.simulate(
        config, wg.RegularWave(amplitude=0.4, omega=omega), duration=round(60 * period, 3)
    )
    t0 = 30 * period
    fd = heave_response(
        config.hydro, omega, config.buoy.moving_mass, config.buoy.hydrostatic_stiffness, damping
    )
    power_fd = fd.absorbed_power[0] * 0.4**2
    assert res.mean_power("mechanical", t_start=t0) == pytest.approx(power_fd, rel=0.01)
    z = res.position[res.time >= t0]
    amplitude = np.sqrt(2) * np.std(z)
    assert amplitude == pytest.approx(abs(fd.position[0]) * 0.4, rel=0.01)


def test_optimal_passive_damping_maximises_time_domain_power(paper_config):
    """Power at c_opt beats +-30 % off it, in the time domain too."""
    omega = 0.8
    c_opt = float(optimal_passive_damping(
        paper_config.hydro, omega, paper_config.buoy.moving_mass, paper_config.buoy.hydrostatic_stiffness
    )[0])  # fmt: skip
    period = 2 * np.pi / omega
    powers = []
    for c in (0.7 * c_opt, c_opt, 1.3 * c_opt):
        res = wg.simulate(paper_config.with_pto(wg.LinearDamperPTO(c=c)),
                          wg.RegularWave(0.4, omega), duration=round(40 * period, 3), record_dt=0.01)  # fmt: skip
        powers.append(res.mean_power("mechanical", t_start=20 * period))
    assert powers[1] > powers[0] and powers[1] > powers[2]


def linear_system_matrix(config, damping):
    """Matrix of y' = S y for y = [z, v, x] in calm water."""
    ss = default_radiation_state_space(config.hydro)
    n = ss.order
    inertia, k_h = config.inertia, config.buoy.hydrostatic_stiffness
    s = np.zeros((2 + n, 2 + n))
    s[0, 1] = 1.0
    s[1, 0] = -k_h / inertia
    s[1, 1] = -damping / inertia
    s[1, 2:] = -ss.C / inertia
    s[2:, 1] = ss.B
    s[2:, 2:] = ss.A
    return s


@pytest.mark.parametrize("damping", [0.0, 5.0e3])
def test_free_decay_matches_state_space_eigenvalues(paper_config, damping):
    """Free decay from z0 = 0.2 m: z(t) equals expm(S t) y0 within 1e-6 of z0, and a damped
    cosine fitted over periods 2-5 has the heave eigenvalue's frequency (1 %) and decay
    rate (2 %); measured 0.3 %: what is left is the other modes of the radiation states."""
    config = paper_config.with_pto(wg.LinearDamperPTO(c=damping))
    z0 = 0.2
    res = wg.simulate(config, None, duration=30.0, initial_position=z0, record_dt=0.01)
    s = linear_system_matrix(config, damping)
    y0 = np.zeros(s.shape[0])
    y0[0] = z0
    step = expm(s * 0.01)
    y, exact = y0.copy(), []
    for _ in res.time:
        exact.append(y[0])
        y = step @ y
    np.testing.assert_allclose(res.position, exact, atol=1e-6 * z0, rtol=0)

    lam, vec = np.linalg.eig(s)
    heave_share = np.abs(vec[0]) / np.linalg.norm(vec, axis=0)
    heave_share[lam.imag <= 0] = 0
    mode = lam[np.argmax(heave_share)]  # the heave mode of buoy plus radiation states
    period = 2 * np.pi / mode.imag
    window = (res.time > 2 * period) & (res.time < 5 * period)  # after the other modes died out
    t, z = res.time[window], res.position[window]

    def damped(t, a, sigma, omega, phase):
        return a * np.exp(sigma * t) * np.cos(omega * t + phase)

    fit, _ = curve_fit(damped, t, z, p0=[z0, mode.real, mode.imag, 0.0])
    assert fit[2] == pytest.approx(mode.imag, rel=0.01)
    assert fit[1] == pytest.approx(mode.real, rel=0.02)


def test_kernel_and_python_twin_agree(paper_config):
    """Numba kernel and NumPy twin agree to 1e-10 in irregular waves with every force term."""
    config = wg.WECConfig(
        pto=wg.LinearDamperPTO(c=3.0e4),
        extra_force=wg.ExtraForce(stiffness=2.0e3, damping=1.0e3, quadratic_drag=5.0e3),
    )
    wave = wg.IrregularWave(Hs=1.5, Tp=6.0, seed=4)
    kwargs = dict(duration=4.0, dt=1e-3, ramp_duration=0.0, initial_velocity=0.3)
    fast = wg.simulate(config, wave, backend="numba", **kwargs)
    slow = wg.simulate(config, wave, backend="python", **kwargs)
    for name in ("position", "velocity", "pto_force"):
        a, b = getattr(fast, name), getattr(slow, name)
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-10 * np.max(np.abs(b)))
    for name in fast.work:
        scale = max(np.max(np.abs(slow.work[name])), 1e-300)
        np.testing.assert_allclose(fast.work[name], slow.work[name], rtol=0, atol=1e-10 * scale)


def test_energy_ledger_closes_in_irregular_waves():
    """Residual below 1e-6 of the PTO work over any window, extra forces included."""
    config = wg.WECConfig(
        pto=wg.LinearDamperPTO(c=4.0e4),
        extra_force=wg.ExtraForce(stiffness=1.0e3, damping=5.0e2, quadratic_drag=2.0e3),
    )
    res = wg.simulate(config, wg.IrregularWave(Hs=1.0, Tp=7.0, seed=2), duration=300.0)
    for t_start, t_end in [(0.0, None), (50.0, 120.0), (200.0, 300.0)]:
        ledger = res.energy_ledger(t_start, t_end)
        assert abs(ledger["residual"]) < 1e-6 * ledger["pto_work"]
        assert ledger["pto_work"] > 0
        assert ledger["radiated_energy"] > 0
    assert res.energy_ledger(100.0)["extra_work"] < 0  # drag and damping only take energy


def test_ledger_power_agrees_with_instantaneous_power(damper_config):
    res = wg.simulate(damper_config, wg.RegularWave(0.4, 0.8), duration=100.0)
    direct = np.trapezoid(res.pto_power[res.time >= 50.0], res.time[res.time >= 50.0]) / 50.0
    assert res.mean_power("mechanical", 50.0) == pytest.approx(direct, rel=1e-6)


def test_convolution_path_agrees_with_state_space(damper_config):
    """Direct convolution with K(t) and the state-space model: heave within 1 % (RMS / std)."""
    wave = wg.IrregularWave(Hs=1.0, Tp=6.0, seed=9)
    kwargs = dict(duration=120.0, dt=2e-3)
    ss = wg.simulate(damper_config, wave, **kwargs)
    conv = wg.simulate(damper_config, wave, radiation="convolution", **kwargs)
    rms = np.sqrt(np.mean((ss.position - conv.position) ** 2))
    assert rms < 0.01 * np.std(ss.position)
    assert conv.mean_power("mechanical", 30.0) == pytest.approx(
        ss.mean_power("mechanical", 30.0), rel=0.01
    )


def test_result_saves_with_units(paper_config, tmp_path):
    import xarray as xr

    res = wg.simulate(paper_config, wg.RegularWave(0.4, 0.8), duration=5.0, record_dt=0.1)
    ds = xr.open_dataset(res.save(tmp_path / "run.nc"))
    assert ds["velocity"].attrs["units"] == "m/s"
    np.testing.assert_allclose(ds["position"].values, res.position)
    ds.close()
    text = (res.save(tmp_path / "run.csv")).read_text().splitlines()
    assert text[0].startswith("time [s],eta [m]")
    assert len(text) == res.time.size + 1
    with pytest.raises(ValueError, match=r"\.nc or \.csv"):
        res.save(tmp_path / "run.txt")


@pytest.mark.parametrize(
    ("factory", "match"),
    [
        (lambda: wg.BuoyConfig(diameter=-4.0), "diameter"),
        (lambda: wg.BuoyConfig(draft=2.0), "draft"),
        (lambda: wg.BuoyConfig(water_depth=0.1), "water_depth"),
        (lambda: wg.BuoyConfig(mass=0.0), "mass"),
        (lambda: wg.LinearDamperPTO(c=-1.0), "c must be"),
        (lambda: wg.LinearDamperPTO(c=float("nan")), "c must be"),
        (lambda: wg.ExtraForce(quadratic_drag=-1.0), "quadratic_drag"),
        (lambda: wg.RadiationConfig(fit_tolerance=0.0), "fit_tolerance"),
        (lambda: wg.WECConfig(buoy=wg.BuoyConfig(diameter=5.0)), "diameter"),
    ],
)
def test_bad_configuration_raises(factory, match):
    with pytest.raises(ValueError, match=match):
        factory()


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"duration": 10.0, "dt": 0.0}, "dt must be"),
        ({"duration": -1.0}, "duration must be"),
        ({"duration": 10.0, "record_dt": 0.0015}, "record_dt"),
        ({"duration": 10.0, "radiation": "prony"}, "radiation"),
        ({"duration": 10.0, "initial_position": float("inf")}, "initial_position"),
    ],
)
def test_bad_simulation_arguments_raise(paper_config, kwargs, match):
    with pytest.raises(ValueError, match=match):
        wg.simulate(paper_config, wg.RegularWave(0.4, 0.8), **kwargs)


def test_a_duration_of_whole_wave_periods_runs_the_nearest_whole_steps(paper_config):
    """20 periods of the seed study's regular wave: not a whole number of 1 ms steps.

    The run is the nearest whole number of steps, within dt / 2 of the request, states
    that duration, and is the very run asked for with that whole duration.
    """
    wave = wg.RegularWave(amplitude=0.4, omega=0.8)
    duration = 20 * 2 * np.pi / wave.omega
    dt = 1e-3
    assert abs(duration / dt - round(duration / dt)) > 1e-3  # not whole: once refused
    res = wg.simulate(paper_config, wave, duration=duration, dt=dt, record_dt=0.01)
    assert abs(res.duration - duration) <= dt / 2
    assert res.duration == round(duration / dt) * dt
    assert duration - 0.01 < res.time[-1] <= res.duration + 1e-9  # last whole record
    whole = wg.simulate(paper_config, wave, duration=res.duration, dt=dt, record_dt=0.01)
    np.testing.assert_array_equal(res.time, whole.time)
    np.testing.assert_array_equal(res.position, whole.position)
    assert res.mean_power("load", t_start=5 * 2 * np.pi / wave.omega) > 0


def test_a_whole_duration_is_run_as_given(paper_config):
    res = wg.simulate(paper_config, wg.RegularWave(0.4, 0.8), duration=10.0, record_dt=0.1)
    assert res.duration == 10.0 and res.time[-1] == pytest.approx(10.0, abs=1e-12)
    assert res.time.size == 101


@pytest.mark.parametrize("duration", [4e-4, 0.0, float("nan"), -1e-3])
def test_a_duration_of_no_whole_step_is_refused(paper_config, duration):
    with pytest.raises(ValueError, match=r"^duration must be"):
        wg.simulate(paper_config, wg.RegularWave(0.4, 0.8), duration=duration, dt=1e-3)


def test_a_duration_shorter_than_half_a_step_says_so(paper_config):
    with pytest.raises(ValueError, match=r"at least one time step dt = 0\.001 s .* 0\.4 steps"):
        wg.simulate(paper_config, wg.RegularWave(0.4, 0.8), duration=4e-4, dt=1e-3)


def test_wave_outside_hydro_range_raises(paper_config):
    with pytest.raises(ValueError, match="omega must lie in"):
        wg.simulate(paper_config, wg.RegularWave(0.001, 20.0), duration=1.0)


def test_bad_pto_type_raises():
    with pytest.raises(TypeError, match="pto"):
        wg.WECConfig(pto="damper")


def test_mean_power_window_checks(paper_config):
    res = wg.simulate(paper_config, wg.RegularWave(0.4, 0.8), duration=10.0, record_dt=0.1)
    with pytest.raises(ValueError, match="t_start"):
        res.mean_power("mechanical", t_start=20.0)
    with pytest.raises(ValueError, match="kind"):
        res.mean_power("electrical")


def test_window_without_a_full_record_interval_raises(damper_config):
    res = wg.simulate(damper_config, wg.RegularWave(0.4, 0.8), duration=20.0, record_dt=0.1)
    with pytest.raises(ValueError, match="no full record interval"):
        res.mean_power("mechanical", 10.01, 10.05)


def test_simulator_state_refuses_to_be_stale(damper_config):
    from wec_gym.physics.kernel_interface import HEAVE, Recording

    sim = wg.Simulator(damper_config, wg.RegularWave(0.4, 0.8), horizon=10.0)
    sim.advance(50, np.ones(1), record=Recording.rows(2, every=100))
    with pytest.raises(RuntimeError, match="record"):
        sim.state()
    sim.advance(100, np.ones(1))
    assert sim.state()["position"] == pytest.approx(sim.plant_state.mechanical[HEAVE])
    with pytest.raises(ValueError, match="record must have"):
        sim.advance(100, np.ones(1), record=Recording.rows(2, every=10))


def test_an_intervals_peak_heave_is_the_largest_heave_over_its_every_step(paper_config):
    """run_interval's peak |z| equals the largest |z| of the same steps recorded one by
    one (an independent record of every step), not only the interval's end."""
    from wec_gym.physics.kernel_interface import POSITION, Recording
    from wec_gym.physics.simulator import Simulator

    wave = wg.IrregularWave(Hs=1.5, Tp=8.0, spectrum="pierson-moskowitz", seed=3)
    stepped = Simulator(paper_config, wave, 1e-3, horizon=30.0)
    recorded = Simulator(paper_config, wave, 1e-3, horizon=30.0)
    beyond_the_end = 0
    for k in range(40):
        resistance = 2.0 + (k % 5)
        interval = stepped.run_interval(250, resistance)
        start = abs(recorded.plant_state.mechanical[0])
        record = Recording.rows(250, every=1)
        recorded.advance(250, np.array([resistance]), record=record)
        expected = max(start, float(np.abs(record.series[:, POSITION]).max()))
        assert interval.peak_heave == expected
        beyond_the_end += interval.peak_heave > abs(interval.series[POSITION])
    assert beyond_the_end > 10  # most intervals peak between their ends
