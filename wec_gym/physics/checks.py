"""Validation of configuration values: errors that name the parameter and its range."""

from __future__ import annotations

import numpy as np

__all__ = ["require_in_range"]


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
