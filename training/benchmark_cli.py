"""``wec-gym benchmark``: the command line of :mod:`wec_gym.benchmark`.

``--quick`` (the default) scores the policies that ship with the package
(``wec_gym/data/policies``) and the baselines on the reduced suite and prints the
table. ``--full`` first retrains every shipped policy from scratch with the command
recorded in its ``config.json`` (``--skip-training`` evaluates the shipped ones
instead), then scores them on the full suite and rewrites the report (by default in
``docs/``), with the written interpretation kept in ``benchmark_reading.md`` beside it.
"""

from __future__ import annotations

import argparse
import json
import shlex
import sys
import time
from importlib import resources
from pathlib import Path

from wec_gym.cli import build_parser

from .cli import train_from_args

__all__ = ["add_arguments", "retrain_policies", "run", "shipped_policy_dirs"]


def shipped_policy_dirs() -> list[Path]:
    """Run directories of the policies that ship with the package, by name."""
    root = Path(str(resources.files("wec_gym") / "data" / "policies"))
    if not root.is_dir():
        return []
    return sorted(p for p in root.iterdir() if (p / "config.json").is_file())


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``wec-gym benchmark``."""
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--quick", action="store_true", help="the reduced suite (the default)")
    mode.add_argument(
        "--full", action="store_true",
        help="retrain the shipped policies from their recorded commands, then the full suite",
    )  # fmt: skip
    parser.add_argument(
        "--skip-training", action="store_true",
        help="with --full: evaluate the shipped policies instead of retraining them",
    )  # fmt: skip
    parser.add_argument(
        "--policies", type=Path, nargs="*", default=None, metavar="RUN_DIR",
        help="run directories of trained policies (default: the shipped ones)",
    )  # fmt: skip
    parser.add_argument(
        "--output", type=Path, default=None,
        help="folder of the report (default: docs for --full, none for --quick)",
    )  # fmt: skip
    parser.add_argument(
        "--switching", choices=("tuned", "fixed"), default=None,
        help="tune the switching heuristic per sea state (row switching-tuned), or use "
        "fixed resistances (switching-fixed) (default: fixed for --quick, tuned for --full)",
    )  # fmt: skip
    parser.add_argument(
        "--no-ceiling", action="store_true",
        help="leave out the clairvoyant preview reference and the gap-closed column",
    )  # fmt: skip
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bars")


def retrain_policies(policy_dirs: list[Path], runs: Path, progress: bool) -> list[Path]:
    """Train each policy again from scratch with the command its config records.

    The recorded command, ``wec-gym train ...``, is parsed by the ``wec-gym`` parser, so
    it is read exactly as the command line would read it; each run goes to
    ``runs/<policy name>`` (resumed if a checkpoint is there).
    """
    out = []
    for policy in policy_dirs:
        config = json.loads((policy / "config.json").read_text())
        command = config.get("command")
        if not command:
            raise ValueError(f"{policy / 'config.json'} records no command to retrain it with")
        run_dir = runs / policy.name
        print(f"retraining {policy.name}: {command} (into {run_dir})", file=sys.stderr)
        parsed = build_parser().parse_args(shlex.split(command)[1:])
        resume = (run_dir / "checkpoints" / "state.json").is_file()
        out.append(
            train_from_args(parsed, command, run_dir=run_dir, resume=resume, progress=progress)
        )
    return out


def run(args: argparse.Namespace) -> int:
    """Run ``wec-gym benchmark``; returns the exit status."""
    from agents.policies import load_policy
    from agents.suite import (
        PREVIEW_SETTINGS,
        QUICK_PREVIEW_SETTINGS,
        default_controllers,
        preview_name,
    )
    from wec_gym.benchmark import run as run_suite
    from wec_gym.benchmark import write_report

    full = bool(args.full)
    if args.skip_training and not full:
        raise ValueError("--skip-training applies to --full only")
    policy_dirs = shipped_policy_dirs() if args.policies is None else list(args.policies)
    for path in policy_dirs:
        if not (path / "config.json").is_file():
            raise ValueError(f"--policies: {str(path)!r} is not a run directory (no config.json)")
    output = args.output if args.output is not None else (Path("docs") if full else None)
    if output is not None:
        output.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    if full and not args.skip_training:
        policy_dirs = retrain_policies(
            policy_dirs, Path("runs") / "benchmark", not args.no_progress
        )
    policies = [load_policy(path, name=path.name) for path in policy_dirs]
    switching = args.switching or ("tuned" if full else "fixed")
    preview = None if args.no_ceiling else (PREVIEW_SETTINGS if full else QUICK_PREVIEW_SETTINGS)
    controllers = default_controllers(policies, switching=switching, preview=preview)
    result = run_suite(
        controllers, "full" if full else "quick", progress=not args.no_progress,
        ceiling=None if preview is None else preview_name(preview),
    )  # fmt: skip
    print(result.table())
    if output is not None:
        reading_file = output / "benchmark_reading.md"
        reading = reading_file.read_text() if reading_file.is_file() else None
        files = write_report(result, output, reading=reading)
        print(f"report written to {files['markdown']}")
    print(f"wall time {time.perf_counter() - start:.0f} s", file=sys.stderr)
    return 0
