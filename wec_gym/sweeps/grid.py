"""The grid of sea states: its axes, checked, and the dataset of results over it.

Every grid of this package (the sweep of the optimal constant load, the tables of the
table-driven controllers) is the product of a significant-wave-height axis ``Hs`` [m]
and a peak-period axis ``Tp`` [s]. :func:`sea_state_axis` checks one axis;
:func:`grid_dataset` lays rows keyed by ``(Hs, Tp)`` out as an :class:`xarray.Dataset`
over ``("Hs", "Tp")`` with units.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
import xarray as xr

__all__ = ["AXIS_ATTRS", "grid_dataset", "is_real", "sea_state_axis"]

#: Attributes of the two axes of every grid.
AXIS_ATTRS = {
    "Hs": {"units": "m", "long_name": "significant wave height"},
    "Tp": {"units": "s", "long_name": "peak period"},
}


def is_real(value: object) -> bool:
    """Whether ``value`` is a real number (Python or NumPy) that is not a bool."""
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(
        value, (bool, np.bool_)
    )


def sea_state_axis(name: str, values: object, quantity: str, unit: str) -> list[float]:
    """The values of one axis of a grid of sea states, checked, as floats.

    Parameters
    ----------
    name : str
        The axis, for the messages (``"Hs"``, ``"Tp"``).
    values : sequence of float
        The grid values: non-empty, each a real number, finite, > 0 and distinct.
    quantity : str
        What a value is, for the messages (``"significant wave height"``).
    unit : str
        The values' unit, for the messages (``"m"``, ``"s"``).

    Returns
    -------
    list of float
        The values, in the given order.

    Raises
    ------
    TypeError
        If ``values`` is not a sequence, or one of them not a real number.
    ValueError
        If ``values`` is empty, or one of them not finite and > 0, or repeated.
    """
    if isinstance(values, (str, bytes)) or not isinstance(values, Iterable):
        raise TypeError(f"{name} must be a sequence of {quantity}s > 0 {unit}; got {values!r}")
    items = list(values)
    if not items:
        raise ValueError(
            f"{name} must hold at least one {quantity} > 0 {unit}; got an empty grid {values!r}"
        )
    axis: list[float] = []
    for i, value in enumerate(items):
        if not is_real(value):
            raise TypeError(
                f"{name}[{i}] = {value!r} is not a {quantity}: every value of {name} must be "
                f"a real number, finite and > 0 {unit}"
            )
        if not (math.isfinite(value) and value > 0):
            raise ValueError(
                f"{name}[{i}] = {value!r} is not a {quantity}: every value of {name} must be "
                f"finite and > 0 {unit}"
            )
        if float(value) in axis:
            raise ValueError(
                f"{name}[{i}] = {value!r} repeats {name}[{axis.index(float(value))}]; the "
                f"values of {name} must be distinct"
            )
        axis.append(float(value))
    return axis


def grid_dataset(
    rows: Mapping[tuple[float, float], Mapping[str, Any]],
    Hs: Sequence[float],
    Tp: Sequence[float],
    variables: Mapping[str, tuple[str, str]],
    attrs: Mapping[str, Any],
) -> xr.Dataset:
    """The results of a grid of sea states as a dataset over ``(Hs, Tp)``, with units.

    Parameters
    ----------
    rows : mapping
        One row per sea state ``(Hs, Tp)`` of the grid, holding every variable.
    Hs, Tp : sequence of float
        The axes of the grid [m], [s] (as :func:`sea_state_axis` returns them).
    variables : mapping of str to (str, str)
        The variables, in order, each with its ``(units, long_name)``.
    attrs : mapping
        The dataset's attributes.

    Returns
    -------
    xarray.Dataset
        One variable per entry of ``variables`` over ``("Hs", "Tp")``, with ``units``
        and ``long_name``; coordinates ``Hs`` and ``Tp`` likewise.
    """
    data = {
        name: (
            ("Hs", "Tp"),
            np.array([[rows[(h, t)][name] for t in Tp] for h in Hs]),
            {"units": units, "long_name": long_name},
        )
        for name, (units, long_name) in variables.items()
    }
    coords = {
        "Hs": ("Hs", list(Hs), dict(AXIS_ATTRS["Hs"])),
        "Tp": ("Tp", list(Tp), dict(AXIS_ATTRS["Tp"])),
    }
    return xr.Dataset(data, coords=coords, attrs=dict(attrs))
