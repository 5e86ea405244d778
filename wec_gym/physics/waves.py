"""Incident waves: regular waves, wave spectra and irregular-wave realisations.

Convention (used throughout the package): the undisturbed elevation at the buoy axis is

.. math:: \\eta(t) = \\sum_i a_i \\cos(\\omega_i t + \\theta_i)
          = \\mathrm{Re} \\sum_i a_i e^{i \\theta_i} e^{+i \\omega_i t},

so a complex amplitude ``a e^{i theta}`` multiplies ``exp(+i omega t)``. The heave
excitation force of the same wave is ``Re sum_i X(omega_i) a_i e^{i theta_i} e^{i omega_i t}``
with ``X`` the excitation coefficient of :class:`wec_gym.physics.hydro.HydroData`.

Irregular waves (seed study, eqs. 2-4): component amplitudes
``a_i = sqrt(2 S(omega_i) d omega)`` and phases uniform in ``[0, 2 pi)``. Each
frequency lies at a random position inside its bin, so that the record does not repeat
with the period ``2 pi / d omega`` of an evenly spaced grid.

Linear wave kinematics, for the whole package: the dispersion relation
``omega^2 = g k tanh(k h)`` (:func:`wavenumber`), the group velocity
``c_g = (omega / k) / 2 (1 + 2 k h / sinh(2 k h))`` (:func:`group_velocity`) and the
incident wave power per metre of crest ``J = rho g int S(omega) c_g(omega) d omega``
(:func:`wave_power`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cache
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import integrate

from .constants import RHO, G
from .signals import harmonic_sum

__all__ = [
    "SPECTRA",
    "IrregularWave",
    "RealisedWave",
    "RegularWave",
    "Wave",
    "WaveComponents",
    "bretschneider_spectrum",
    "energy_period_ratio",
    "estimate_sea_state",
    "group_velocity",
    "jonswap_spectrum",
    "pierson_moskowitz_spectrum",
    "spectral_moment",
    "wave_power",
    "wavenumber",
]

FloatArray = NDArray[np.float64]
SpectrumName = Literal["pierson-moskowitz", "jonswap", "bretschneider"]
SPECTRA: tuple[str, ...] = ("pierson-moskowitz", "jonswap", "bretschneider")


def _check_sea_state(Hs: float, Tp: float) -> None:
    if not (np.isfinite(Hs) and Hs > 0.0):
        raise ValueError(f"Hs must be a finite significant wave height > 0 m; got {Hs!r}")
    if not (np.isfinite(Tp) and Tp > 0.0):
        raise ValueError(f"Tp must be a finite peak period > 0 s; got {Tp!r}")


def pierson_moskowitz_spectrum(omega: ArrayLike, Hs: float, Tp: float) -> FloatArray:
    """Pierson-Moskowitz spectrum in the (Hs, Tp) form of the seed study (eq. 4).

    .. math:: S(\\omega) = \\frac{5 \\pi^4 H_s^2}{T_p^4 \\omega^5}
              \\exp\\left(-\\frac{20 \\pi^4}{T_p^4 \\omega^4}\\right)

    Its zeroth moment is exactly ``Hs**2 / 16`` and its peak lies at ``2 pi / Tp``.

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s].
    Hs : float
        Significant wave height [m].
    Tp : float
        Peak period [s].

    Returns
    -------
    ndarray
        Spectral density [m^2 s/rad]; 0 at ``omega <= 0``.
    """
    _check_sea_state(Hs, Tp)
    w = np.asarray(omega, dtype=float)
    out = np.zeros_like(w)
    pos = w > 0.0
    wp = w[pos]
    out[pos] = (
        5.0 * np.pi**4 * Hs**2 / (Tp**4 * wp**5) * np.exp(-20.0 * np.pi**4 / (Tp**4 * wp**4))
    )
    return out


def bretschneider_spectrum(omega: ArrayLike, Hs: float, Tp: float) -> FloatArray:
    """Two-parameter Bretschneider spectrum.

    .. math:: S(\\omega) = \\frac{5}{16} \\frac{\\omega_p^4}{\\omega^5} H_s^2
              \\exp\\left(-\\frac{5}{4} \\frac{\\omega_p^4}{\\omega^4}\\right),
              \\quad \\omega_p = 2 \\pi / T_p

    Written out, this is the same function as the seed study's (Hs, Tp) form of the
    Pierson-Moskowitz spectrum: the two names coincide once both Hs and Tp are given.
    Both names are kept because the literature uses both.

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s].
    Hs : float
        Significant wave height [m].
    Tp : float
        Peak period [s].

    Returns
    -------
    ndarray
        Spectral density [m^2 s/rad].
    """
    _check_sea_state(Hs, Tp)
    w = np.asarray(omega, dtype=float)
    wpk = 2.0 * np.pi / Tp
    out = np.zeros_like(w)
    pos = w > 0.0
    r4 = (wpk / w[pos]) ** 4
    out[pos] = 5.0 / 16.0 * Hs**2 * r4 / w[pos] * np.exp(-1.25 * r4)
    return out


@cache
def _jonswap_normalisation(gamma: float, sigma_a: float, sigma_b: float) -> float:
    """Factor that brings the peak-enhanced spectrum back to m0 = Hs^2 / 16."""

    def shape(x: float) -> float:  # omega / omega_p, Hs = 4, Tp = 2 pi
        sigma = sigma_a if x <= 1.0 else sigma_b
        pm = 5.0 / 16.0 * 16.0 / x**5 * np.exp(-1.25 / x**4)
        return pm * gamma ** np.exp(-((x - 1.0) ** 2) / (2.0 * sigma**2))

    m0 = sum(
        integrate.quad(shape, lo, hi, limit=200)[0]
        for lo, hi in ((0.05, 1.0), (1.0, 5.0), (5.0, np.inf))
    )
    return 1.0 / m0  # Hs = 4 m has m0 = 1 m^2


def jonswap_spectrum(
    omega: ArrayLike,
    Hs: float,
    Tp: float,
    gamma: float = 3.3,
    sigma_a: float = 0.07,
    sigma_b: float = 0.09,
) -> FloatArray:
    """JONSWAP spectrum: Bretschneider shape times a peak enhancement, normalised to Hs.

    .. math:: S(\\omega) = \\alpha_\\gamma S_B(\\omega)\\,
              \\gamma^{\\exp(-(\\omega - \\omega_p)^2 / (2 \\sigma^2 \\omega_p^2))}

    with ``sigma = sigma_a`` below the peak and ``sigma_b`` above. The factor
    ``alpha_gamma`` is computed by quadrature so that ``m0 = Hs**2 / 16`` exactly.

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s].
    Hs : float
        Significant wave height [m].
    Tp : float
        Peak period [s].
    gamma : float
        Peak enhancement factor [-], in [1, 10].
    sigma_a, sigma_b : float
        Relative peak widths below and above the peak [-].

    Returns
    -------
    ndarray
        Spectral density [m^2 s/rad].
    """
    if not (1.0 <= gamma <= 10.0):
        raise ValueError(f"gamma must be a peak enhancement factor in [1, 10]; got {gamma!r}")
    for name, value in (("sigma_a", sigma_a), ("sigma_b", sigma_b)):
        if not (np.isfinite(value) and 0.0 < value <= 1.0):
            raise ValueError(f"{name} must be a relative peak width in (0, 1]; got {value!r}")
    w = np.asarray(omega, dtype=float)
    wpk = 2.0 * np.pi / Tp
    sigma = np.where(w <= wpk, sigma_a, sigma_b)
    peak = gamma ** np.exp(-((w - wpk) ** 2) / (2.0 * sigma**2 * wpk**2))
    alpha = _jonswap_normalisation(float(gamma), float(sigma_a), float(sigma_b))
    return alpha * peak * bretschneider_spectrum(w, Hs, Tp)


def spectral_moment(omega: ArrayLike, spectrum: ArrayLike, order: int = 0) -> float:
    """Spectral moment ``m_n = int omega^n S(omega) d omega`` by the trapezoidal rule.

    Parameters
    ----------
    omega : array_like
        Angular frequency grid [rad/s].
    spectrum : array_like
        Spectral density on that grid [m^2 s/rad].
    order : int
        Moment order ``n``.

    Returns
    -------
    float
        ``m_n`` [m^2 (rad/s)^n].
    """
    w = np.asarray(omega, dtype=float)
    return float(np.trapezoid(w**order * np.asarray(spectrum, dtype=float), w))


def _check_kinematics(omega: ArrayLike, water_depth: float, g: float) -> FloatArray:
    """``omega`` as a float array, after checking the three inputs of the dispersion relation."""
    om = np.asarray(omega, dtype=float)
    bad = ~(np.isfinite(om) & (om > 0.0))
    if np.any(bad):
        raise ValueError(
            f"omega must be finite angular frequencies in (0, inf) rad/s; got {om[bad].flat[0]!r}"
        )
    if not (water_depth > 0.0):  # also rejects NaN
        raise ValueError(f"water_depth must be in (0, inf] m; got {water_depth!r}")
    if not (np.isfinite(g) and g > 0.0):
        raise ValueError(f"g must be a finite acceleration in (0, inf) m/s^2; got {g!r}")
    return om


def wavenumber(omega: ArrayLike, water_depth: float, g: float = G) -> FloatArray:
    """Wavenumber from the linear dispersion relation.

    .. math:: \\omega^2 = g k \\tanh(k h)

    Solved by Newton's method started above the root (the residual is convex in ``k``),
    to a relative step of 1e-14.

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s], finite and > 0.
    water_depth : float
        Water depth ``h`` [m], > 0; ``np.inf`` for deep water.
    g : float
        Gravitational acceleration [m/s^2], > 0.

    Returns
    -------
    numpy.ndarray
        Wavenumber ``k`` [rad/m], of the shape of ``omega``.

    Raises
    ------
    ValueError
        If an input is out of range.
    """
    om = _check_kinematics(omega, water_depth, g)
    k_deep = om**2 / g
    if np.isinf(water_depth):
        return k_deep
    # Newton iteration on f(k) = k tanh(kh) - k_deep, started above the root (f convex)
    k = np.maximum(k_deep, om / np.sqrt(g * water_depth))
    for _ in range(100):
        th = np.tanh(k * water_depth)
        f = k * th - k_deep
        df = th + k * water_depth * (1.0 - th**2)
        step = f / df
        k = k - step
        if np.all(np.abs(step) <= 1e-14 * k):
            break
    return k


def group_velocity(omega: ArrayLike, water_depth: float, g: float = G) -> FloatArray:
    """Group velocity of linear waves: the speed at which their energy travels.

    .. math:: c_g = \\frac{\\omega}{2 k}
              \\left(1 + \\frac{2 k h}{\\sinh(2 k h)}\\right)

    with ``k`` from :func:`wavenumber`. It tends to ``g / (2 omega)`` in deep water
    (``k h -> inf``) and to ``sqrt(g h)`` in shallow water (``k h -> 0``).

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s], finite and > 0.
    water_depth : float
        Water depth ``h`` [m], > 0; ``np.inf`` for deep water.
    g : float
        Gravitational acceleration [m/s^2], > 0.

    Returns
    -------
    numpy.ndarray
        Group velocity ``c_g`` [m/s], of the shape of ``omega``.

    Raises
    ------
    ValueError
        If an input is out of range.
    """
    om = _check_kinematics(omega, water_depth, g)
    if np.isinf(water_depth):
        return g / (2.0 * om)
    k = wavenumber(om, water_depth, g)
    x = 2.0 * k * water_depth
    # x / sinh(x) = 2 x e^-x / (1 - e^-2x): no overflow in deep water, exact as x -> 0
    ratio = 2.0 * x * np.exp(-x) / -np.expm1(-2.0 * x)
    return 0.5 * om / k * (1.0 + ratio)


@dataclass(frozen=True)
class WaveComponents:
    """One realisation of a wave as harmonic components.

    Parameters
    ----------
    omega : ndarray
        Angular frequencies [rad/s].
    amplitude : ndarray
        Real amplitudes ``a_i`` [m].
    phase : ndarray
        Phases ``theta_i`` [rad].
    """

    omega: FloatArray
    amplitude: FloatArray
    phase: FloatArray

    @property
    def complex_amplitude(self) -> NDArray[np.complex128]:
        """``a_i exp(i theta_i)`` [m], multiplying ``exp(+i omega_i t)``."""
        return self.amplitude * np.exp(1j * self.phase)

    def elevation(self, t: ArrayLike) -> FloatArray:
        """Elevation ``eta(t)`` at the buoy axis, without ramp [m]."""
        return harmonic_sum(self.omega, self.complex_amplitude, t)[0]


class Wave:
    """Base of the incident waves: anything that yields :class:`WaveComponents`."""

    def components(self, rng: np.random.Generator | None = None) -> WaveComponents:
        """The harmonic components of this wave [rad/s, m, rad]."""
        raise NotImplementedError

    @property
    def peak_period(self) -> float:
        """Period of the dominant component [s]."""
        raise NotImplementedError


@dataclass(frozen=True)
class RegularWave(Wave):
    """Regular (monochromatic) wave ``eta = a cos(omega t + phase)``.

    Parameters
    ----------
    amplitude : float
        Wave amplitude ``a`` [m] (half the wave height).
    omega : float
        Angular frequency [rad/s].
    phase : float
        Phase at ``t = 0`` [rad].
    """

    amplitude: float
    omega: float
    phase: float = 0.0

    def __post_init__(self) -> None:
        if not (np.isfinite(self.amplitude) and self.amplitude >= 0.0):
            raise ValueError(
                f"amplitude must be a finite wave amplitude >= 0 m; got {self.amplitude!r}"
            )
        if not (np.isfinite(self.omega) and self.omega > 0.0):
            raise ValueError(
                f"omega must be a finite angular frequency > 0 rad/s; got {self.omega!r}"
            )
        if not np.isfinite(self.phase):
            raise ValueError(f"phase must be finite [rad]; got {self.phase!r}")

    @property
    def height(self) -> float:
        """Wave height ``2 a`` [m]."""
        return 2.0 * self.amplitude

    @property
    def peak_period(self) -> float:
        """Wave period ``2 pi / omega`` [s]."""
        return 2.0 * np.pi / self.omega

    def components(self, rng: np.random.Generator | None = None) -> WaveComponents:
        """The single component; ``rng`` is ignored (a regular wave is deterministic)."""
        return WaveComponents(
            omega=np.array([self.omega]),
            amplitude=np.array([self.amplitude]),
            phase=np.array([self.phase]),
        )


@dataclass(frozen=True)
class IrregularWave(Wave):
    """Irregular long-crested sea state from a wave spectrum.

    Parameters
    ----------
    Hs : float
        Significant wave height [m].
    Tp : float
        Peak period [s].
    spectrum : {"pierson-moskowitz", "jonswap", "bretschneider"}
        Spectrum shape (see the ``*_spectrum`` functions of this module).
    gamma : float
        JONSWAP peak enhancement factor [-]; used only for ``"jonswap"``.
    seed : int, numpy.random.Generator or None
        Source of the random phases and frequency offsets. An int gives the same
        realisation every time; ``None`` draws a fresh one unless ``components`` is given
        a generator.
    n_components : int
        Number of harmonic components, at least 10.
    omega_range : (float, float) or None
        Frequency band [rad/s]; default ``(0.5, 5) * 2 pi / Tp``, which holds all but
        about 0.2 % of the energy of the Pierson-Moskowitz spectrum.
    """

    Hs: float
    Tp: float
    spectrum: SpectrumName = "pierson-moskowitz"
    gamma: float = 3.3
    seed: int | np.random.Generator | None = field(default=None, compare=False)
    n_components: int = 300
    omega_range: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        _check_sea_state(self.Hs, self.Tp)
        if self.spectrum not in SPECTRA:
            raise ValueError(f"spectrum must be one of {SPECTRA}; got {self.spectrum!r}")
        if self.spectrum == "jonswap" and not (1.0 <= self.gamma <= 10.0):
            raise ValueError(
                f"gamma must be a peak enhancement factor in [1, 10]; got {self.gamma!r}"
            )
        if int(self.n_components) != self.n_components or self.n_components < 10:
            raise ValueError(f"n_components must be an integer >= 10; got {self.n_components!r}")
        lo, hi = self.band
        if not (0.0 < lo < hi and np.isfinite(hi)):
            raise ValueError(
                f"omega_range must be (low, high) with 0 < low < high < inf rad/s; got {self.omega_range!r}"
            )

    @property
    def peak_period(self) -> float:
        """Peak period ``Tp`` [s]."""
        return self.Tp

    @property
    def band(self) -> tuple[float, float]:
        """The frequency band the components are drawn from [rad/s]."""
        if self.omega_range is not None:
            return float(self.omega_range[0]), float(self.omega_range[1])
        wp = 2.0 * np.pi / self.Tp
        return 0.5 * wp, 5.0 * wp

    def spectral_density(self, omega: ArrayLike) -> FloatArray:
        """Spectral density of this sea state [m^2 s/rad] at ``omega`` [rad/s]."""
        if self.spectrum == "jonswap":
            return jonswap_spectrum(omega, self.Hs, self.Tp, self.gamma)
        if self.spectrum == "bretschneider":
            return bretschneider_spectrum(omega, self.Hs, self.Tp)
        return pierson_moskowitz_spectrum(omega, self.Hs, self.Tp)

    def components(self, rng: np.random.Generator | None = None) -> WaveComponents:
        """Draw a realisation: frequencies at random offsets inside equal bins, random phases.

        Parameters
        ----------
        rng : numpy.random.Generator, optional
            Overrides ``seed``; the env passes its own ``np_random`` here.
        """
        if rng is None:
            rng = (
                self.seed
                if isinstance(self.seed, np.random.Generator)
                else np.random.default_rng(self.seed)
            )
        lo, hi = self.band
        n = int(self.n_components)
        d_omega = (hi - lo) / n
        omega = lo + d_omega * (np.arange(n) + rng.uniform(0.0, 1.0, n))
        amplitude = np.sqrt(2.0 * self.spectral_density(omega) * d_omega)
        phase = rng.uniform(0.0, 2.0 * np.pi, n)
        return WaveComponents(omega=omega, amplitude=amplitude, phase=phase)


@dataclass(frozen=True, eq=False)
class RealisedWave(Wave):
    """A fixed realisation: given components, returned as they are.

    Replays exactly the waves of another run (for example one episode of the
    environment) in :func:`~wec_gym.physics.simulator.simulate`.

    Parameters
    ----------
    realisation : WaveComponents
        The harmonic components [rad/s, m, rad].
    period : float
        Period of the dominant component [s] (sets the default ramp).
    """

    realisation: WaveComponents
    period: float

    @property
    def peak_period(self) -> float:
        """The given dominant period [s]."""
        return self.period

    def components(self, rng: np.random.Generator | None = None) -> WaveComponents:
        """The stored components; ``rng`` is ignored."""
        return self.realisation


def energy_period_ratio(spectrum: str = "pierson-moskowitz", gamma: float = 3.3) -> float:
    """``T_e / T_p`` of a spectrum shape, with ``T_e = 2 pi m_-1 / m_0`` the energy period [-].

    0.857 for Pierson-Moskowitz and Bretschneider, about 0.90 for JONSWAP with gamma 3.3;
    computed by quadrature of this module's spectra.
    """
    wave = IrregularWave(Hs=1.0, Tp=2 * np.pi, spectrum=spectrum, gamma=gamma)  # type: ignore[arg-type]
    omega = np.linspace(0.05, 20.0, 40_000)
    density = wave.spectral_density(omega)
    m0 = spectral_moment(omega, density, 0)
    m_minus1 = spectral_moment(omega, density, -1)
    return float(2 * np.pi * m_minus1 / m0 / (2 * np.pi))


def estimate_sea_state(
    elevation: ArrayLike,
    dt: float,
    spectrum: str = "pierson-moskowitz",
    gamma: float = 3.3,
    segment: float = 100.0,
) -> tuple[float, float]:
    """Estimate ``(Hs, Tp)`` from a record of wave elevation at one point.

    ``Hs = 4 sqrt(m0)`` from the record's variance. The energy period
    ``T_e = 2 pi m_-1 / m_0`` from a Welch spectrum is a low-variance statistic; ``Tp``
    follows with the ratio ``T_e / T_p`` of the assumed spectrum shape
    (:func:`energy_period_ratio`), as a deployed controller that knows its site's
    spectrum type would do.

    Parameters
    ----------
    elevation : array_like
        Elevation samples [m], evenly spaced.
    dt : float
        Sample spacing [s].
    spectrum : str
        Assumed spectrum shape.
    gamma : float
        JONSWAP peak enhancement of the assumed shape [-].
    segment : float
        Welch segment length [s].

    Returns
    -------
    (float, float)
        ``Hs`` [m] and ``Tp`` [s].
    """
    from scipy.signal import welch

    eta = np.asarray(elevation, dtype=float)
    if eta.ndim != 1 or eta.size < 16 or not np.all(np.isfinite(eta)):
        raise ValueError(
            f"elevation must be a finite 1-D record of >= 16 samples; got shape {eta.shape}"
        )
    if not (np.isfinite(dt) and dt > 0):
        raise ValueError(f"dt must be a sample spacing > 0 s; got {dt!r}")
    hs = 4.0 * float(np.std(eta))
    nperseg = int(min(eta.size, max(16, round(segment / dt))))
    f, density = welch(eta - eta.mean(), fs=1.0 / dt, nperseg=nperseg)
    f, density = f[1:], density[1:]
    m0 = float(np.trapezoid(density, f))
    if not m0 > 0:
        raise ValueError("elevation has no variance: no sea state to estimate")
    energy_period = float(np.trapezoid(density / f, f)) / m0
    return hs, energy_period / energy_period_ratio(spectrum, gamma)


def wave_power(wave: Wave, water_depth: float, rho: float = RHO, g: float = G) -> float:
    """Incident wave power per metre of crest (energy flux of the undisturbed waves).

    .. math:: J = \\rho g \\int S(\\omega)\\, c_g(\\omega)\\, d\\omega

    for an :class:`IrregularWave` (its spectrum over its band, 2,000-point trapezoidal
    rule), and ``J = rho g sum_i a_i^2 c_g(omega_i) / 2`` over the components of any
    other wave (a :class:`RegularWave`, a :class:`RealisedWave`).

    Parameters
    ----------
    wave : Wave
        The sea state.
    water_depth : float
        Water depth [m], > 0; ``np.inf`` for deep water.
    rho : float
        Water density [kg/m^3], > 0.
    g : float
        Gravitational acceleration [m/s^2], > 0.

    Returns
    -------
    float
        Wave power ``J`` [W/m].

    Raises
    ------
    ValueError
        If an input is out of range.
    """
    if not (np.isfinite(rho) and rho > 0.0):
        raise ValueError(f"rho must be a finite density in (0, inf) kg/m^3; got {rho!r}")
    if isinstance(wave, IrregularWave):
        omega = np.linspace(*wave.band, 2000)
        c_g = group_velocity(omega, water_depth, g)
        return float(rho * g * np.trapezoid(wave.spectral_density(omega) * c_g, omega))
    comps = wave.components()
    c_g = group_velocity(comps.omega, water_depth, g)
    return float(0.5 * rho * g * np.sum(comps.amplitude**2 * c_g))
