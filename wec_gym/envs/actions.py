"""The action's log map onto the load resistance, in Python and compiled from one source.

:func:`action_to_resistance` and :func:`resistance_to_action` are what the environment
calls; the batched environment's compiled step calls :data:`compiled_action_to_resistance`
and :data:`compiled_resistance_to_action`, numba compilations of the same function bodies
(both call the C library's ``exp`` and ``log``, so that the values agree bit for bit; a
test checks it).
"""

from __future__ import annotations

import math

import numba as nb

__all__ = [
    "action_to_resistance",
    "compiled_action_to_resistance",
    "compiled_resistance_to_action",
    "resistance_to_action",
]


def action_to_resistance(action: float, r_min: float, r_max: float) -> float:
    """Resistance [ohm] of an action in [-1, 1] (clipped): ``R_min (R_max/R_min)^((a+1)/2)``."""
    a = min(max(float(action), -1.0), 1.0)
    r = math.exp(math.log(r_min) + 0.5 * (a + 1.0) * math.log(r_max / r_min))
    return min(max(r, r_min), r_max)  # no round-off outside the range


def _action_in_range(resistance: float, r_min: float, r_max: float) -> float:
    """The action of ``resistance`` [ohm], unchecked (the body of :func:`resistance_to_action`)."""
    a = 2.0 * math.log(resistance / r_min) / math.log(r_max / r_min) - 1.0
    return min(max(a, -1.0), 1.0)


def resistance_to_action(resistance: float, r_min: float, r_max: float) -> float:
    """Action in [-1, 1] giving ``resistance`` [ohm]; the resistance must lie in the range."""
    if not (r_min * (1 - 1e-12) <= resistance <= r_max * (1 + 1e-12)):
        raise ValueError(f"resistance must be in [{r_min:g}, {r_max:g}] ohm; got {resistance!r}")
    return _action_in_range(resistance, r_min, r_max)


#: :func:`action_to_resistance` compiled, for other compiled code.
compiled_action_to_resistance = nb.njit(cache=True)(action_to_resistance)
#: :func:`resistance_to_action` without its range check, compiled (its argument comes
#: from :func:`action_to_resistance`, inside the range by construction).
compiled_resistance_to_action = nb.njit(cache=True)(_action_in_range)
