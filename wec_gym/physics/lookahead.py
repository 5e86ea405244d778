"""Look-ahead on copies of the plant: the best resistance plan over a horizon.

A clairvoyant reference controller knows the whole future wave; at each control interval
it asks which sequence of resistances, one per interval of the coming horizon, delivers
the most load energy, and applies the first. :func:`refine_plan` answers that question
approximately, in one compiled call, on copies of a :class:`PlantState`: the real
coupled model (mechanics, radiation memory, generator, cable, bridge, load) run forward
by :func:`~wec_gym.physics.kernel.wave_to_wire_run`, never a linearisation.

The search is coordinate descent on a plan of one resistance per interval: for each
interval in turn, every candidate resistance replaces the plan's value there, the plant
runs from that interval's start to the horizon's end, and the candidate that delivers
the most load energy stays (ties keep the plan's value). The states at the starts of the
intervals are kept, so that a change at interval ``j`` costs only the simulation from
``j`` on. :func:`refine_plan_reference` is the same search through the plain-Python twin
of the kernel, for tests.
"""

from __future__ import annotations

import types
from collections.abc import Callable
from typing import Any

import numba as nb
import numpy as np

from .kernel import wave_to_wire_run
from .kernel_interface import (
    LOAD_ENERGY,
    N_SERIES,
    N_WORK,
    PlantState,
    PrescribedMotionTable,
    Recording,
)
from .kernel_reference import wave_to_wire_run_reference

__all__ = ["refine_plan", "refine_plan_reference"]


@nb.njit(cache=True)
def _refine_plan(
    state, model, excitation, step0, dt, steps_per_interval, plan, candidates, sweeps
):  # pragma: no cover - compiled; the twin runs the same source in Python
    n_intervals = plan.shape[0]
    n = steps_per_interval
    n_mech = state.mechanical.shape[0]
    n_elec = state.electrical.shape[0]
    # plant state at the start of each interval of the current plan, and at the end
    starts_mech = np.empty((n_intervals + 1, n_mech))
    starts_elec = np.empty((n_intervals + 1, n_elec))
    starts_work = np.empty((n_intervals + 1, N_WORK))
    starts_mech[0] = state.mechanical
    starts_elec[0] = state.electrical
    starts_work[0] = state.work
    trial = PlantState(np.empty(n_mech), np.empty(n_elec), np.empty(N_WORK))
    no_motion = np.zeros(0)
    motion = PrescribedMotionTable(no_motion, no_motion)
    record = Recording(n, 0, np.empty((1, N_SERIES)), np.empty((1, N_WORK)), np.zeros(1))
    resistance = np.empty(1)
    energy0 = state.work[LOAD_ENERGY]

    def load(j):
        trial.mechanical[:] = starts_mech[j]
        trial.electrical[:] = starts_elec[j]
        trial.work[:] = starts_work[j]

    def keep(j):
        starts_mech[j] = trial.mechanical
        starts_elec[j] = trial.electrical
        starts_work[j] = trial.work

    def interval(j, r):
        resistance[0] = r
        wave_to_wire_run(
            trial, model, excitation, motion, step0 + j * n, dt, n, resistance, record
        )

    load(0)
    for j in range(n_intervals):
        interval(j, plan[j])
        keep(j + 1)
    best = starts_work[n_intervals, LOAD_ENERGY] - energy0
    for _ in range(sweeps):
        for j in range(n_intervals):
            choice = plan[j]
            for c in range(candidates.shape[0]):
                r = candidates[c]
                if r == plan[j]:
                    continue
                load(j)
                interval(j, r)
                for k in range(j + 1, n_intervals):
                    interval(k, plan[k])
                energy = trial.work[LOAD_ENERGY] - energy0
                if energy > best:
                    best, choice = energy, r
            if choice != plan[j]:
                plan[j] = choice
                load(j)
                for k in range(j, n_intervals):
                    interval(k, plan[k])
                    keep(k + 1)
    return best


def refine_plan(
    state: PlantState,
    model: Any,
    excitation: Any,
    step0: int,
    dt: float,
    steps_per_interval: int,
    plan: np.ndarray,
    candidates: np.ndarray,
    sweeps: int,
) -> float:
    """Improve a resistance plan by coordinate descent on copies of the plant.

    Parameters
    ----------
    state : PlantState
        The plant now; only read.
    model : PlantModel
        Mechanics, radiation memory and PTO.
    excitation : SignalTable
        Excitation force [N], tabulated to at least
        ``(step0 + steps_per_interval * len(plan) + 1) * dt``.
    step0 : int
        Index of the current step of length ``dt``: the time now is ``step0 * dt`` [s].
    dt : float
        Step of the look-ahead [s].
    steps_per_interval : int
        Steps of ``dt`` per control interval.
    plan : ndarray, shape (n_intervals,)
        One resistance per coming interval [ohm]; improved in place.
    candidates : ndarray, shape (n_candidates,)
        Resistances tried at every interval [ohm].
    sweeps : int
        Passes of coordinate descent over the plan.

    Returns
    -------
    float
        Load energy of the returned plan over the horizon [J].
    """
    energy = _refine_plan(
        state, model, excitation, int(step0), float(dt), int(steps_per_interval), plan,
        candidates, int(sweeps),
    )  # fmt: skip
    return float(energy)


def _with_reference_kernel(function: Callable[..., float]) -> Callable[..., float]:
    """``function``'s Python source with the kernel's plain-Python twin in its globals."""
    namespace = dict(function.__globals__, wave_to_wire_run=wave_to_wire_run_reference)
    return types.FunctionType(function.__code__, namespace, function.__name__)


#: The same search, the same source run as plain Python through the kernel's twin
#: (:func:`~wec_gym.physics.kernel_reference.wave_to_wire_run_reference`): slow, for tests.
refine_plan_reference = _with_reference_kernel(_refine_plan.py_func)
