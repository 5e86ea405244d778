"""Wave spectra, realisations and tabulated signals."""

import itertools

import numpy as np
import pytest
from scipy import integrate

from wec_gym.physics.signals import HermiteTable, cosine_ramp, harmonic_sum, tabulate_harmonics
from wec_gym.physics.waves import (
    SPECTRA,
    IrregularWave,
    RealisedWave,
    RegularWave,
    group_velocity,
    jonswap_spectrum,
    pierson_moskowitz_spectrum,
    wave_power,
    wavenumber,
)

SEA_STATES = [(0.8, 2 * np.pi / 0.8), (2.0, 8.0), (3.0, 12.0), (0.5, 4.0)]


def zeroth_moment(spectrum, Tp):
    wp = 2 * np.pi / Tp
    edges = (0.01 * wp, wp, 5 * wp, np.inf)
    return sum(integrate.quad(spectrum, a, b, limit=400)[0] for a, b in itertools.pairwise(edges))


@pytest.mark.parametrize("name", SPECTRA)
@pytest.mark.parametrize(("Hs", "Tp"), SEA_STATES)
def test_zeroth_moment_is_hs_squared_over_16(name, Hs, Tp):
    """m0 = Hs^2 / 16 within 1 % (quadrature over (0, inf))."""
    wave = IrregularWave(Hs=Hs, Tp=Tp, spectrum=name)
    m0 = zeroth_moment(lambda w: wave.spectral_density(np.array([w]))[0], Tp)
    assert m0 == pytest.approx(Hs**2 / 16, rel=0.01)


@pytest.mark.parametrize("name", SPECTRA)
@pytest.mark.parametrize(("Hs", "Tp"), SEA_STATES)
def test_spectral_peak_is_at_tp(name, Hs, Tp):
    """The spectral density is largest at omega_p = 2 pi / Tp (grid step 1e-4 omega_p)."""
    wp = 2 * np.pi / Tp
    w = wp * np.linspace(0.5, 2.0, 15001)
    s = IrregularWave(Hs=Hs, Tp=Tp, spectrum=name).spectral_density(w)
    assert w[np.argmax(s)] == pytest.approx(wp, rel=2e-4)


def test_seed_pierson_moskowitz_formula():
    """The seed study's eq. 4, evaluated by hand at one point."""
    Hs, Tp, w = 0.8, 2 * np.pi / 0.8, 1.1
    expected = 5 * np.pi**4 * Hs**2 / (Tp**4 * w**5) * np.exp(-20 * np.pi**4 / (Tp**4 * w**4))
    assert pierson_moskowitz_spectrum(np.array([w]), Hs, Tp)[0] == pytest.approx(
        expected, rel=1e-14
    )


def test_jonswap_with_gamma_one_is_pierson_moskowitz():
    w = np.linspace(0.2, 5.0, 200)
    np.testing.assert_allclose(
        jonswap_spectrum(w, 1.5, 7.0, gamma=1.0),
        pierson_moskowitz_spectrum(w, 1.5, 7.0),
        rtol=1e-6,
    )


@pytest.mark.parametrize("name", ["pierson-moskowitz", "jonswap"])
def test_one_hour_record_has_hs(name):
    """4 std(eta) of a synthesised one-hour record within 3 % of Hs."""
    wave = IrregularWave(Hs=2.0, Tp=8.0, spectrum=name, seed=7)
    comps = wave.components()
    t = np.arange(0.0, 3600.0, 0.1)
    eta = HermiteTable.from_harmonics(comps.omega, comps.complex_amplitude, 3600.0)(t)
    assert 4 * np.std(eta) == pytest.approx(2.0, rel=0.03)


def test_frequencies_lie_in_their_bins_and_do_not_repeat():
    wave = IrregularWave(Hs=1.0, Tp=6.0, seed=3, n_components=100)
    comps = wave.components()
    lo, hi = wave.band
    edges = np.linspace(lo, hi, 101)
    assert np.all((comps.omega >= edges[:-1]) & (comps.omega < edges[1:]))
    spacing = np.diff(comps.omega)
    # an evenly spaced grid would repeat after 2 pi / d_omega; random offsets break that
    assert np.std(spacing) > 0.2 * np.mean(spacing)


def test_same_seed_same_wave_other_seed_other_wave():
    a = IrregularWave(Hs=1.0, Tp=6.0, seed=11).components()
    b = IrregularWave(Hs=1.0, Tp=6.0, seed=11).components()
    c = IrregularWave(Hs=1.0, Tp=6.0, seed=12).components()
    np.testing.assert_array_equal(a.phase, b.phase)
    np.testing.assert_array_equal(a.omega, b.omega)
    assert not np.allclose(a.phase, c.phase)


