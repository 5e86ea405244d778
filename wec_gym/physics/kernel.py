"""Fixed-step RK4 integration of the Cummins heave equation (numba kernel and Python twin).

.. math::

    (M + A_\\infty) \\ddot z = F_e(t) - K_h z - C_r x + F_{pto} + F_{x},
    \\qquad \\dot x = A_r x + B_r \\dot z

with ``F_pto = -c z'`` and the extra force ``F_x = -k z - b z' - q z'|z'|``.
The state is ``y = [z, z', x_1 .. x_n]``. Four work integrals are advanced with the same
RK4 weights as the state, so that the energy ledger closes to the integrator's accuracy:

``work[0]`` excitation work ``int F_e z' dt``, ``work[1]`` radiated energy
``int C_r x z' dt``, ``work[2]`` PTO work ``-int F_pto z' dt`` (absorbed, >= 0),
``work[3]`` extra-force work ``int F_x z' dt`` [J].

Both implementations share one signature; :func:`heave_run` is the compiled one and
:func:`heave_run_reference` the plain NumPy one the tests compare it with.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from .signals import hermite_read

__all__ = ["N_WORK", "heave_run", "heave_run_convolution", "heave_run_reference"]

#: Number of work integrals (excitation, radiation, PTO, extra).
N_WORK = 4


@nb.njit(cache=True)
def heave_run(
    y,
    work,
    t_start,
    dt,
    n_steps,
    record_every,
    record_start,
    inertia,
    stiffness,
    ss_a,
    ss_b,
    ss_c,
    pto_damping,
    extra,
    exc_t0,
    exc_h,
    exc_value,
    exc_slope,
    out_state,
    out_work,
):  # pragma: no cover - compiled; the twin below is covered
    """Advance ``y`` and ``work`` in place by ``n_steps`` steps of ``dt`` from ``t_start``.

    Parameters
    ----------
    y : ndarray, shape (2 + n,)
        State ``[z, z', x]`` [m, m/s, radiation states].
    work : ndarray, shape (4,)
        Work integrals [J], accumulated.
    t_start : float
        Time of the current state [s].
    dt : float
        Step [s].
    n_steps, record_every, record_start : int
        Steps to take; record after every ``record_every``-th step into row
        ``record_start + j`` of the outputs.
    inertia, stiffness : float
        ``M + A_inf`` [kg] and ``K_h`` [N/m].
    ss_a : ndarray, shape (3, n)
        Bands ``[sub, main, super]`` of the radiation state matrix in real modal form
        (:attr:`RadiationStateSpace.bands`).
    ss_b, ss_c : ndarray, shape (n,)
        Input and output vectors of the radiation state space.
    pto_damping : float
        Damper coefficient ``c`` [N s/m].
    extra : ndarray, shape (3,)
        ``k`` [N/m], ``b`` [N s/m], ``q`` [N s^2/m^2] of the extra force.
    exc_t0, exc_h, exc_value, exc_slope
        Hermite table of the excitation force [s, s, N, N/s].
    out_state : ndarray, shape (n_rec, 3)
        Recorded ``z`` [m], ``z'`` [m/s], ``F_pto`` [N].
    out_work : ndarray, shape (n_rec, 4)
        Recorded work integrals [J].
    """
    n = ss_b.shape[0]
    x = y[2:].copy()
    xs = np.zeros(n + 2)  # stage radiation state, padded with a zero at each end
    dx = np.empty((4, n))
    rate = np.empty((4, 2 + N_WORK))  # per stage: dz, dv, then the four powers
    kx, bx, qx = extra[0], extra[1], extra[2]
    z = y[0]
    v = y[1]
    f_next = hermite_read(exc_t0, exc_h, exc_value, exc_slope, t_start)
    row = record_start
    w6 = dt / 6.0
    for step in range(n_steps):
        t = t_start + step * dt
        f0 = f_next
        fh = hermite_read(exc_t0, exc_h, exc_value, exc_slope, t + 0.5 * dt)
        f_next = hermite_read(exc_t0, exc_h, exc_value, exc_slope, t + dt)
        for s in range(4):
            if s == 0:
                zs, vs, f_e = z, v, f0
                for i in range(n):
                    xs[i + 1] = x[i]
            else:
                h = dt if s == 3 else 0.5 * dt
                zs = z + h * rate[s - 1, 0]
                vs = v + h * rate[s - 1, 1]
                f_e = f_next if s == 3 else fh
                for i in range(n):
                    xs[i + 1] = x[i] + h * dx[s - 1, i]
            f_rad = 0.0
            for i in range(n):
                f_rad += ss_c[i] * xs[i + 1]
                dx[s, i] = (
                    ss_b[i] * vs
                    + ss_a[0, i] * xs[i]
                    + ss_a[1, i] * xs[i + 1]
                    + ss_a[2, i] * xs[i + 2]
                )
            f_ext = -kx * zs - bx * vs - qx * vs * abs(vs)
            rate[s, 0] = vs
            rate[s, 1] = (f_e - stiffness * zs - f_rad - pto_damping * vs + f_ext) / inertia
            rate[s, 2] = f_e * vs
            rate[s, 3] = f_rad * vs
            rate[s, 4] = pto_damping * vs * vs
            rate[s, 5] = f_ext * vs
        z += w6 * (rate[0, 0] + 2.0 * rate[1, 0] + 2.0 * rate[2, 0] + rate[3, 0])
        v += w6 * (rate[0, 1] + 2.0 * rate[1, 1] + 2.0 * rate[2, 1] + rate[3, 1])
        for i in range(n):
            x[i] += w6 * (dx[0, i] + 2.0 * dx[1, i] + 2.0 * dx[2, i] + dx[3, i])
        for k in range(N_WORK):
            work[k] += w6 * (
                rate[0, 2 + k] + 2.0 * rate[1, 2 + k] + 2.0 * rate[2, 2 + k] + rate[3, 2 + k]
            )
        if (step + 1) % record_every == 0:
            out_state[row, 0] = z
            out_state[row, 1] = v
            out_state[row, 2] = -pto_damping * v
            for k in range(N_WORK):
                out_work[row, k] = work[k]
            row += 1
    y[0] = z
    y[1] = v
    for i in range(n):
        y[2 + i] = x[i]


def heave_run_reference(
    y,
    work,
    t_start,
    dt,
    n_steps,
    record_every,
    record_start,
    inertia,
    stiffness,
    ss_a,
    ss_b,
    ss_c,
    pto_damping,
    extra,
    exc_t0,
    exc_h,
    exc_value,
    exc_slope,
    out_state,
    out_work,
):
    """Plain NumPy twin of :func:`heave_run` (same arguments, same effect)."""
    from .signals import HermiteTable

    excitation = HermiteTable(exc_t0, exc_h, exc_value, exc_slope)
    k_x, b_x, q_x = extra
    a_matrix = np.diag(ss_a[1]) + np.diag(ss_a[0, 1:], -1) + np.diag(ss_a[2, :-1], 1)

    def rates(t, state):
        """d/dt of the augmented state [z, v, x..., W_exc, W_rad, W_pto, W_x]."""
        z, v, x = state[0], state[1], state[2 : 2 + ss_b.size]
        f_e = float(excitation(t))
        f_rad = float(ss_c @ x)
        f_pto = -pto_damping * v
        f_x = -k_x * z - b_x * v - q_x * v * abs(v)
        accel = (f_e - stiffness * z - f_rad + f_pto + f_x) / inertia
        return np.concatenate(
            [[v, accel], a_matrix @ x + ss_b * v, [f_e * v, f_rad * v, -f_pto * v, f_x * v]]
        )

    state = np.concatenate([y, work])
    row = record_start
    for step in range(n_steps):
        t = t_start + step * dt
        k1 = rates(t, state)
        k2 = rates(t + dt / 2, state + dt / 2 * k1)
        k3 = rates(t + dt / 2, state + dt / 2 * k2)
        k4 = rates(t + dt, state + dt * k3)
        state = state + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        if (step + 1) % record_every == 0:
            out_state[row] = state[0], state[1], -pto_damping * state[1]
            out_work[row] = state[-N_WORK:]
            row += 1
    y[:] = state[: y.size]
    work[:] = state[y.size :]


@nb.njit(cache=True)
def heave_run_convolution(
    z0,
    v0,
    dt,
    n_steps,
    inertia,
    stiffness,
    irf,
    pto_damping,
    extra,
    exc_t0,
    exc_h,
    exc_value,
    exc_slope,
    out_state,
    out_work,
):  # pragma: no cover - compiled; validated against the state-space path
    """Cummins equation with the memory force as a direct convolution (validation path).

    ``F_mem(t_n) = dt sum_j w_j K(t_n - t_j) v_j`` (trapezoidal weights) over the stored
    velocity history, with ``irf[m] = K(m dt)`` truncated at its length. Inside a step the
    memory force is extrapolated linearly from the last two steps (second order in
    ``dt``). Starts from rest history at ``t = 0``; records every step into
    ``out_state[n] = z, v, F_pto`` and ``out_work[n]`` (as :func:`heave_run`).
    """
    m_irf = irf.shape[0]
    vel = np.zeros(n_steps + 1)
    z, v = z0, v0
    vel[0] = v
    kx, bx, qx = extra[0], extra[1], extra[2]
    work = np.zeros(N_WORK)
    f_mem = 0.5 * dt * irf[0] * v
    f_mem_prev = f_mem
    out_state[0, 0] = z
    out_state[0, 1] = v
    out_state[0, 2] = -pto_damping * v
    rate = np.empty((4, 2 + N_WORK))
    f_next = hermite_read(exc_t0, exc_h, exc_value, exc_slope, 0.0)
    for step in range(n_steps):
        t = step * dt
        f0 = f_next
        fh = hermite_read(exc_t0, exc_h, exc_value, exc_slope, t + 0.5 * dt)
        f_next = hermite_read(exc_t0, exc_h, exc_value, exc_slope, t + dt)
        slope = (f_mem - f_mem_prev) / dt if step > 0 else 0.0
        for s in range(4):
            h = 0.0 if s == 0 else (dt if s == 3 else 0.5 * dt)
            zs = z if s == 0 else z + h * rate[s - 1, 0]
            vs = v if s == 0 else v + h * rate[s - 1, 1]
            f_e = f0 if s == 0 else (f_next if s == 3 else fh)
            f_rad = f_mem + slope * h
            f_ext = -kx * zs - bx * vs - qx * vs * abs(vs)
            rate[s, 0] = vs
            rate[s, 1] = (f_e - stiffness * zs - f_rad - pto_damping * vs + f_ext) / inertia
            rate[s, 2] = f_e * vs
            rate[s, 3] = f_rad * vs
            rate[s, 4] = pto_damping * vs * vs
            rate[s, 5] = f_ext * vs
        w6 = dt / 6.0
        z += w6 * (rate[0, 0] + 2.0 * rate[1, 0] + 2.0 * rate[2, 0] + rate[3, 0])
        v += w6 * (rate[0, 1] + 2.0 * rate[1, 1] + 2.0 * rate[2, 1] + rate[3, 1])
        for k in range(N_WORK):
            work[k] += w6 * (
                rate[0, 2 + k] + 2.0 * rate[1, 2 + k] + 2.0 * rate[2, 2 + k] + rate[3, 2 + k]
            )
        n = step + 1
        vel[n] = v
        acc = 0.5 * irf[0] * v
        j_min = max(0, n - m_irf + 1)
        for j in range(j_min, n):
            acc += irf[n - j] * vel[j]
        if j_min == 0 and n < m_irf:
            acc -= 0.5 * irf[n] * vel[0]
        f_mem_prev = f_mem
        f_mem = dt * acc
        out_state[n, 0] = z
        out_state[n, 1] = v
        out_state[n, 2] = -pto_damping * v
        for k in range(N_WORK):
            out_work[n, k] = work[k]
