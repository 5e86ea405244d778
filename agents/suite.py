"""The standard set of controllers of the benchmark (:mod:`wec_gym.benchmark`).

:func:`default_controllers` returns the baselines as factories
``callable(env_config) -> Predictor``, so that :func:`wec_gym.benchmark.run` builds each
one for the env config of the sea state it scores, plus any trained policies and, when
asked, the clairvoyant preview reference (:data:`PREVIEW`, to be passed to ``run`` as its
``ceiling``). The golden-section oracle and the constant tuned on the evaluation
episodes are not here: ``run`` adds them itself.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from wec_gym.benchmark import REFERENCES
from wec_gym.envs import EnvConfig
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
from .wave_by_wave import WaveByWaveFactory

__all__ = [
    "FIXED_SWITCHING_RESISTANCES",
    "PREVIEW",
    "PREVIEW_SETTINGS",
    "QUICK_PREVIEW_SETTINGS",
    "SWITCHING_TUNING_SEEDS",
    "SwitchingFactory",
    "default_controllers",
]

#: Wave seeds the switching heuristic is tuned on (training seeds, never evaluated).
SWITCHING_TUNING_SEEDS = (0, 1)
#: Longest episode of the switching tuning [s]: longer benchmark episodes are tuned on
#: their first 300 s.
SWITCHING_TUNING_DURATION = TUNING_DURATION
#: ``(R_accelerating, R_decelerating)`` [ohm] of the untuned switching heuristic:
#: ``tune_switching_agent`` on the seed study's irregular sea (PM, Hs 0.8 m, Tp 7.85 s),
#: seeds 0-1, 300 s episodes, rounded.
FIXED_SWITCHING_RESISTANCES = (2.3, 5.1)


#: Name of the clairvoyant preview reference among the controllers.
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


def default_controllers(
    policies: Iterable[Any] = (),
    *,
    switching: str | tuple[float, float] = "tuned",
    table: OptimalResistanceTable | None = None,
    preview: Mapping[str, Any] | None = None,
) -> dict[str, Predictor | Callable[[EnvConfig], Predictor]]:
    """The benchmark's baselines and the given trained policies, by name.

    ``"constant-default"``
        :class:`ConstantLoadAgent` at the geometric mean of the env's resistance range
        (the env's warm-up resistance).
    ``"sea-state-table"``
        :class:`SeaStateOracleAgent` told the true Hs and Tp, looking the optimum up in
        the sweep table (no on-line search).
    ``"estimated-sea-state"``
        :class:`EstimatedSeaStateAgent`: Hs and Tp estimated from the observed elevation,
        then the table.
    ``"switching"``
        :class:`SwitchingLoadAgent`, tuned per sea state on training seeds
        (:class:`SwitchingFactory`), or with fixed resistances.
    ``"wave-by-wave"``
        :class:`~agents.wave_by_wave.WaveByWaveAgent`, ``R = R0 exp(k sin(2 theta +
        phi))`` of the buoy's phase, its three parameters tuned per sea state on training
        seeds (:class:`~agents.wave_by_wave.WaveByWaveFactory`); it observes the heave
        position besides the env config's observations.

    Parameters
    ----------
    policies : iterable of RLPolicy or path
        Trained policies (:class:`~agents.policies.RLPolicy`), or run directories to load
        with :func:`~agents.policies.load_policy`; each is named by its ``name`` (made
        unique with a suffix).
    switching : "tuned", "fixed" or (float, float)
        How the switching heuristic gets its ``(R_accelerating, R_decelerating)`` [ohm]:
        tuned per sea state (about 15 s each), :data:`FIXED_SWITCHING_RESISTANCES`, or
        the given pair.
    table : OptimalResistanceTable, optional
        The sweep table of the table agents; default the shipped one.
    preview : mapping, optional
        Settings of the clairvoyant :class:`~agents.preview.PreviewAgent` (e.g.
        :data:`PREVIEW_SETTINGS`), added as :data:`PREVIEW`: a non-causal reference, to
        be named the ``ceiling`` of :func:`wec_gym.benchmark.run`. Default: none.

    Returns
    -------
    dict of str to Predictor or factory
        For :func:`wec_gym.benchmark.run`.
    """
    if table is None:
        table = OptimalResistanceTable.default()
    elif not isinstance(table, OptimalResistanceTable):
        raise TypeError(
            f"table must be an OptimalResistanceTable or None; got {type(table).__name__}"
        )
    switching_factory: Callable[[EnvConfig], Predictor]
    if isinstance(switching, str) and switching == "tuned":
        switching_factory = SwitchingFactory()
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

    def constant_default(cfg: EnvConfig) -> Predictor:
        r_min, r_max = cfg.resistance_range
        return ConstantLoadAgent(math.sqrt(r_min * r_max), cfg)

    wave_by_wave_factory = WaveByWaveFactory()

    def wave_by_wave(cfg: EnvConfig) -> Predictor:
        if "position" not in cfg.observations:
            cfg = cfg.replace(observations=(*cfg.observations, "position"))
        return wave_by_wave_factory(cfg)

    def sea_state_table(cfg: EnvConfig) -> Predictor:
        return SeaStateOracleAgent(cfg, table=table)

    def estimated_sea_state(cfg: EnvConfig) -> Predictor:
        return EstimatedSeaStateAgent(cfg, table=table)

    controllers: dict[str, Predictor | Callable[[EnvConfig], Predictor]] = {
        "constant-default": constant_default,
        "sea-state-table": sea_state_table,
        "estimated-sea-state": estimated_sea_state,
        "switching": switching_factory,
        "wave-by-wave": wave_by_wave,
    }
    if preview is not None:
        if not isinstance(preview, Mapping):
            raise TypeError(
                f"preview must be a mapping of PreviewAgent settings or None; got "
                f"{type(preview).__name__}"
            )
        PreviewAgent(**preview)  # checks the settings now
        controllers[PREVIEW] = functools.partial(PreviewAgent, **preview)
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
        controllers[name] = policy
    return controllers
