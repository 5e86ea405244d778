"""``wec-gym benchmark``: the command line of :mod:`wec_gym.benchmark`."""

from __future__ import annotations

import argparse
from pathlib import Path

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``wec-gym benchmark``."""
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--quick", action="store_true", help="the reduced suite (default)")
    mode.add_argument("--full", action="store_true", help="the full suite")


def run(args: argparse.Namespace) -> int:
    """Run ``wec-gym benchmark``; returns the exit status."""
    raise NotImplementedError(Path)
