"""Tabulated time signals: sums of harmonics sampled once, evaluated anywhere.

A wave record is a sum of a few hundred harmonics. Evaluating that sum at every
Runge-Kutta stage of a 1 ms simulation would cost far more than the simulation itself,
so each signal is sampled once on a coarse grid of step ``h`` together with its exact
time derivative, and evaluated in between by cubic Hermite interpolation. With the
value and slope exact at the nodes the interpolation error of a harmonic of angular
frequency omega is at most ``(omega h)**4 / 384`` of its amplitude; :func:`table_step`
chooses ``h`` so that this is below about 1e-5 for the highest component.

Convention: a harmonic with complex amplitude ``c`` and angular frequency ``omega``
contributes ``Re(c * exp(+i omega t))``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numba as nb
import numpy as np
from numpy.typing import ArrayLike, NDArray

from .kernel_interface import SignalTable

__all__ = [
    "HermiteTable",
    "cosine_ramp",
    "harmonic_sum",
    "table_step",
    "tabulate_harmonics",
]

FloatArray = NDArray[np.float64]

#: Samples between exact re-evaluations of the phasors in the recurrence.
_RESYNC_INTERVAL = 256


def table_step(omega_max: float, max_step: float = 0.05) -> float:
    """Node spacing of a Hermite table for harmonics up to ``omega_max``.

    Parameters
    ----------
    omega_max : float
        Highest angular frequency in the signal [rad/s].
    max_step : float
        Upper bound on the spacing [s].

    Returns
    -------
    float
        Spacing ``min(max_step, 0.2 / omega_max)`` [s]: relative interpolation error
        below ``0.2**4 / 384 = 4.2e-6`` for the highest harmonic.
    """
    return min(max_step, 0.2 / max(omega_max, 1e-12))


def harmonic_sum(
    omega: ArrayLike, amplitude: ArrayLike, t: ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """Value and time derivative of ``sum_i Re(c_i exp(i omega_i t))``, evaluated directly.

    The plain reference for :func:`tabulate_harmonics`; O(len(t) * len(omega)).

    Parameters
    ----------
    omega : array_like
        Angular frequencies [rad/s].
    amplitude : array_like
        Complex amplitudes ``c_i`` [signal unit].
    t : array_like
        Times [s].

    Returns
    -------
    value, derivative : ndarray
        Signal [signal unit] and its time derivative [signal unit / s] at ``t``.
    """
    w = np.asarray(omega, dtype=float)
    c = np.asarray(amplitude, dtype=complex)
    tt = np.atleast_1d(np.asarray(t, dtype=float))
    phasor = np.exp(1j * np.outer(tt, w))
    value = (phasor @ c).real
    derivative = (phasor @ (1j * w * c)).real
    return value, derivative


@nb.njit(cache=True)
def _tabulate_kernel(omega, amp_re, amp_im, t0, h, n, value, slope):  # pragma: no cover - jit
    m = omega.shape[0]
    p_re = np.empty(m)
    p_im = np.empty(m)
    r_re = np.cos(omega * h)
    r_im = np.sin(omega * h)
    for k in range(n):
        if k % _RESYNC_INTERVAL == 0:
            tk = t0 + k * h
            for i in range(m):
                p_re[i] = np.cos(omega[i] * tk)
                p_im[i] = np.sin(omega[i] * tk)
        v = 0.0
        s = 0.0
        for i in range(m):
            # c * p = (a_re p_re - a_im p_im) + i (...); Re(i w c p) = -w Im(c p)
            cp_re = amp_re[i] * p_re[i] - amp_im[i] * p_im[i]
            cp_im = amp_re[i] * p_im[i] + amp_im[i] * p_re[i]
            v += cp_re
            s -= omega[i] * cp_im
            # advance the phasor by one node: p <- p * exp(i w h)
            q_re = p_re[i] * r_re[i] - p_im[i] * r_im[i]
            p_im[i] = p_re[i] * r_im[i] + p_im[i] * r_re[i]
            p_re[i] = q_re
        value[k] = v
        slope[k] = s


def tabulate_harmonics(
    omega: ArrayLike, amplitude: ArrayLike, t0: float, h: float, n: int
) -> tuple[FloatArray, FloatArray]:
    """Sample ``sum_i Re(c_i exp(i omega_i t))`` and its derivative at ``t0 + k h``.

    A numba kernel advancing each phasor by a complex rotation per node, re-evaluated
    exactly every 256 nodes so that round-off cannot accumulate; agrees with
    :func:`harmonic_sum` to about 1e-13 relative.

    Parameters
    ----------
    omega : array_like
        Angular frequencies [rad/s].
    amplitude : array_like
        Complex amplitudes [signal unit].
    t0 : float
        Time of the first node [s].
    h : float
        Node spacing [s].
    n : int
        Number of nodes.

    Returns
    -------
    value, slope : ndarray
        Signal and its time derivative at the nodes.
    """
    w = np.ascontiguousarray(omega, dtype=float)
    c = np.asarray(amplitude, dtype=complex)
    value = np.empty(n)
    slope = np.empty(n)
    _tabulate_kernel(
        w, np.ascontiguousarray(c.real), np.ascontiguousarray(c.imag), t0, h, n, value, slope
    )
    return value, slope


def cosine_ramp(t: ArrayLike, duration: float) -> tuple[FloatArray, FloatArray]:
    """Cosine ramp ``r(t) = (1 - cos(pi t / T)) / 2`` for ``t < T``, else 1, and ``r'(t)``.

    Parameters
    ----------
    t : array_like
        Times [s].
    duration : float
        Ramp duration ``T`` [s]; 0 gives no ramp.

    Returns
    -------
    ramp, ramp_rate : ndarray
        ``r(t)`` [-] and ``dr/dt`` [1/s].
    """
    tt = np.asarray(t, dtype=float)
    if duration <= 0.0:
        return np.ones_like(tt), np.zeros_like(tt)
    inside = (tt >= 0.0) & (tt < duration)
    phase = np.pi * np.clip(tt, 0.0, duration) / duration
    ramp = np.where(inside, 0.5 * (1.0 - np.cos(phase)), np.where(tt < 0.0, 0.0, 1.0))
    rate = np.where(inside, 0.5 * np.pi / duration * np.sin(phase), 0.0)
    return ramp, rate


@dataclass(frozen=True)
class HermiteTable:
    """A signal sampled with its slope at ``t0 + k h``, read by cubic Hermite interpolation.

    Parameters
    ----------
    t0 : float
        Time of the first node [s].
    h : float
        Node spacing [s].
    value : ndarray
        Signal at the nodes [signal unit].
    slope : ndarray
        Time derivative at the nodes [signal unit / s].
    """

    t0: float
    h: float
    value: FloatArray
    slope: FloatArray

    @classmethod
    def from_harmonics(
        cls,
        omega: ArrayLike,
        amplitude: ArrayLike,
        t_end: float,
        ramp_duration: float = 0.0,
        t0: float = 0.0,
        envelope: Callable[[FloatArray], tuple[FloatArray, FloatArray]] | None = None,
    ) -> HermiteTable:
        """Tabulate a sum of harmonics, times an envelope, over ``[t0, t_end]``.

        Parameters
        ----------
        omega : array_like
            Angular frequencies [rad/s].
        amplitude : array_like
            Complex amplitudes [signal unit].
        t_end : float
            Last time the table must cover [s].
        ramp_duration : float
            Duration of the cosine ramp starting at ``t = 0`` [s] (ignored when
            ``envelope`` is given).
        t0 : float
            First node [s].
        envelope : callable, optional
            ``envelope(t) -> (g, dg/dt)`` multiplying the signal [-, 1/s]; default the
            cosine ramp.
        """
        w = np.asarray(omega, dtype=float)
        h = table_step(float(np.max(w)) if w.size else 1.0)
        n = int(np.ceil((t_end - t0) / h)) + 2
        value, slope = tabulate_harmonics(w, amplitude, t0, h, n)
        t: FloatArray = t0 + h * np.arange(n, dtype=np.float64)
        g, rate = cosine_ramp(t, ramp_duration) if envelope is None else envelope(t)
        value, slope = g * value, g * slope + rate * value
        return cls(t0=float(t0), h=float(h), value=value, slope=slope)

    @property
    def t_end(self) -> float:
        """Last node [s]."""
        return self.t0 + self.h * (self.value.shape[0] - 1)

    def kernel_table(self) -> SignalTable:
        """The table as the compiled kernels read it."""
        return SignalTable(float(self.t0), float(self.h), self.value, self.slope)

    def __call__(self, t: ArrayLike) -> FloatArray:
        """Interpolated signal at times ``t`` [s] (vectorised twin of the kernel's reader)."""
        tt = np.asarray(t, dtype=float)
        if np.any(tt < self.t0) or np.any(tt > self.t_end):
            raise ValueError(
                f"t must lie in the tabulated range [{self.t0}, {self.t_end}] s; "
                f"got [{np.min(tt)}, {np.max(tt)}] s"
            )
        u = (tt - self.t0) / self.h
        k = np.minimum(u.astype(np.int64), self.value.shape[0] - 2)
        s = u - k
        return _hermite(
            self.value[k], self.value[k + 1], self.slope[k], self.slope[k + 1], s, self.h
        )


def _hermite(y0, y1, d0, d1, s, h):
    """Cubic Hermite polynomial through (0, y0, d0) and (1, y1, d1) at fraction ``s``."""
    s2 = s * s
    s3 = s2 * s
    return (
        (2 * s3 - 3 * s2 + 1) * y0
        + (s3 - 2 * s2 + s) * h * d0
        + (-2 * s3 + 3 * s2) * y1
        + (s3 - s2) * h * d1
    )


@nb.njit(cache=True, inline="always")
def hermite_read(t0, h, value, slope, t):  # pragma: no cover - jit
    """Scalar Hermite read of a table inside numba kernels (no range check)."""
    u = (t - t0) / h
    k = int(u)
    if k > value.shape[0] - 2:
        k = value.shape[0] - 2
    s = u - k
    s2 = s * s
    s3 = s2 * s
    return (
        (2.0 * s3 - 3.0 * s2 + 1.0) * value[k]
        + (s3 - 2.0 * s2 + s) * h * slope[k]
        + (-2.0 * s3 + 3.0 * s2) * value[k + 1]
        + (s3 - s2) * h * slope[k + 1]
    )
