"""wec-gym: a validated wave-to-wire model of a point-absorber wave energy converter."""

from .physics import (
    BuoyConfig,
    ExtraForce,
    HydroData,
    IrregularWave,
    LinearDamperPTO,
    RadiationConfig,
    RegularWave,
    SimulationResult,
    WECConfig,
    simulate,
)

__version__ = "0.1.0"

__all__ = [
    "BuoyConfig",
    "ExtraForce",
    "HydroData",
    "IrregularWave",
    "LinearDamperPTO",
    "RadiationConfig",
    "RegularWave",
    "SimulationResult",
    "WECConfig",
    "__version__",
    "simulate",
]
