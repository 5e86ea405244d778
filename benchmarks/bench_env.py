"""Speed of ``WaveToWireEnv.step`` beside the raw coupled kernel, on one core.

- raw kernel: :func:`wec_gym.physics.kernel.wave_to_wire_run` called once for 120 s of
  sea (Load A, irregular waves), in substeps per second;
- ``env.step`` at the default ``ctrl_dt`` (0.25 s = 250 substeps), constant action, on
  the unwrapped env and through ``gymnasium.make`` (time limit and checkers).

The Python overhead is ``1 - env rate / (kernel rate / substeps)``. JIT compile time is
excluded (warm-up runs first). Usage::

    python benchmarks/bench_env.py [--steps 2000]
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import gymnasium as gym
import numpy as np

import wec_gym as wg


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2000, help="env steps to time")
    args = parser.parse_args()

    env = wg.WaveToWireEnv(episode_duration=args.steps * 0.25 + 10.0)
    env.reset(seed=0)
    sim = env.simulator
    assert sim is not None
    n_sub = env.n_substeps

    # raw kernel: one long call on the episode's own simulator state
    raw_steps = 120_000
    resistance = np.array([5.0])
    sim.advance(1000, resistance)  # warm-up
    t0 = time.perf_counter()
    sim.advance(raw_steps, resistance)
    kernel_rate = raw_steps / (time.perf_counter() - t0)

    action = np.zeros(1, dtype=np.float32)
    results = {}
    for name, e in [("env.step (unwrapped)", env), ("env.step (gymnasium.make)", None)]:
        if e is None:
            e = gym.make(
                "wec_gym/WaveToWire-v1", episode_duration=args.steps * 0.25 + 10.0,
                max_episode_steps=args.steps + 100,
            )  # fmt: skip
        e.reset(seed=0)
        for _ in range(20):
            e.step(action)
        t0 = time.perf_counter()
        for _ in range(args.steps):
            e.step(action)
        results[name] = args.steps / (time.perf_counter() - t0)

    ideal = kernel_rate / n_sub
    print(f"ctrl_dt = {env.ctrl_dt:g} s = {n_sub} substeps of {env.sim_dt:g} s; one core")
    print(
        f"  raw coupled kernel          {kernel_rate / 1e6:6.2f} M substeps/s -> {ideal:8,.0f} env steps/s at most"
    )
    for name, rate in results.items():
        print(f"  {name:<27s} {rate:8,.0f} env steps/s = {rate / ideal:.1%} of the kernel bound "
              f"({rate * env.ctrl_dt:,.0f} x real time)")  # fmt: skip


if __name__ == "__main__":
    main()
