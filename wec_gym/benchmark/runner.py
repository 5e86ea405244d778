"""The benchmark's run: every controller, and the references, on every sea state of a suite.

:func:`run_benchmark` builds each controller for the env config of each sea state (or
runs it on its own env config), evaluates it on the suite's evaluation seeds beside the
references of :mod:`wec_gym.benchmark.references`, and records the time series that the
report draws.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..control import ConstantResistance, Predictor
from ..envs.config import EnvConfig
from ..envs.wave_to_wire import WaveToWireEnv
from ..evaluation import EvaluationResult, evaluate, wrap_for
from ..version import __version__
from .references import ORACLE, REFERENCES, TUNED_CONSTANT, ReferenceLoads, reference_loads
from .results import BenchmarkResult, BenchmarkRow, Trace
from .suites import BenchmarkSuite, resolve_suite

__all__ = ["TRACE_START", "TRACE_WINDOW", "run_benchmark"]

#: Length of the recorded time-series window [s].
TRACE_WINDOW = 60.0
#: Start of the recorded window after the first observation, where the episode allows [s].
TRACE_START = 120.0


def _same_plant(a: EnvConfig, b: EnvConfig) -> bool:
    """Whether two env configs hold the same converter (compared as plain data)."""
    try:
        return bool(a.to_dict()["config"] == b.to_dict()["config"])
    except ValueError:  # hydrodynamic data with no plain form: compare the objects
        return a.config is b.config


def _check_controllers(controllers: Any) -> dict[str, Any]:
    if not isinstance(controllers, Mapping):
        raise TypeError(
            "controllers must map names to Predictors or to factories "
            f"callable(env_config) -> Predictor; got {type(controllers).__name__}"
        )
    if not controllers:
        raise ValueError("controllers must hold at least one controller; got an empty mapping")
    out: dict[str, Any] = {}
    for name, controller in controllers.items():
        if not isinstance(name, str) or not name.strip():
            raise TypeError(f"controllers must be keyed by non-empty names; got {name!r}")
        if name in REFERENCES:
            raise ValueError(
                f"controllers must not use the reference names {list(REFERENCES)}, which "
                f"run() adds itself; got {name!r}"
            )
        predict = getattr(controller, "predict", None)
        if not callable(predict) and not callable(controller):
            raise TypeError(
                f"controllers[{name!r}] must have a method predict(observation, state=None, "
                "episode_start=None, deterministic=True) -> (action, state), or be a factory "
                f"callable(env_config) -> Predictor; got {type(controller).__name__}"
            )
        out[name] = controller
    return out


def _own_env_config(name: str, controller: Any) -> EnvConfig | None:
    own = (
        getattr(controller, "env_config", None)
        if callable(getattr(controller, "predict", None))
        else None
    )
    if own is None:
        return None
    if isinstance(own, dict):
        own = EnvConfig.from_dict(own)
    if not isinstance(own, EnvConfig):
        raise TypeError(
            f"controllers[{name!r}].env_config must be an EnvConfig; got {type(own).__name__}"
        )
    return own


def _build(name: str, controller: Any, cfg: EnvConfig) -> Predictor:
    if callable(getattr(controller, "predict", None)):
        return controller
    built = controller(cfg)
    if not callable(getattr(built, "predict", None)):
        raise TypeError(
            f"controllers[{name!r}] is a factory, so it must return a Predictor (an object "
            f"with predict); it returned {type(built).__name__}"
        )
    return built


def _progress(total: int, enabled: bool) -> Any:
    from tqdm.auto import tqdm

    return tqdm(total=total, unit="run", desc="benchmark", disable=not enabled)


def run_benchmark(
    controllers: Mapping[str, Predictor | Callable[[EnvConfig], Predictor]],
    suite: str | BenchmarkSuite = "quick",
    *,
    progress: bool = True,
    n_envs: int = 1,
    trace: bool = True,
    ceiling: str | None = None,
) -> BenchmarkResult:
    """Score controllers on every sea state of a suite against the golden-section oracle.

    For each sea state, the references (:func:`reference_loads`) are found (or taken from
    the cache), then the oracle, the tuned constant and every controller run one episode
    per evaluation seed with :func:`~wec_gym.evaluation.evaluate`: the same seeds, so the
    same waves, for all. A controller's ratio to the oracle is its load power divided by
    the oracle's on the same seed, averaged over the seeds.

    Parameters
    ----------
    controllers : mapping of str to Predictor or callable
        Name to controller. A :class:`~wec_gym.evaluation.Predictor` runs as it is; a
        callable without ``predict`` is a factory, called with the env config of each sea
        state (``factory(env_config) -> Predictor``), so that a baseline can build (and
        tune) itself for it; if what it builds has an ``env_config`` of its own (more
        observations), it runs on that, with the suite's sea and episode settings. A Predictor with an ``env_config`` attribute (a trained
        policy, see :func:`agents.policies.load_policy`) runs on its own env config
        (observations, history, ``ctrl_dt``) with the suite's sea state and episode
        settings substituted (:meth:`BenchmarkSuite.env_config_for`); its plant must be
        the suite's. The names ``"oracle"`` and ``"tuned-constant"`` are taken.
    suite : str or BenchmarkSuite
        ``"quick"``, ``"full"`` (:data:`SUITES`) or a suite of one's own.
    progress : bool
        Show a progress bar of the (sea state, controller) runs.
    n_envs : int
        Sub-envs of each evaluation (see :func:`~wec_gym.evaluation.evaluate`).
    trace : bool
        Record a 60 s window of the best trained policy, the best controller, the
        ceiling and the oracle on the suite's ``trace_sea_state`` (for
        :func:`~wec_gym.benchmark.write_report`).
    ceiling : str, optional
        The name, among ``controllers``, of a non-causal reference (the clairvoyant
        preview of :mod:`agents.preview`): every row then also reports the share of the
        oracle-to-ceiling gap it closes (:meth:`BenchmarkResult.gap_closed`), and the
        ceiling is never the "best controller".

    Returns
    -------
    BenchmarkResult

    Raises
    ------
    ValueError
        If ``suite`` is an unknown name, ``controllers`` is empty or uses a reference
        name, ``ceiling`` is not one of them, or a controller's plant differs from the
        suite's.
    TypeError
        If ``controllers`` is not a mapping, or a controller has no ``predict`` and is not
        a factory (or its factory returns no Predictor).
    """
    suite = resolve_suite(suite)
    checked = _check_controllers(controllers)
    if ceiling is not None and ceiling not in checked:
        raise ValueError(
            f"ceiling must be the name of one of the controllers {list(checked)}; got {ceiling!r}"
        )
    own = {name: _own_env_config(name, c) for name, c in checked.items()}
    for name, cfg in own.items():
        if cfg is not None and not _same_plant(cfg, suite.env_config):
            raise ValueError(
                f"controllers[{name!r}] was made for another converter (env_config.config) "
                f"than the suite's; the oracle of suite {suite.name!r} is computed for the "
                "suite's env_config.config"
            )
    meta: dict[str, dict[str, Any]] = {
        ref: {"kind": "reference", "type": "constant", "run_dir": None, "own_env_config": False}
        for ref in REFERENCES
    }
    for name, c in checked.items():
        run_dir = getattr(c, "run_dir", None)
        meta[name] = {
            "kind": "predictor" if callable(getattr(c, "predict", None)) else "factory",
            "type": type(c).__name__,
            "run_dir": None if run_dir is None else str(run_dir),
            "own_env_config": own[name] is not None,
        }
    t_start = time.perf_counter()
    rows: list[BenchmarkRow] = []
    references: dict[str, ReferenceLoads] = {}
    built: dict[tuple[str, str], tuple[Predictor, EnvConfig]] = {}
    bar = _progress(len(suite.sea_states) * (len(checked) + len(REFERENCES)), progress)
    try:
        for sea in suite.sea_states:
            bar.set_postfix_str(f"{sea.name}: references")
            t0 = time.perf_counter()
            ref = references[sea.name] = reference_loads(suite, sea, n_envs=n_envs)
            cfg = suite.env_config_for(sea)
            oracle_power: NDArray[np.float64] | None = None
            for ref_name, r in (
                (ORACLE, ref.oracle_resistance),
                (TUNED_CONSTANT, ref.tuned_resistance),
            ):
                controller = ConstantResistance(r, cfg.resistance_range)
                built[(sea.name, ref_name)] = (controller, cfg)
                evaluation = evaluate(controller, cfg, suite.seeds, n_envs=n_envs)
                if oracle_power is None:
                    oracle_power = _oracle_power(evaluation, sea.name)
                rows.append(
                    BenchmarkRow(
                        sea.name, ref_name, evaluation,
                        _ratio(evaluation, oracle_power), time.perf_counter() - t0, r,
                    )
                )  # fmt: skip
                t0 = time.perf_counter()
                bar.update(1)
            assert oracle_power is not None
            for name, c in checked.items():
                bar.set_postfix_str(f"{sea.name}: {name}")
                t0 = time.perf_counter()
                run_cfg = suite.env_config_for(sea, own[name])
                predictor = _build(name, c, run_cfg)
                made_for = _own_env_config(name, predictor)
                if made_for is not None and made_for != run_cfg:
                    # a factory's controller observing more: its env, the suite's waves
                    if not _same_plant(made_for, suite.env_config):
                        raise ValueError(
                            f"controllers[{name!r}] built a controller for another converter "
                            "(env_config.config) than the suite's"
                        )
                    run_cfg = suite.env_config_for(sea, made_for)
                built[(sea.name, name)] = (predictor, run_cfg)
                evaluation = evaluate(predictor, run_cfg, suite.seeds, n_envs=n_envs)
                rows.append(
                    BenchmarkRow(
                        sea.name, name, evaluation, _ratio(evaluation, oracle_power),
                        time.perf_counter() - t0,
                    )
                )  # fmt: skip
                bar.update(1)
    finally:
        bar.close()
    result = BenchmarkResult(
        suite=suite,
        rows=tuple(rows),
        references=references,
        controllers=meta,
        ceiling=ceiling,
        wall_time=0.0,
        package_version=__version__,
    )
    traces: list[Trace] = []
    if trace:
        # the best trained policy on the traced sea, the best controller overall, the oracle
        sea_name = suite.trace_sea_state
        policies = [n for n, cfg in own.items() if cfg is not None]
        best_policy = max(
            policies, key=lambda n: result.row(sea_name, n).summary()["ratio_to_oracle"],
            default=None,
        )  # fmt: skip
        names = list(
            dict.fromkeys(n for n in (best_policy, result.best_controller(), ceiling, ORACLE) if n)
        )
        seed = suite.seeds[0]
        for name in names:
            predictor, run_cfg = built[(sea_name, name)]
            traces.append(_record_trace(name, sea_name, predictor, run_cfg, seed))
    return dataclasses.replace(
        result, traces=tuple(traces), wall_time=time.perf_counter() - t_start
    )


def _oracle_power(evaluation: EvaluationResult, sea: str) -> NDArray[np.float64]:
    power = evaluation.mean_load_power
    if not np.all(power > 0.0):
        raise RuntimeError(
            f"the oracle delivered no load power on sea state {sea!r} for some seed "
            f"({power.tolist()} W): the ratio to the oracle is undefined"
        )
    return power


def _ratio(evaluation: EvaluationResult, oracle_power: NDArray[np.float64]) -> NDArray[np.float64]:
    ratio = np.asarray(evaluation.mean_load_power / oracle_power, dtype=np.float64)
    ratio.setflags(write=False)
    return ratio


def _record_trace(
    name: str, sea: str, controller: Predictor, env_config: EnvConfig, seed: int
) -> Trace:
    """Step one episode as ``evaluate`` does and keep a window of at most 60 s."""
    env: Any = wrap_for(controller, WaveToWireEnv(env_config=env_config))
    steps = env_config.episode_steps
    window = min(steps, max(1, round(TRACE_WINDOW / env_config.ctrl_dt)))
    first = min(round(TRACE_START / env_config.ctrl_dt), steps - window)
    columns: list[list[float]] = [[] for _ in range(5)]
    try:
        obs, _ = env.reset(seed=seed)
        state: Any = None
        start = np.ones(1, dtype=bool)
        for k in range(first + window):
            action, state = controller.predict(
                obs, state=state, episode_start=start, deterministic=True
            )
            start = np.zeros(1, dtype=bool)
            obs, _, _, _, info = env.step(action)
            if k >= first:
                values = env.unwrapped.simulator.state()
                for column, value in zip(
                    columns,
                    (
                        info["time"],
                        info["resistance"],
                        values["velocity"],
                        info["mean_load_power"],
                        values["eta"],
                    ),
                    strict=True,
                ):
                    column.append(float(value))
    finally:
        env.close()
    arrays = [np.array(c, dtype=np.float64) for c in columns]
    return Trace(name, sea, int(seed), *arrays)
