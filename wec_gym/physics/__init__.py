"""The physics core: waves, hydrodynamics, PTO and the time-domain kernel.

Nothing here imports gymnasium; the environment in :mod:`wec_gym.envs` wraps it.
"""

from .config import BuoyConfig, ExtraForce, LinearDamperPTO, RadiationConfig, WECConfig
from .frequency_domain import HeaveResponse, heave_response, optimal_passive_damping
from .hydro import HydroData, wavenumber
from .radiation import RadiationStateSpace, fit_radiation_state_space, impulse_response
from .simulator import SimulationResult, simulate
from .waves import IrregularWave, RegularWave, Wave, WaveComponents

__all__ = [
    "BuoyConfig",
    "ExtraForce",
    "HeaveResponse",
    "HydroData",
    "IrregularWave",
    "LinearDamperPTO",
    "RadiationConfig",
    "RadiationStateSpace",
    "RegularWave",
    "SimulationResult",
    "WECConfig",
    "Wave",
    "WaveComponents",
    "fit_radiation_state_space",
    "heave_response",
    "impulse_response",
    "optimal_passive_damping",
    "simulate",
    "wavenumber",
]
