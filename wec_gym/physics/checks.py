"""Validation of configuration values: errors that name the parameter and its range."""

from __future__ import annotations

import numpy as np

__all__ = ["require_in_range", "require_time_step", "steps_per_interval"]


def require_in_range(
    name: str, value: float, low: float, high: float = np.inf, *, low_open: bool = True
) -> None:
    """Raise ValueError unless ``low < value <= high`` (``low <= value`` if not ``low_open``).

    Parameters
    ----------
    name : str
        Parameter name for the message.
    value : float
        The value to check; NaN and infinities are rejected.
    low, high : float
        Allowed range.
    low_open : bool
        Whether ``low`` itself is excluded.
    """
    ok = (
        isinstance(value, (int, float, np.floating, np.integer))
        and np.isfinite(value)
        and (value > low if low_open else value >= low)
        and value <= high
    )
    if not ok:
        bracket = "(" if low_open else "["
        raise ValueError(f"{name} must be in {bracket}{low:g}, {high:g}]; got {value!r}")


def require_time_step(name: str, dt: float) -> None:
    """Raise ValueError unless ``dt`` is a usable integration step, 1e-5 to 0.1 s."""
    if not (np.isfinite(dt) and 1e-5 <= dt <= 0.1):
        raise ValueError(f"{name} must be a time step in [1e-5, 0.1] s; got {dt!r}")


def steps_per_interval(name: str, interval: float, step_name: str, step: float) -> int:
    """Number of steps of ``step`` in ``interval``; ValueError unless it is whole and >= 1.

    Parameters
    ----------
    name, step_name : str
        Parameter names for the message.
    interval, step : float
        The interval and the step [s].
    """
    ratio = interval / step
    if not (np.isfinite(ratio) and ratio >= 1 and abs(ratio - round(ratio)) < 1e-9):
        raise ValueError(
            f"{name} must be a whole multiple of {step_name} = {step:g} s; got {interval!r} s"
        )
    return round(ratio)
