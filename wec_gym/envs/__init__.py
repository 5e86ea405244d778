"""Gymnasium environments of the wave-to-wire model.

Importing :mod:`wec_gym` registers ``wec_gym/WaveToWire-v0`` (idempotently).
"""

from __future__ import annotations

import gymnasium as gym

from .config import EnvConfig
from .observations import OBSERVABLES, Observable, ObservationLayout
from .sea_states import SeaState, SeaStateDistribution
from .wave_to_wire import WaveToWireEnv, action_to_resistance, resistance_to_action
from .wrappers import SeaStateObservation

__all__ = [
    "ENV_ID",
    "OBSERVABLES",
    "EnvConfig",
    "Observable",
    "ObservationLayout",
    "SeaState",
    "SeaStateDistribution",
    "SeaStateObservation",
    "WaveToWireEnv",
    "action_to_resistance",
    "register",
    "resistance_to_action",
]

ENV_ID = "wec_gym/WaveToWire-v0"
#: Default episode length in control steps: 300 s at ctrl_dt = 0.25 s.
MAX_EPISODE_STEPS = 1200


def register() -> None:
    """Register ``wec_gym/WaveToWire-v0`` with Gymnasium, once."""
    if ENV_ID not in gym.registry:
        gym.register(
            id=ENV_ID,
            entry_point="wec_gym.envs.wave_to_wire:WaveToWireEnv",
            max_episode_steps=MAX_EPISODE_STEPS,
        )


register()
