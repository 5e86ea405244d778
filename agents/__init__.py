"""Controllers of the load resistance, all behind one SB3-style ``predict`` interface.

Every controller is a :class:`~wec_gym.evaluation.Predictor`; the baselines are
written for one observation on :class:`~agents.base.BatchPredictor`, which carries
their memory of each env in the ``state`` that ``predict`` returns.
"""

from .base import BatchPredictor
from .baselines import (
    ConstantLoadAgent,
    EstimatedSeaStateAgent,
    EstimatorMemory,
    OptimalResistanceTable,
    SeaStateEstimator,
    SeaStateOracleAgent,
    SwitchingLoadAgent,
    tune_switching_agent,
)
from .policies import ObservationNormalization, RLPolicy, load_policy
from .predictive import ForecastObservation, PredictiveAgent
from .preview import PreviewAgent, PreviewObservation
from .residual import ResidualLaw
from .suite import default_controllers
from .wave_by_wave import (
    EstimatedLawMemory,
    EstimatedWaveByWaveAgent,
    WaveByWaveAgent,
    WaveByWaveFactory,
    WaveByWaveTable,
    WaveByWaveTableAgent,
    tune_wave_by_wave_agent,
)
from .wave_by_wave_table import tune_wave_by_wave_table

__all__ = [
    "BatchPredictor",
    "ConstantLoadAgent",
    "EstimatedLawMemory",
    "EstimatedSeaStateAgent",
    "EstimatedWaveByWaveAgent",
    "EstimatorMemory",
    "ForecastObservation",
    "ObservationNormalization",
    "OptimalResistanceTable",
    "PredictiveAgent",
    "PreviewAgent",
    "PreviewObservation",
    "RLPolicy",
    "ResidualLaw",
    "SeaStateEstimator",
    "SeaStateOracleAgent",
    "SwitchingLoadAgent",
    "WaveByWaveAgent",
    "WaveByWaveFactory",
    "WaveByWaveTable",
    "WaveByWaveTableAgent",
    "default_controllers",
    "load_policy",
    "tune_switching_agent",
    "tune_wave_by_wave_agent",
    "tune_wave_by_wave_table",
]
