"""wec-gym: a validated wave-to-wire model of a point-absorber wave energy converter."""

from . import envs  # registers wec_gym/WaveToWire-v0
from .envs import EnvConfig, ObservationLayout, SeaState, SeaStateDistribution, WaveToWireEnv
from .evaluation import EvaluationResult, Predictor, evaluate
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
    "EnvConfig",
    "EvaluationResult",
    "ExtraForce",
    "GeneratorPTO",
    "HydroData",
    "IrregularWave",
    "LinearDamperPTO",
    "LinearGenerator",
    "LoadOptimum",
    "ObservationLayout",
    "Predictor",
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
    "evaluate",
    "optimize_load",
    "simulate",
    "sweep_sea_states",
]
