"""Golden-section search of a maximum, after a coarse bracketing pass.

The pass evaluates a few evenly spaced points first, so that a function with more than
one maximum is detected and reported (:class:`NonUnimodalWarning`) instead of being
silently mis-searched; the golden section then narrows the best bracket.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = ["NonUnimodalWarning", "SearchResult", "golden_section_maximum"]

INV_PHI = (math.sqrt(5.0) - 1.0) / 2.0  # 0.618...


class NonUnimodalWarning(RuntimeWarning):
    """The coarse pass found more than one local maximum of the power curve."""


@dataclass(frozen=True)
class SearchResult:
    """Maximum of a one-dimensional function found by :func:`golden_section_maximum`.

    Attributes
    ----------
    x : float
        Location of the maximum (in the searched coordinate).
    value : float
        Function value there.
    history : list of (float, float)
        Every evaluation ``(x, value)`` in order.
    unimodal : bool
        False if the coarse grid had more than one local maximum.
    """

    x: float
    value: float
    history: list[tuple[float, float]]
    unimodal: bool


def golden_section_maximum(
    f: Callable[[float], float],
    low: float,
    high: float,
    tol: float,
    n_grid: int = 7,
    max_evaluations: int = 60,
) -> SearchResult:
    """Maximise ``f`` on ``[low, high]``: coarse grid, then golden-section in the bracket.

    Parameters
    ----------
    f : callable
        The function to maximise.
    low, high : float
        Search interval.
    tol : float
        Final bracket width (same unit as ``x``).
    n_grid : int
        Points of the coarse pass (ends included), at least 3.
    max_evaluations : int
        Safety limit on the evaluations.

    Returns
    -------
    SearchResult
        ``unimodal`` is False (and a :class:`NonUnimodalWarning` is issued) when the grid
        values rise and fall more than once by more than 0.1 % of their range; the search
        then refines the highest grid point.
    """
    if not (low < high and tol > 0 and n_grid >= 3):
        raise ValueError(
            f"need low < high, tol > 0 and n_grid >= 3; got {low}, {high}, {tol}, {n_grid}"
        )
    cache: dict[float, float] = {}
    history: list[tuple[float, float]] = []

    def evaluate(x: float) -> float:
        if x not in cache:
            if len(history) >= max_evaluations:
                raise RuntimeError(f"golden-section search exceeded {max_evaluations} evaluations")
            cache[x] = float(f(x))
            history.append((x, cache[x]))
        return cache[x]

    grid = np.linspace(low, high, n_grid)
    values = np.array([evaluate(float(x)) for x in grid])
    span = float(np.ptp(values)) or 1.0
    # local maxima of the grid, ignoring wiggles below 0.1 % of the range
    rises = np.sign(np.where(np.abs(np.diff(values)) > 1e-3 * span, np.diff(values), 0.0))
    rises = rises[rises != 0]
    peaks = int(np.sum((rises[:-1] > 0) & (rises[1:] < 0)))  # rise followed by a fall
    unimodal = peaks <= 1
    if not unimodal:
        warnings.warn(
            f"the coarse pass found {peaks} local maxima on [{low:g}, {high:g}]; "
            "refining the highest one",
            NonUnimodalWarning,
            stacklevel=2,
        )
    best = int(np.argmax(values))
    a = float(grid[max(best - 1, 0)])
    b = float(grid[min(best + 1, n_grid - 1)])
    c = b - INV_PHI * (b - a)
    d = a + INV_PHI * (b - a)
    while b - a > tol:
        if evaluate(c) >= evaluate(d):
            b, d = d, c
            c = b - INV_PHI * (b - a)
        else:
            a, c = c, d
            d = a + INV_PHI * (b - a)
    x_best, v_best = max(cache.items(), key=lambda item: item[1])
    return SearchResult(x=x_best, value=v_best, history=history, unimodal=unimodal)
