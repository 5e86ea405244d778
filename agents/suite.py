"""The standard set of controllers of the benchmark (:mod:`wec_gym.benchmark`).

:func:`default_controllers` returns the baselines as factories
``callable(env_config) -> Predictor``, so that :func:`wec_gym.benchmark.run` builds each
one for the env config of the sea state it scores, plus any trained policies and, when
asked, the clairvoyant preview reference (named by :func:`preview_name`, to be passed to
``run`` as its ``ceiling``). Each comes as a
:class:`~wec_gym.benchmark.LabelledController` that declares its track (what it sees)
and its tuning (what it was fitted to). The golden-section oracle and the constant tuned
on the evaluation episodes are not here: ``run`` adds them itself.

One name is one controller wherever it appears: the switching heuristic with fixed
resistances is :data:`SWITCHING_FIXED`, the one tuned per sea state
:data:`SWITCHING_TUNED`, and a preview reference with other settings than
:data:`PREVIEW_SETTINGS` carries them in its name.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from wec_gym.benchmark import REFERENCES, LabelledController
from wec_gym.envs import EnvConfig, RegularSea, SeaState, SeaStateDistribution
from wec_gym.evaluation import Predictor

from .baselines import (
    ConstantLoadAgent,
    EstimatedSeaStateAgent,
    OptimalResistanceTable,
    SeaStateOracleAgent,
    SwitchingLoadAgent,
    tune_switching_agent,
)
from .preview import PreviewAgent
from .tuning import TUNING_DURATION, TunedFactory
from .wave_by_wave import (
    EstimatedWaveByWaveAgent,
    WaveByWaveFactory,
    WaveByWaveTable,
    WaveByWaveTableAgent,
)

__all__ = [
    "FIXED_SWITCHING_RESISTANCES",
    "PREDICTIVE",
    "PREVIEW",
    "PREVIEW_SETTINGS",
    "QUICK_PREVIEW",
    "QUICK_PREVIEW_SETTINGS",
    "SWITCHING_FIXED",
    "SWITCHING_TUNED",
    "SWITCHING_TUNING_SEEDS",
    "WAVE_BY_WAVE_ESTIMATED",
    "WAVE_BY_WAVE_TABLE",
    "SwitchingFactory",
    "default_controllers",
    "preview_name",
    "wave_by_wave_table_agent",
]

#: Wave seeds the switching heuristic is tuned on (training seeds, never evaluated).
SWITCHING_TUNING_SEEDS = (0, 1)
#: Longest episode of the switching tuning [s]: longer benchmark episodes are tuned on
#: their first 300 s.
SWITCHING_TUNING_DURATION = TUNING_DURATION
#: ``(R_accelerating, R_decelerating)`` [ohm] of the switching heuristic that is not
#: tuned per sea state: ``tune_switching_agent`` on the seed study's irregular sea (PM,
#: Hs 0.8 m, Tp 7.85 s), seeds 0-1, 300 s episodes, at the standard suites' control
#: interval of 0.5 s (2.36, 5.60 ohm), rounded; at 0.25 s the same search gives
#: (2.3, 5.1) ohm.
FIXED_SWITCHING_RESISTANCES = (2.4, 5.6)
#: Name of the switching heuristic with :data:`FIXED_SWITCHING_RESISTANCES`.
SWITCHING_FIXED = "switching-fixed"
#: Name of the switching heuristic tuned per sea state (:class:`SwitchingFactory`).
SWITCHING_TUNED = "switching-tuned"
#: Name of the blind wave-by-wave law: the sea state estimated from the observed
#: elevation, the law from the shipped wave-by-wave table
#: (:class:`~agents.wave_by_wave.EstimatedWaveByWaveAgent`).
WAVE_BY_WAVE_ESTIMATED = "wave-by-wave-estimated"
#: Name of the wave-by-wave law told the sea state, on the shipped table: the yardstick of
#: a generalist (one policy for every sea state).
WAVE_BY_WAVE_TABLE = "wave-by-wave-table"


#: Name of the predictive controller (:class:`~agents.predictive.PredictiveAgent`).
PREDICTIVE = "predictive"
#: Name of the clairvoyant preview reference with :data:`PREVIEW_SETTINGS` among the
#: controllers; other settings give other names (:func:`preview_name`).
PREVIEW = "preview"
#: Look-ahead of the preview reference in the full suite: a 3 s horizon and 12 candidate
#: resistances per interval come within 0.15 % of a 6 s horizon and of 16 candidates on
#: the seed study's irregular sea, at Hs 1.5 m / Tp 9 s and on the long swell
#: (``benchmarks/preview_convergence.py``, ``docs/preview_convergence.md``).
PREVIEW_SETTINGS: dict[str, Any] = {
    "horizon": 3.0,
    "candidates": 12,
    "sweeps": 1,
    "lookahead_dt": 5e-3,
}
#: A cheaper look-ahead for the quick suite: a 2 s horizon and 8 candidates, about 2 %
#: less load power than converged on the seed study's irregular sea.
QUICK_PREVIEW_SETTINGS: dict[str, Any] = dict(PREVIEW_SETTINGS, horizon=2.0, candidates=8)


def _setting_text(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, tuple):
        return "(" + ",".join(_setting_text(v) for v in value) + ")"
    return str(value)


def preview_name(settings: Mapping[str, Any]) -> str:
    """The row name of the preview reference with these settings.

    :data:`PREVIEW` for :data:`PREVIEW_SETTINGS` (missing settings take
    :class:`~agents.preview.PreviewAgent`'s defaults); otherwise ``"preview"`` followed
    by the settings that differ, e.g. ``"preview(horizon=2,candidates=8)"`` for
    :data:`QUICK_PREVIEW_SETTINGS`, so that two look-aheads never share a name.

    Parameters
    ----------
    settings : mapping
        Keyword arguments of :class:`~agents.preview.PreviewAgent` (``horizon`` [s],
        ``candidates``, ``sweeps``, ``initial_sweeps``, ``lookahead_dt`` [s]).

    Returns
    -------
    str
    """
    if not isinstance(settings, Mapping):
        raise TypeError(
            f"settings must be a mapping of PreviewAgent settings; got {type(settings).__name__}"
        )
    chosen = PreviewAgent(**settings).settings
    standard = PreviewAgent(**PREVIEW_SETTINGS).settings
    different = [f"{k}={_setting_text(v)}" for k, v in chosen.items() if v != standard[k]]
    return PREVIEW if not different else f"{PREVIEW}({','.join(different)})"


#: Name of the preview reference with :data:`QUICK_PREVIEW_SETTINGS`.
QUICK_PREVIEW = preview_name(QUICK_PREVIEW_SETTINGS)


class SwitchingFactory(TunedFactory[tuple[float, float], SwitchingLoadAgent]):
    """Builds a :class:`SwitchingLoadAgent` tuned for each env config it is given.

    ``tune_switching_agent`` (two rounds of golden-section search per resistance) on the
    training seeds, with the env config's episode cut to at most 300 s; each env config
    is tuned once and remembered (``tuned``: ``(R_accelerating, R_decelerating)`` [ohm]
    by env config; see :class:`~agents.tuning.TunedFactory`).

    Parameters
    ----------
    seeds : sequence of int
        Wave seeds of the tuning episodes.
    rounds : int
        Passes of the coordinate search.
    """

    tuning_duration = SWITCHING_TUNING_DURATION

    def __init__(self, seeds: Sequence[int] = SWITCHING_TUNING_SEEDS, rounds: int = 2) -> None:
        super().__init__()
        self.seeds = tuple(int(s) for s in seeds)
        if not self.seeds:
            raise ValueError(f"seeds must hold at least one wave seed; got {seeds!r}")
        self.rounds = rounds

    def tune(self, env_config: EnvConfig) -> tuple[float, float]:
        """``(R_accelerating, R_decelerating)`` [ohm] tuned on ``env_config``."""
        agent, _ = tune_switching_agent(env_config, seeds=self.seeds, rounds=self.rounds)
        return agent.r_accelerating, agent.r_decelerating

    def build(self, parameters: tuple[float, float], env_config: EnvConfig) -> SwitchingLoadAgent:
        """The heuristic with the tuned resistances for ``env_config``."""
        return SwitchingLoadAgent(*parameters, env_config)


def _sea_text(sea: Any) -> str:
    """What a policy was trained on, in words."""
    if isinstance(sea, SeaStateDistribution):
        return f"a scatter of {len(sea.sea_states)} sea states"
    if isinstance(sea, RegularSea):
        return f"a regular wave (H {sea.Hs:g} m, omega {sea.omega:g} rad/s)"
    if isinstance(sea, SeaState):
        return f"one sea state ({sea.spectrum}, Hs {sea.Hs:g} m, Tp {sea.Tp:.3g} s)"
    return "its own env"


def _policy_entry(policy: Any) -> LabelledController:
    """A trained policy with its labels: fitted once on its env's seas."""
    observes = bool(getattr(policy, "observes_sea_state", False))
    env_config = getattr(policy, "env_config", None)
    algo = str(getattr(policy, "algo", "trained")).upper()
    trained_on = _sea_text(getattr(env_config, "sea_state", None))
    ctrl_dt = getattr(env_config, "ctrl_dt", None)
    return LabelledController(
        policy,
        track="told-sea-state" if observes else "blind",
        tuning="per-scatter",
        description=(
            f"{algo} policy trained on {trained_on}"
            + ("" if ctrl_dt is None else f" at ctrl_dt {ctrl_dt:g} s")
            + ("; observes Hs and Tp" if observes else "")
        ),
    )


def wave_by_wave_table_agent(
    env_config: EnvConfig, table: WaveByWaveTable | None = None
) -> WaveByWaveTableAgent:
    """:class:`~agents.wave_by_wave.WaveByWaveTableAgent` on ``env_config``, with the heave
    position added to its observations if they lack it (a factory for the benchmark,
    also as ``--controller wave-by-wave-table=agents.suite:wave_by_wave_table_agent``)."""
    if "position" not in env_config.observations:
        env_config = env_config.replace(observations=(*env_config.observations, "position"))
    return WaveByWaveTableAgent(env_config, table=table)


def default_controllers(
    policies: Iterable[Any] = (),
    *,
    switching: str | tuple[float, float] = "tuned",
    table: OptimalResistanceTable | None = None,
    preview: Mapping[str, Any] | None = None,
    baselines: bool = True,
    predictive: Mapping[str, Any] | None = None,
) -> dict[str, LabelledController]:
    """The benchmark's baselines and the given trained policies, by name, with labels.

    Each value is a :class:`~wec_gym.benchmark.LabelledController`: the controller (a
    factory for the baselines), its track and its tuning.

    ``"constant-default"`` (blind, no tuning)
        :class:`ConstantLoadAgent` at the geometric mean of the env's resistance range
        (the env's warm-up resistance).
    ``"sea-state-table"`` (told the sea state, tuned per scatter)
        :class:`SeaStateOracleAgent` told the true Hs and Tp, looking the optimum up in
        the sweep table (fitted once on the sweep grid; no on-line search).
    ``"estimated-sea-state"`` (blind, tuned per scatter)
        :class:`EstimatedSeaStateAgent`: Hs and Tp estimated from the observed elevation,
        then the table.
    ``"switching-tuned"`` (blind, tuned per sea state) or ``"switching-fixed"`` (blind, tuned per scatter)
        :class:`SwitchingLoadAgent`, tuned per sea state on training seeds
        (:class:`SwitchingFactory`), or with :data:`FIXED_SWITCHING_RESISTANCES` (tuned
        once on the seed study's irregular sea); a pair of one's own is
        ``"switching(R_acc,R_dec)"`` (no tuning).
    ``"wave-by-wave"`` (told the sea state, tuned per sea state)
        :class:`~agents.wave_by_wave.WaveByWaveAgent`, ``R = R0 exp(k sin(2 theta +
        phi))`` of the buoy's phase at the sea's peak frequency, its three parameters
        tuned per sea state on training seeds
        (:class:`~agents.wave_by_wave.WaveByWaveFactory`); it observes the heave
        position besides the env config's observations.
    ``"wave-by-wave-table"`` (told the sea state, tuned per scatter)
        :class:`~agents.wave_by_wave.WaveByWaveTableAgent`: the same law with ``(R0, k,
        phi)`` from the shipped wave-by-wave table for the true Hs and Tp
        (:func:`wave_by_wave_table_agent`): the yardstick of a generalist.
    ``"wave-by-wave-estimated"`` (blind, tuned per scatter)
        :class:`~agents.wave_by_wave.EstimatedWaveByWaveAgent`: Hs and Tp estimated from
        the observed elevation as ``"estimated-sea-state"`` does, then the same phase
        law with ``(R0, k, phi)`` from the shipped wave-by-wave table (tuned once over
        the sweep grid) and ``omega_p = 2 pi / Tp`` of the estimate; it observes the
        elevation, heave position and velocity besides the env config's observations.
        The hand-made law a blind learned controller has to beat.

    Parameters
    ----------
    policies : iterable of RLPolicy or path
        Trained policies (:class:`~agents.policies.RLPolicy`), or run directories to load
        with :func:`~agents.policies.load_policy`; each is named by its ``name`` (made
        unique with a suffix), blind (told the sea state if it observes it) and tuned
        per scatter (trained once on its env's seas).
    switching : "tuned", "fixed" or (float, float)
        How the switching heuristic gets its ``(R_accelerating, R_decelerating)`` [ohm]:
        tuned per sea state (about 15 s each), :data:`FIXED_SWITCHING_RESISTANCES`, or
        the given pair; each under its own name.
    table : OptimalResistanceTable, optional
        The sweep table of the table agents; default the shipped one.
    preview : mapping, optional
        Settings of the clairvoyant :class:`~agents.preview.PreviewAgent` (e.g.
        :data:`PREVIEW_SETTINGS`), added as :func:`preview_name` of them (clairvoyant,
        no tuning): a non-causal reference, to be named the ``ceiling`` of
        :func:`wec_gym.benchmark.run`. Default: none.
    baselines : bool
        Include the baselines; ``False`` leaves the policies and the preview only.
    predictive : mapping, optional
        Settings of :class:`~agents.predictive.PredictiveAgent` (``{}`` for its
        defaults), added as :data:`PREDICTIVE` (observer track, no tuning): the
        preview's plan search on an autoregressive forecast of the excitation force
        made from its past. Default: none (it costs about as much as the preview).

    Returns
    -------
    dict of str to LabelledController
        For :func:`wec_gym.benchmark.run`.
    """
    if table is None:
        table = OptimalResistanceTable.default()
    elif not isinstance(table, OptimalResistanceTable):
        raise TypeError(
            f"table must be an OptimalResistanceTable or None; got {type(table).__name__}"
        )
    switching_name: str
    switching_entry: LabelledController
    if isinstance(switching, str) and switching == "tuned":
        switching_name = SWITCHING_TUNED
        switching_entry = LabelledController(
            SwitchingFactory(), "blind", "per-sea-state",
            "low resistance while the buoy speeds up, high while it slows down; the two "
            "resistances tuned for each sea state on training seeds",
        )  # fmt: skip
    else:
        pair = FIXED_SWITCHING_RESISTANCES if switching == "fixed" else switching
        try:
            if isinstance(pair, str):
                raise TypeError(pair)
            r_acc, r_dec = (float(r) for r in pair)
        except (TypeError, ValueError):
            raise ValueError(
                f"switching must be 'tuned', 'fixed' or (R_accelerating, R_decelerating) "
                f"[ohm]; got {switching!r}"
            ) from None

        def switching_factory(cfg: EnvConfig) -> Predictor:
            return SwitchingLoadAgent(r_acc, r_dec, cfg)

        law = (
            f"low resistance ({r_acc:g} ohm) while the buoy speeds up, high ({r_dec:g} ohm) "
            "while it slows down"
        )
        if switching == "fixed":
            switching_name = SWITCHING_FIXED
            switching_entry = LabelledController(
                switching_factory, "blind", "per-scatter",
                law + "; the pair tuned once on the seed study's irregular sea",
            )  # fmt: skip
        else:
            switching_name = f"switching({r_acc:g},{r_dec:g})"
            switching_entry = LabelledController(switching_factory, "blind", "none", law)

    def constant_default(cfg: EnvConfig) -> Predictor:
        r_min, r_max = cfg.resistance_range
        return ConstantLoadAgent(math.sqrt(r_min * r_max), cfg)

    wave_by_wave_factory = WaveByWaveFactory()

    def wave_by_wave(cfg: EnvConfig) -> Predictor:
        if "position" not in cfg.observations:
            cfg = cfg.replace(observations=(*cfg.observations, "position"))
        return wave_by_wave_factory(cfg)

    wave_by_wave_table = WaveByWaveTable.default() if baselines else None

    def wave_by_wave_estimated(cfg: EnvConfig) -> Predictor:
        missing = [n for n in EstimatedWaveByWaveAgent.reads if n not in cfg.observations]
        if missing:
            cfg = cfg.replace(observations=(*cfg.observations, *missing))
        return EstimatedWaveByWaveAgent(cfg, table=wave_by_wave_table)

    def sea_state_table(cfg: EnvConfig) -> Predictor:
        return SeaStateOracleAgent(cfg, table=table)

    def estimated_sea_state(cfg: EnvConfig) -> Predictor:
        return EstimatedSeaStateAgent(cfg, table=table)

    controllers: dict[str, LabelledController] = {}
    if baselines:
        controllers = {
            "constant-default": LabelledController(
                constant_default, "blind", "none",
                "holds the geometric mean of the resistance range (the warm-up resistance)",
            ),
            "sea-state-table": LabelledController(
                sea_state_table, "told-sea-state", "per-scatter",
                "told Hs and Tp, holds the sweep table's optimal constant resistance for them",
            ),
            "estimated-sea-state": LabelledController(
                estimated_sea_state, "blind", "per-scatter",
                "estimates Hs and Tp from the observed elevation, then holds the sweep "
                "table's optimal constant resistance for them",
            ),
            switching_name: switching_entry,
            "wave-by-wave": LabelledController(
                wave_by_wave, "told-sea-state", "per-sea-state",
                "R = R0 exp(k sin(2 theta + phi)) of the buoy's phase at the sea's peak "
                "frequency (told Tp); R0, k and phi tuned for each sea state on training seeds",
            ),
            WAVE_BY_WAVE_TABLE: LabelledController(
                functools.partial(wave_by_wave_table_agent, table=wave_by_wave_table),
                "told-sea-state", "per-scatter",
                "told Hs and Tp, R = R0 exp(k sin(2 theta + phi)) of the buoy's phase with R0, "
                "k and phi from the wave-by-wave table for them (tuned once over the sweep "
                "grid)",
            ),
            WAVE_BY_WAVE_ESTIMATED: LabelledController(
                wave_by_wave_estimated, "blind", "per-scatter",
                "estimates Hs and Tp from the observed elevation, then R = R0 exp(k sin(2 "
                "theta + phi)) of the buoy's phase at the estimated peak frequency, with R0, "
                "k and phi from the wave-by-wave table for the estimate (tuned once over the "
                "sweep grid)",
            ),
        }  # fmt: skip
    if preview is not None:
        if not isinstance(preview, Mapping):
            raise TypeError(
                f"preview must be a mapping of PreviewAgent settings or None; got "
                f"{type(preview).__name__}"
            )
        name = preview_name(preview)  # checks the settings now
        settings = ", ".join(f"{k} {_setting_text(v)}" for k, v in preview.items())
        controllers[name] = LabelledController(
            functools.partial(PreviewAgent, **preview), "clairvoyant", "none",
            "knows the future wave and the plant's state; applies the first resistance of "
            f"the best plan found by looking ahead on copies of the plant ({settings})",
        )  # fmt: skip
    if predictive is not None:
        if not isinstance(predictive, Mapping):
            raise TypeError(
                f"predictive must be a mapping of PredictiveAgent settings or None; got "
                f"{type(predictive).__name__}"
            )
        from .predictive import PredictiveAgent

        chosen = PredictiveAgent(**predictive).settings  # checks the settings now
        controllers[PREDICTIVE] = LabelledController(
            functools.partial(PredictiveAgent, **predictive), "observer", "none",
            "the preview's plan search (horizon {horizon:g} s, {candidates} candidates) on an "
            "AR({order}) forecast of the excitation force, fitted on its last {fit_window:g} "
            "s observed with {noise:.0%} error; reads the plant's state as an ideal observer "
            "would".format(**chosen),
        )  # fmt: skip
    if isinstance(policies, (str, Path)):
        policies = [policies]
    for i, policy in enumerate(policies):
        if isinstance(policy, (str, Path)):
            from .policies import load_policy

            policy = load_policy(policy)
        if not callable(getattr(policy, "predict", None)):
            raise TypeError(
                f"policies[{i}] must be an RLPolicy (or a Predictor) or a run directory; got "
                f"{type(policy).__name__}"
            )
        base = str(getattr(policy, "name", f"policy-{i}"))
        name, k = base, 2
        while name in controllers or name in REFERENCES:
            name, k = f"{base}-{k}", k + 1
        controllers[name] = _policy_entry(policy)
    return controllers
