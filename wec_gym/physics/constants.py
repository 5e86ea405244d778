"""Physical constants and shared defaults, each defined once for the whole package.

Attributes
----------
RHO : float
    Density of sea water [kg/m^3].
G : float
    Gravitational acceleration [m/s^2].
DEFAULT_RESISTANCE_RANGE : (float, float)
    Default interval ``(R_min, R_max)`` of the load resistance [ohm]: the action range
    of the environment, the bracket of the golden-section search and the range of the
    baseline controllers.
"""

from __future__ import annotations

from typing import Final

__all__ = ["DEFAULT_RESISTANCE_RANGE", "RHO", "G"]

RHO: Final[float] = 1025.0
"""Density of sea water [kg/m^3]."""

G: Final[float] = 9.81
"""Gravitational acceleration [m/s^2]."""

DEFAULT_RESISTANCE_RANGE: Final[tuple[float, float]] = (0.5, 50.0)
"""Default ``(R_min, R_max)`` of the load resistance [ohm]."""
