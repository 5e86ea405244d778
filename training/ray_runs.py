"""Training runs as Ray Tune trials, and the hyperparameter search of ``wec-gym tune``.

Needs the ``distributed`` extra (Ray Tune and Optuna); Ray is imported inside the
functions only.

- :func:`train_on_ray`: one Tune trial per run (algorithm, hyperparameter file, seed),
  each writing the run directory that :func:`training.train.train` writes locally. A
  trial reports every held-out evaluation to Tune with a checkpoint (model,
  normalisation, step count, learning curve, ``config.json``); a trial that fails (its
  worker or node died) is started again from its last checkpoint.
- :func:`tune_hyperparameters`: Optuna proposes hyperparameters (Tune's
  ``OptunaSearch``), ASHA stops the trials whose held-out mean load power falls behind
  at the same env step, and the best trial's hyperparameters are written as an
  rl-baselines3-zoo YAML file that ``wec-gym train -conf`` reads, beside a CSV table and
  a PNG figure of all trials.

Run directories and Tune's storage must be on a file system that every node sees at the
same path (the head node's disk for a one-machine cluster, NFS or similar for several).
"""

from __future__ import annotations

import csv
import math
import shutil
import tempfile
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

__all__ = [
    "DEFAULT_SPACES",
    "TUNE_METRIC",
    "TuneSummary",
    "parse_space",
    "plot_trials",
    "train_on_ray",
    "tune_hyperparameters",
]

#: Metric reported by every trial, maximised by the search: the mean over the held-out
#: wave seeds of the mean load power [W] (the env's reward integrated over an episode).
TUNE_METRIC = "mean_load_power"
#: CPUs Ray gives each training trial, and the torch threads of its learner.
TRIAL_CPUS = 1
#: Distributions of :func:`parse_space` and the arguments each takes.
DISTRIBUTIONS = {"uniform": 2, "loguniform": 2, "randint": 2, "choice": None}
#: Default search spaces per algorithm: ``name: [distribution, *arguments]``.
DEFAULT_SPACES: dict[str, dict[str, list[Any]]] = {
    "ppo": {
        "learning_rate": ["loguniform", 1e-4, 3e-3],
        "gamma": ["uniform", 0.8, 0.99],
        "gae_lambda": ["uniform", 0.8, 0.99],
        "clip_range": ["choice", 0.1, 0.2, 0.3],
    },
    "recurrentppo": {
        "learning_rate": ["loguniform", 1e-4, 3e-3],
        "gamma": ["uniform", 0.8, 0.99],
        "gae_lambda": ["uniform", 0.8, 0.99],
    },
    "sac": {
        "learning_rate": ["loguniform", 1e-4, 3e-3],
        "gamma": ["uniform", 0.8, 0.99],
        "tau": ["loguniform", 1e-3, 5e-2],
    },
}
#: Files of a run directory kept in each Tune checkpoint, beside ``checkpoints/``.
_CHECKPOINT_EXTRAS = ("config.json",)


# ------------------------------------------------------------------- the trial
def _train_trial(config: dict[str, Any], fixed: dict[str, Any]) -> None:
    """Tune's function trainable: one :func:`training.train.train` run.

    ``config["run"]`` (``train_on_ray``) or the trial id (``tune_hyperparameters``) gives
    the run directory; ``config["hyperparams"]`` the sampled hyperparameters.
    """
    from ray import tune

    from .train import train

    run = {**fixed.get("run", {}), **config.get("run", {})}
    if "run_dir" in run:
        run_dir = Path(run["run_dir"])
    else:
        run_dir = Path(fixed["trials_dir"]) / tune.get_context().get_trial_id()
    resume = _restore(tune.get_checkpoint(), run_dir, bool(fixed["resume"]))

    def report(row: dict[str, float], checkpoint_dir: Path) -> None:
        metrics = {
            TUNE_METRIC: float(row["mean_load_power"]),
            "std_load_power": float(row["std_load_power"]),
            "timesteps": float(row["timesteps"]),
            "run_dir": str(run_dir),
        }
        with tempfile.TemporaryDirectory(prefix="wec-gym-checkpoint-") as folder:
            shutil.copytree(checkpoint_dir, folder, dirs_exist_ok=True)
            for name in _CHECKPOINT_EXTRAS:
                if (run_dir / name).is_file():
                    shutil.copyfile(run_dir / name, Path(folder) / name)
            tune.report(metrics, checkpoint=tune.Checkpoint.from_directory(folder))

    train(
        run["algo"], fixed["env_id"], run_dir=run_dir,
        hyperparams_file=run.get("hyperparams_file"),
        overrides={**fixed["overrides"], **config.get("hyperparams", {})},
        env_kwargs=fixed["env_kwargs"], total_timesteps=fixed["total_timesteps"],
        seed=int(run["seed"]), eval_seeds=fixed["eval_seeds"], eval_freq=fixed["eval_freq"],
        checkpoint_freq=fixed["checkpoint_freq"], resume=resume, progress=False,
        command=run.get("command"), on_evaluation=report,
        torch_threads=TRIAL_CPUS,  # one learner thread per trial's CPU: no oversubscription
    )  # fmt: skip


