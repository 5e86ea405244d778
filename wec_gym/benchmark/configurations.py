"""Learned configurations over training seeds: their grouping and their statistics.

A learned *configuration* (an algorithm with its hyperparameters) trained with several
training seeds is one benchmark row per seed. :func:`check_configurations` checks a
grouping of rows into configurations and the hand-made law they are compared with;
:class:`ConfigurationStatistics` holds one configuration's normalised scores per
(training seed, sea state) with their interquartile mean and mean and stratified-
bootstrap intervals, and its comparison with the law; :class:`TrainingSeedStatistics`
all configurations of a result, with the best one where the intervals name one
(:mod:`wec_gym.benchmark.statistics` holds the methods).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .references import REFERENCES
from .statistics import Aggregate, Comparison, interquartile_mean

__all__ = [
    "DEFAULT_LAW",
    "STATISTICS_CONFIDENCE",
    "STATISTICS_REPS",
    "STATISTICS_SEED",
    "ConfigurationStatistics",
    "TrainingSeedStatistics",
    "check_configurations",
]

#: The row that the learned configurations are compared with when the run has it: the
#: hand-made wave-by-wave phase law (``agents.wave_by_wave``), tuned per sea state.
DEFAULT_LAW = "wave-by-wave"
#: Bootstrap replicates of the statistics over training seeds.
STATISTICS_REPS = 2000
#: Nominal coverage of their intervals [-].
STATISTICS_CONFIDENCE = 0.95
#: Seed of their resampling: the same result always gives the same intervals.
STATISTICS_SEED = 0


def check_configurations(
    configurations: Mapping[str, Iterable[str]] | None,
    controllers: Iterable[str],
    *,
    ceiling: str | None = None,
    law: str | None = None,
) -> dict[str, tuple[str, ...]]:
    """The grouping of rows into learned configurations, checked; and the law against it.

    Parameters
    ----------
    configurations : mapping of str to sequence of str, or None
        Configuration name to its rows, one per training seed (``None``: no
        configurations). A configuration of one row is allowed (it gets no interval).
    controllers : iterable of str
        The row names of the run, references included.
    ceiling : str, optional
        The run's ceiling, which is no configuration's row and not the law.
    law : str, optional
        The row the configurations are compared with: a row of the run, in no
        configuration, not the ceiling.

    Returns
    -------
    dict of str to tuple of str
        The configurations in their given order, each row in its given order.

    Raises
    ------
    TypeError
        ``configurations`` not a mapping; a name that is not a non-empty string; the rows
        of a configuration given as one string instead of a sequence of names.
    ValueError
        A configuration with no row; a row that is not in the run, is a reference or
        the ceiling; a row named twice, in one configuration or in two; a law that is
        not a row of the run, is the ceiling or is a configuration's row.
    """
    rows = list(controllers)
    groups: dict[str, tuple[str, ...]] = {}
    if configurations is None:
        configurations = {}
    if not isinstance(configurations, Mapping):
        raise TypeError(
            "configurations must map configuration names to sequences of row names; got "
            f"{type(configurations).__name__}"
        )
    owner: dict[str, str] = {}
    for name, members in configurations.items():
        if not isinstance(name, str) or not name.strip():
            raise TypeError(f"configurations must be keyed by non-empty names; got {name!r}")
        if isinstance(members, str) or not isinstance(members, Iterable):
            raise TypeError(
                f"configurations[{name!r}] must be a sequence of row names (one per training "
                f"seed); got {members!r}"
            )
        members = tuple(members)
        if not members:
            raise ValueError(f"configurations[{name!r}] must name at least one row; got none")
        for row in members:
            if not isinstance(row, str) or row not in rows:
                raise ValueError(
                    f"configurations[{name!r}] names {row!r}, which is not a row of the run; "
                    f"the rows are {rows}"
                )
            if row in REFERENCES or row == ceiling:
                what = "a reference" if row in REFERENCES else "the ceiling"
                raise ValueError(
                    f"configurations[{name!r}] names {row!r}, {what}: a configuration's rows "
                    "are the policies of its training seeds"
                )
            if row in owner:
                where = (
                    f"configurations[{name!r}] names the row {row!r} twice"
                    if owner[row] == name
                    else f"configurations[{owner[row]!r}] and configurations[{name!r}] both "
                    f"name the row {row!r}"
                )
                raise ValueError(f"{where}: a row is one training seed of one configuration")
            owner[row] = name
        groups[name] = members
    if law is not None:
        if law not in rows:
            raise ValueError(f"law must be a row of the run, one of {rows}; got {law!r}")
        if law == ceiling:
            raise ValueError(
                f"law must not be the ceiling {ceiling!r}, whose normalised score is 1 by "
                "definition"
            )
        if law in owner:
            raise ValueError(
                f"law must be a row with no training seeds (a hand-made law); {law!r} is a "
                f"row of configurations[{owner[law]!r}]"
            )
    return groups


def _seed_to_json(seed: Any) -> int | None:
    return (
        int(seed) if isinstance(seed, (int, np.integer)) and not isinstance(seed, bool) else None
    )


@dataclass(frozen=True, eq=False)
class ConfigurationStatistics:
    """One learned configuration's normalised scores over its training seeds.

    Parameters
    ----------
    name : str
        The configuration.
    controllers : tuple of str
        Its rows, one per training seed.
    training_seeds : tuple of int or None
        Each row's training seed (``None`` where the controller does not say).
    sea_states : tuple of str
        The sea states, the columns of ``scores``.
    scores : ndarray, shape (n_runs, n_sea_states)
        Normalised score of each row on each sea state, the evaluation seeds averaged
        first (:func:`~wec_gym.benchmark.statistics.run_scores`) [-]: 0 at the oracle, 1
        at the ceiling.
    aggregate : Aggregate or None
        IQM and mean with their bootstrap intervals; ``None`` for a configuration of one
        run, which no interval describes.
    comparison : Comparison or None
        The configuration (X) against the law (Y, one run held fixed); ``None`` without a
        law or with one run.
    """

    name: str
    controllers: tuple[str, ...]
    training_seeds: tuple[int | None, ...]
    sea_states: tuple[str, ...]
    scores: NDArray[np.float64]
    aggregate: Aggregate | None
    comparison: Comparison | None

    @property
    def n_runs(self) -> int:
        """Runs (training seeds) per sea state."""
        return int(self.scores.shape[0])

    @property
    def iqm(self) -> float:
        """Interquartile mean of the scores, runs and sea states pooled [-]."""
        return interquartile_mean(self.scores)

    @property
    def mean(self) -> float:
        """Mean over sea states of the mean over runs [-]."""
        return float(self.scores.mean(axis=0).mean())

    @property
    def note(self) -> str | None:
        """Why the configuration has no interval, in words; ``None`` when it has one."""
        if self.aggregate is not None:
            return None
        return f"{self.n_runs} training seed: an interval over training seeds needs at least 2"

    def to_dict(self) -> dict[str, Any]:
        """Plain data: point estimates, intervals, verdicts and every run's scores."""
        return {
            "controllers": list(self.controllers),
            "n_runs": self.n_runs,
            "n_sea_states": len(self.sea_states),
            "iqm": self.iqm,
            "mean": self.mean,
            "aggregate": None if self.aggregate is None else self.aggregate.to_dict(),
            "comparison": None if self.comparison is None else self.comparison.to_dict(),
            "note": self.note,
            "runs": [
                {
                    "controller": controller,
                    "training_seed": seed,
                    "scores": dict(zip(self.sea_states, scores.tolist(), strict=True)),
                }
                for controller, seed, scores in zip(
                    self.controllers, self.training_seeds, self.scores, strict=True
                )
            ],
        }


