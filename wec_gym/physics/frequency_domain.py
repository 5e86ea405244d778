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

__all__ = ["HeaveResponse", "heave_response", "optimal_passive_damping"]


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
