"""Speed of the heave kernel: simulated 1 ms steps per second on one core.

Runs, in one process and on one core:

- a bare numba RK4 loop of a heave equation with a 4th-order radiation state space and a
  single cosine force (the reference: the least a kernel of this model can do);
- the package's heave kernel (:func:`wec_gym.physics.kernel.heave_run`) on the shipped
  hydrodynamics, irregular waves, recording every step;
- wave synthesis of the same record (components, Hermite tables).

JIT compile time is excluded (each kernel runs once before it is timed). Usage::

    python benchmarks/bench_kernel.py [--duration 3600]
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numba as nb
import numpy as np

import wec_gym as wg
from wec_gym.physics.kernel import N_WORK, heave_run
from wec_gym.physics.signals import HermiteTable


@nb.njit(cache=True)
def bare_rk4(n_steps, dt, inertia, stiffness, damping, a, b, c, f_amp, omega):
    """Reference: RK4 of the heave equation with a dense state space, no recording."""
    n = b.shape[0]
    z = 0.0
    v = 0.0
    x = np.zeros(n)
    kx = np.empty((4, n))
    kz = np.empty(4)
    kv = np.empty(4)
    xs = np.empty(n)
    for step in range(n_steps):
        t = step * dt
        for s in range(4):
            h = 0.0 if s == 0 else (dt if s == 3 else 0.5 * dt)
            zs = z if s == 0 else z + h * kz[s - 1]
            vs = v if s == 0 else v + h * kv[s - 1]
            for i in range(n):
                xs[i] = x[i] if s == 0 else x[i] + h * kx[s - 1, i]
            f_rad = 0.0
            for i in range(n):
                f_rad += c[i] * xs[i]
                acc = b[i] * vs
                for j in range(n):
                    acc += a[i, j] * xs[j]
                kx[s, i] = acc
            f = f_amp * np.cos(omega * (t + h))
            kz[s] = vs
            kv[s] = (f - stiffness * zs - f_rad - damping * vs) / inertia
        z += dt / 6 * (kz[0] + 2 * kz[1] + 2 * kz[2] + kz[3])
        v += dt / 6 * (kv[0] + 2 * kv[1] + 2 * kv[2] + kv[3])
        for i in range(n):
            x[i] += dt / 6 * (kx[0, i] + 2 * kx[1, i] + 2 * kx[2, i] + kx[3, i])
    return z


def best_of(fn, repeat: int = 3) -> float:
    """Fastest wall time of ``repeat`` calls [s]."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=600.0, help="simulated time [s]")
    args = parser.parse_args()
    dt = 1e-3
    n_steps = round(args.duration / dt)
    config = (
        wg.WECConfig(hydro=wg.HydroData.from_netcdf(os.environ["WEC_HYDRO"]))
        if "WEC_HYDRO" in os.environ
        else wg.WECConfig.paper()
    )
    hydro = config.hydro
    ss = hydro.radiation_state_space
    stiffness = config.buoy.hydrostatic_stiffness
    wave = wg.IrregularWave(Hs=0.8, Tp=2 * np.pi / 0.8, seed=1)

    def synthesise():
        comps = wave.components()
        amp = hydro.excitation_at(comps.omega) * comps.complex_amplitude
        HermiteTable.from_harmonics(comps.omega, amp, args.duration + dt, 2 * wave.Tp)
        return HermiteTable.from_harmonics(comps.omega, amp, args.duration + dt, 2 * wave.Tp)

    table = synthesise()
    # reference with a 4th-order state space, as the bare loop quoted for this machine
    a4 = np.diag([-0.5, -1.0, -2.0, -3.0])
    b4 = np.ones(4)
    c4 = np.full(4, 1e3)
    bare_rk4(10, dt, config.inertia, stiffness, 4e4, a4, b4, c4, 1e4, 0.8)
    bare_rk4(10, dt, config.inertia, stiffness, 4e4, ss.A, ss.B, ss.C, 1e4, 0.8)

    n_rec = n_steps + 1
    out_state = np.zeros((n_rec, 3))
    out_work = np.zeros((n_rec, N_WORK))

    def kernel():
        y = np.zeros(2 + ss.order)
        work = np.zeros(N_WORK)
        heave_run(y, work, 0.0, dt, n_steps, 1, 1, config.inertia, stiffness, ss.bands, ss.B, ss.C,
                  4e4, np.zeros(3), table.t0, table.h, table.value, table.slope, out_state,
                  out_work)  # fmt: skip

    heave_run(np.zeros(2 + ss.order), np.zeros(N_WORK), 0.0, dt, 10, 1, 1, config.inertia,
              stiffness, ss.A, ss.B, ss.C, 4e4, np.zeros(3), table.t0, table.h, table.value,
              table.slope, out_state, out_work)  # fmt: skip

    t_bare4 = best_of(
        lambda: bare_rk4(n_steps, dt, config.inertia, stiffness, 4e4, a4, b4, c4, 1e4, 0.8)
    )
    t_bare = best_of(
        lambda: bare_rk4(n_steps, dt, config.inertia, stiffness, 4e4, ss.A, ss.B, ss.C, 1e4, 0.8)
    )
    t_kernel = best_of(kernel)
    t_synth = best_of(synthesise)
    print(f"{args.duration:g} s of sea at dt = 1 ms ({n_steps:,} steps), one core")
    print(f"radiation state space: order {ss.order}, fit error {ss.fit_error:.3%}")
    rows = [
        ("bare numba RK4, order-4 radiation", t_bare4),
        (f"bare numba RK4, order-{ss.order} radiation", t_bare),
        ("wec_gym heave kernel (recording)", t_kernel),
    ]
    for name, t in rows:
        print(
            f"  {name:<38s} {n_steps / t / 1e6:7.2f} M steps/s  {args.duration / t:9,.0f} x real time"
        )
    print(f"  kernel / bare order-4 reference:       {t_bare4 / t_kernel:.2f}")
    print(f"  wave synthesis of the record:          {t_synth * 1e3:7.1f} ms "
          f"({t_synth / t_kernel:.1%} of the simulation)")  # fmt: skip


if __name__ == "__main__":
    main()
