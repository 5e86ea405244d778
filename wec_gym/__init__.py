"""wec-gym: a validated wave-to-wire model of a point-absorber wave energy converter."""

from . import envs  # registers wec_gym/WaveToWire-v0
from .envs import SeaState, SeaStateDistribution, WaveToWireEnv
from .optimize import LoadOptimum, optimize_load, sweep_sea_states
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
    RealisedWave,
    RegularWave,
    ResistiveLoad,
    SeaCable,
    SimulationResult,
    Simulator,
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
    "LoadOptimum",
    "PrescribedMotion",
    "RCLoad",
    "RadiationConfig",
    "RealisedWave",
    "RegularWave",
    "ResistiveLoad",
    "SeaCable",
    "SeaState",
    "SeaStateDistribution",
    "SimulationResult",
    "Simulator",
    "WECConfig",
    "WaveToWireEnv",
    "__version__",
    "envs",
    "optimize_load",
    "simulate",
    "sweep_sea_states",
]