def _restore(checkpoint: Any, run_dir: Path, resume: bool) -> bool:
    """Put Tune's last checkpoint of this trial into ``run_dir``; whether to resume.

    Without a Tune checkpoint, this is the trial's first attempt, or a new attempt of
    one that failed before its first evaluation: the files of that attempt (the run
    directory was checked empty before Tune started, unless resuming) are removed.
    """
    if checkpoint is not None:
        with checkpoint.as_directory() as folder:
            target = run_dir / "checkpoints"
            target.mkdir(parents=True, exist_ok=True)
            for item in Path(folder).iterdir():
                if item.name in _CHECKPOINT_EXTRAS:
                    if not (run_dir / item.name).is_file():
                        shutil.copyfile(item, run_dir / item.name)
                elif item.is_file():
                    shutil.copyfile(item, target / item.name)
        return True
    if not resume and run_dir.exists():
        shutil.rmtree(run_dir)
    return resume


def _tune_modules() -> Any:
    from wec_gym.distributed import require_ray

    require_ray()
    try:
        from ray import tune
    except ImportError:  # pragma: no cover - ray without its tune extra
        from wec_gym.distributed import INSTALL_HINT, RayNotInstalledError

        raise RayNotInstalledError(f"this needs Ray Tune: {INSTALL_HINT}") from None
    return tune


def _fixed(
    env_id: str, overrides: Mapping[str, Any] | None, env_kwargs: Mapping[str, Any] | None,
    total_timesteps: int | None, eval_seeds: Sequence[int], eval_freq: int,
    checkpoint_freq: int, resume: bool,
) -> dict[str, Any]:  # fmt: skip
    return {
        "env_id": env_id,
        "overrides": dict(overrides or {}),
        "env_kwargs": dict(env_kwargs or {}),
        "total_timesteps": total_timesteps,
        "eval_seeds": [int(s) for s in eval_seeds],
        "eval_freq": int(eval_freq),
        "checkpoint_freq": int(checkpoint_freq),
        "resume": bool(resume),
    }


def _raise_errors(results: Any) -> None:
    failed = [r for r in results if r.error is not None]
    if failed:
        lines = "; ".join(f"{r.path}: {type(r.error).__name__}: {r.error}" for r in failed)
        raise RuntimeError(f"{len(failed)} of {len(results)} Tune trials failed: {lines}")


