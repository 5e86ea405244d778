"""Scores over training seeds: normalisation, stratified-bootstrap intervals, verdicts.

The intervals are checked against distributions whose IQM, mean and probability of
improvement are known in closed form: over many repeats the 95 % intervals must cover
the true value about 95 % of the time (a binomial band), which a pooled (unstratified)
bootstrap, too wide on tasks of different levels, or an IQM swapped for the mean fail.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import optimize, stats

from wec_gym.benchmark.statistics import (
    Aggregate,
    Interval,
    aggregate_scores,
    best_configuration,
    compare,
    interval_figure,
    normalised_score,
    probability_of_improvement,
    run_scores,
    run_scores_from_result,
)

#: Five "sea states" of different levels and spreads: normal run scores per task.
TASK_MEANS = np.array([0.0, 0.2, 0.5, 0.9, 1.5])
TASK_STDS = np.array([0.1, 0.1, 0.2, 0.3, 0.5])


def _mixture_iqm(means: np.ndarray, stds: np.ndarray) -> float:
    """IQM of the equal-weight mixture of normals: the mean between its quartiles."""

    def cdf(x: float) -> float:
        return float(stats.norm.cdf(x, means, stds).mean())

    q1 = optimize.brentq(lambda x: cdf(x) - 0.25, -10.0, 10.0, xtol=1e-14)
    q3 = optimize.brentq(lambda x: cdf(x) - 0.75, -10.0, 10.0, xtol=1e-14)
    a, b = (q1 - means) / stds, (q3 - means) / stds
    # integral of x * pdf over [q1, q3] for each normal, in closed form
    part = means * (stats.norm.cdf(b) - stats.norm.cdf(a)) + stds * (
        stats.norm.pdf(a) - stats.norm.pdf(b)
    )
    return float(part.mean() / 0.5)


# --------------------------------------------------------------------------- scores
def test_normalised_score_against_hand_computed_values() -> None:
    # (1.02 - 1) / (1.05 - 1) = 0.4; oracle 0; ceiling 1; below the oracle negative
    ratio = np.array([1.02, 1.0, 1.05, 0.99])
    np.testing.assert_allclose(
        normalised_score(ratio, 1.05), [0.4, 0.0, 1.0, -0.2], rtol=1e-12, atol=1e-15
    )
    # broadcasting: one ceiling per sea state (the last axis)
    out = normalised_score([[1.01, 1.03], [1.02, 1.0]], [1.02, 1.06])
    np.testing.assert_allclose(out, [[0.5, 0.5], [1.0, 0.0]], rtol=1e-12, atol=1e-15)


def test_run_scores_average_the_evaluation_seeds_before_normalising() -> None:
    # 2 training seeds, 2 sea states, 2 evaluation seeds
    ratio = np.array(
        [
            [[1.00, 1.04], [1.10, 1.10]],
            [[1.03, 1.03], [0.90, 1.00]],
        ]
    )
    ceiling = np.array([[1.02, 1.06], [1.20, 1.20]])
    # sea 0: ceiling mean 1.04; run means 1.02 and 1.03 -> 0.5, 0.75
    # sea 1: ceiling mean 1.20; run means 1.10 and 0.95 -> 0.5, -0.25
    expected = [[0.5, 0.5], [0.75, -0.25]]
    np.testing.assert_allclose(run_scores(ratio, ceiling), expected, rtol=1e-12)
    # normalising each episode first gives another number on sea 0
    per_episode = normalised_score(ratio, ceiling).mean(axis=-1)
    assert per_episode[0, 0] == pytest.approx((0.0 + 4.0 / 6.0) / 2.0)


class _Row:
    def __init__(self, ratio: list[float]) -> None:
        self.ratio = np.array(ratio)


class _Result:
    """The part of a :class:`~wec_gym.benchmark.BenchmarkResult` that the scores read."""

    def __init__(self, ratios: dict[str, dict[str, list[float]]], ceiling: str | None) -> None:
        self.ratios = ratios
        self.ceiling = ceiling
        self.sea_state_names = list(next(iter(ratios.values())))

    def row(self, sea_state: str, controller: str) -> _Row:
        if controller not in self.ratios:
            raise KeyError(f"no row for sea_state={sea_state!r}, controller={controller!r}")
        return _Row(self.ratios[controller][sea_state])


def test_run_scores_from_result_are_the_gap_closed_of_each_policy() -> None:
    ratios = {
        "preview": {"irregular": [1.05, 1.07], "regular": [1.01, 1.03]},
        "ppo-0": {"irregular": [1.02, 1.01], "regular": [1.00, 1.02]},
        "ppo-1": {"irregular": [1.04, 0.98], "regular": [0.99, 1.00]},
    }
    result = _Result(ratios, ceiling="preview")
    scores = run_scores_from_result(result, ["ppo-0", "ppo-1"])  # type: ignore[arg-type]
    # (mean ratio - 1) / (mean ceiling ratio - 1), as BenchmarkResult.gap_closed
    expected = [[0.015 / 0.06, 0.01 / 0.02], [0.01 / 0.06, -0.005 / 0.02]]
    np.testing.assert_allclose(scores, expected, rtol=1e-12)

    with pytest.raises(ValueError, match="controllers must name at least 2 distinct"):
        run_scores_from_result(result, ["ppo-0", "ppo-0"])  # type: ignore[arg-type]
    with pytest.raises(KeyError, match="ppo-9"):
        run_scores_from_result(result, ["ppo-0", "ppo-9"])  # type: ignore[arg-type]
    no_ceiling = _Result(ratios, ceiling=None)
    with pytest.raises(ValueError, match=r"result must have a ceiling.*ceiling=None"):
        run_scores_from_result(no_ceiling, ["ppo-0", "ppo-1"])  # type: ignore[arg-type]


# --------------------------------------------------------------------------- aggregates
def test_point_estimates_are_the_trimmed_mean_and_the_mean_of_task_means() -> None:
    # 4 runs x 2 sea states = 8 scores: the IQM drops the 2 lowest and the 2 highest
    scores = np.array([[0.0, 14.0], [1.0, 3.0], [2.0, 4.0], [-5.0, 5.0]])
    agg = aggregate_scores(scores, reps=100, seed=1)
    assert agg.iqm.estimate == pytest.approx((1.0 + 2.0 + 3.0 + 4.0) / 4.0)
    assert agg.mean.estimate == pytest.approx(np.mean([-0.5, 6.5]))
    assert (agg.n_runs, agg.n_sea_states, agg.reps) == (4, 2, 100)
    for interval in (agg.iqm, agg.mean):
        assert interval.low <= interval.estimate <= interval.high
        assert interval.confidence == 0.95


def test_the_bootstrap_is_stratified_over_sea_states() -> None:
    # every run alike within each sea state: resampling runs within a sea state changes
    # nothing, so the intervals collapse onto the estimate (a pooled bootstrap would not)
    scores = np.tile([0.1, 0.4, 0.9], (6, 1))
    agg = aggregate_scores(scores, reps=200, seed=0)
    for interval in (agg.iqm, agg.mean):
        assert interval.low == pytest.approx(interval.estimate, abs=1e-12)
        assert interval.high == pytest.approx(interval.estimate, abs=1e-12)


def test_the_seed_fixes_the_intervals() -> None:
    scores = np.random.default_rng(5).normal(size=(5, 3))
    first = aggregate_scores(scores, reps=300, seed=7)
    assert aggregate_scores(scores, reps=300, seed=7) == first
    assert aggregate_scores(scores, reps=300, seed=8).iqm != first.iqm
    gen = aggregate_scores(scores, reps=300, seed=np.random.default_rng(7))
    assert gen == first


def test_intervals_cover_the_true_iqm_and_mean_about_95_percent_of_the_time() -> None:
    true_iqm = _mixture_iqm(TASK_MEANS, TASK_STDS)
    true_mean = float(TASK_MEANS.mean())
    # the mixture is skewed: its IQM (0.489) is well away from its mean (0.62)
    assert true_mean - true_iqm > 0.1
    rng = np.random.default_rng(2021)
    repeats = 400
    covered_iqm = covered_mean = 0
    for k in range(repeats):
        scores = rng.normal(TASK_MEANS, TASK_STDS, size=(12, TASK_MEANS.size))
        agg = aggregate_scores(scores, reps=400, seed=k)
        covered_iqm += agg.iqm.low <= true_iqm <= agg.iqm.high
        covered_mean += agg.mean.low <= true_mean <= agg.mean.high
    # binomial band around 0.95 (the percentile bootstrap runs slightly under at 12 runs):
    # about +-4 standard deviations of a coverage proportion over 400 repeats
    assert 0.88 <= covered_iqm / repeats <= 0.98
    assert 0.88 <= covered_mean / repeats <= 0.98


# --------------------------------------------------------------------------- comparisons
def test_probability_of_improvement_against_mann_whitney() -> None:
    rng = np.random.default_rng(3)
    x = rng.normal(size=(6, 4))
    y = rng.normal(size=(9, 4))
    x[0, 1] = y[2, 1]  # a tie counts one half
    expected = np.mean(
        [
            stats.mannwhitneyu(x[:, m], y[:, m], alternative="greater").statistic / (6 * 9)
            for m in range(4)
        ]
    )
    improvement = probability_of_improvement(x, y, reps=200, seed=0)
    assert improvement.estimate == pytest.approx(expected, rel=1e-12)
    # every run of x above every run of y on every sea state: exactly 1, and 0 reversed
    assert probability_of_improvement(x + 100.0, y, reps=100).estimate == 1.0
    assert probability_of_improvement(x, y + 100.0, reps=100).estimate == 0.0
    # the comparison's interval is the same computation
    assert compare(x, y, reps=200, seed=0).improvement == improvement


def test_a_clearly_better_configuration_wins_and_identical_ones_do_not() -> None:
    rng = np.random.default_rng(11)
    y = rng.normal(TASK_MEANS, TASK_STDS, size=(8, TASK_MEANS.size))
    x = rng.normal(TASK_MEANS + 1.0, TASK_STDS, size=(8, TASK_MEANS.size))
    better = compare(x, y, reps=1000, seed=0)
    assert better.improvement.estimate > 0.95
    assert better.improvement.above(0.5) and better.iqm_difference.above(0.0)
    assert better.x_wins and not better.y_wins
    worse = compare(y, x, reps=1000, seed=0)
    assert worse.y_wins and not worse.x_wins
    assert worse.improvement.estimate == pytest.approx(1.0 - better.improvement.estimate)

    same = compare(y, y.copy(), reps=1000, seed=0)
    assert same.improvement.estimate == 0.5
    assert same.improvement.low < 0.5 < same.improvement.high
    assert not same.improvement.excludes(0.5) and not same.iqm_difference.excludes(0.0)
    assert not same.x_wins and not same.y_wins


def test_probability_of_improvement_intervals_cover_the_true_value() -> None:
    # X = Y + 0.1 on each sea state: P(X > Y) = Phi(0.1 / (std sqrt 2)), averaged
    shift = 0.1
    true = float(stats.norm.cdf(shift / (TASK_STDS * np.sqrt(2.0))).mean())
    rng = np.random.default_rng(7)
    repeats = 300
    covered = 0
    for k in range(repeats):
        x = rng.normal(TASK_MEANS + shift, TASK_STDS, size=(10, TASK_MEANS.size))
        y = rng.normal(TASK_MEANS, TASK_STDS, size=(12, TASK_MEANS.size))
        iv = probability_of_improvement(x, y, reps=300, seed=k)
        covered += iv.low <= true <= iv.high
    assert 0.88 <= covered / repeats <= 0.99


def _aggregate(estimate: float, low: float, high: float) -> Aggregate:
    interval = Interval(estimate, low, high, 0.95)
    return Aggregate(iqm=interval, mean=interval, n_runs=5, n_sea_states=3, reps=2000)


def test_best_configuration_needs_an_interval_clear_of_all_others() -> None:
    clear = {
        "ppo": _aggregate(0.6, 0.5, 0.7),
        "sac": _aggregate(0.3, 0.2, 0.45),
        "constant": _aggregate(0.0, -0.1, 0.1),
    }
    assert best_configuration(clear) == "ppo"
    overlapping = clear | {"sac": _aggregate(0.4, 0.3, 0.55)}
    assert best_configuration(overlapping) is None
    assert best_configuration({"ppo": clear["ppo"]}) == "ppo"
    # from real scores: a shift of 1 separates the intervals, a shift of 0.001 does not
    rng = np.random.default_rng(4)
    base = rng.normal(TASK_MEANS, TASK_STDS, size=(8, TASK_MEANS.size))
    far = {"a": aggregate_scores(base + 1.0), "b": aggregate_scores(base)}
    assert best_configuration(far) == "a"
    near = {"a": aggregate_scores(base + 1e-3), "b": aggregate_scores(base)}
    assert best_configuration(near) is None


# --------------------------------------------------------------------------- bad input
GOOD = np.zeros((3, 2))


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: normalised_score([1.0, np.nan], 1.1), r"ratio must be finite; got nan at index \(1,\)"),
        (lambda: normalised_score(1.0, [1.1, 1.0]), r"ceiling_ratio must be > 1.*got 1\.0 at index \(1,\)"),
        (lambda: normalised_score(1.0, 0.9), r"ceiling_ratio must be > 1"),
        (lambda: normalised_score([1.0, 1.1, 1.2], [1.1, 1.2]), r"must broadcast.*\(3,\) and \(2,\)"),
        (lambda: normalised_score(["a"], 1.1), r"ratio must be an array of real numbers"),
        (lambda: run_scores(np.ones((2, 3)), np.ones((2, 3)) * 1.1), r"ratio must have shape \(n_training_seeds, n_sea_states, n_evaluation_seeds\).*\(2, 3\)"),
        (lambda: run_scores(np.ones((2, 3, 4)), np.ones((3, 5)) * 1.1), r"ceiling_ratio must have shape.*\(3, 4\).*got shape \(3, 5\)"),
        (lambda: run_scores(np.ones((2, 1, 2)), [[1.1, 0.8]]), r"averaged over the evaluation seeds must be > 1.*sea state 0"),
        (lambda: aggregate_scores(np.zeros(5)), r"scores must have shape \(n_runs, n_sea_states\).*got shape \(5,\)"),
        (lambda: aggregate_scores(np.zeros((1, 4))), r"scores must hold at least 2 runs.*n_runs=1"),
        (lambda: aggregate_scores(np.zeros((3, 0))), r"scores must have shape.*got shape \(3, 0\)"),
        (lambda: aggregate_scores([[0.0, np.inf], [0.0, 1.0]]), r"scores must be finite; got inf at index \(0, 1\)"),
        (lambda: aggregate_scores(GOOD, reps=10), r"reps must be an integer >= 40.*confidence=0.95; got 10"),
        (lambda: aggregate_scores(GOOD, reps=2.5), r"reps must be an integer >= 1; got 2.5"),
        (lambda: aggregate_scores(GOOD, confidence=1.0), r"confidence must be a finite value in \(0, 1\); got 1.0"),
        (lambda: aggregate_scores(GOOD, confidence=np.nan), r"confidence must be a finite value in \(0, 1\)"),
        (lambda: aggregate_scores(GOOD, seed=-1), r"seed must be an integer >= 0; got -1"),
        (lambda: probability_of_improvement(GOOD, np.zeros((4, 3))), r"scores_x and scores_y must cover the same sea states.*\(3, 2\) and \(4, 3\)"),
        (lambda: probability_of_improvement(GOOD, np.zeros((1, 2))), r"scores_y must hold at least 2 runs"),
        (lambda: compare(np.full((3, 2), np.nan), GOOD), r"scores_x must be finite"),
        (lambda: best_configuration({}), r"aggregates must hold at least 1 configuration"),
        (lambda: best_configuration({"a": 0.5}), r"aggregates\['a'\] must be an Aggregate.*float"),
        (lambda: best_configuration({"a": _aggregate(0, 0, 0), "b": Aggregate(Interval(0, 0, 0, 0.9), Interval(0, 0, 0, 0.9), 2, 1, 100)}), r"aggregates must share one confidence"),
    ],
)  # fmt: skip
def test_bad_input_raises_naming_the_parameter(call, message) -> None:
    with pytest.raises(ValueError, match=message):
        call()


def test_a_seed_of_the_wrong_type_is_a_type_error() -> None:
    with pytest.raises(TypeError, match="seed must be None, an integer >= 0"):
        aggregate_scores(GOOD, seed="zero")


# --------------------------------------------------------------------------- figure
def test_interval_figure_writes_a_png(tmp_path) -> None:
    rng = np.random.default_rng(0)
    aggregates = {
        name: aggregate_scores(rng.normal(level, 0.1, size=(5, 3)), reps=200)
        for name, level in (("ppo", 0.6), ("sac", 0.4), ("wave-by-wave", 0.2))
    }
    path = interval_figure(aggregates, tmp_path / "intervals.png")
    assert path == tmp_path / "intervals.png"
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert path.stat().st_size > 5000
    with pytest.raises(ValueError, match="aggregates must hold at least 1"):
        interval_figure({}, tmp_path / "empty.png")
    with_law = interval_figure(aggregates, tmp_path / "law.png", {"the law": (0.5, 0.45)})
    assert with_law.read_bytes() != path.read_bytes()  # the law's line is drawn
    for bad in ((0.5,), (0.5, float("nan")), "ab"):
        with pytest.raises(ValueError, match=r"references\['law'\] must be two finite"):
            interval_figure(aggregates, tmp_path / "bad.png", {"law": bad})
