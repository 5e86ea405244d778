"""Scores over training seeds: normalised scores, IQM and mean with bootstrap intervals.

A learned configuration (an algorithm with its hyperparameters) is trained several times
with different *training seeds* (the seed of the RL run: network initialisation,
exploration; not the wave seeds of :data:`~wec_gym.benchmark.TRAINING_SEEDS`), and every
trained policy is scored on the same suite. This module turns those scores into figures
with uncertainty, following Agarwal et al. (2021): the interquartile mean (IQM) and the
mean of the normalised scores with stratified-bootstrap confidence intervals, and the
probability of improvement of one configuration over another.

Normalised score
----------------
On one sea state, with ``r`` a controller's load power divided by the oracle's (the
golden-section best constant resistance, :data:`~wec_gym.benchmark.ORACLE`) and
``r_c`` the same ratio of the ceiling (the clairvoyant reference of the run,
``run_benchmark(..., ceiling=name)``),

.. math::

    s = \\frac{r - 1}{r_c - 1},

0 at the oracle, 1 at the ceiling, negative below the oracle. It is undefined where the
ceiling is not above the oracle (``r_c <= 1``), and amplifies noise where the ceiling's
margin is small (a regular wave, on which a constant is nearly optimal): read such a sea
state's scores with care.

Runs, tasks and evaluation seeds
--------------------------------
The bootstrap needs a matrix of *runs* by *tasks*. Here the tasks are the sea states and
the runs the training seeds. The evaluation seeds (the suite's held-out wave seeds) are
averaged away first: on each sea state, a training seed's run score is its ratio to the
oracle averaged over the evaluation seeds, normalised with the ceiling's ratio averaged
over the same seeds (:func:`run_scores`),

.. math::

    s_{km} = \\frac{\\bar r_{km} - 1}{\\bar r_{c,m} - 1},
    \\qquad \\bar r_{km} = \\frac{1}{E}\\sum_e r_{kme},

for training seed ``k``, sea state ``m`` and evaluation seed ``e``. That is exactly the
gap closed of the benchmark's table (:meth:`BenchmarkResult.gap_closed`) of each
training seed's policy, and it divides by the ceiling's margin averaged over ``E``
episodes rather than by the margin of one episode, which can be tiny. (Normalising each
episode first would be ``normalised_score(ratio, ceiling_ratio).mean(axis=-1)``.)
Every policy meets the same evaluation seeds (common random numbers), so the seeds are a
fixed part of the benchmark, as the sea states are: the intervals describe how the
figures would move with other training seeds on this suite, not with other wave
realisations or other sea states.

Bootstrap
---------
Each replicate resamples, on every sea state separately, as many runs as there are, with
replacement, from that sea state's runs (stratified over tasks: every replicate keeps
every sea state). The statistic of the replicate is computed as for the data; the
interval is the percentile interval of the replicates (``confidence = 0.95``: the 2.5 %
and 97.5 % percentiles, linearly interpolated). The IQM is the mean of the middle half
of all ``n_runs * n_sea_states`` scores pooled, ``floor(n / 4)`` cut at each end
(:func:`scipy.stats.trim_mean` with 0.25); the mean is the mean over sea states of the
mean over runs. Two configurations are resampled independently of each other (their
training runs are not paired, and may differ in number). A controller with no training
seed (a hand-made law, tuned the same way whatever the seed of a learning run) is one
run that no replicate changes: ``compare(x, law, y_fixed=True)`` takes it as Y, and the
intervals then reflect X's training seeds alone.

These are the definitions of the ``rliable`` library, which is not used: its resampling
draws from NumPy's global random state whatever ``random_state`` it is given, so a
``seed`` argument could only be honoured by reseeding the caller's global generator; it
loops over the replicates in Python, with a Mann-Whitney test per task and replicate
(seconds for one probability of improvement on a few sea states); and it brings
``arch``, ``statsmodels``, ``seaborn``, ``pandas`` and ``absl-py`` for some forty lines of
array arithmetic. Here each replicate block is one NumPy expression, drawn from a
:class:`numpy.random.Generator` of its own.

Verdicts
--------
X is a *clear win* over Y (:attr:`Comparison.x_wins`) when both the interval of the
IQM difference ``IQM(X) - IQM(Y)`` lies above 0 and the interval of the probability of
improvement ``P(X > Y)`` lies above 0.5; where the two disagree there is no clear
winner. The *best* configuration (:func:`best_configuration`) is the one whose IQM
interval's low end lies above every other configuration's high end; otherwise there is
no single best. Disjoint intervals are a stricter test than a pairwise clear win.

Reference: R. Agarwal, M. Schwarzer, P. S. Castro, A. Courville, M. G. Bellemare, "Deep
reinforcement learning at the edge of the statistical precipice", NeurIPS 2021.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import scipy.stats
from numpy.typing import ArrayLike, NDArray

from ..physics.checks import require_count, require_number, require_seed

if TYPE_CHECKING:
    from .results import BenchmarkResult

__all__ = [
    "Aggregate",
    "Comparison",
    "Interval",
    "aggregate_scores",
    "best_configuration",
    "compare",
    "interquartile_mean",
    "interval_figure",
    "normalised_score",
    "probability_of_improvement",
    "run_scores",
    "run_scores_from_result",
]

#: Resampled scores held at once: replicates are drawn in blocks of about this many.
_BLOCK_ELEMENTS = 1 << 20


# --------------------------------------------------------------------------- results
@dataclass(frozen=True)
class Interval:
    """A point estimate and its bootstrap confidence interval.

    Parameters
    ----------
    estimate : float
        The statistic of the data, in the unit of the scores (normalised scores: [-];
        a probability: [-]).
    low, high : float
        Ends of the percentile interval, same unit.
    confidence : float
        Nominal coverage of the interval, in (0, 1) [-].
    """

    estimate: float
    low: float
    high: float
    confidence: float

    def above(self, value: float) -> bool:
        """Whether the whole interval lies above ``value`` (``low > value``)."""
        return self.low > value

    def below(self, value: float) -> bool:
        """Whether the whole interval lies below ``value`` (``high < value``)."""
        return self.high < value

    def excludes(self, value: float) -> bool:
        """Whether ``value`` lies outside the interval."""
        return self.above(value) or self.below(value)

    def to_dict(self) -> dict[str, float]:
        """Plain data."""
        return {
            "estimate": self.estimate,
            "low": self.low,
            "high": self.high,
            "confidence": self.confidence,
        }


@dataclass(frozen=True)
class Aggregate:
    """IQM and mean of one configuration's run scores, with their bootstrap intervals.

    Parameters
    ----------
    iqm : Interval
        Interquartile mean of all run scores pooled [-].
    mean : Interval
        Mean over sea states of the mean over runs [-].
    n_runs : int
        Runs (training seeds) per sea state.
    n_sea_states : int
        Sea states (the bootstrap's strata).
    reps : int
        Bootstrap replicates behind the intervals.
    """

    iqm: Interval
    mean: Interval
    n_runs: int
    n_sea_states: int
    reps: int

    def to_dict(self) -> dict[str, Any]:
        """Plain data."""
        return {
            "iqm": self.iqm.to_dict(),
            "mean": self.mean.to_dict(),
            "n_runs": self.n_runs,
            "n_sea_states": self.n_sea_states,
            "reps": self.reps,
        }


@dataclass(frozen=True)
class Comparison:
    """Configuration X against configuration Y, from independent resamples of both.

    Parameters
    ----------
    iqm_difference : Interval
        ``IQM(X) - IQM(Y)`` of the normalised scores [-].
    mean_difference : Interval
        ``mean(X) - mean(Y)`` [-].
    improvement : Interval
        Probability of improvement ``P(X > Y)`` (:func:`probability_of_improvement`) [-].
    """

    iqm_difference: Interval
    mean_difference: Interval
    improvement: Interval

    @property
    def x_wins(self) -> bool:
        """Clear win of X: the IQM-difference interval above 0 and ``P(X > Y)``'s above 0.5."""
        return self.iqm_difference.above(0.0) and self.improvement.above(0.5)

    @property
    def y_wins(self) -> bool:
        """Clear win of Y: the IQM-difference interval below 0 and ``P(X > Y)``'s below 0.5."""
        return self.iqm_difference.below(0.0) and self.improvement.below(0.5)

    def to_dict(self) -> dict[str, Any]:
        """Plain data, with both verdicts."""
        return {
            "iqm_difference": self.iqm_difference.to_dict(),
            "mean_difference": self.mean_difference.to_dict(),
            "improvement": self.improvement.to_dict(),
            "x_wins": self.x_wins,
            "y_wins": self.y_wins,
        }


# --------------------------------------------------------------------------- checks
def _finite_array(name: str, value: ArrayLike) -> NDArray[np.float64]:
    """``value`` as a float array; ValueError unless it is real-valued and finite."""
    array = np.asarray(value)
    if array.dtype.kind not in "iuf":
        raise ValueError(
            f"{name} must be an array of real numbers; got dtype {array.dtype} "
            f"(shape {array.shape})"
        )
    array = array.astype(np.float64)
    bad = ~np.isfinite(array)
    if bad.any():
        where = tuple(int(i) for i in np.argwhere(bad)[0])
        raise ValueError(
            f"{name} must be finite; got {float(array[where])!r} at index {where} "
            f"({int(bad.sum())} of {array.size} values not finite)"
        )
    return array


def _score_matrix(name: str, scores: ArrayLike) -> NDArray[np.float64]:
    """Scores of shape ``(n_runs, n_sea_states)`` with at least 2 runs and 1 sea state."""
    array = _finite_array(name, scores)
    if array.ndim != 2 or array.shape[1] < 1:
        raise ValueError(
            f"{name} must have shape (n_runs, n_sea_states) with n_runs >= 2 and "
            f"n_sea_states >= 1; got shape {array.shape}"
        )
    if array.shape[0] < 2:
        raise ValueError(
            f"{name} must hold at least 2 runs (training seeds) per sea state for a "
            f"bootstrap interval; got shape {array.shape} (n_runs={array.shape[0]})"
        )
    return array


def _fixed_run(name: str, scores: ArrayLike) -> NDArray[np.float64]:
    """Scores of shape ``(1, n_sea_states)``: one run that every replicate keeps."""
    array = _finite_array(name, scores)
    if array.ndim != 2 or array.shape[0] != 1 or array.shape[1] < 1:
        raise ValueError(
            f"{name} must have shape (1, n_sea_states) with n_sea_states >= 1 (one run, "
            f"held fixed); got shape {array.shape}"
        )
    return array


def _confidence(confidence: Any) -> float:
    value = require_number("confidence", confidence)
    if not 0.0 < value < 1.0:
        raise ValueError(f"confidence must be a finite value in (0, 1); got {confidence!r}")
    return value


def _reps(reps: Any, confidence: float) -> int:
    """Replicates; enough that each tail of the interval holds at least one."""
    count = require_count("reps", reps, 1)
    smallest = math.ceil(2.0 / (1.0 - confidence) - 1e-9)
    if count < smallest:
        raise ValueError(
            f"reps must be an integer >= {smallest} (2 / (1 - confidence), so that each "
            f"tail of the interval holds a replicate) for confidence={confidence:g}; "
            f"got {reps!r}"
        )
    return count


def _generator(seed: Any) -> np.random.Generator:
    return np.random.default_rng(require_seed("seed", seed))


# --------------------------------------------------------------------------- scores
def normalised_score(ratio: ArrayLike, ceiling_ratio: ArrayLike) -> NDArray[np.float64]:
    """Share of the oracle-to-ceiling gap closed: ``(ratio - 1) / (ceiling_ratio - 1)``.

    Parameters
    ----------
    ratio : array_like
        A controller's load power divided by the oracle's on the same episodes [-].
    ceiling_ratio : array_like
        The ceiling's ratio on the same sea states and episodes [-], broadcastable
        against ``ratio``; every value must be above 1 (the normalisation is undefined
        where the ceiling is not above the oracle).

    Returns
    -------
    ndarray
        Normalised scores, of the broadcast shape [-]: 0 at the oracle, 1 at the
        ceiling, negative below the oracle.

    Raises
    ------
    ValueError
        A value that is not finite, a ``ceiling_ratio <= 1``, or shapes that do not
        broadcast.
    """
    r = _finite_array("ratio", ratio)
    top = _finite_array("ceiling_ratio", ceiling_ratio)
    if (top <= 1.0).any():
        where = tuple(int(i) for i in np.argwhere(top <= 1.0)[0])
        raise ValueError(
            f"ceiling_ratio must be > 1 everywhere (the score divides by "
            f"ceiling_ratio - 1, the ceiling's margin over the oracle); got "
            f"{float(top[where])!r} at index {where}"
        )
    try:
        shape = np.broadcast_shapes(r.shape, top.shape)
    except ValueError:
        raise ValueError(
            f"ratio and ceiling_ratio must broadcast against each other; got shapes "
            f"{r.shape} and {top.shape}"
        ) from None
    return np.broadcast_to((r - 1.0) / (top - 1.0), shape).copy()


def run_scores(ratio: ArrayLike, ceiling_ratio: ArrayLike) -> NDArray[np.float64]:
    """One score per training seed and sea state, the evaluation seeds averaged first.

    Parameters
    ----------
    ratio : array_like, shape (n_training_seeds, n_sea_states, n_evaluation_seeds)
        Each trained policy's ratio to the oracle per sea state and evaluation seed [-].
    ceiling_ratio : array_like, shape (n_sea_states, n_evaluation_seeds)
        The ceiling's ratio on the same sea states and evaluation seeds [-].

    Returns
    -------
    ndarray, shape (n_training_seeds, n_sea_states)
        ``(mean_e ratio - 1) / (mean_e ceiling_ratio - 1)`` [-], the means over the
        evaluation seeds: the gap closed of each policy's benchmark row.

    Raises
    ------
    ValueError
        Wrong shapes, values that are not finite, or a sea state whose ceiling ratio
        averaged over the evaluation seeds is not above 1.
    """
    r = _finite_array("ratio", ratio)
    top = _finite_array("ceiling_ratio", ceiling_ratio)
    if r.ndim != 3 or 0 in r.shape:
        raise ValueError(
            "ratio must have shape (n_training_seeds, n_sea_states, n_evaluation_seeds), "
            f"none of them 0; got shape {r.shape}"
        )
    if top.shape != r.shape[1:]:
        raise ValueError(
            f"ceiling_ratio must have shape (n_sea_states, n_evaluation_seeds) = "
            f"{r.shape[1:]} to match ratio; got shape {top.shape}"
        )
    mean_top = top.mean(axis=1)
    if (mean_top <= 1.0).any():
        sea = int(np.argmax(mean_top <= 1.0))
        raise ValueError(
            f"ceiling_ratio averaged over the evaluation seeds must be > 1 on every sea "
            f"state (the score divides by the ceiling's margin over the oracle); got "
            f"{float(mean_top[sea])!r} on sea state {sea}"
        )
    return normalised_score(r.mean(axis=2), mean_top)


def run_scores_from_result(
    result: BenchmarkResult, controllers: Sequence[str]
) -> NDArray[np.float64]:
    """:func:`run_scores` of a benchmark run, one controller per training seed.

    Parameters
    ----------
    result : BenchmarkResult
        A run with a ceiling (``run_benchmark(..., ceiling=name)``).
    controllers : sequence of str
        The controllers of one configuration, one per training seed (at least 2).

    Returns
    -------
    ndarray, shape (len(controllers), n_sea_states)
        Run scores [-], sea states in the suite's order; equal to
        ``result.gap_closed(sea_state, controller)``.

    Raises
    ------
    ValueError
        No ceiling in ``result``, fewer than 2 controllers, or one named twice.
    KeyError
        A controller that is not in ``result``.
    """
    if result.ceiling is None:
        raise ValueError(
            "result must have a ceiling (run_benchmark(..., ceiling=name)) to normalise "
            "the scores; got result.ceiling=None"
        )
    names = list(controllers)
    if len(names) < 2 or len(set(names)) != len(names):
        raise ValueError(
            f"controllers must name at least 2 distinct controllers (one per training "
            f"seed); got {names!r}"
        )
    seas = result.sea_state_names
    ratio = [[result.row(sea, name).ratio for sea in seas] for name in names]
    ceiling = [result.row(sea, result.ceiling).ratio for sea in seas]
    return run_scores(ratio, ceiling)


def interquartile_mean(scores: ArrayLike) -> float:
    """IQM of run scores, runs and sea states pooled: the point estimate of the intervals.

    Parameters
    ----------
    scores : array_like, shape (n_runs, n_sea_states)
        Normalised run scores [-]; one run is enough (there is no interval here).

    Returns
    -------
    float
        The mean of the middle half of the ``n_runs * n_sea_states`` scores,
        ``floor(n / 4)`` cut at each end [-], as :func:`aggregate_scores` estimates it.

    Raises
    ------
    ValueError
        Scores that are not a non-empty 2-D array of finite numbers.
    """
    array = _finite_array("scores", scores)
    if array.ndim != 2 or 0 in array.shape:
        raise ValueError(
            f"scores must have shape (n_runs, n_sea_states), neither 0; got shape {array.shape}"
        )
    return float(_iqm(array))


# --------------------------------------------------------------------------- bootstrap
def _iqm(scores: NDArray[np.float64]) -> NDArray[np.float64]:
    """IQM over the last two axes (runs and sea states pooled) of ``(..., n, m)``."""
    pooled = scores.reshape(*scores.shape[:-2], -1)
    return np.asarray(scipy.stats.trim_mean(pooled, 0.25, axis=-1))


def _mean(scores: NDArray[np.float64]) -> NDArray[np.float64]:
    """Mean over sea states of the mean over runs, over the last two axes."""
    return np.asarray(scores.mean(axis=-2).mean(axis=-1))


def _improvement(x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.float64]:
    """``P(X > Y)`` (ties count half) per sea state, averaged over sea states.

    ``x`` is ``(..., n_x, m)``, ``y`` ``(..., n_y, m)``. On each sea state the
    Mann-Whitney statistic ``U = #{x_i > y_j} + #{x_i = y_j} / 2`` comes from the rank
    sum of the x's among both samples (average ranks for ties), divided by
    ``n_x * n_y``.
    """
    n_x, n_y = x.shape[-2], y.shape[-2]
    ranks = scipy.stats.rankdata(np.concatenate([x, y], axis=-2), axis=-2)
    u = ranks[..., :n_x, :].sum(axis=-2) - n_x * (n_x + 1) / 2.0
    return np.asarray((u / (n_x * n_y)).mean(axis=-1))


def _blocks(reps: int, size: int) -> Iterator[int]:
    """Sizes of the replicate blocks, each about :data:`_BLOCK_ELEMENTS` scores."""
    block = max(1, _BLOCK_ELEMENTS // size)
    for start in range(0, reps, block):
        yield min(block, reps - start)


def _resample(
    scores: NDArray[np.float64], count: int, rng: np.random.Generator
) -> NDArray[np.float64]:
    """``count`` stratified resamples, ``(count, n_runs, n_sea_states)``.

    Element ``[b, i, m]`` is ``scores[k, m]`` with ``k`` drawn uniformly from the runs
    for every replicate, position and sea state: each sea state keeps its own runs.
    """
    n_runs, n_seas = scores.shape
    runs = rng.integers(0, n_runs, size=(count, n_runs, n_seas))
    return scores[runs, np.arange(n_seas)]


def _interval(estimate: float, replicates: NDArray[np.float64], confidence: float) -> Interval:
    tail = 100.0 * (1.0 - confidence) / 2.0
    low, high = np.percentile(replicates, [tail, 100.0 - tail])
    return Interval(float(estimate), float(low), float(high), confidence)


def aggregate_scores(
    scores: ArrayLike, *, reps: int = 2000, confidence: float = 0.95, seed: Any = 0
) -> Aggregate:
    """IQM and mean of a configuration's run scores, with stratified-bootstrap intervals.

    Parameters
    ----------
    scores : array_like, shape (n_runs, n_sea_states)
        Normalised run scores [-] (:func:`run_scores`): runs are training seeds, at
        least 2; sea states at least 1.
    reps : int
        Bootstrap replicates, at least ``2 / (1 - confidence)`` (40 for 95 %).
    confidence : float
        Nominal coverage of the intervals, in (0, 1) [-].
    seed : int, numpy.random.Generator or None
        Seed of the resampling (``None``: fresh entropy); the same seed gives the same
        intervals.

    Returns
    -------
    Aggregate
        Point estimates and percentile intervals of the IQM and the mean, both from the
        same replicates.

    Raises
    ------
    ValueError
        Scores of the wrong shape, with fewer than 2 runs or not finite; ``reps`` or
        ``confidence`` out of range.
    """
    data = _score_matrix("scores", scores)
    level = _confidence(confidence)
    count = _reps(reps, level)
    rng = _generator(seed)
    iqm, mean = [], []
    for block in _blocks(count, data.size):
        resampled = _resample(data, block, rng)
        iqm.append(_iqm(resampled))
        mean.append(_mean(resampled))
    return Aggregate(
        iqm=_interval(float(_iqm(data)), np.concatenate(iqm), level),
        mean=_interval(float(_mean(data)), np.concatenate(mean), level),
        n_runs=data.shape[0],
        n_sea_states=data.shape[1],
        reps=count,
    )


def _pair(
    scores_x: ArrayLike, scores_y: ArrayLike, y_fixed: bool = False
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    x = _score_matrix("scores_x", scores_x)
    y = _fixed_run("scores_y", scores_y) if y_fixed else _score_matrix("scores_y", scores_y)
    if x.shape[1] != y.shape[1]:
        raise ValueError(
            f"scores_x and scores_y must cover the same sea states (same number of "
            f"columns); got shapes {x.shape} and {y.shape}"
        )
    return x, y


def _compare(
    x: NDArray[np.float64],
    y: NDArray[np.float64],
    reps: Any,
    confidence: Any,
    seed: Any,
    y_fixed: bool = False,
) -> Comparison:
    level = _confidence(confidence)
    count = _reps(reps, level)
    rng = _generator(seed)
    iqm, mean, improvement = [], [], []
    for block in _blocks(count, max(x.size, y.size)):
        rx = _resample(x, block, rng)
        ry = np.broadcast_to(y, (block, *y.shape)) if y_fixed else _resample(y, block, rng)
        iqm.append(_iqm(rx) - _iqm(ry))
        mean.append(_mean(rx) - _mean(ry))
        improvement.append(_improvement(rx, ry))
    return Comparison(
        iqm_difference=_interval(float(_iqm(x) - _iqm(y)), np.concatenate(iqm), level),
        mean_difference=_interval(float(_mean(x) - _mean(y)), np.concatenate(mean), level),
        improvement=_interval(float(_improvement(x, y)), np.concatenate(improvement), level),
    )


def probability_of_improvement(
    scores_x: ArrayLike,
    scores_y: ArrayLike,
    *,
    reps: int = 2000,
    confidence: float = 0.95,
    seed: Any = 0,
    y_fixed: bool = False,
) -> Interval:
    """Probability that a run of X scores above a run of Y on the same sea state.

    .. math::

        P(X > Y) = \\frac{1}{M} \\sum_{m=1}^{M} \\frac{1}{N_x N_y}
            \\sum_{i=1}^{N_x} \\sum_{j=1}^{N_y}
            \\left( [x_{im} > y_{jm}] + \\tfrac{1}{2} [x_{im} = y_{jm}] \\right),

    the Mann-Whitney probability on each sea state, averaged over the ``M`` sea states:
    0.5 for two configurations that score alike, 1 when every run of X beats every run
    of Y.

    Parameters
    ----------
    scores_x, scores_y : array_like, shapes (n_x, n_sea_states) and (n_y, n_sea_states)
        Run scores of the two configurations [-], at least 2 runs each; the numbers of
        runs may differ.
    reps : int
        Bootstrap replicates, at least ``2 / (1 - confidence)``.
    confidence : float
        Nominal coverage of the interval, in (0, 1) [-].
    seed : int, numpy.random.Generator or None
        Seed of the resampling.
    y_fixed : bool
        Y is one run with no training seed (a hand-made law): ``scores_y`` has shape
        ``(1, n_sea_states)`` and every replicate keeps it as it is.

    Returns
    -------
    Interval
        ``P(X > Y)`` [-] and its percentile interval, X and Y resampled independently
        (stratified over sea states). The same as ``compare(...).improvement`` for the
        same arguments.

    Raises
    ------
    ValueError
        Either score matrix of the wrong shape, with fewer than 2 runs (Y: other than
        exactly 1 with ``y_fixed``) or not finite; different numbers of sea states;
        ``reps`` or ``confidence`` out of range.
    """
    x, y = _pair(scores_x, scores_y, y_fixed)
    return _compare(x, y, reps, confidence, seed, y_fixed).improvement


def compare(
    scores_x: ArrayLike,
    scores_y: ArrayLike,
    *,
    reps: int = 2000,
    confidence: float = 0.95,
    seed: Any = 0,
    y_fixed: bool = False,
) -> Comparison:
    """X against Y: IQM and mean differences and ``P(X > Y)``, with the verdicts.

    Parameters
    ----------
    scores_x, scores_y : array_like, shapes (n_x, n_sea_states) and (n_y, n_sea_states)
        Run scores of the two configurations [-], at least 2 runs each (Y one run with
        ``y_fixed``).
    reps : int
        Bootstrap replicates, at least ``2 / (1 - confidence)``.
    confidence : float
        Nominal coverage of the intervals, in (0, 1) [-].
    seed : int, numpy.random.Generator or None
        Seed of the resampling.
    y_fixed : bool
        Y is one run with no training seed (a hand-made law), held fixed in every
        replicate: the intervals then come from X's training seeds alone.

    Returns
    -------
    Comparison
        The three intervals, all from the same independent resamples of X and Y, and
        :attr:`Comparison.x_wins` / :attr:`Comparison.y_wins`: a clear win needs the IQM
        difference's interval to exclude 0 and the probability of improvement's to
        exclude 0.5, on the same side.

    Raises
    ------
    ValueError
        As :func:`probability_of_improvement`.
    """
    x, y = _pair(scores_x, scores_y, y_fixed)
    return _compare(x, y, reps, confidence, seed, y_fixed)


def best_configuration(aggregates: Mapping[str, Aggregate]) -> str | None:
    """The configuration whose IQM interval lies above every other's, if there is one.

    Parameters
    ----------
    aggregates : mapping of str to Aggregate
        Each configuration's :func:`aggregate_scores`, at the same confidence.

    Returns
    -------
    str or None
        The name whose IQM interval's low end is above the high end of every other
        configuration's IQM interval; ``None`` where no configuration is separated so
        from all the others: no single best. A single configuration is returned as it
        is (there is nothing to separate it from).

    Raises
    ------
    ValueError
        An empty mapping, a value that is not an :class:`Aggregate`, or intervals at
        different confidences.
    """
    if not aggregates:
        raise ValueError("aggregates must hold at least 1 configuration; got an empty mapping")
    _check_aggregates(aggregates)
    levels = {agg.iqm.confidence for agg in aggregates.values()}
    if len(levels) > 1:
        raise ValueError(
            f"aggregates must share one confidence to be compared; got {sorted(levels)}"
        )
    leader = max(aggregates, key=lambda name: aggregates[name].iqm.low)
    low = aggregates[leader].iqm.low
    if all(low > agg.iqm.high for name, agg in aggregates.items() if name != leader):
        return leader
    return None


def _check_aggregates(aggregates: Mapping[str, Aggregate]) -> None:
    for name, agg in aggregates.items():
        if not isinstance(agg, Aggregate):
            raise ValueError(
                f"aggregates[{name!r}] must be an Aggregate (from aggregate_scores); got "
                f"{type(agg).__name__}"
            )


# --------------------------------------------------------------------------- figure
def interval_figure(
    aggregates: Mapping[str, Aggregate],
    path: str | Path,
    references: Mapping[str, tuple[float, float]] | None = None,
) -> Path:
    """Horizontal interval bars of the IQM and the mean per configuration; saved as PNG.

    Two panels side by side, IQM on the left and mean on the right, one row per
    configuration (in the mapping's order, top down): a bar from the interval's low to
    its high end and a tick at the point estimate, the oracle (0) and the ceiling (1)
    as dotted lines. Drawn on its own Agg canvas: the user's matplotlib backend and
    pyplot state are left alone.

    Parameters
    ----------
    aggregates : mapping of str to Aggregate
        Each configuration's :func:`aggregate_scores`, at least one.
    path : str or Path
        Output PNG file.
    references : mapping of str to (float, float), optional
        Rows with no training seeds to draw as labelled vertical lines, such as the
        hand-made law: name to ``(IQM, mean)`` of its normalised scores [-].

    Returns
    -------
    Path
        The written file.

    Raises
    ------
    ValueError
        An empty mapping or a value that is not an :class:`Aggregate`, or a reference
        that is not two finite numbers.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    if not aggregates:
        raise ValueError("aggregates must hold at least 1 configuration; got an empty mapping")
    _check_aggregates(aggregates)
    lines = dict(references or {})
    for name, pair in lines.items():
        try:
            values = np.asarray(pair, dtype=float)
        except (TypeError, ValueError):
            values = np.full(0, np.nan)
        if values.shape != (2,) or not np.all(np.isfinite(values)):
            raise ValueError(
                f"references[{name!r}] must be two finite numbers (IQM, mean); got {pair!r}"
            )
    path = Path(path)
    names = list(aggregates)
    rows = np.arange(len(names))[::-1]
    fig = Figure(figsize=(9.0, 1.2 + 0.45 * len(names)), layout="constrained")
    canvas = FigureCanvasAgg(fig)
    axes = fig.subplots(1, 2, sharey=True)
    levels = sorted({agg.iqm.confidence for agg in aggregates.values()})
    for ax, statistic, label in zip(axes, ("iqm", "mean"), ("IQM", "Mean"), strict=True):
        intervals = [getattr(aggregates[name], statistic) for name in names]
        colours = [f"C{k % 10}" for k in range(len(names))]
        ax.barh(
            rows,
            [iv.high - iv.low for iv in intervals],
            left=[iv.low for iv in intervals],
            height=0.6,
            color=colours,
            alpha=0.6,
        )
        ax.vlines([iv.estimate for iv in intervals], rows - 0.3, rows + 0.3, colors="k", lw=2)
        for reference in (0.0, 1.0):
            ax.axvline(reference, color="0.4", lw=0.8, ls=":")
        for k, (name, pair) in enumerate(lines.items()):
            value = float(pair[0] if statistic == "iqm" else pair[1])
            ax.axvline(value, color=f"C{(len(names) + k) % 10}", lw=1.5, ls="--", label=name)
        if lines:
            ax.legend(loc="best", fontsize=8)
        ax.set_title(label)
        ax.set_xlabel("normalised score [-] (0 oracle, 1 ceiling)")
    axes[0].set_yticks(rows, names)
    share = ", ".join(f"{level:.0%}" for level in levels)
    runs = sorted({agg.n_runs for agg in aggregates.values()})
    fig.suptitle(
        f"{share} stratified-bootstrap intervals over training seeds "
        f"({'/'.join(str(n) for n in runs)} runs per sea state)",
        fontsize=10,
    )
    canvas.print_png(str(path))
    return path