# -------------------------------------------------------------- train on Ray
def train_on_ray(
    runs: Sequence[Mapping[str, Any]],
    env_id: str = "wec_gym/WaveToWire-v1",
    *,
    storage_path: str | Path,
    overrides: Mapping[str, Any] | None = None,
    env_kwargs: Mapping[str, Any] | None = None,
    total_timesteps: int | None = None,
    eval_seeds: Sequence[int] = (900, 901, 902),
    eval_freq: int = 20_000,
    checkpoint_freq: int = 20_000,
    resume: bool = False,
    max_failures: int = 2,
    progress: bool = True,
) -> list[Path]:
    """Train several runs at once, one Ray Tune trial each, into their run directories.

    Ray must be initialised (:func:`wec_gym.distributed.init_ray`). Each trial takes one
    core and writes the run directory of :func:`training.train.train` with the same
    files; the only difference is that the checkpoint is written at every held-out
    evaluation, and copied into Tune's storage from where a failed trial resumes.

    Parameters
    ----------
    runs : sequence of mapping
        One per trial: ``algo``, ``seed``, ``run_dir`` and optionally
        ``hyperparams_file`` and ``command`` (recorded in ``config.json``).
    env_id : str
        Gymnasium id of the env.
    storage_path : str or Path
        Folder of Tune's experiment state and checkpoints.
    overrides, env_kwargs, total_timesteps, eval_seeds, eval_freq, checkpoint_freq, resume
        As for :func:`training.train.train`, the same for every run.
    max_failures : int
        Restarts of a failed trial from its last checkpoint, >= 0.
    progress : bool
        Print Tune's trial table as it goes.

    Returns
    -------
    list of Path
        The run directories, in the order of ``runs``.

    Raises
    ------
    RuntimeError
        If a trial failed more than ``max_failures`` times (every failure listed).
    """
    tune = _tune_modules()
    if isinstance(max_failures, bool) or not isinstance(max_failures, int) or max_failures < 0:
        raise ValueError(f"max_failures must be a whole number >= 0; got {max_failures!r}")
    if not runs:
        raise ValueError("runs must hold at least one run")
    specs = []
    for run in runs:
        missing = {"algo", "seed", "run_dir"} - set(run)
        if missing:
            raise ValueError(f"each run needs algo, seed and run_dir; {dict(run)!r} lacks {sorted(missing)}")  # fmt: skip
        spec = {k: v for k, v in run.items() if v is not None}
        spec["run_dir"] = str(Path(run["run_dir"]).absolute())
        if spec.get("hyperparams_file") is not None:
            spec["hyperparams_file"] = str(Path(spec["hyperparams_file"]).absolute())
        specs.append(spec)
    fixed = _fixed(env_id, overrides, env_kwargs, total_timesteps, eval_seeds, eval_freq,
                   checkpoint_freq, resume)  # fmt: skip
    trainable = tune.with_resources(
        tune.with_parameters(_train_trial, fixed=fixed), {"cpu": TRIAL_CPUS}
    )
    tuner = tune.Tuner(
        trainable,
        param_space={"run": tune.grid_search(specs)},
        tune_config=tune.TuneConfig(
            trial_dirname_creator=lambda trial: Path(trial.config["run"]["run_dir"]).name,
            reuse_actors=True,  # a worker that finished a trial takes the next one
        ),
        run_config=tune.RunConfig(
            name=f"train-{time.strftime('%Y%m%d-%H%M%S')}",
            storage_path=str(Path(storage_path).absolute()),
            failure_config=tune.FailureConfig(max_failures=max_failures),
            checkpoint_config=tune.CheckpointConfig(num_to_keep=1),
            verbose=1 if progress else 0,
        ),
    )
    results = tuner.fit()
    _raise_errors(results)
    return [Path(spec["run_dir"]) for spec in specs]


# ------------------------------------------------------------- the search
def parse_space(space: Mapping[str, Any]) -> dict[str, Any]:
    """Tune distributions from ``{name: [distribution, *arguments]}``.

    Parameters
    ----------
    space : mapping
        E.g. ``{"learning_rate": ["loguniform", 1e-4, 1e-3], "n_steps": ["choice", 64,
        128]}``; distributions ``uniform`` and ``loguniform`` (low, high),
        ``randint`` (low, high exclusive) and ``choice`` (one or more values).

    Returns
    -------
    dict
        Tune search-space objects by name.
    """
    tune = _tune_modules()
    out: dict[str, Any] = {}
    for name, spec in space.items():
        if not (isinstance(spec, list | tuple) and spec and spec[0] in DISTRIBUTIONS):
            raise ValueError(
                f"search space {name!r} must be [distribution, *arguments] with distribution "
                f"one of {sorted(DISTRIBUTIONS)}; got {spec!r}"
            )
        kind, *arguments = spec
        n = DISTRIBUTIONS[kind]
        if (n is not None and len(arguments) != n) or not arguments:
            raise ValueError(
                f"search space {name!r}: {kind} takes "
                f"{'one or more values' if n is None else f'{n} arguments (low, high)'}; "
                f"got {arguments!r}"
            )
        if n is not None:
            arguments = [_number(v) for v in arguments]
            low, high = arguments
            if not all(isinstance(v, int | float) and math.isfinite(v) for v in arguments):
                raise ValueError(f"search space {name!r}: low and high must be finite numbers; got {arguments!r}")  # fmt: skip
            if not low < high or (kind == "loguniform" and low <= 0):
                raise ValueError(
                    f"search space {name!r}: need low < high"
                    + (" and low > 0" if kind == "loguniform" else "")
                    + f"; got low = {low!r}, high = {high!r}"
                )
        out[name] = getattr(tune, kind)(*arguments) if n else tune.choice(list(arguments))
    return out


class TuneSummary(dict):
    """Files written by :func:`tune_hyperparameters` (``best_config``, ``table``,
    ``figure``) plus ``best_hyperparams`` and ``best_metric`` [W]."""


