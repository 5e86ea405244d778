"""Speed of the wave-to-wire kernel: simulated 1 ms steps per second on one core.

Runs, in one process and on one core, 600 s of irregular sea (Hs 0.8 m, Tp 7.85 s):

- a bare numba RK4 loop of a heave equation with a 4th-order radiation state space and a
  single cosine force (the reference: the least a kernel of this model can do);
- ``simulate()`` with the mechanics-only path (linear damper PTO);
- ``simulate()`` with the coupled generator, cable, diode bridge and Load A;
- wave synthesis of the same record (components and Hermite tables).

Each timing is the best of three after a warm-up run, so JIT compilation is excluded;
``simulate()`` is timed end to end (wave tables, radiation model from cache, recording
every 10 ms). Usage::

    python benchmarks/bench_kernel.py [--duration 600]
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numba as nb
import numpy as np

import wec_gym as wg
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
    coupled = wg.WECConfig.paper()  # generator, cable, bridge, Load A 3 ohm
    damper = coupled.with_pto(wg.LinearDamperPTO(c=4.0e4))
    hydro = coupled.hydro
    ss = hydro.radiation_state_space
    stiffness = coupled.buoy.hydrostatic_stiffness
    wave = wg.IrregularWave(Hs=0.8, Tp=2 * np.pi / 0.8, seed=1)

    def synthesise():
        comps = wave.components()
        amp = hydro.excitation_at(comps.omega) * comps.complex_amplitude
        HermiteTable.from_harmonics(comps.omega, comps.complex_amplitude, args.duration + dt)
        return HermiteTable.from_harmonics(comps.omega, amp, args.duration + dt)

    a4 = np.diag([-0.5, -1.0, -2.0, -3.0])
    b4, c4 = np.ones(4), np.full(4, 1e3)

    def bare():
        bare_rk4(n_steps, dt, coupled.inertia, stiffness, 4e4, a4, b4, c4, 1e4, 0.8)

    def run(config):
        return lambda: wg.simulate(config, wave, args.duration, dt, record_dt=0.01)

    timings = {}
    for name, fn in [
        ("bare numba RK4, order-4 radiation", bare),
        (f"simulate(), damper, order-{ss.order} radiation", run(damper)),
        ("simulate(), generator + bridge + Load A", run(coupled)),
        ("wave synthesis of the record", synthesise),
    ]:
        fn()  # warm-up: JIT compile and caches
        timings[name] = best_of(fn)
    print(f"{args.duration:g} s of sea at dt = 1 ms ({n_steps:,} steps), one core")
    print(f"radiation state space: order {ss.order}, fit error {ss.fit_error:.3%}")
    for name, t in list(timings.items())[:3]:
        print(
            f"  {name:<44s} {n_steps / t / 1e6:6.2f} M steps/s  {args.duration / t:8,.0f} x real time"
        )
    t_ref, t_mech, t_coupled, t_synth = timings.values()
    print(f"  mechanics-only / bare reference:             {t_ref / t_mech:6.2f}")
    print(f"  coupled / mechanics-only:                    {t_mech / t_coupled:6.2f}")
    print(
        f"  wave synthesis: {t_synth * 1e3:.1f} ms = {t_synth / t_mech:.1%} of the mechanics-only run"
    )


if __name__ == "__main__":
    main()
