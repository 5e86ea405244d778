"""wec-gym: a validated wave-to-wire model of a point-absorber wave energy converter."""

from .physics import (
    ACResistiveLoad,
    BatteryLoad,
    BuoyConfig,
    DiodeBridge,
    ExtraForce,
    GeneratorPTO,
    HydroData,
    IrregularWave,
    LinearDamperPTO,
    LinearGenerator,
    PrescribedMotion,
    RadiationConfig,
    RCLoad,
    RegularWave,
    ResistiveLoad,
    SeaCable,
    SimulationResult,
    WECConfig,
    simulate,
)

__version__ = "0.1.0"

__all__ = [
    "ACResistiveLoad",
    "BatteryLoad",
    "BuoyConfig",
    "DiodeBridge",
    "ExtraForce",
    "GeneratorPTO",
    "HydroData",
    "IrregularWave",
    "LinearDamperPTO",
    "LinearGenerator",
    "PrescribedMotion",
    "RCLoad",
    "RadiationConfig",
    "RegularWave",
    "ResistiveLoad",
    "SeaCable",
    "SimulationResult",
    "WECConfig",
    "__version__",
    "simulate",
]