def tune_hyperparameters(
    algo: str,
    env_id: str = "wec_gym/WaveToWire-v1",
    *,
    output: str | Path,
    space: Mapping[str, Any] | None = None,
    hyperparams_file: str | Path | None = None,
    overrides: Mapping[str, Any] | None = None,
    env_kwargs: Mapping[str, Any] | None = None,
    samples: int = 8,
    total_timesteps: int = 20_000,
    eval_seeds: Sequence[int] = (900, 901, 902),
    eval_freq: int = 5_000,
    grace_period: int = 1,
    seed: int = 0,
    max_concurrent: int | None = None,
    progress: bool = True,
) -> TuneSummary:
    """Search hyperparameters with Optuna and ASHA on the held-out mean load power.

    Ray must be initialised (:func:`wec_gym.distributed.init_ray`). Every trial trains
    ``total_timesteps`` env steps from the base hyperparameters with the sampled ones
    replacing them, and reports its held-out evaluation every ``eval_freq`` steps; ASHA
    stops the trials in the lower half at each rung. The best trial (by its last
    report) gives the written configuration.

    Parameters
    ----------
    algo : {"ppo", "sac", "recurrentppo"}
        Algorithm.
    env_id : str
        Gymnasium id of the env (the YAML's key).
    output : str or Path
        Folder of ``best.yml``, ``trials.csv``, ``trials.png``, the trials' run
        directories (``trials/``) and Tune's state (``tune/``).
    space : mapping, optional
        ``{name: [distribution, *arguments]}`` (:func:`parse_space`); default
        :data:`DEFAULT_SPACES` of ``algo``.
    hyperparams_file : str or Path, optional
        Base rl-baselines3-zoo YAML; default ``training/hyperparams/<algo>.yml``.
    overrides : mapping, optional
        Hyperparameters fixed for every trial (``n_envs``, ``n_steps``...).
    env_kwargs : mapping, optional
        Env arguments of every trial.
    samples : int
        Trials, >= 1.
    total_timesteps : int
        Env steps of a trial that is not stopped, >= ``eval_freq``.
    eval_seeds : sequence of int
        Held-out wave seeds of the evaluations.
    eval_freq : int
        Env steps between evaluations (the rungs of ASHA), >= 1.
    grace_period : int
        Evaluations before ASHA may stop a trial, >= 1.
    seed : int
        Seed of Optuna's sampler and of every trial's training.
    max_concurrent : int, optional
        Trials running at once; default as many as the cluster has cores.
    progress : bool
        Print Tune's trial table as it goes.

    Returns
    -------
    TuneSummary

    Raises
    ------
    RuntimeError
        If every trial failed (a failed trial among others is listed in the table).
    """
    tune = _tune_modules()
    from ray.tune.schedulers import ASHAScheduler
    from ray.tune.search.optuna import OptunaSearch

    from .train import ALGORITHMS, load_hyperparams

    if algo not in ALGORITHMS:
        raise ValueError(f"algo must be one of {ALGORITHMS}; got {algo!r}")
    for name, value, low in (("samples", samples, 1), ("eval_freq", eval_freq, 1),
                             ("grace_period", grace_period, 1),
                             ("total_timesteps", total_timesteps, eval_freq)):  # fmt: skip
        if isinstance(value, bool) or not isinstance(value, int) or value < low:
            raise ValueError(f"{name} must be a whole number >= {low}; got {value!r}")
    base = load_hyperparams(algo, env_id, hyperparams_file)
    base.update(overrides or {})
    search_space = dict(DEFAULT_SPACES[algo] if space is None else space)
    distributions = parse_space(search_space)
    output = Path(output).absolute()
    output.mkdir(parents=True, exist_ok=True)
    n_reports = math.ceil(total_timesteps / eval_freq)
    fixed = _fixed(env_id, overrides, env_kwargs, total_timesteps, eval_seeds, eval_freq,
                   eval_freq, False)  # fmt: skip
    fixed["trials_dir"] = str(output / "trials")
    fixed["run"] = {
        "algo": algo, "seed": int(seed),
        "hyperparams_file": None if hyperparams_file is None else str(Path(hyperparams_file).absolute()),
    }  # fmt: skip
    trainable = tune.with_resources(
        tune.with_parameters(_train_trial, fixed=fixed), {"cpu": TRIAL_CPUS}
    )
    tuner = tune.Tuner(
        trainable,
        param_space={"hyperparams": distributions},
        tune_config=tune.TuneConfig(
            metric=TUNE_METRIC,
            mode="max",
            search_alg=OptunaSearch(seed=seed),
            scheduler=ASHAScheduler(
                time_attr="training_iteration",
                max_t=n_reports,
                grace_period=min(grace_period, n_reports),
                reduction_factor=2,
            ),
            num_samples=samples,
            max_concurrent_trials=max_concurrent,
            reuse_actors=True,
        ),
        run_config=tune.RunConfig(
            name="tune",
            storage_path=str(output),
            failure_config=tune.FailureConfig(max_failures=1),
            checkpoint_config=tune.CheckpointConfig(num_to_keep=1),
            verbose=1 if progress else 0,
        ),
    )
    results = tuner.fit()
    if all(result.error is not None for result in results):
        _raise_errors(results)
    trials, failed = [], []
    for result in results:
        if result.error is not None:  # listed in the table, left out of the search's answer
            failed.append({"trial_id": Path(result.path).name, "error": repr(result.error),
                           "hyperparams": result.config.get("hyperparams", {})})  # fmt: skip
            continue
        history = result.metrics_dataframe
        trials.append({
            "trial_id": result.metrics.get("trial_id", Path(result.path).name),
            "hyperparams": {k: _plain(v) for k, v in result.config["hyperparams"].items()},
            "steps": [float(v) for v in history["timesteps"]],
            "power": [float(v) for v in history[TUNE_METRIC]],
        })  # fmt: skip
    best = max(trials, key=lambda t: t["power"][-1])
    best_hp = {**{k: _plain(v) for k, v in base.items()}, **best["hyperparams"]}
    best_config = output / "best.yml"
    header = (
        f"# {algo} for {env_id}: the best of {len(trials)} trials of wec-gym tune (Optuna "
        f"search, ASHA stopping), held-out mean load power {best['power'][-1]:.6g} W after "
        f"{best['steps'][-1]:.0f} env steps (trial {best['trial_id']}).\n"
        f"# Tuned: {', '.join(sorted(search_space))}; the rest from the base file.\n"
    )
    best_config.write_text(header + yaml.safe_dump({env_id: best_hp}, sort_keys=False))
    table = output / "trials.csv"
    names = sorted(search_space)
    with table.open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["trial_id", *names, "evaluations", "timesteps",
                         "mean_load_power_W", "best_mean_load_power_W", "status"])  # fmt: skip
        for t in trials:
            status = "stopped early" if t["steps"][-1] < total_timesteps else "completed"
            writer.writerow([t["trial_id"], *(t["hyperparams"].get(n) for n in names),
                             len(t["power"]), int(t["steps"][-1]), t["power"][-1],
                             max(t["power"]), status])  # fmt: skip
        for t in failed:
            writer.writerow([t["trial_id"], *(_plain(t["hyperparams"].get(n)) for n in names),
                             0, 0, "", "", f"failed: {t['error']}"])  # fmt: skip
    figure = plot_trials(trials, output / "trials.png", best_id=best["trial_id"])
    return TuneSummary(best_config=best_config, table=table, figure=figure,
                       best_hyperparams=best["hyperparams"], best_metric=best["power"][-1])  # fmt: skip


