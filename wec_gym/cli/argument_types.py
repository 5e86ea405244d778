"""Argument types of the ``wec-gym`` options, shared by every subcommand.

Each type turns the text of one option into its value or raises
:class:`argparse.ArgumentTypeError` with the allowed range, which argparse reports as
``argument --name: must be ...`` and exit status 2. The application packages that add
subcommands (``training``, ``agents``) use them too.
"""

from __future__ import annotations

import argparse

import numpy as np

from ..optimize import MIN_TOLERANCE

__all__ = [
    "integer",
    "non_negative",
    "number",
    "positive",
    "seed",
    "tolerance",
    "workers",
]


def number(text: str) -> float:
    """Any float, ``inf`` and ``nan`` included."""
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number; got {text!r}") from None


def positive(text: str) -> float:
    """A finite float > 0."""
    value = number(text)
    if not (np.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0; got {text}")
    return value


def non_negative(text: str) -> float:
    """A finite float >= 0."""
    value = number(text)
    if not (np.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0; got {text}")
    return value


def tolerance(text: str) -> float:
    """A relative tolerance in ``[MIN_TOLERANCE, 1)`` (the golden-section search's)."""
    value = number(text)
    if not (np.isfinite(value) and MIN_TOLERANCE <= value < 1):
        raise argparse.ArgumentTypeError(
            f"must be a relative tolerance in [{MIN_TOLERANCE:g}, 1); got {text}"
        )
    return value


def integer(text: str) -> int:
    """Any int."""
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer; got {text!r}") from None


def seed(text: str) -> int:
    """A random seed, an int >= 0."""
    value = integer(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be a seed, an integer >= 0; got {text}")
    return value


def workers(text: str) -> int:
    """A number of worker processes, an int >= 1."""
    value = integer(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a number of processes >= 1; got {text}")
    return value
