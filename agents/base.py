"""The controller base of :mod:`agents`: the library's, re-exported.

:class:`BatchPredictor` (a controller written for one observation, run on batches), the
:class:`Predictor` protocol and the helpers every controller uses live in
:mod:`wec_gym.control`; they are importable from here as before.
"""

from __future__ import annotations

from wec_gym.control import (
    BatchPredictor,
    Memory,
    Predictor,
    checked_action,
    observed_index,
    observed_sea_state,
    require_env_config,
)

__all__ = [
    "BatchPredictor",
    "Memory",
    "Predictor",
    "checked_action",
    "observed_index",
    "observed_sea_state",
    "require_env_config",
]
