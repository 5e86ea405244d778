"""``wec-gym train`` and ``wec-gym tune``: the command lines of :func:`training.train.train`
and :func:`training.ray_runs.tune_hyperparameters`.

``wec-gym train`` makes one run per algorithm, hyperparameter file and seed given
(``--algo ppo sac -conf a.yml b.yml --seeds 0-7``), one after the other, or at once as
Ray Tune trials with ``--ray ADDRESS``. Ray is imported only with ``--ray`` and by
``wec-gym tune``.
"""

from __future__ import annotations

import argparse
import itertools
import shlex
import sys
from pathlib import Path
from typing import Any

__all__ = [
    "add_arguments",
    "add_tune_arguments",
    "default_run_dir",
    "parse_seeds",
    "run",
    "run_specs",
    "run_tune",
    "train_from_args",
]

_RAY_HELP = (
    "Ray cluster: 'local' (Ray in this process), 'auto' (the cluster running on this "
    "machine) or HOST:PORT of a head node (needs the distributed extra)"
)


def parse_seeds(text: str) -> list[int]:
    """``"3"`` -> ``[3]``, ``"0-7"`` -> ``[0, 1, ..., 7]`` (both ends included)."""
    first, sep, last = text.partition("-")
    try:
        low = int(first)
        high = int(last) if sep else low
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"must be a seed N or a range N-M of seeds (integers >= 0); got {text!r}"
        ) from None
    if low < 0 or high < low:
        raise argparse.ArgumentTypeError(
            f"must be a seed N >= 0 or a range N-M with 0 <= N <= M; got {text!r}"
        )
    return list(range(low, high + 1))


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``wec-gym train``."""
    from .train import ALGORITHMS, DEFAULT_EVAL_SEEDS, VEC_ENVS

    parser.add_argument(
        "--algo", choices=ALGORITHMS, nargs="+", required=True,
        help="algorithm; several make one run each",
    )  # fmt: skip
    parser.add_argument(
        "--env", default="wec_gym/WaveToWire-v1",
        help="env id (wec_gym/WaveToWire-v1: one sea state; wec_gym/WaveToWireScatter-v1: "
        "the generalist's scatter)",
    )  # fmt: skip
    parser.add_argument(
        "-conf", "--conf-file", type=Path, nargs="+", default=None,
        help="hyperparameter YAML in rl-baselines3-zoo's format "
        "(default: training/hyperparams/<algo>.yml); several make one run each",
    )  # fmt: skip
    parser.add_argument(
        "--set", nargs="*", default=[], metavar="KEY=VALUE",
        help="override hyperparameters, e.g. --set gamma=0.95 n_envs=4",
    )  # fmt: skip
    parser.add_argument(
        "--env-kwargs", nargs="*", default=[], metavar="KEY=VALUE",
        help="env arguments, e.g. --env-kwargs ctrl_dt=0.5 "
        "'observations=[eta, velocity, position]'",
    )  # fmt: skip
    parser.add_argument(
        "--timesteps", type=int, default=None, help="env steps (default: the file's)"
    )
    parser.add_argument(
        "--vec-env", choices=VEC_ENVS, default=VEC_ENVS[0],
        help="batched: all training envs stepped in one compiled call (default); dummy: "
        "stable-baselines3's DummyVecEnv of single envs (the same numbers, slower)",
    )  # fmt: skip
    parser.add_argument(
        "--torch-threads", type=int, default=1,
        help="torch threads of the learner (1 is as fast or faster on two cores)",
    )  # fmt: skip
    seeds = parser.add_mutually_exclusive_group()
    seeds.add_argument("--seed", type=int, default=0, help="seed of the run")
    seeds.add_argument(
        "--seeds", type=parse_seeds, nargs="+", default=None, metavar="N|N-M",
        help="several seeds, one run each, e.g. --seeds 0-7 or --seeds 0 3 5-6",
    )  # fmt: skip
    parser.add_argument(
        "--eval-seeds", type=int, nargs="+", default=list(DEFAULT_EVAL_SEEDS),
        help="held-out wave seeds of the evaluations during training",
    )  # fmt: skip
    parser.add_argument(
        "--eval-freq", type=int, default=20_000, help="env steps between evaluations"
    )
    parser.add_argument(
        "--checkpoint-freq", type=int, default=20_000, help="env steps between checkpoints"
    )
    parser.add_argument(
        "--run-dir", type=Path, default=None,
        help="run directory (default: runs/<algo>-<env>-seed<seed>); with several runs, the "
        "folder of their run directories",
    )  # fmt: skip
    parser.add_argument("--resume", action="store_true", help="continue the run in --run-dir")
    parser.add_argument("--ray", default=None, metavar="ADDRESS",
                        help=f"run every run as a Ray Tune trial at once; {_RAY_HELP}")  # fmt: skip
    parser.add_argument(
        "--max-failures", type=int, default=2,
        help="with --ray: restarts of a failed trial from its last checkpoint",
    )  # fmt: skip
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar")


def add_tune_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``wec-gym tune``."""
    from .train import ALGORITHMS, DEFAULT_EVAL_SEEDS

    parser.add_argument("--algo", choices=ALGORITHMS, required=True, help="algorithm")
    parser.add_argument("--env", default="wec_gym/WaveToWire-v1", help="env id")
    parser.add_argument(
        "-conf", "--conf-file", type=Path, default=None,
        help="base hyperparameter YAML (default: training/hyperparams/<algo>.yml)",
    )  # fmt: skip
    parser.add_argument(
        "--set", nargs="*", default=[], metavar="KEY=VALUE",
        help="hyperparameters fixed for every trial, e.g. --set n_envs=2 n_steps=64",
    )  # fmt: skip
    parser.add_argument("--env-kwargs", nargs="*", default=[], metavar="KEY=VALUE",
                        help="env arguments of every trial")  # fmt: skip
    parser.add_argument(
        "--space", nargs="*", default=[], metavar="KEY=[DIST, ...]",
        help="search space, e.g. 'learning_rate=[loguniform, 1e-4, 1e-3]' "
        "'n_steps=[choice, 64, 128]' (uniform, loguniform, randint, choice; default: a "
        "space per algorithm)",
    )  # fmt: skip
    parser.add_argument("--samples", type=int, default=8, help="trials")
    parser.add_argument("--timesteps", type=int, default=20_000,
                        help="env steps of a trial that runs to the end")  # fmt: skip
    parser.add_argument(
        "--eval-seeds", type=int, nargs="+", default=list(DEFAULT_EVAL_SEEDS),
        help="held-out wave seeds of the evaluations (the metric)",
    )  # fmt: skip
    parser.add_argument("--eval-freq", type=int, default=5_000,
                        help="env steps between evaluations (ASHA's rungs)")  # fmt: skip
    parser.add_argument("--grace-period", type=int, default=1,
                        help="evaluations before ASHA may stop a trial")  # fmt: skip
    parser.add_argument("--seed", type=int, default=0, help="seed of the search and the trials")
    parser.add_argument("--max-concurrent", type=int, default=None,
                        help="trials at once (default: one per core of the cluster)")  # fmt: skip
    parser.add_argument("--ray", default="local", metavar="ADDRESS", help=_RAY_HELP)
    parser.add_argument(
        "--output", type=Path, default=None,
        help="folder of best.yml, trials.csv, trials.png and the trials "
        "(default: runs/tune-<algo>-<env>)",
    )  # fmt: skip
    parser.add_argument("--no-progress", action="store_true", help="hide Tune's trial table")


