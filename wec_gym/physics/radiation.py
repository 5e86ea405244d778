"""Radiation memory: impulse response, Kramers-Kronig check and state-space realisation.

The memory part of the radiation force is a convolution of the buoy velocity with the
impulse response function

.. math:: K(t) = \\frac{2}{\\pi} \\int_0^\\infty B(\\omega) \\cos(\\omega t)\\, d\\omega ,
          \\qquad \\hat K(\\omega) = \\int_0^\\infty K(t) e^{-i \\omega t} dt
          = B(\\omega) + i \\omega (A(\\omega) - A_\\infty).

A linear system ``x' = A_r x + B_r v``, ``F_mem = C_r x`` with ``C_r e^{A_r t} B_r ~ K(t)``
replaces the convolution at O(order) cost per step. It is realised from samples of
``K(t)`` by the eigensystem realisation algorithm (Hankel matrix SVD, Kung's method),
mapped to continuous time through the matrix logarithm, and its order is the smallest
that fits both ``B(omega)`` and ``A(omega) - A_inf`` within the stated tolerance.

This module builds on :mod:`wec_gym.physics.hydro` (the data layer does not import it).
:func:`default_radiation_state_space` is the default fit, computed once per
:class:`~wec_gym.physics.hydro.HydroData` and kept with it; the assembly of the kernel's
inputs calls it (or :func:`fit_radiation_state_space` for other settings).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import CubicSpline

from .hydro import HydroData

__all__ = [
    "RadiationStateSpace",
    "default_radiation_state_space",
    "fit_radiation_state_space",
    "impulse_response",
    "kramers_kronig_added_mass",
]

FloatArray = NDArray[np.float64]


def _damping_on_fine_grid(hydro: HydroData, d_omega: float) -> tuple[FloatArray, FloatArray]:
    """B(omega) on a fine grid from 0, with B(0) = 0 and a cosine taper to 0 at omega_max."""
    w_data = np.concatenate([[0.0], hydro.omega])
    b_data = np.concatenate([[0.0], hydro.radiation_damping])
    w = np.arange(0.0, hydro.omega[-1] + 0.5 * d_omega, d_omega)
    b = CubicSpline(w_data, b_data)(w)
    # the last 5 % of the band tapers to zero so that truncating the integral at
    # omega_max does not ring (B there is < 1e-3 of its peak for the shipped buoy)
    w_taper = 0.95 * w[-1]
    taper = np.where(w > w_taper, 0.5 * (1 + np.cos(np.pi * (w - w_taper) / (w[-1] - w_taper))), 1)
    return w, np.maximum(b, 0.0) * taper


def impulse_response(hydro: HydroData, t: ArrayLike, d_omega: float = 2e-3) -> FloatArray:
    """Radiation impulse response ``K(t) = 2/pi int B(omega) cos(omega t) d omega``.

    ``B`` is spline-interpolated onto a grid of step ``d_omega`` (fine enough that
    ``omega t`` advances by at most ``0.1`` rad per step for ``t <= 50 s``) and
    integrated by the trapezoidal rule.

    Parameters
    ----------
    hydro : HydroData
        Coefficients providing ``B(omega)``.
    t : array_like
        Times [s], >= 0.
    d_omega : float
        Integration step [rad/s].

    Returns
    -------
    ndarray
        ``K(t)`` [N/m] (force per velocity per time: N s/m / s).
    """
    tt = np.atleast_1d(np.asarray(t, dtype=float))
    w, b = _damping_on_fine_grid(hydro, d_omega)
    weights = np.full_like(w, d_omega)
    weights[[0, -1]] *= 0.5
    wb = weights * b
    out = np.empty_like(tt)
    for start in range(0, tt.size, 512):
        chunk = tt[start : start + 512]
        out[start : start + 512] = np.cos(np.outer(chunk, w)) @ wb
    return 2.0 / np.pi * out


def kramers_kronig_added_mass(
    hydro: HydroData, omega: ArrayLike, t_max: float = 60.0, dt: float = 0.01
) -> FloatArray:
    """``A(omega) - A_inf = -1/omega int_0^inf K(t) sin(omega t) dt`` from ``B`` alone.

    An independent check of the BEM added mass against its damping: both come from one
    causal impulse response.

    Parameters
    ----------
    hydro : HydroData
        Coefficients providing ``B(omega)``.
    omega : array_like
        Angular frequencies [rad/s].
    t_max : float
        Truncation of the time integral [s].
    dt : float
        Time step of the quadrature [s].

    Returns
    -------
    ndarray
        ``A(omega) - A_inf`` [kg].
    """
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    t = np.arange(0.0, t_max + 0.5 * dt, dt)
    k = impulse_response(hydro, t)
    weights = np.full_like(t, dt)
    weights[[0, -1]] *= 0.5
    return -(np.sin(np.outer(w, t)) @ (weights * k)) / w


@dataclass(frozen=True, eq=False)
class RadiationStateSpace:
    """``x' = A x + B v``, ``F_mem = C x``: the radiation memory force [N].

    Parameters
    ----------
    A : ndarray, shape (n, n)
        State matrix [1/s].
    B : ndarray, shape (n,)
        Input vector (input: heave velocity [m/s]).
    C : ndarray, shape (n,)
        Output vector (output: memory force [N]).
    damping_fit_error : float
        ``max |B_fit - B| / max B`` over the BEM grid [-].
    added_mass_fit_error : float
        ``max |A_fit - (A - A_inf)| / max |A - A_inf|`` over the BEM grid [-].
    """

    A: FloatArray
    B: FloatArray
    C: FloatArray
    damping_fit_error: float
    added_mass_fit_error: float

    @property
    def order(self) -> int:
        """Number of states."""
        return int(self.B.shape[0])

    @property
    def fit_error(self) -> float:
        """The larger of the two relative fit errors [-]."""
        return max(self.damping_fit_error, self.added_mass_fit_error)

    @property
    def bands(self) -> FloatArray:
        """``A`` as three bands ``[sub, main, super]``, shape (3, n), for the kernels.

        ``A`` is block diagonal with 1x1 and 2x2 blocks (real modal form), so these bands
        hold all of it: ``sub[i] = A[i, i-1]``, ``main[i] = A[i, i]``,
        ``super[i] = A[i, i+1]`` (zero where the index leaves the matrix).
        """
        n = self.order
        out = np.zeros((3, n))
        out[0, 1:] = np.diag(self.A, -1)
        out[1] = np.diag(self.A)
        out[2, :-1] = np.diag(self.A, 1)
        return out

    def transfer(self, omega: ArrayLike) -> NDArray[np.complex128]:
        """``K_hat(omega) = C (i omega I - A)^-1 B = B_fit + i omega (A_fit - A_inf)`` [N s/m]."""
        w = np.atleast_1d(np.asarray(omega, dtype=float))
        eye = np.eye(self.order)
        return np.array([self.C @ np.linalg.solve(1j * wi * eye - self.A, self.B) for wi in w])

    def impulse_response(self, t: ArrayLike) -> FloatArray:
        """``C exp(A t) B`` [N/m]."""
        lam, vec = np.linalg.eig(self.A)
        left = self.C @ vec
        right = np.linalg.solve(vec, self.B)
        tt = np.atleast_1d(np.asarray(t, dtype=float))
        return np.real(np.exp(np.outer(tt, lam)) @ (left * right))


class _HankelRealisation:
    """Kung's eigensystem realisation of sampled impulse-response values ``K(k dt)``."""

    def __init__(self, samples: FloatArray, dt: float) -> None:
        n = samples.shape[0] // 2
        rows = np.arange(n)[:, None] + np.arange(n)[None, :]
        self.dt = dt
        self.u, self.s, self.vt = np.linalg.svd(samples[rows])
        self.shifted = samples[rows + 1]

    def system(self, order: int) -> tuple[FloatArray, FloatArray, FloatArray] | None:
        """Continuous-time (A, B, C) of the given order, or None if it has no stable one."""
        sr = np.sqrt(self.s[:order])
        u, vt = self.u[:, :order], self.vt[:order]
        a_d = (u.T @ self.shifted @ vt.T) / np.outer(sr, sr)
        lam, vec = np.linalg.eig(a_d)
        if np.any(np.abs(lam) >= 1.0) or np.any((np.abs(lam.imag) < 1e-12) & (lam.real <= 0.0)):
            return None  # unstable, or a real negative eigenvalue without a logarithm
        a_c = np.real(vec @ np.diag(np.log(lam) / self.dt) @ np.linalg.inv(vec))
        return a_c, vt[:, 0] * sr, u[0] * sr


