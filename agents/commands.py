"""The subcommands that ``agents`` adds to ``wec-gym``: ``wave-by-wave-table`` and
``dataset``.

Each is an entry point of the ``wec_gym.commands`` group (see :mod:`wec_gym.cli`): it adds
its subparser and the handler that runs it.
"""

from __future__ import annotations

import argparse
import shlex
import sys

from . import datasets
from .wave_by_wave_table import TABLE_COMMAND_DESCRIPTION, add_arguments
from .wave_by_wave_table import run as run_table

__all__ = ["add_dataset_command", "add_wave_by_wave_table_command"]


def add_wave_by_wave_table_command(commands: argparse._SubParsersAction) -> None:
    """``wec-gym wave-by-wave-table``: the tuned law over a grid (see :mod:`agents.wave_by_wave`)."""
    parser = commands.add_parser(
        "wave-by-wave-table",
        help="tune the wave-by-wave resistor law over a grid of sea states (netCDF)",
        description=TABLE_COMMAND_DESCRIPTION,
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    add_arguments(parser)
    parser.set_defaults(handler=_run)


def _run(args: argparse.Namespace) -> int:
    """Run the table with the command line recorded in its provenance."""
    return run_table(args, shlex.join(["wec-gym", *sys.argv[1:]]))


def add_dataset_command(commands: argparse._SubParsersAction) -> None:
    """``wec-gym dataset``: a controller's episodes as a Minari dataset (see :mod:`agents.datasets`)."""
    parser = commands.add_parser(
        "dataset",
        help="record a controller's episodes on the training scatter as a Minari dataset",
        description=datasets.DATASET_COMMAND_DESCRIPTION,
    )
    datasets.add_arguments(parser)
    parser.set_defaults(handler=_run_dataset, interrupted_note=" (no dataset was written)")


def _run_dataset(args: argparse.Namespace) -> int:
    """Write the dataset; its metadata records the command line that ``args`` stand for."""
    return datasets.run(args)