def _number(value: Any) -> Any:
    """``value``, or the float a string spells (YAML reads ``1e-4`` as a string)."""
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            return value
    return value


def _plain(value: Any) -> Any:
    """A YAML-ready value: numpy scalars as Python numbers."""
    return value.item() if hasattr(value, "item") else value


def plot_trials(trials: Sequence[Mapping[str, Any]], path: str | Path, best_id: str = "") -> Path:
    """Held-out mean load power against env steps of each trial; saved as PNG.

    Parameters
    ----------
    trials : sequence of mapping
        Each with ``trial_id``, ``steps`` [-] and ``power`` [W].
    path : str or Path
        Output PNG file.
    best_id : str
        Trial drawn bold.

    Returns
    -------
    Path
        The written file.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10, 4), layout="constrained")
    FigureCanvasAgg(fig)
    curves, finals = fig.subplots(1, 2)
    for i, trial in enumerate(trials):
        bold = trial["trial_id"] == best_id
        kw = {"lw": 2.5, "color": "k", "zorder": 3} if bold else {"lw": 1, "alpha": 0.7}
        curves.plot(trial["steps"], [p / 1e3 for p in trial["power"]], marker="o", ms=3,
                    label=f"{trial['trial_id']} (best)" if bold else None, **kw)  # fmt: skip
        finals.bar(i, trial["power"][-1] / 1e3, color="k" if bold else "tab:blue")
    curves.set_xlabel("env steps")
    curves.set_ylabel("held-out mean load power [kW]")
    curves.grid(alpha=0.3)
    if best_id:
        curves.legend(fontsize=8)
    finals.set_xticks(range(len(trials)), [str(t["trial_id"]) for t in trials], rotation=60,
                      fontsize=7)  # fmt: skip
    finals.set_ylabel("last held-out mean load power [kW]")
    finals.set_title("last report of each trial")
    path = Path(path)
    fig.savefig(path, dpi=110)
    return path
