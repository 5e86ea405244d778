"""Controllers of the load resistance, all behind one SB3-style ``predict`` interface."""

from .baselines import (
    ConstantLoadAgent,
    EstimatedSeaStateAgent,
    OptimalResistanceTable,
    SeaStateOracleAgent,
    SwitchingLoadAgent,
    tune_switching_agent,
)

__all__ = [
    "ConstantLoadAgent",
    "EstimatedSeaStateAgent",
    "OptimalResistanceTable",
    "SeaStateOracleAgent",
    "SwitchingLoadAgent",
    "tune_switching_agent",
]