def _env_name(env_id: str) -> str:
    return env_id.split("/")[-1]


def default_run_dir(args: argparse.Namespace) -> Path:
    """``--run-dir``, or ``runs/<algo>-<env>-seed<seed>``, of a command of one run."""
    (spec,) = run_specs(args)[:1]
    return Path(spec["run_dir"])


def _seeds(args: argparse.Namespace) -> list[int]:
    if getattr(args, "seeds", None) is None:
        return [int(args.seed)]
    seeds = [seed for group in args.seeds for seed in group]
    repeated = sorted({s for s in seeds if seeds.count(s) > 1})
    if repeated:
        raise ValueError(f"--seeds repeats the seeds {repeated}; each seed must appear once")
    return seeds


def _listed(value: Any) -> list[Any]:
    """An option that takes one or several values, as a list (``None`` as ``[None]``)."""
    if value is None:
        return [None]
    return list(value) if isinstance(value, list | tuple) else [value]


def run_specs(args: argparse.Namespace) -> list[dict[str, Any]]:
    """The runs of a ``wec-gym train`` command: one per algorithm, file and seed.

    Returns
    -------
    list of dict
        ``algo``, ``hyperparams_file``, ``seed``, ``run_dir`` and ``command``: the
        ``wec-gym train`` command of that run alone (None for a command of one run,
        which records its own command line).
    """
    algos, files, seeds = _listed(args.algo), _listed(args.conf_file), _seeds(args)
    for flag, values in (("--algo", algos), ("-conf", [str(f) for f in files])):
        if len(set(values)) != len(values):
            raise ValueError(f"{flag} repeats a value; got {' '.join(values)}")
    stems = [None if f is None else Path(f).stem for f in files]
    if len(files) > 1 and len(set(stems)) != len(stems):
        raise ValueError(
            f"-conf files must have distinct names (they name the run directories); got "
            f"{' '.join(str(f) for f in files)}"
        )
    combos = list(itertools.product(algos, zip(files, stems, strict=True), seeds))
    single = len(combos) == 1
    specs = []
    for algo, (conf, stem), seed in combos:
        name = f"{algo}-{_env_name(args.env)}" + (f"-{stem}" if len(files) > 1 else "")
        name += f"-seed{seed}"
        if single:
            run_dir = Path(args.run_dir) if args.run_dir is not None else Path("runs") / name
        else:
            run_dir = (Path("runs") if args.run_dir is None else Path(args.run_dir)) / name
        spec = {"algo": algo, "hyperparams_file": conf, "seed": int(seed), "run_dir": run_dir}
        spec["command"] = None if single else _run_command(args, spec)
        specs.append(spec)
    return specs