def _real_modal_form(
    a: FloatArray, b: FloatArray, c: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Similarity transform to block-diagonal real modal form (1x1 and 2x2 blocks).

    A complex pair ``sigma +- i w`` with eigenvector ``p + i q`` becomes the block
    ``[[sigma, w], [-w, sigma]]`` in the basis ``(p, q)``; the input-output map is
    unchanged, and each kernel stage costs O(n) instead of O(n^2).
    """
    lam, vec = np.linalg.eig(a)
    order = np.argsort(np.abs(lam.imag) + 1e-9 * np.abs(lam.real))
    columns: list[FloatArray] = []
    blocks: list[int] = []
    for k in order:
        if lam[k].imag < -1e-12 * abs(lam[k]):
            continue  # the conjugate partner of a pair already taken
        v = vec[:, k]
        if abs(lam[k].imag) <= 1e-12 * abs(lam[k]):
            columns.append(np.real(v) / np.linalg.norm(np.real(v)))
            blocks.append(1)
        else:
            scale = np.linalg.norm(v)
            columns.extend([v.real / scale, v.imag / scale])
            blocks.append(2)
    t = np.column_stack(columns)
    t_inv = np.linalg.inv(t)
    a_m = t_inv @ a @ t
    # clear the round-off outside the blocks
    block_id = np.repeat(np.arange(len(blocks)), blocks)
    mask = block_id[:, None] == block_id[None, :]
    return np.where(mask, a_m, 0.0), t_inv @ b, c @ t


def fit_radiation_state_space(
    hydro: HydroData,
    tolerance: float = 0.01,
    max_order: int = 16,
    dt: float = 0.1,
    t_max: float = 30.0,
) -> RadiationStateSpace:
    """Fit the lowest-order state-space radiation model meeting ``tolerance``.

    Parameters
    ----------
    hydro : HydroData
        Coefficients to fit.
    tolerance : float
        Largest allowed relative fit error of both ``B`` and ``A - A_inf`` [-].
    max_order : int
        Highest order tried.
    dt : float
        Sampling step of ``K(t)`` for the realisation [s]; ``pi / dt`` must exceed the
        highest BEM frequency.
    t_max : float
        Length of the sampled impulse response [s].

    Returns
    -------
    RadiationStateSpace
        The fitted model, with its fit errors. If no order up to ``max_order`` meets the
        tolerance the best one is returned with a ``RuntimeWarning``.
    """
    if not (0.0 < tolerance < 1.0):
        raise ValueError(f"tolerance must be a relative error in (0, 1); got {tolerance!r}")
    if np.pi / dt <= hydro.omega[-1]:
        raise ValueError(
            f"dt must satisfy pi / dt > omega_max = {hydro.omega[-1]:g} rad/s; got {dt!r} s"
        )
    samples = impulse_response(hydro, np.arange(0.0, t_max, dt))
    b_ref = hydro.radiation_damping
    a_ref = hydro.added_mass - hydro.added_mass_inf
    realisation = _HankelRealisation(samples, dt)
    best: RadiationStateSpace | None = None
    for order in range(2, max_order + 1):
        abc = realisation.system(order)
        if abc is None:
            continue
        a, b, c = _real_modal_form(*abc)
        if np.any(np.linalg.eigvals(a).real >= 0.0):
            continue
        trial = RadiationStateSpace(
            A=a, B=b, C=c, damping_fit_error=np.inf, added_mass_fit_error=np.inf
        )
        k_hat = trial.transfer(hydro.omega)
        model = RadiationStateSpace(
            A=a,
            B=b,
            C=c,
            damping_fit_error=float(np.max(np.abs(k_hat.real - b_ref)) / np.max(np.abs(b_ref))),
            added_mass_fit_error=float(
                np.max(np.abs(k_hat.imag / hydro.omega - a_ref)) / np.max(np.abs(a_ref))
            ),
        )
        if best is None or model.fit_error < best.fit_error:
            best = model
        if model.fit_error <= tolerance:
            return model
    if best is None:
        raise RuntimeError("no stable radiation state-space model was found")
    warnings.warn(
        f"radiation state-space fit error {best.fit_error:.2%} exceeds tolerance {tolerance:.2%} "
        f"(best order {best.order} of up to {max_order})",
        RuntimeWarning,
        stacklevel=2,
    )
    return best


def default_radiation_state_space(hydro: HydroData) -> RadiationStateSpace:
    """``fit_radiation_state_space(hydro)`` with the default settings, fitted once per dataset.

    The fit is kept with ``hydro`` (:meth:`~wec_gym.physics.hydro.HydroData.cached`) and
    pickled with it, so that every simulator built on the same ``HydroData``, in this
    process or in a worker that received it, shares one fit.

    Parameters
    ----------
    hydro : HydroData

    Returns
    -------
    RadiationStateSpace
    """
    return hydro.cached("radiation_state_space", fit_radiation_state_space)
