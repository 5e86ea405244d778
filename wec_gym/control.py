"""Controllers of the load resistance: what every controller of this package builds on.

:func:`require_env_config` reads the env config a controller is built for.
"""

from __future__ import annotations

from typing import Any

from .envs.config import EnvConfig

__all__ = ["require_env_config"]


def require_env_config(value: Any, owner: str) -> EnvConfig:
    """The env config a controller is built for (default ``EnvConfig()``).

    Parameters
    ----------
    value : EnvConfig, dict or None
        An :class:`~wec_gym.envs.EnvConfig`, its ``to_dict()``, or ``None`` for
        ``EnvConfig()``.
    owner : str
        The controller or tuner, for the message.

    Returns
    -------
    EnvConfig

    Raises
    ------
    TypeError
        For anything else (with a hint when an env was passed instead of its config).
    """
    if value is None:
        return EnvConfig()
    if isinstance(value, dict):
        return EnvConfig.from_dict(value)
    if not isinstance(value, EnvConfig):
        hint = " (pass env.unwrapped.env_config for an env)" if hasattr(value, "unwrapped") else ""
        raise TypeError(
            f"{owner} needs env_config, an EnvConfig or its to_dict(); got "
            f"{type(value).__name__}{hint}"
        )
    return value
