"""``wec-gym reproduce``: the seed study's cases, written as a page with figures."""

from __future__ import annotations

import argparse
from pathlib import Path

from .argument_types import positive
from .options import check_writable

__all__ = ["add_command", "run"]


def add_command(commands: argparse._SubParsersAction) -> None:
    """Add ``reproduce`` to the subcommands ``commands``."""
    rep = commands.add_parser(
        "reproduce",
        help="run the seed study's cases and write docs/seed_reproduction.md with figures",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    rep.add_argument("--output-dir", type=Path, default=Path("docs"), help="folder of the page")
    rep.add_argument("--duration", type=positive, default=300.0, help="regular-wave run [s]")
    rep.add_argument("--irregular-duration", type=positive, default=1200.0,
                     help="irregular-wave run [s]")  # fmt: skip
    rep.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    rep.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Run ``wec-gym reproduce``; returns the exit status."""
    from ..physics.checks import steps_per_interval
    from ..reproduction import reproduce_seed_study

    check_writable("--output-dir", args.output_dir)
    # the page's runs record every 0.01 s (regular) and 0.005 s (irregular) and average
    # the irregular run after its first 100 s
    steps_per_interval("--duration", args.duration, "its record interval", 0.01)
    steps_per_interval("--irregular-duration", args.irregular_duration,
                       "its record interval", 0.005)  # fmt: skip
    if not args.irregular_duration > 100.0 + 0.005:
        raise ValueError(
            "--irregular-duration must be > 100 s (the power is averaged after the first "
            f"100 s); got {args.irregular_duration:g} s"
        )
    page = reproduce_seed_study(
        args.output_dir, args.duration, args.irregular_duration, not args.no_progress
    )
    print(f"seed-study reproduction written to {page}")
    return 0
