"""Training throughput: env steps per second during ``learn`` and the env's share of it.

For PPO, SAC and recurrent PPO with the shipped hyperparameters (``training/hyperparams``)
on the training set-up (``ctrl_dt`` = 0.5 s, five observed signals, ``VecNormalize``),
side by side in one run:

- ``dummy``: stable-baselines3's ``DummyVecEnv`` of single envs with torch's default
  thread count (the set-up before the batched env);
- ``batched``: the batched env (:class:`~wec_gym.envs.sb3_vec_env.WaveToWireVecEnv`,
  what ``wec-gym train`` uses) with the same torch threads;
- ``batched, 1 torch thread``: the same with ``torch.set_num_threads(1)``;
- ``batched, 1 torch thread, sim_dt 4 ms``: the same on the cheaper training plant
  (``--sim-dt``; 125 substeps per control interval instead of 500).

The env is timed from outside the learner: a ``VecEnvWrapper`` adds up the wall time of
``step`` and ``reset``, so the share is the env's time over the whole ``learn`` call (the
rest is the policy, the optimiser and SB3's bookkeeping). Each variant first learns a
short warm-up (numba and torch compilation, first rollouts) that is not timed. Usage::

    python benchmarks/bench_training.py [--algos ppo sac recurrentppo] [--ppo-steps 16384]
        [--sac-steps 4000] [--recurrentppo-steps 4096]
"""

from __future__ import annotations

import argparse
import time
from typing import Any

import gymnasium as gym
import torch
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper

import wec_gym  # noqa: F401  (registers the env)
from training.train import load_hyperparams, parse_policy_kwargs, training_envs

ENV_ID = "wec_gym/WaveToWire-v1"
ENV_KWARGS = {
    "ctrl_dt": 0.5,
    "observations": ("eta", "velocity", "dc_voltage", "position", "resistance"),
}


class TimedVecEnv(VecEnvWrapper):
    """Adds the wall time of the wrapped vector env's step and reset to ``total`` [s]."""

    def __init__(self, venv: VecEnv) -> None:
        super().__init__(venv)
        self.total = 0.0

    def reset(self) -> Any:
        t = time.perf_counter()
        out = self.venv.reset()
        self.total += time.perf_counter() - t
        return out

    def step_wait(self) -> Any:
        t = time.perf_counter()
        out = self.venv.step_wait()
        self.total += time.perf_counter() - t
        return out


def make_venv(kind: str, n_envs: int, sim_dt: float) -> VecEnv:
    """The ``n_envs`` training envs, made by ``wec-gym train``'s own code for ``kind``."""
    from wec_gym.envs import EnvConfig

    env_config = EnvConfig(**{**ENV_KWARGS, "sim_dt": sim_dt})  # type: ignore[arg-type]
    return training_envs(ENV_ID, env_config, n_envs, 0, kind)  # type: ignore[no-any-return]


def measure(algo: str, kind: str, steps: int, sim_dt: float = 1e-3) -> tuple[float, float]:
    """``(env steps/s, env share of the wall time)`` of ``learn(steps)``."""
    from sb3_contrib import RecurrentPPO
    from stable_baselines3 import PPO, SAC
    from stable_baselines3.common.vec_env import VecNormalize

    hp = load_hyperparams(algo, ENV_ID)
    for key in ("n_timesteps", "normalize", "env_kwargs"):
        hp.pop(key, None)
    policy = hp.pop("policy")
    n_envs = hp.pop("n_envs", 1)
    hp["policy_kwargs"] = parse_policy_kwargs(hp.get("policy_kwargs"))
    timed = TimedVecEnv(make_venv(kind, n_envs, sim_dt))
    venv = VecNormalize(timed, gamma=hp["gamma"])
    cls = {"ppo": PPO, "sac": SAC, "recurrentppo": RecurrentPPO}[algo]
    model = cls(policy, venv, seed=0, verbose=0, **hp)
    model.learn(min(steps, 2048))  # warm-up: compilation, first rollouts
    timed.total = 0.0
    t = time.perf_counter()
    model.learn(steps, reset_num_timesteps=False)
    wall = time.perf_counter() - t
    return steps / wall, timed.total / wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--algos", nargs="+", default=["ppo", "sac", "recurrentppo"])
    parser.add_argument("--ppo-steps", type=int, default=16384)
    parser.add_argument("--sac-steps", type=int, default=4000)
    parser.add_argument("--recurrentppo-steps", type=int, default=4096)
    parser.add_argument("--sim-dt", type=float, default=4e-3, help="cheaper plant [s]")
    args = parser.parse_args()
    default_threads = torch.get_num_threads()
    gym.logger.min_level = 40
    print(f"torch {torch.__version__}, default threads {default_threads}")
    print("algo          vec env   torch threads  sim_dt [ms]  env steps/s   env share")
    for algo in args.algos:
        steps = getattr(args, f"{algo}_steps")
        for kind, threads, sim_dt in (("dummy", default_threads, 1e-3),
                                      ("batched", default_threads, 1e-3), ("batched", 1, 1e-3),
                                      ("batched", 1, args.sim_dt)):  # fmt: skip
            torch.set_num_threads(threads)
            rate, share = measure(algo, kind, steps, sim_dt)
            print(f"{algo:<13} {kind:<9} {threads:>13} {sim_dt * 1e3:>12g} {rate:>12.0f} "
                  f"{share:>11.0%}", flush=True)  # fmt: skip
        torch.set_num_threads(default_threads)


if __name__ == "__main__":
    main()
