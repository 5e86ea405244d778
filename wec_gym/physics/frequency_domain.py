"""Linear frequency-domain heave response: the reference the time-domain model must meet.

For a regular wave ``eta = Re(a e^{i omega t})`` and a linear damper ``c`` the velocity
amplitude is

.. math:: \\hat v = \\frac{X(\\omega) a}{B(\\omega) + c + i(\\omega (M + A(\\omega)) - K_h/\\omega)}

and the mean absorbed power ``P = c |v|^2 / 2``. The best passive damper is
``c_opt = |B + i(omega (M + A) - K_h / omega)|``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .hydro import HydroData

__all__ = [
    "HeaveResponse",
    "RegularWaveBounds",
    "heave_response",
    "optimal_passive_damping",
    "regular_wave_bounds",
]


@dataclass(frozen=True)
class HeaveResponse:
    """Steady regular-wave response per metre of wave amplitude.

    Parameters
    ----------
    omega : ndarray
        Angular frequency [rad/s].
    position : ndarray of complex
        Heave amplitude per wave amplitude [m/m].
    velocity : ndarray of complex
        Heave velocity amplitude per wave amplitude [m/s/m].
    absorbed_power : ndarray
        Mean power absorbed by the damper per squared wave amplitude [W/m^2].
    """

    omega: NDArray[np.float64]
    position: NDArray[np.complex128]
    velocity: NDArray[np.complex128]
    absorbed_power: NDArray[np.float64]


def _intrinsic_impedance(
    hydro: HydroData, omega: NDArray[np.float64], mass: float, stiffness: float
) -> NDArray[np.complex128]:
    reactance = omega * (mass + hydro.added_mass_at(omega)) - stiffness / omega
    return hydro.radiation_damping_at(omega) + 1j * reactance


def heave_response(
    hydro: HydroData,
    omega: ArrayLike,
    mass: float,
    stiffness: float,
    damping: float,
) -> HeaveResponse:
    """Regular-wave heave response of a buoy with a linear damper.

    Parameters
    ----------
    hydro : HydroData
        BEM coefficients.
    omega : array_like
        Angular frequencies [rad/s].
    mass : float
        Moving mass ``M`` [kg] (without added mass).
    stiffness : float
        Total restoring stiffness [N/m] (hydrostatic plus any spring).
    damping : float
        Damping of the PTO (plus any linear extra damping) [N s/m].

    Returns
    -------
    HeaveResponse
    """
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    velocity = hydro.excitation_at(w) / (_intrinsic_impedance(hydro, w, mass, stiffness) + damping)
    return HeaveResponse(
        omega=w,
        position=velocity / (1j * w),
        velocity=velocity,
        absorbed_power=0.5 * damping * np.abs(velocity) ** 2,
    )


def optimal_passive_damping(
    hydro: HydroData, omega: ArrayLike, mass: float, stiffness: float
) -> NDArray[np.float64]:
    """Damping that maximises the power of a passive linear damper [N s/m].

    Parameters
    ----------
    hydro : HydroData
        BEM coefficients.
    omega : array_like
        Angular frequencies [rad/s].
    mass : float
        Moving mass [kg].
    stiffness : float
        Restoring stiffness [N/m].
    """
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    return np.abs(_intrinsic_impedance(hydro, w, mass, stiffness))


@dataclass(frozen=True)
class RegularWaveBounds:
    """Linear frequency-domain bounds of the mean absorbed power in one regular wave.

    Parameters
    ----------
    optimal_damping : float
        The best passive linear damper ``c_opt`` [N s/m].
    passive_damper : float
        Mean power absorbed by ``c_opt`` [W]: the most a constant linear damper absorbs.
    complex_conjugate : float
        ``|X a|^2 / (8 B)`` [W]: the most any PTO absorbs, reactive ones included
        (complex-conjugate control), without stroke limits.
    """

    optimal_damping: float
    passive_damper: float
    complex_conjugate: float


def regular_wave_bounds(
    hydro: HydroData, omega: float, amplitude: float, mass: float, stiffness: float
) -> RegularWaveBounds:
    """The passive-damper and complex-conjugate power bounds of a buoy in a regular wave.

    Parameters
    ----------
    hydro : HydroData
        BEM coefficients.
    omega : float
        Wave angular frequency [rad/s].
    amplitude : float
        Wave amplitude [m].
    mass : float
        Moving mass [kg].
    stiffness : float
        Restoring stiffness [N/m].
    """
    c_opt = float(optimal_passive_damping(hydro, omega, mass, stiffness)[0])
    passive = float(heave_response(hydro, omega, mass, stiffness, c_opt).absorbed_power[0])
    x = complex(np.asarray(hydro.excitation_at(np.atleast_1d(float(omega))))[0])
    b = float(np.asarray(hydro.radiation_damping_at(np.atleast_1d(float(omega))))[0])
    return RegularWaveBounds(
        optimal_damping=c_opt,
        passive_damper=passive * amplitude**2,
        complex_conjugate=abs(x * amplitude) ** 2 / (8.0 * b),
    )
