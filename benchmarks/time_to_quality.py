"""Wall time until a PPO specialist first scores +8 % over the oracle, before and after.

Trains the seed study's irregular specialist (the YAML's task: PM Hs 0.8 m, Tp 7.85 s,
``ctrl_dt`` 0.5 s, five observed signals, the shipped PPO hyperparameters) and stops at
the first held-out evaluation (wave seeds 900-902, every ``--eval-freq`` env steps, on
the validated 1 ms plant) whose mean load power reaches ``--target`` times the
golden-section oracle's constant resistance on the same waves. Set-ups, one after the
other in one run on this machine:

- ``before``: SB3's ``DummyVecEnv`` of single envs, torch's default threads, 1 ms plant
  (how the shipped specialist was trained);
- ``before, 1 torch thread``: the same on one torch thread (what the thread count
  alone gives);
- ``after``: the batched env, one torch thread, the training plant's ``sim_dt`` of
  ``--sim-dt`` (the training default).

The wall time counts ``train`` from its call (env construction, compilation and the
evaluations included). Usage::

    python benchmarks/time_to_quality.py [--target 1.08] [--budget 300000] [--seed 0]
        [--sim-dt 0.004] [--runs runs/time_to_quality]
"""

from __future__ import annotations

import argparse
import shutil
import time
from pathlib import Path
from typing import Any

import torch

EVAL_SEEDS = (900, 901, 902)


class TargetReached(Exception):
    """Raised by the evaluation hook to end training at the target."""


def oracle_power() -> float:
    """Mean load power [W] of the oracle's constant resistance on the evaluation seeds."""
    from agents.baselines import ConstantLoadAgent
    from training.train import load_hyperparams
    from wec_gym.benchmark import QUICK, reference_loads
    from wec_gym.envs import ENV_ID, EnvConfig
    from wec_gym.evaluation import evaluate

    cfg = EnvConfig(**load_hyperparams("ppo", ENV_ID)["env_kwargs"])
    resistance = reference_loads(QUICK, QUICK.sea_state("seed-irregular")).oracle_resistance
    return float(
        evaluate(ConstantLoadAgent(resistance, cfg), cfg, EVAL_SEEDS).mean_load_power.mean()
    )


def time_to_target(
    name: str, runs: Path, target_power: float, budget: int, seed: int, eval_freq: int,
    **options: Any,
) -> dict[str, Any]:  # fmt: skip
    """Train until the target; the wall time and env steps when it was first reached."""
    from training.train import train

    run_dir = runs / name.replace(", ", "-").replace(" ", "-")
    shutil.rmtree(run_dir, ignore_errors=True)
    reached: dict[str, Any] = {}
    t0 = time.perf_counter()

    def hook(row: dict[str, float], checkpoint: Path) -> None:
        if row["mean_load_power"] >= target_power and not reached:
            reached.update(wall_s=time.perf_counter() - t0, timesteps=row["timesteps"])
            raise TargetReached

    try:
        train(
            "ppo", run_dir=run_dir, total_timesteps=budget, seed=seed, eval_seeds=EVAL_SEEDS,
            eval_freq=eval_freq, checkpoint_freq=10 * budget, progress=False,
            on_evaluation=hook, **options,
        )  # fmt: skip
    except TargetReached:
        pass
    return {"name": name, **reached, "total_wall_s": time.perf_counter() - t0}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--target", type=float, default=1.08)
    parser.add_argument("--budget", type=int, default=300_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--eval-freq", type=int, default=10_000)
    parser.add_argument("--sim-dt", type=float, default=4e-3)
    parser.add_argument("--runs", type=Path, default=Path("runs/time_to_quality"))
    args = parser.parse_args()
    target = args.target * oracle_power()
    print(f"target: {target:.1f} W ({args.target:g} x the oracle on seeds {EVAL_SEEDS})")
    default_threads = torch.get_num_threads()
    setups = {
        "before": dict(vec_env="dummy", torch_threads=default_threads),
        "before, 1 torch thread": dict(vec_env="dummy", torch_threads=1),
        "after": dict(vec_env="batched", torch_threads=1, env_kwargs={"sim_dt": args.sim_dt}),
    }
    for name, options in setups.items():
        out = time_to_target(
            name, args.runs, target, args.budget, args.seed, args.eval_freq, **options
        )
        if "wall_s" in out:
            print(f"{name}: +{args.target - 1:.0%} after {out['wall_s']:.0f} s "
                  f"({out['timesteps']:.0f} env steps); {options}", flush=True)  # fmt: skip
        else:
            print(f"{name}: target not reached in {args.budget} env steps "
                  f"({out['total_wall_s']:.0f} s); {options}", flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