def test_generator_overrides_seed():
    wave = IrregularWave(Hs=1.0, Tp=6.0, seed=11)
    a = wave.components(np.random.default_rng(5))
    b = IrregularWave(Hs=1.0, Tp=6.0, seed=5).components()
    np.testing.assert_array_equal(a.phase, b.phase)


def test_tabulated_harmonics_match_direct_sum():
    """The phasor recurrence agrees with direct evaluation to 1e-10 relative."""
    rng = np.random.default_rng(0)
    w = rng.uniform(0.3, 6.0, 50)
    c = rng.normal(size=50) + 1j * rng.normal(size=50)
    value, slope = tabulate_harmonics(w, c, 3.0, 0.01, 5000)
    ref_value, ref_slope = harmonic_sum(w, c, 3.0 + 0.01 * np.arange(5000))
    scale = np.sum(np.abs(c))
    np.testing.assert_allclose(value, ref_value, atol=1e-10 * scale, rtol=0)
    np.testing.assert_allclose(slope, ref_slope, atol=1e-10 * scale * w.max(), rtol=0)


def test_hermite_interpolation_error_bound():
    """Error at most (omega h)^4 / 384 of the amplitude between nodes."""
    w = 2.5
    table = HermiteTable.from_harmonics([w], [1.0], 50.0)
    t = np.linspace(0.0, 50.0, 100_001)
    err = np.max(np.abs(table(t) - np.cos(w * t)))
    assert err <= (w * table.h) ** 4 / 384 * 1.01
    assert err > 0  # the bound is tight, not vacuous


def test_cosine_ramp():
    t = np.array([-1.0, 0.0, 5.0, 10.0, 20.0])
    r, dr = cosine_ramp(t, 10.0)
    np.testing.assert_allclose(r, [0, 0, 0.5, 1, 1], atol=1e-15)
    np.testing.assert_allclose(dr, [0, 0, np.pi / 20, 0, 0], atol=1e-15)


def test_table_rejects_times_outside_its_range():
    table = HermiteTable.from_harmonics([1.0], [1.0], 10.0)
    with pytest.raises(ValueError, match="tabulated range"):
        table(np.array([table.t_end + 1.0]))


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"Hs": -1.0, "Tp": 6.0}, "Hs"),
        ({"Hs": 1.0, "Tp": 0.0}, "Tp"),
        ({"Hs": 1.0, "Tp": 6.0, "spectrum": "pm"}, "spectrum"),
        ({"Hs": 1.0, "Tp": 6.0, "spectrum": "jonswap", "gamma": 0.5}, "gamma"),
        ({"Hs": 1.0, "Tp": 6.0, "n_components": 3}, "n_components"),
        ({"Hs": 1.0, "Tp": 6.0, "omega_range": (2.0, 1.0)}, "omega_range"),
    ],
)
def test_bad_irregular_wave_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        IrregularWave(**kwargs)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"amplitude": -0.1, "omega": 1.0}, "amplitude"),
        ({"amplitude": 0.4, "omega": 0.0}, "omega"),
    ],
)
def test_bad_regular_wave_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        RegularWave(**kwargs)


def test_regular_wave_elevation():
    wave = RegularWave(amplitude=0.4, omega=0.8, phase=0.3)
    t = np.linspace(0, 20, 11)
    np.testing.assert_allclose(
        wave.components().elevation(t), 0.4 * np.cos(0.8 * t + 0.3), atol=1e-14
    )
    assert wave.height == 0.8


# ---------------------------------------------------------------------- wave kinematics
def dispersion_omega(k, h, g=9.81):
    """omega(k) of the linear dispersion relation [rad/s]."""
    return np.sqrt(g * k * np.tanh(k * h))


@pytest.mark.parametrize("depth", [1.0, 20.0, 1000.0])
def test_wavenumber_solves_the_dispersion_relation(depth):
    w = np.array([0.01, 0.05, 0.8, 3.0, 8.0, 20.0])
    k = wavenumber(w, depth)
    np.testing.assert_allclose(9.81 * k * np.tanh(k * depth), w**2, rtol=1e-12)
    assert k.shape == w.shape
    np.testing.assert_allclose(wavenumber(w, np.inf), w**2 / 9.81, rtol=1e-15)


def test_group_velocity_is_d_omega_d_k():
    """c_g = d omega / d k: against a central difference of omega(k), within 1e-7."""
    for depth in (2.0, 20.0):
        w = np.array([0.1, 0.8, 2.0, 5.0])
        k = wavenumber(w, depth)
        dk = 1e-5 * k
        numeric = (dispersion_omega(k + dk, depth) - dispersion_omega(k - dk, depth)) / (2 * dk)
        np.testing.assert_allclose(group_velocity(w, depth), numeric, rtol=1e-7)