@dataclass(frozen=True, eq=False)
class TrainingSeedStatistics:
    """Every configuration's statistics over training seeds, and the verdicts.

    Parameters
    ----------
    configurations : dict of str to ConfigurationStatistics
        By configuration, in the order of the run.
    law : str or None
        The row the configurations are compared with.
    law_scores : ndarray or None, shape (n_sea_states,)
        Its normalised score per sea state [-].
    sea_states : tuple of str
        The sea states.
    best : str or None
        :func:`~wec_gym.benchmark.statistics.best_configuration` of the configurations
        with an interval, when there are at least 2 of them and one's IQM interval lies
        above all the others'; ``None`` otherwise (:attr:`best_note` says which).
    reps : int
        Bootstrap replicates.
    confidence : float
        Nominal coverage of the intervals [-].
    seed : int, numpy.random.Generator or None
        Seed of the resampling.
    """

    configurations: dict[str, ConfigurationStatistics]
    law: str | None
    law_scores: NDArray[np.float64] | None
    sea_states: tuple[str, ...]
    best: str | None
    reps: int
    confidence: float
    seed: Any

    @property
    def aggregates(self) -> dict[str, Aggregate]:
        """The configurations with an interval (2 runs or more), by name."""
        return {
            name: stats.aggregate
            for name, stats in self.configurations.items()
            if stats.aggregate is not None
        }

    @property
    def best_note(self) -> str:
        """The verdict on the best configuration, in words."""
        ranked = list(self.aggregates)
        if len(ranked) < 2:
            return (
                f"{len(ranked)} configuration with an interval (at least 2 training seeds): "
                "none to rank it against, so no best configuration is named"
                if ranked
                else "no configuration has an interval (each has 1 training seed), so no "
                "best configuration is named"
            )
        if self.best is None:
            return (
                "no single best configuration: no IQM interval lies above all the others "
                f"(of {', '.join(ranked)})"
            )
        return (
            f"{self.best} is the best configuration: its IQM interval lies above those of "
            + ", ".join(n for n in ranked if n != self.best)
        )

    def to_dict(self) -> dict[str, Any]:
        """Plain data, in the layout of the ``"statistics"`` of :func:`results_schema`."""
        law_scores = self.law_scores
        return {
            "reps": self.reps,
            "confidence": self.confidence,
            "seed": _seed_to_json(self.seed),
            "sea_states": list(self.sea_states),
            "law": self.law,
            "law_scores": None
            if law_scores is None
            else dict(zip(self.sea_states, law_scores.tolist(), strict=True)),
            "law_iqm": None if law_scores is None else interquartile_mean(law_scores[None, :]),
            "law_mean": None if law_scores is None else float(law_scores.mean()),
            "best": self.best,
            "best_note": self.best_note,
            "configurations": {name: c.to_dict() for name, c in self.configurations.items()},
        }
