"""Env steps per second of the batched env beside DummyVecEnv and the bare kernel bound.

All at ``num_envs`` = 8 and the training set-up of ``bench_training.py`` (ctrl_dt = 0.5 s
= 500 substeps of 1 ms, five observed signals, constant action), in one run:

- ``DummyVecEnv`` of 8 ``gymnasium.make`` envs (stable-baselines3's default);
- the batched env through its stable-baselines3 adapter (``WaveToWireVecEnv``, which
  builds the ``infos`` list SB3 wants) and through the Gymnasium vector API, on one
  numba thread and on ``--threads``;
- the bare kernel bound: the batch's compiled loop of the per-plant control intervals
  alone (no actions, observations, rewards, infos or checks), on the same threads.

Episodes are longer than the timed steps, so no reset is timed (resets cost the same
in every variant: the sub-envs' own). Each figure is the best of ``--repeats`` timings,
as other work on the machine slows single runs. Usage::

    python benchmarks/bench_vector_env.py [--steps 200] [--threads 2] [--repeats 3]
"""

from __future__ import annotations

import argparse
import os
import time
from collections.abc import Callable
from functools import partial

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import gymnasium as gym
import numba as nb
import numpy as np

import wec_gym  # noqa: F401  (registers the envs)
from wec_gym.envs import ENV_ID, WaveToWireVectorEnv
from wec_gym.physics.batch import (
    PlantBatch,
    control_intervals,
    control_intervals_parallel,
    run_threaded,
)
from wec_gym.physics.kernel_interface import compiled_entry

N_ENVS = 8
SETUP = {
    "ctrl_dt": 0.5,
    "observations": ("eta", "velocity", "dc_voltage", "position", "resistance"),
}


def best_rate(step: Callable[[], object], n_steps: int, repeats: int) -> float:
    """Env steps per second (``N_ENVS`` per call of ``step``), best of ``repeats``."""
    for _ in range(5):
        step()  # compile, warm caches
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(n_steps):
            step()
        best = min(best, time.perf_counter() - t0)
    return N_ENVS * n_steps / best


def bare_step(
    entry: Callable[..., object],
    arguments: tuple[object, ...],
    threads: int,
    batch: PlantBatch,
    n_substeps: int,
) -> None:
    """One control interval of every plant by the compiled loop alone."""
    run_threaded(entry, arguments, threads)
    batch.step_index += n_substeps


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=200, help="vector steps per timing")
    parser.add_argument(
        "--threads", type=int, default=2, help="numba threads of the parallel runs"
    )
    parser.add_argument("--repeats", type=int, default=3, help="timings; the best counts")
    args = parser.parse_args()
    from stable_baselines3.common.vec_env import DummyVecEnv

    from wec_gym.envs.sb3_vec_env import WaveToWireVecEnv

    limit = 10 * (args.steps * (args.repeats + 1) + 10)  # no reset while timing
    actions = np.zeros((N_ENVS, 1), dtype=np.float32)
    rates: dict[str, float] = {}

    dummy = DummyVecEnv([lambda: gym.make(ENV_ID, max_episode_steps=limit, **SETUP)] * N_ENVS)
    dummy.seed(0)
    dummy.reset()
    rates["DummyVecEnv, 8 single envs"] = best_rate(
        partial(dummy.step, actions), args.steps, args.repeats
    )

    bound: dict[int, float] = {}
    for threads in (1, args.threads):
        sb3 = WaveToWireVecEnv(
            num_envs=N_ENVS, max_episode_steps=limit, num_threads=threads, **SETUP
        )
        sb3.seed(0)
        sb3.reset()
        rates[f"batched, SB3 VecEnv, {threads} thread(s)"] = best_rate(
            partial(sb3.step, actions), args.steps, args.repeats
        )
        vector = WaveToWireVectorEnv(N_ENVS, max_episode_steps=limit, num_threads=threads, **SETUP)
        vector.reset(seed=0)
        rates[f"batched, Gymnasium VectorEnv, {threads} thread(s)"] = best_rate(
            partial(vector.step, actions), args.steps, args.repeats
        )
        # the bare bound: the compiled loop of control intervals on fresh plants
        fresh = WaveToWireVectorEnv(N_ENVS, max_episode_steps=limit, **SETUP)
        fresh.reset(seed=0)
        batch = fresh.batch
        batch.resistance[:] = vector.envs[0].resistance_of(0.0)
        plants = batch.kernel_arguments()
        arguments = (
            np.ones(N_ENVS, dtype=np.bool_), batch.eta, *plants[:13], batch.dt,
            vector.n_substeps, *plants[15:],
        )  # fmt: skip
        entry = compiled_entry(
            control_intervals_parallel if threads > 1 else control_intervals, *arguments
        )

        bound[threads] = best_rate(
            partial(bare_step, entry, arguments, threads, batch, fresh.n_substeps),
            args.steps,
            args.repeats,
        )
        rates[f"bare kernel bound, {threads} thread(s)"] = bound[threads]

    print(
        f"{N_ENVS} envs, ctrl_dt = {SETUP['ctrl_dt']} s = {vector.n_substeps} substeps; "
        f"numba threading layer {nb.threading_layer()}, {os.cpu_count()} CPUs, "
        f"load average {os.getloadavg()[0]:.2f}"
    )
    print(f"  {'variant':<42s} {'env steps/s':>12s} {'of bound':>9s} {'vs Dummy':>9s}")
    dummy_rate = rates["DummyVecEnv, 8 single envs"]
    for name, rate in rates.items():
        threads = args.threads if f"{args.threads} thread" in name else 1
        print(
            f"  {name:<42s} {rate:12,.0f} {rate / bound[threads]:9.1%} {rate / dummy_rate:8.2f}x"
        )


if __name__ == "__main__":
    main()
