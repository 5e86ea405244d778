"""Training throughput: env steps per second during ``learn`` for PPO and SAC, and the
env's share of PPO's wall time, on this machine's cores.

The env is timed from inside: a wrapper adds up the wall time of ``env.step`` and
``env.reset`` in every copy, so the share is the env's time over the whole ``learn``
call (the rest is the policy, the optimiser and SB3's bookkeeping). Uses the shipped
PPO hyperparameters (8 envs in a DummyVecEnv) and the SAC ones (1 env, a gradient step
every 8 env steps). Usage::

    python benchmarks/bench_training.py [--ppo-steps 32768] [--sac-steps 8000]
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym

import wec_gym  # noqa: F401  (registers the env)
from training.train import load_hyperparams, parse_policy_kwargs

OBSERVATIONS = ("eta", "velocity", "dc_voltage", "position", "resistance")


class Timed(gym.Wrapper):  # type: ignore[type-arg]
    """Adds the wall time of step and reset to a shared counter [s]."""

    total = 0.0

    def step(self, action):  # type: ignore[no-untyped-def]
        t = time.perf_counter()
        out = self.env.step(action)
        Timed.total += time.perf_counter() - t
        return out

    def reset(self, **kwargs):  # type: ignore[no-untyped-def]
        t = time.perf_counter()
        out = self.env.reset(**kwargs)
        Timed.total += time.perf_counter() - t
        return out


def measure(algo: str, steps: int) -> tuple[float, float]:
    from stable_baselines3 import PPO, SAC
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    hp = load_hyperparams(algo, "wec_gym/WaveToWire-v0")
    for key in ("n_timesteps", "policy", "normalize"):
        hp.pop(key)
    n_envs = hp.pop("n_envs")
    hp["policy_kwargs"] = parse_policy_kwargs(hp["policy_kwargs"])
    venv = make_vec_env(
        "wec_gym/WaveToWire-v0", n_envs=n_envs, seed=0, vec_env_cls=DummyVecEnv,
        env_kwargs={"ctrl_dt": 0.5, "observations": OBSERVATIONS}, wrapper_class=Timed,
    )  # fmt: skip
    venv = VecNormalize(venv, gamma=hp["gamma"])
    model = (PPO if algo == "ppo" else SAC)("MlpPolicy", venv, seed=0, verbose=0, **hp)
    model.learn(min(steps, 2048))  # warm-up: JIT compile, first rollouts
    Timed.total = 0.0
    t = time.perf_counter()
    model.learn(steps, reset_num_timesteps=False)
    wall = time.perf_counter() - t
    return steps / wall, Timed.total / wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ppo-steps", type=int, default=32768)
    parser.add_argument("--sac-steps", type=int, default=8000)
    args = parser.parse_args()
    for algo, steps in (("ppo", args.ppo_steps), ("sac", args.sac_steps)):
        rate, share = measure(algo, steps)
        print(f"{algo}: {rate:7.0f} env steps/s during learn; env share of wall time {share:.0%}")


if __name__ == "__main__":
    main()