def _run_command(args: argparse.Namespace, spec: dict[str, Any]) -> str:
    """The ``wec-gym train`` command of one run of a command of several."""
    words = ["wec-gym", "train", "--algo", spec["algo"], "--env", args.env]
    if spec["hyperparams_file"] is not None:
        words += ["-conf", str(spec["hyperparams_file"])]
    if args.set:
        words += ["--set", *args.set]
    if args.env_kwargs:
        words += ["--env-kwargs", *args.env_kwargs]
    if args.timesteps is not None:
        words += ["--timesteps", str(args.timesteps)]
    words += ["--seed", str(spec["seed"]), "--eval-seeds", *map(str, args.eval_seeds),
              "--eval-freq", str(args.eval_freq), "--checkpoint-freq",
              str(args.checkpoint_freq), "--run-dir", str(spec["run_dir"])]  # fmt: skip
    if args.no_progress:
        words.append("--no-progress")
    return shlex.join(words)


def train_from_args(
    args: argparse.Namespace, command: str | None, *, run_dir: Path | None = None,
    resume: bool | None = None, progress: bool | None = None,
    spec: dict[str, Any] | None = None,
) -> Path:  # fmt: skip
    """Run :func:`training.train.train` with the options of ``wec-gym train``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed ``wec-gym train`` options.
    command : str
        The command line, recorded in the run's ``config.json``.
    run_dir, resume, progress : optional
        Replace ``--run-dir``, ``--resume`` and ``--no-progress``.
    spec : dict, optional
        One of :func:`run_specs`; needed when the options name several runs.
    """
    from .train import parse_overrides, train

    if spec is None:
        specs = run_specs(args)
        if len(specs) != 1:
            raise ValueError(f"the options name {len(specs)} runs; pass spec= for one of them")
        spec = specs[0]
    return train(
        spec["algo"], args.env, run_dir=spec["run_dir"] if run_dir is None else run_dir,
        hyperparams_file=spec["hyperparams_file"], overrides=parse_overrides(args.set, "--set"),
        env_kwargs=parse_overrides(args.env_kwargs, "--env-kwargs"),
        total_timesteps=args.timesteps, seed=spec["seed"], eval_seeds=args.eval_seeds,
        eval_freq=args.eval_freq, checkpoint_freq=args.checkpoint_freq,
        resume=args.resume if resume is None else resume,
        progress=(not args.no_progress) if progress is None else progress, command=command,
        vec_env=args.vec_env, torch_threads=args.torch_threads,
    )  # fmt: skip


def _check_run_dirs(specs: list[dict[str, Any]], resume: bool) -> None:
    """Before any run starts: FileExistsError / FileNotFoundError as train() would raise."""
    for spec in specs:
        run_dir = Path(spec["run_dir"])
        if resume and not (run_dir / "checkpoints" / "state.json").is_file():
            raise FileNotFoundError(f"--resume: {str(run_dir)!r} has no checkpoint to resume from")
        if not resume and run_dir.exists() and any(run_dir.iterdir()):
            raise FileExistsError(
                f"run directory {str(run_dir)!r} is not empty: pass --resume to continue it, "
                "or another --run-dir"
            )


