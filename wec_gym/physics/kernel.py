"""Fixed-step wave-to-wire kernel: heave mechanics, radiation memory and the PTO circuit.

Mechanics (Cummins equation, classic RK4):

.. math::

    (M + A_\\infty) \\ddot z = F_e(t) - K_h z - C_r x + F_{pto} + F_{x},
    \\qquad \\dot x = A_r x + B_r \\dot z

with the extra force ``F_x = -k z - b z' - q z'|z'|`` plus end-stop springs. The PTO is
one of

- ``PTO_DAMPER``: ``F_pto = -c z'``;
- ``PTO_RECTIFIER``: the generator with sea cable, six-diode bridge and a DC load;
- ``PTO_AC``: the generator with sea cable on a three-phase resistive load.

For the generator, ``F_pto = sum_k lambda_k'(z) i_k``. Each step first advances the
circuit implicitly (see :mod:`wec_gym.physics.circuit`) with the EMF at the predicted
mid-step (or, on switching steps, end-of-step) motion, then the mechanics by RK4 with the
phase currents varying linearly over the step. All work integrals are accumulated as the
state advances, so the energy ledger closes to the scheme's accuracy.

A prescribed motion (``motion`` arrays of position and velocity on the half-step grid)
replaces the mechanics, as on a generator test bench.

:func:`wave_to_wire_run` is the compiled kernel and :func:`wave_to_wire_run_reference`
its plain-Python twin with the same signature (it solves the bridge by generic linear
algebra instead of the closed form).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from .circuit import FASTMATH, PATTERN_SIGN, solve_bridge
from .generator import flux_linkage_gradient, flux_linkage_gradient_near
from .signals import hermite_read

__all__ = [
    "LOAD_BATTERY",
    "LOAD_RC",
    "LOAD_RESISTIVE",
    "PTO_AC",
    "PTO_DAMPER",
    "PTO_RECTIFIER",
    "SERIES",
    "WORK_TERMS",
    "heave_run_convolution",
    "wave_to_wire_run",
]

PTO_DAMPER, PTO_RECTIFIER, PTO_AC = 0, 1, 2
LOAD_RESISTIVE, LOAD_RC, LOAD_BATTERY = 0, 1, 2

#: Recorded series, in column order of ``out_state``.
SERIES = (
    "position", "velocity", "pto_force", "phase_current_0", "phase_current_1",
    "phase_current_2", "phase_emf_0", "phase_emf_1", "phase_emf_2", "dc_voltage",
    "dc_current", "load_resistance", "load_power",
)  # fmt: skip
#: Cumulative work integrals [J], in column order of ``out_work``.
WORK_TERMS = (
    "excitation_work", "radiated_energy", "pto_work", "extra_work", "emf_work",
    "stator_copper_loss", "cable_copper_loss", "diode_loss", "load_energy",
)  # fmt: skip
N_SERIES = len(SERIES)
N_WORK = len(WORK_TERMS)
#: Layout of ``mech``: inertia, K_h, k_x, b_x, q_x, end-stop position, end-stop stiffness, c.
N_MECH = 8
#: Layout of ``elec``: i_0, i_1, i_2, capacitor voltage, conduction pattern.
N_ELEC = 5


@nb.njit(cache=True, inline="always")
def _extra_force(z, v, mech):  # pragma: no cover - jit
    f = -mech[2] * z - mech[3] * v - mech[4] * v * abs(v)
    if z > mech[5]:
        f -= mech[6] * (z - mech[5])
    elif z < -mech[5]:
        f -= mech[6] * (z + mech[5])
    return f


@nb.njit(cache=True, fastmath=FASTMATH)
def wave_to_wire_run(
    y, elec, work, step0, dt, n_steps, record_every, record_start,
    mech, ss_a, ss_b, ss_c, exc_t0, exc_h, exc_value, exc_slope, motion_z, motion_v,
    pto_kind, gen, circ, load_kind, load, resistance, out_state, out_work,
):  # fmt: skip  # pragma: no cover - compiled; the twin below is covered
    """Advance the state in place by ``n_steps`` steps of ``dt`` from ``step0 * dt``.

    Parameters
    ----------
    y : ndarray, shape (2 + n,)
        Mechanical state ``[z, z', x]`` [m, m/s, radiation states].
    elec : ndarray, shape (5,)
        ``[i_0, i_1, i_2, V_c, pattern]`` [A, A, A, V, -].
    work : ndarray, shape (9,)
        Work integrals of :data:`WORK_TERMS` [J], accumulated.
    step0 : int
        Index of the current step; the current time is ``step0 * dt`` [s], so that a run
        split into several calls steps through exactly the same times.
    dt : float
        Step [s].
    n_steps, record_every, record_start : int
        Steps to take; record after every ``record_every``-th step into row
        ``record_start + j`` of the outputs.
    mech : ndarray, shape (8,)
        ``[M + A_inf, K_h, k, b, q, end-stop position, end-stop stiffness, c]``.
    ss_a : ndarray, shape (3, n)
        Bands of the radiation state matrix in real modal form.
    ss_b, ss_c : ndarray, shape (n,)
        Radiation input and output vectors.
    exc_t0, exc_h, exc_value, exc_slope
        Hermite table of the excitation force [s, s, N, N/s].
    motion_z, motion_v : ndarray, shape (2 n_steps + 1,) or (0,)
        Prescribed position [m] and velocity [m/s] at ``(step0 + j / 2) dt``; empty for
        free mechanics.
    pto_kind : int
        ``PTO_DAMPER``, ``PTO_RECTIFIER`` or ``PTO_AC``.
    gen : ndarray, shape (5,)
        Generator parameters (:meth:`LinearGenerator.kernel_parameters`).
    circ : ndarray, shape (5,)
        ``[L_s + L_c, R_s, R_c, V_f, R_on]`` [H, ohm, ohm, V, ohm].
    load_kind : int
        ``LOAD_RESISTIVE``, ``LOAD_RC`` or ``LOAD_BATTERY`` (rectifier only).
    load : ndarray, shape (3,)
        ``[C, E, f]``: capacitance [F], source voltage [V], and the factor from the
        resistance to the per-phase star resistance of an AC load [-].
    resistance : ndarray, shape (n_steps,) or (1,)
        Load resistance for each step, or one value for all [ohm].
    out_state : ndarray, shape (n_rec, 13)
        Recorded :data:`SERIES`.
    out_work : ndarray, shape (n_rec, 9)
        Recorded work integrals.
    """
    n = ss_b.shape[0]
    prescribed = motion_z.shape[0] > 0
    inertia, stiffness, damping = mech[0], mech[1], mech[7]
    inductance, r_stator, r_cable, v_f, r_on = circ[0], circ[1], circ[2], circ[3], circ[4]
    r_phase = r_stator + r_cable
    cap, source = load[0], load[1]
    generator = pto_kind != PTO_DAMPER
    x = y[2:].copy()
    xs = np.zeros(n + 2)  # stage radiation state, padded with a zero at each end
    dx = np.empty((4, n))
    rate = np.empty((4, 2 + 4))  # per stage: dz, dv and four mechanical powers
    grad = np.zeros(3)
    grad0 = np.zeros(3)  # flux-linkage gradient at the start of the step
    i_old = np.empty(3)
    i_new = elec[:3].copy()
    i_use = np.zeros(3)
    emf = np.zeros(3)
    b = np.empty(3)
    sol = np.empty(5)
    v_cap = elec[3]
    pattern = int(elec[4])
    z = y[0]
    v = y[1]
    f_next = hermite_read(exc_t0, exc_h, exc_value, exc_slope, step0 * dt)
    row = record_start
    w6 = dt / 6.0
    r_load = resistance[0]
    phase0 = gen[1] * z + gen[2]
    s_ref, c_ref = np.sin(phase0), np.cos(phase0)  # electrical angle at the step start
    if generator:
        flux_linkage_gradient(z, gen, grad0)
    for step in range(n_steps):
        t = (step0 + step) * dt
        if resistance.shape[0] > 1:
            r_load = resistance[step]
        for k in range(3):
            i_old[k] = i_new[k]
        f0 = f_next
        fh = hermite_read(exc_t0, exc_h, exc_value, exc_slope, t + 0.5 * dt)
        f_next = hermite_read(exc_t0, exc_h, exc_value, exc_slope, t + dt)
        # -- mechanics at the start of the step (RK4 stage 1) and the predicted motion
        f_pto0 = -damping * v + grad0[0] * i_old[0] + grad0[1] * i_old[1] + grad0[2] * i_old[2]
        if prescribed:
            z_mid, v_mid = motion_z[2 * step + 1], motion_v[2 * step + 1]
            z_end, v_end = motion_z[2 * step + 2], motion_v[2 * step + 2]
        elif generator:
            f_rad0 = 0.0
            for i in range(n):
                f_rad0 += ss_c[i] * x[i]
            a0 = (f0 - stiffness * z - f_rad0 + f_pto0 + _extra_force(z, v, mech)) / inertia
            z_mid, v_mid = z + 0.5 * dt * v + 0.125 * dt * dt * a0, v + 0.5 * dt * a0
            z_end, v_end = z + dt * v + 0.5 * dt * dt * a0, v + dt * a0
        else:
            z_mid = v_mid = z_end = v_end = 0.0  # no circuit to drive
        # -- circuit: implicit midpoint, backward Euler on switching steps
        v_dc = 0.0
        i_dc = 0.0
        p_load = 0.0
        if generator:
            flux_linkage_gradient_near(z_mid, z, s_ref, c_ref, gen, grad)
            for k in range(3):
                emf[k] = -grad[k] * v_mid
            l_eff = 2.0 * inductance / dt
            if pto_kind == PTO_AC:
                r_star = r_load * load[2]
                g = 1.0 / (l_eff + r_phase + r_star)
                mean_b = 0.0
                for k in range(3):
                    b[k] = emf[k] + l_eff * i_old[k]
                    mean_b += b[k] / 3.0
                for k in range(3):
                    i_use[k] = g * (b[k] - mean_b)
                    i_new[k] = 2.0 * i_use[k] - i_old[k]
                p_load = r_star * (i_use[0] ** 2 + i_use[1] ** 2 + i_use[2] ** 2)
            else:
                for k in range(3):
                    b[k] = emf[k] + l_eff * i_old[k]
                y_dc = 1.0 / r_load
                j_dc = 0.0
                if load_kind != LOAD_RESISTIVE:
                    y_dc += 2.0 * cap / dt
                    j_dc += 2.0 * cap * v_cap / dt
                if load_kind == LOAD_BATTERY:
                    j_dc += source / r_load
                g = 1.0 / (l_eff + r_phase + r_on)
                new_pattern = solve_bridge(b, g, v_f, y_dc, j_dc, pattern, sol)
                switching = new_pattern != pattern
                for k in range(3):
                    i_new[k] = 2.0 * sol[k] - i_old[k]
                    sgn = PATTERN_SIGN[new_pattern, k]
                    if sgn * i_new[k] < 0.0 or (sgn == 0 and i_new[k] != 0.0):
                        switching = True
                if switching:
                    # backward Euler with the EMF at the end of the step
                    flux_linkage_gradient_near(z_end, z, s_ref, c_ref, gen, grad)
                    l_eff = inductance / dt
                    for k in range(3):
                        emf[k] = -grad[k] * v_end
                        b[k] = emf[k] + l_eff * i_old[k]
                    y_dc = 1.0 / r_load
                    j_dc = 0.0
                    if load_kind != LOAD_RESISTIVE:
                        y_dc += cap / dt
                        j_dc += cap * v_cap / dt
                    if load_kind == LOAD_BATTERY:
                        j_dc += source / r_load
                    g = 1.0 / (l_eff + r_phase + r_on)
                    new_pattern = solve_bridge(b, g, v_f, y_dc, j_dc, new_pattern, sol)
                    for k in range(3):
                        i_new[k] = sol[k]
                        i_use[k] = sol[k]
                    v_step = sol[3]
                    if load_kind != LOAD_RESISTIVE:
                        v_cap = sol[3]
                else:
                    for k in range(3):
                        i_use[k] = sol[k]
                    v_step = sol[3]
                    if load_kind != LOAD_RESISTIVE:
                        v_cap = 2.0 * sol[3] - v_cap
                pattern = new_pattern
                p_load = v_step * v_step / r_load
                if load_kind == LOAD_BATTERY:
                    p_load = v_step * (v_step - source) / r_load
                # diode conduction loss
                p_diode = 0.0
                for k in range(3):
                    sgn = PATTERN_SIGN[pattern, k]
                    if sgn != 0:
                        p_diode += v_f * sgn * i_use[k] + r_on * i_use[k] * i_use[k]
                work[7] += dt * p_diode
            sq = i_use[0] ** 2 + i_use[1] ** 2 + i_use[2] ** 2
            work[4] += dt * (emf[0] * i_use[0] + emf[1] * i_use[1] + emf[2] * i_use[2])
            work[5] += dt * r_stator * sq
            work[6] += dt * r_cable * sq
            work[8] += dt * p_load
        # -- mechanics: RK4 with the currents linear over the step
        if prescribed:
            # Simpson's rule on the prescribed motion: the same weights as RK4
            p_pto = 0.0
            for s in range(3):
                zs, vs = motion_z[2 * step + s], motion_v[2 * step + s]
                theta = 0.5 * s
                flux_linkage_gradient(zs, gen, grad)
                f_pto = -damping * vs
                for k in range(3):
                    f_pto += grad[k] * (i_old[k] + theta * (i_new[k] - i_old[k]))
                p_pto += (1.0 if s != 1 else 4.0) * (-f_pto * vs)
            work[2] += w6 * p_pto
            z, v = motion_z[2 * step + 2], motion_v[2 * step + 2]
        else:
            for s in range(4):
                if s == 0:
                    zs, vs, f_e, theta = z, v, f0, 0.0
                    for i in range(n):
                        xs[i + 1] = x[i]
                else:
                    h = dt if s == 3 else 0.5 * dt
                    theta = 1.0 if s == 3 else 0.5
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
                f_pto = -damping * vs
                if generator:
                    if s > 0:
                        flux_linkage_gradient_near(zs, z, s_ref, c_ref, gen, grad)
                    else:
                        for k in range(3):
                            grad[k] = grad0[k]
                    for k in range(3):
                        f_pto += grad[k] * (i_old[k] + theta * (i_new[k] - i_old[k]))
                f_x = _extra_force(zs, vs, mech)
                rate[s, 0] = vs
                rate[s, 1] = (f_e - stiffness * zs - f_rad + f_pto + f_x) / inertia
                rate[s, 2] = f_e * vs
                rate[s, 3] = f_rad * vs
                rate[s, 4] = -f_pto * vs
                rate[s, 5] = f_x * vs
            z += w6 * (rate[0, 0] + 2.0 * rate[1, 0] + 2.0 * rate[2, 0] + rate[3, 0])
            v += w6 * (rate[0, 1] + 2.0 * rate[1, 1] + 2.0 * rate[2, 1] + rate[3, 1])
            for i in range(n):
                x[i] += w6 * (dx[0, i] + 2.0 * dx[1, i] + 2.0 * dx[2, i] + dx[3, i])
            for k in range(4):
                work[k] += w6 * (
                    rate[0, 2 + k] + 2.0 * rate[1, 2 + k] + 2.0 * rate[2, 2 + k] + rate[3, 2 + k]
                )
        if generator:
            # the new step's reference angle: exact, so that round-off cannot accumulate
            phase0 = gen[1] * z + gen[2]
            s_ref, c_ref = np.sin(phase0), np.cos(phase0)
            flux_linkage_gradient_near(z, z, s_ref, c_ref, gen, grad0)
        if (step + 1) % record_every == 0:
            f_pto = -damping * v
            if generator:
                for k in range(3):
                    f_pto += grad0[k] * i_new[k]
                if pto_kind == PTO_RECTIFIER:
                    i_dc = 0.0
                    for k in range(3):
                        if PATTERN_SIGN[pattern, k] == 1:
                            i_dc += i_new[k]
                    if load_kind == LOAD_RESISTIVE:
                        v_dc = r_load * i_dc
                        p_load = v_dc * i_dc
                    else:
                        v_dc = v_cap
                        p_load = v_cap * v_cap / r_load
                        if load_kind == LOAD_BATTERY:
                            p_load = v_cap * (v_cap - source) / r_load
                else:
                    p_load = load[2] * r_load * (i_new[0] ** 2 + i_new[1] ** 2 + i_new[2] ** 2)
            out_state[row, 0] = z
            out_state[row, 1] = v
            out_state[row, 2] = f_pto
            for k in range(3):
                out_state[row, 3 + k] = i_new[k]
                out_state[row, 6 + k] = -grad0[k] * v
            out_state[row, 9] = v_dc
            out_state[row, 10] = i_dc
            out_state[row, 11] = r_load
            out_state[row, 12] = p_load
            for k in range(N_WORK):
                out_work[row, k] = work[k]
            row += 1
    y[0] = z
    y[1] = v
    for i in range(n):
        y[2 + i] = x[i]
    for k in range(3):
        elec[k] = i_new[k]
    elec[3] = v_cap
    elec[4] = pattern


#: Work integrals of the mechanics alone (the first four of WORK_TERMS).
N_MECH_WORK = 4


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
    work = np.zeros(N_MECH_WORK)
    f_mem = 0.5 * dt * irf[0] * v
    f_mem_prev = f_mem
    out_state[0, 0] = z
    out_state[0, 1] = v
    out_state[0, 2] = -pto_damping * v
    rate = np.empty((4, 2 + N_MECH_WORK))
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
        for k in range(N_MECH_WORK):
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
        for k in range(N_MECH_WORK):
            out_work[n, k] = work[k]