def test_group_velocity_deep_water_limit():
    """c_g -> g / (2 omega) as k h -> inf: within 1e-6 for k h >= 10, exact for h = inf."""
    depth = 20.0
    w = np.array([2.3, 4.0, 8.0, 30.0])  # k h = 10.8 ... 1800
    assert np.all(wavenumber(w, depth) * depth >= 10.0)
    np.testing.assert_allclose(group_velocity(w, depth), 9.81 / (2 * w), rtol=1e-6)
    np.testing.assert_array_equal(group_velocity(w, np.inf), 9.81 / (2 * w))
    # no overflow of sinh(2 k h) however deep the water
    assert np.all(np.isfinite(group_velocity(w, 1e6)))


def test_group_velocity_shallow_water_limit():
    """c_g -> sqrt(g h) as k h -> 0, as sqrt(g h) (1 - (k h)^2 / 2).

    Within 1e-4 for k h <= 0.01; the second-order coefficient -1/2 within 2 % for
    k h = 0.003-0.03, which also checks that 2 k h / sinh(2 k h) keeps its precision.
    """
    depth = 1.0
    shallow = np.sqrt(9.81 * depth)
    w = np.array([0.01, 0.03, 0.09])
    kh = wavenumber(w, depth) * depth
    assert np.all(kh <= 0.03)
    c_g = group_velocity(w, depth)
    np.testing.assert_allclose(c_g[kh <= 0.01], shallow, rtol=1e-4)
    np.testing.assert_allclose((c_g / shallow - 1.0) / kh**2, -0.5, rtol=0.02)


@pytest.mark.parametrize("function", [wavenumber, group_velocity])
@pytest.mark.parametrize(
    ("args", "match"),
    [
        ((0.0, 20.0), "omega"),
        ((-1.0, 20.0), "omega"),
        ((np.nan, 20.0), "omega"),
        ((np.array([0.5, np.inf]), 20.0), "omega"),
        ((1.0, 0.0), "water_depth"),
        ((1.0, -5.0), "water_depth"),
        ((1.0, np.nan), "water_depth"),
        ((1.0, 20.0, 0.0), "g must"),
        ((1.0, 20.0, np.inf), "g must"),
    ],
)
def test_bad_kinematics_arguments(function, args, match):
    with pytest.raises(ValueError, match=match):
        function(*args)


def test_regular_wave_power():
    """J = rho g a^2 c_g / 2 for a regular wave; rho g^2 a^2 / (4 omega) in deep water."""
    wave = RegularWave(amplitude=0.4, omega=0.8)
    expected = 0.5 * 1025.0 * 9.81 * 0.4**2 * group_velocity(0.8, 20.0)
    assert wave_power(wave, 20.0) == pytest.approx(float(expected), rel=1e-12)
    deep = 1025.0 * 9.81**2 * 0.4**2 / (4 * 0.8)
    assert wave_power(wave, np.inf) == pytest.approx(deep, rel=1e-12)
    assert wave_power(wave, np.inf, rho=1000.0) == pytest.approx(deep * 1000 / 1025, rel=1e-12)


def test_irregular_wave_power_is_the_mean_of_its_realisations():
    """The spectral J equals the mean component sum of 30 realisations within 1 %."""
    sea = IrregularWave(Hs=1.5, Tp=7.0, seed=3)
    realised = [
        wave_power(RealisedWave(sea.components(np.random.default_rng(s)), 7.0), 20.0)
        for s in range(30)
    ]
    assert np.mean(realised) == pytest.approx(wave_power(sea, 20.0), rel=0.01)


def test_wave_power_rejects_a_bad_density():
    with pytest.raises(ValueError, match="rho"):
        wave_power(RegularWave(0.4, 0.8), 20.0, rho=0.0)


# ---------------------------------------------------------------------- physical limits
def test_breaking_limit_is_the_boundary():
    """A regular wave just below Miche's deep-water limit is accepted, just above refused."""
    omega = 0.8
    h_max = 0.142 * 2 * np.pi * 9.81 / omega**2
    RegularWave(amplitude=0.999 * h_max / 2, omega=omega)
    with pytest.raises(ValueError, match="steeper than a wave can be"):
        RegularWave(amplitude=1.001 * h_max / 2, omega=omega)


@pytest.mark.parametrize("name", ["pierson-moskowitz", "jonswap", "bretschneider"])
def test_energy_band_holds_the_stated_fraction(name):
    """The 99 % band by quadrature of the spectrum (1e-4), and the default band holds more."""
    wave = IrregularWave(Hs=1.5, Tp=7.0, spectrum=name)
    lo, hi = wave.energy_band(0.99)
    w = np.linspace(0.05, 40.0, 400_000)
    s = wave.spectral_density(w)
    inside = (w >= lo) & (w <= hi)
    m0 = np.trapezoid(s, w)
    assert np.trapezoid(s[inside], w[inside]) / m0 == pytest.approx(0.99, abs=1e-4)
    assert wave.energy_fraction(*wave.band) >= 0.99
