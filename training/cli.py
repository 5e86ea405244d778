"""``wec-gym train``: the command line of :func:`training.train.train`."""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

__all__ = ["add_arguments", "default_run_dir", "run", "train_from_args"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``wec-gym train``."""
    from .train import ALGORITHMS, DEFAULT_EVAL_SEEDS

    parser.add_argument("--algo", choices=ALGORITHMS, required=True, help="algorithm")
    parser.add_argument(
        "--env", default="wec_gym/WaveToWire-v0",
        help="env id (wec_gym/WaveToWire-v0: one sea state; wec_gym/WaveToWireScatter-v0: "
        "the generalist's scatter)",
    )  # fmt: skip
    parser.add_argument(
        "-conf", "--conf-file", type=Path, default=None,
        help="hyperparameter YAML in rl-baselines3-zoo's format "
        "(default: training/hyperparams/<algo>.yml)",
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
    parser.add_argument("--seed", type=int, default=0, help="seed of the run")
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
        help="run directory (default: runs/<algo>-<env>-seed<seed>)",
    )  # fmt: skip
    parser.add_argument("--resume", action="store_true", help="continue the run in --run-dir")
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar")


def default_run_dir(args: argparse.Namespace) -> Path:
    """``--run-dir``, or ``runs/<algo>-<env>-seed<seed>``."""
    if args.run_dir is not None:
        return Path(args.run_dir)
    return Path("runs") / f"{args.algo}-{args.env.split('/')[-1]}-seed{args.seed}"


def train_from_args(
    args: argparse.Namespace, command: str, *, run_dir: Path | None = None,
    resume: bool | None = None, progress: bool | None = None,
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
    """
    from .train import parse_overrides, train

    return train(
        args.algo, args.env, run_dir=default_run_dir(args) if run_dir is None else run_dir,
        hyperparams_file=args.conf_file, overrides=parse_overrides(args.set, "--set"),
        env_kwargs=parse_overrides(args.env_kwargs, "--env-kwargs"),
        total_timesteps=args.timesteps, seed=args.seed, eval_seeds=args.eval_seeds,
        eval_freq=args.eval_freq, checkpoint_freq=args.checkpoint_freq,
        resume=args.resume if resume is None else resume,
        progress=(not args.no_progress) if progress is None else progress, command=command,
    )  # fmt: skip


def run(args: argparse.Namespace) -> int:
    """Run ``wec-gym train``; returns the exit status."""
    run_dir = default_run_dir(args)
    try:
        out = train_from_args(args, shlex.join(["wec-gym", *sys.argv[1:]]))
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
