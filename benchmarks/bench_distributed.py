"""Ray against the local pool on this machine: per-task overhead and multi-seed training.

(a) The same small sweep (4 sea states, short runs) with the local process pool and as
Ray tasks on a local Ray instance of ``--cpus`` cores, beside one sea state computed
in this process (the bare reference). The overhead per task is the core time a sweep
spends beyond the bare sea states: ``(W * wall - S * t_state) / S`` for S states on W
workers.

(b) ``wec-gym train --seeds 0-7`` of a tiny run: one seed after the other in this
process, against ``--ray`` (one Tune trial per seed) on the same cores.

Usage: ``python benchmarks/bench_distributed.py [--cpus 2] [--skip-training]``; prints a
Markdown table (the figures of docs/scaling.md).
"""

from __future__ import annotations

import argparse
import math
import tempfile
import time
from pathlib import Path

import wec_gym as wg
from wec_gym.optimize import SWEEP_N_GRID, optimize_load, sweep_sea_states
from wec_gym.physics.waves import IrregularWave

SWEEP = dict(Hs=[0.5, 1.0], Tp=[4.0, 5.0], duration=100.0, tol=0.2, seeds=[0], progress=False)
TRAIN = [
    "train", "--algo", "ppo", "--seeds", "0-7", "--timesteps", "512", "--set", "n_envs=2", "n_steps=64",
    "batch_size=64", "n_epochs=1", "--env-kwargs", "warmup=10.0", "episode_duration=30.0",
    "--eval-seeds", "900", "--eval-freq", "256", "--checkpoint-freq", "256", "--no-progress",
]  # fmt: skip


def _wall(function, *args, **kwargs) -> float:
    start = time.perf_counter()
    function(*args, **kwargs)
    return time.perf_counter() - start


def _one_state(config: wg.WECConfig) -> None:
    wave = IrregularWave(Hs=SWEEP["Hs"][0], Tp=SWEEP["Tp"][0], seed=0)
    optimize_load(config, wave, SWEEP["duration"], tol=SWEEP["tol"], seeds=SWEEP["seeds"],
                  n_grid=SWEEP_N_GRID)  # fmt: skip


def bench_sweep(cpus: int) -> list[tuple[str, float, str]]:
    import ray

    config = wg.WECConfig.paper()
    _one_state(config)  # compile / load the kernels
    t_state = min(_wall(_one_state, config) for _ in range(2))
    n_states = len(SWEEP["Hs"]) * len(SWEEP["Tp"])
    rows = [("one sea state in this process", t_state, "the bare reference")]

    def overhead(wall: float) -> str:
        per_task = (cpus * wall - n_states * t_state) / n_states
        return f"overhead {per_task:.2f} core-s per task"

    pool = _wall(sweep_sea_states, config, workers=cpus, **SWEEP)
    rows.append((f"{n_states} states, local pool of {cpus}", pool, overhead(pool)))
    rows.append((f"ray.init (local, {cpus} cores)",
                 _wall(ray.init, num_cpus=cpus, include_dashboard=False, log_to_driver=False),
                 "once per sweep command"))  # fmt: skip
    try:
        cold = _wall(sweep_sea_states, config, backend="ray", **SWEEP)
        rows.append((f"{n_states} states on Ray, new workers", cold, overhead(cold)))
        warm = _wall(sweep_sea_states, config, backend="ray", **SWEEP)
        rows.append((f"{n_states} states on Ray, warm workers", warm, overhead(warm)))

        @ray.remote
        def nothing() -> None:
            return None

        ray.get([nothing.remote() for _ in range(10)])
        trip = _wall(lambda: ray.get([nothing.remote() for _ in range(200)])) / 200
        rows.append(("an empty Ray task", trip, "submit and get, amortised over 200"))
    finally:
        ray.shutdown()
    ideal = math.ceil(n_states / cpus) * t_state
    rows.append((f"ideal: ceil({n_states}/{cpus}) x one state", ideal, "no overhead"))
    return rows


def bench_training(cpus: int) -> list[tuple[str, float, str]]:
    import ray

    from wec_gym.cli import main

    rows = []
    with tempfile.TemporaryDirectory() as folder:
        local = _wall(main, [*TRAIN, "--run-dir", str(Path(folder) / "local")])
        rows.append(("8 tiny seeds, one after the other", local, "wec-gym train --seeds 0-7"))
        ray.init(num_cpus=cpus, include_dashboard=False, log_to_driver=False)
        try:
            tuned = _wall(main, [*TRAIN, "--run-dir", str(Path(folder) / "ray"), "--ray", "auto"])
        finally:
            ray.shutdown()
        rows.append((f"8 tiny seeds, Tune trials on {cpus} cores", tuned,
                     f"speed-up {local / tuned:.2f}x"))  # fmt: skip
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cpus", type=int, default=2, help="cores of the pool and of Ray")
    parser.add_argument("--skip-training", action="store_true", help="only the sweep")
    args = parser.parse_args()
    print("| measurement | wall [s] | note |", flush=True)
    print("|---|---:|---|", flush=True)
    parts = [bench_sweep] + ([] if args.skip_training else [bench_training])
    for part in parts:
        for name, seconds, note in part(args.cpus):
            print(f"| {name} | {seconds:.3f} | {note} |", flush=True)


if __name__ == "__main__":
    main()
