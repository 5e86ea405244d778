"""The physics core: waves, hydrodynamics, generator, circuit and the time-domain kernel.

Nothing here imports gymnasium; the environment in :mod:`wec_gym.envs` wraps it.
"""

from .circuit import ACResistiveLoad, BatteryLoad, DiodeBridge, RCLoad, ResistiveLoad
from .config import (
    BuoyConfig,
    ExtraForce,
    GeneratorPTO,
    LinearDamperPTO,
    RadiationConfig,
    WECConfig,
)
from .frequency_domain import HeaveResponse, heave_response, optimal_passive_damping
from .generator import LinearGenerator, SeaCable
from .hydro import HydroData
from .radiation import RadiationStateSpace, fit_radiation_state_space, impulse_response
from .simulator import PrescribedMotion, SimulationResult, Simulator, simulate
from .waves import (
    IrregularWave,
    RealisedWave,
    RegularWave,
    Wave,
    WaveComponents,
    wavenumber,
)

__all__ = [
    "ACResistiveLoad",
    "BatteryLoad",
    "BuoyConfig",
    "DiodeBridge",
    "ExtraForce",
    "GeneratorPTO",
    "HeaveResponse",
    "HydroData",
    "IrregularWave",
    "LinearDamperPTO",
    "LinearGenerator",
    "PrescribedMotion",
    "RCLoad",
    "RadiationConfig",
    "RadiationStateSpace",
    "RealisedWave",
    "RegularWave",
    "ResistiveLoad",
    "SeaCable",
    "SimulationResult",
    "Simulator",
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