def run(args: argparse.Namespace) -> int:
    """Run ``wec-gym train``; returns the exit status."""
    specs = run_specs(args)
    if args.ray is not None:
        return _run_on_ray(args, specs)
    command = shlex.join(["wec-gym", *sys.argv[1:]])
    if len(specs) > 1:
        try:
            _check_run_dirs(specs, args.resume)
        except (FileExistsError, FileNotFoundError) as error:
            print(f"wec-gym: error: {error}", file=sys.stderr)
            return 2
    for spec in specs:
        run_dir = Path(spec["run_dir"])
        try:
            out = train_from_args(args, spec["command"] or command, spec=spec)
        except KeyboardInterrupt:
            print(
                f"wec-gym: interrupted; the checkpoint in {run_dir}/checkpoints is saved: run "
                "the same command with --resume to continue",
                file=sys.stderr,
            )
            return 130
        except FileExistsError as error:
            print(f"wec-gym: error: {error}", file=sys.stderr)
            return 2
        print(f"run written to {out}")
    return 0


def _run_on_ray(args: argparse.Namespace, specs: list[dict[str, Any]]) -> int:
    """``wec-gym train --ray ADDRESS``: every run a Ray Tune trial."""
    from wec_gym.distributed import check_address, init_ray, require_ray

    from .ray_runs import train_on_ray
    from .train import parse_overrides

    check_address(args.ray)
    ray = require_ray()
    if args.max_failures < 0:
        raise ValueError(f"--max-failures must be >= 0; got {args.max_failures}")
    overrides = parse_overrides(args.set, "--set")
    env_kwargs = parse_overrides(args.env_kwargs, "--env-kwargs")
    try:
        _check_run_dirs(specs, args.resume)
    except (FileExistsError, FileNotFoundError) as error:
        print(f"wec-gym: error: {error}", file=sys.stderr)
        return 2
    for spec in specs:
        spec["command"] = _run_command(args, spec)
    root = Path(specs[0]["run_dir"]).parent if len(specs) == 1 else (
        Path("runs") if args.run_dir is None else Path(args.run_dir))  # fmt: skip
    connected = init_ray(args.ray)
    try:
        dirs = train_on_ray(
            specs, args.env, storage_path=root / "tune", overrides=overrides,
            env_kwargs=env_kwargs, total_timesteps=args.timesteps, eval_seeds=args.eval_seeds,
            eval_freq=args.eval_freq, checkpoint_freq=args.checkpoint_freq, resume=args.resume,
            max_failures=args.max_failures, progress=not args.no_progress,
        )  # fmt: skip
    except KeyboardInterrupt:
        print(
            "wec-gym: interrupted; each run's last checkpoint is in its checkpoints/ folder: "
            "run the same command with --resume to continue",
            file=sys.stderr,
        )
        return 130
    except RuntimeError as error:
        print(f"wec-gym: error: {error}", file=sys.stderr)
        return 1
    finally:
        if connected:
            ray.shutdown()
    for out in dirs:
        print(f"run written to {out}")
    return 0


def run_tune(args: argparse.Namespace) -> int:
    """Run ``wec-gym tune``; returns the exit status."""
    from wec_gym.distributed import check_address, init_ray, require_ray

    from .ray_runs import tune_hyperparameters
    from .train import parse_overrides

    check_address(args.ray)
    ray = require_ray()
    output = args.output or Path("runs") / f"tune-{args.algo}-{_env_name(args.env)}"
    for name in ("best.yml", "tune"):
        if (output / name).exists():
            raise ValueError(
                f"--output {str(output)!r} holds an earlier search ({name}); pass another "
                "--output or delete it"
            )
    space = parse_overrides(args.space, "--space") or None
    overrides = parse_overrides(args.set, "--set")
    env_kwargs = parse_overrides(args.env_kwargs, "--env-kwargs")
    connected = init_ray(args.ray)
    try:
        summary = tune_hyperparameters(
            args.algo, args.env, output=output, space=space, hyperparams_file=args.conf_file,
            overrides=overrides, env_kwargs=env_kwargs, samples=args.samples,
            total_timesteps=args.timesteps, eval_seeds=args.eval_seeds,
            eval_freq=args.eval_freq, grace_period=args.grace_period, seed=args.seed,
            max_concurrent=args.max_concurrent, progress=not args.no_progress,
        )  # fmt: skip
    except RuntimeError as error:
        print(f"wec-gym: error: {error}", file=sys.stderr)
        return 1
    finally:
        if connected:
            ray.shutdown()
    best = ", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}"
                     for k, v in summary["best_hyperparams"].items())  # fmt: skip
    print(f"best of {args.samples} trials: {best}: held-out mean load power "
          f"{summary['best_metric'] / 1e3:.3f} kW")  # fmt: skip
    print(f"best config {summary['best_config']} (wec-gym train --algo {args.algo} "
          f"-conf {summary['best_config']}); table {summary['table']}; figure {summary['figure']}")  # fmt: skip
    return 0
