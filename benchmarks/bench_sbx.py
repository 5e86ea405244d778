"""SB3's SAC against sbx's JAX SAC, TQC and CrossQ: training throughput and final score.

sbx (PyPI ``sbx-rl``) re-implements SAC-family learners in JAX behind stable-baselines3's
API. This benchmark asks whether it trains our env faster to the same score. Every learner
gets the shipped SAC hyperparameters (``training/hyperparams/sac.yml``: ``ctrl_dt`` 0.5 s,
five observed signals, ``VecNormalize``, net_arch [64, 64], one gradient step per 8 env
steps), the batched env (:class:`~wec_gym.envs.sb3_vec_env.WaveToWireVecEnv`, one sub-env)
and one thread (``torch.set_num_threads(1)``; XLA without its multi-threaded Eigen and
with one intra-op thread). Where a setting has no meaning for an algorithm its own
default holds:

- TQC takes SAC's settings as they are (plus its defaults: 25 quantiles per critic, two
  dropped per critic);
- CrossQ has no target network, so ``tau`` is dropped; its batch normalisation (actor and
  critic), actor update every third critic update (``policy_delay`` 3) and Adam with
  ``b1`` 0.5 are sbx's defaults. Its learning rate (3e-4; sbx's default is 1e-3) and
  ``net_arch`` ([64, 64] for both networks; sbx's default critic is [1024, 1024]) are
  SAC's.

Two measurements, side by side in one run:

- throughput: each learner first learns ``learning_starts`` + ``--warmup`` steps, not
  timed (the buffer's random steps, then gradient steps: numba, torch and JIT
  compilation), then ``learn(--steps)`` is timed ``--repeats`` times, the learners taking
  turns so that load from other work on the machine falls on all of them alike. Reported:
  env steps per wall second (median of the repeats), env steps per CPU second of this
  process (less sensitive to a busy machine) and the env's share of the wall time;
- score: each learner trains ``--budget`` env steps from scratch (one ``learn`` call, so
  its wall time includes compilation) for each of ``--train-seeds``; the final policy,
  with the training observation normalisation, is evaluated deterministically with
  :func:`wec_gym.evaluation.evaluate` on held-out wave seeds 1000-1002 of the quick
  suite's ``seed-irregular`` sea (the training env's own sea and episode). Reported: the
  mean load power [W] and its ratio to the oracle constant resistance
  (:func:`wec_gym.benchmark.reference_loads`) on the same seeds.

Measured on a 2-core machine shared with other work (SB3 2.9.2 with torch 2.13 CPU,
sbx 0.28.0 with jax 0.10.2; 30,000 steps, training seeds 0 and 1): after compilation sbx's
SAC took about 1.5 times as many env steps per CPU second as SB3's SAC (its gradient steps
are about three times cheaper, but choosing each action costs more than in torch, and the
env and SB3's per-step bookkeeping are the same), and a whole training run took 38 s
against 49 s of wall time (38 s against 43 s of CPU time); it scored 0.97-1.00 of the
oracle constant against SB3's 1.00-1.03. sbx's TQC and CrossQ were no faster than SB3's
SAC and scored no better: a modest speed-up of SAC alone, with no gain in score.

Without sbx installed only SB3's rows are measured. Usage::

    python benchmarks/bench_sbx.py [--algos sb3-sac sbx-sac sbx-tqc sbx-crossq]
        [--warmup 2000] [--steps 6000] [--repeats 3] [--budget 30000]
        [--train-seeds 0 1] [--no-score]
"""

from __future__ import annotations

import os

# One XLA thread; set before JAX starts (it is imported only below, by sbx).
_XLA_ONE_THREAD = "--xla_cpu_multi_thread_eigen=false intra_op_parallelism_threads=1"
os.environ["XLA_FLAGS"] = f"{os.environ.get('XLA_FLAGS', '')} {_XLA_ONE_THREAD}".strip()
os.environ.setdefault("JAX_PLATFORMS", "cpu")

import argparse  # noqa: E402
import importlib.util  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402
from dataclasses import dataclass  # noqa: E402
from typing import Any  # noqa: E402

import gymnasium as gym  # noqa: E402
import numpy as np  # noqa: E402
import torch  # noqa: E402
from bench_training import TimedVecEnv  # noqa: E402  (this folder's training benchmark)
from stable_baselines3.common.vec_env import VecNormalize  # noqa: E402

import wec_gym  # noqa: E402, F401  (registers the env)
from training.train import load_hyperparams, parse_policy_kwargs  # noqa: E402

ENV_ID = "wec_gym/WaveToWire-v1"
ALGOS = ("sb3-sac", "sbx-sac", "sbx-tqc", "sbx-crossq")
EVAL_SEEDS = (1000, 1001, 1002)
SEA = "seed-irregular"
HAS_SBX = importlib.util.find_spec("sbx") is not None


class NormalizedPolicy:
    """A trained model as a controller of raw observations: normalises them as in training."""

    def __init__(self, model: Any, venv: VecNormalize) -> None:
        self.model = model
        self.venv = venv

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, Any]:
        obs = self.venv.normalize_obs(observation)
        return self.model.predict(obs, state, episode_start, deterministic)


@dataclass
class Learner:
    """One algorithm with its env: the model, the timed raw env and the normalising wrapper."""

    model: Any
    timed: TimedVecEnv
    venv: VecNormalize
    learning_starts: int


def shipped_sac() -> tuple[str, dict[str, Any], dict[str, Any]]:
    """``(policy, algorithm kwargs, env kwargs)`` of the shipped SAC hyperparameters."""
    hp = load_hyperparams("sac", ENV_ID)
    env_kwargs = {k: tuple(v) if isinstance(v, list) else v for k, v in hp["env_kwargs"].items()}
    for key in ("n_timesteps", "normalize", "env_kwargs", "n_envs"):
        hp.pop(key, None)
    policy = hp.pop("policy")
    hp["policy_kwargs"] = parse_policy_kwargs(hp.get("policy_kwargs"))
    return policy, hp, env_kwargs


def algorithm_class(algo: str) -> type:
    if algo == "sb3-sac":
        from stable_baselines3 import SAC

        return SAC
    import sbx

    return {"sbx-sac": sbx.SAC, "sbx-tqc": sbx.TQC, "sbx-crossq": sbx.CrossQ}[algo]


def make_learner(algo: str, seed: int) -> Learner:
    """``algo`` with the shipped SAC settings (those that apply) on a fresh env."""
    from stable_baselines3.common.vec_env import VecMonitor

    from wec_gym.envs import EnvConfig
    from wec_gym.envs.sb3_vec_env import WaveToWireVecEnv

    policy, hp, env_kwargs = shipped_sac()
    if algo == "sbx-crossq":
        hp.pop("tau")  # no target network
    raw = VecMonitor(WaveToWireVecEnv(num_envs=1, env_config=EnvConfig(**env_kwargs)))
    raw.seed(seed)
    timed = TimedVecEnv(raw)
    venv = VecNormalize(timed, gamma=hp["gamma"])
    model = algorithm_class(algo)(policy, venv, seed=seed, verbose=0, device="cpu", **hp)
    return Learner(model, timed, venv, hp["learning_starts"])


def throughput(algos: list[str], warmup: int, steps: int, repeats: int) -> None:
    learners = {}
    for algo in algos:
        learner = make_learner(algo, seed=0)
        t = time.perf_counter()
        learner.model.learn(learner.learning_starts + warmup)
        print(f"  {algo}: warm-up {learner.learning_starts + warmup} steps "
              f"{time.perf_counter() - t:.1f} s", flush=True)  # fmt: skip
        learners[algo] = learner
    walls: dict[str, list[float]] = {a: [] for a in algos}
    cpus: dict[str, list[float]] = {a: [] for a in algos}
    env_times: dict[str, list[float]] = {a: [] for a in algos}
    for _ in range(repeats):
        for algo, learner in learners.items():
            learner.timed.total = 0.0
            t, c = time.perf_counter(), time.process_time()
            learner.model.learn(steps, reset_num_timesteps=False)
            walls[algo].append(time.perf_counter() - t)
            cpus[algo].append(time.process_time() - c)
            env_times[algo].append(learner.timed.total)
    print(f"\nthroughput: learn({steps}) after the warm-up, {repeats} repeats taking turns")
    print("algo          env steps/s (wall)  env steps/CPU s  env share  each repeat [steps/s]")
    for algo in algos:
        rates = [steps / w for w in walls[algo]]
        share = sum(env_times[algo]) / sum(walls[algo])
        print(f"{algo:<13} {statistics.median(rates):>18.0f} "
              f"{steps * repeats / sum(cpus[algo]):>16.0f} {share:>10.0%}  "
              + " ".join(f"{r:.0f}" for r in rates), flush=True)  # fmt: skip


def oracle_reference() -> tuple[Any, float, np.ndarray]:
    """``(env config, oracle resistance [ohm], oracle's load power per eval seed [W])``."""
    from agents.baselines import ConstantLoadAgent
    from wec_gym.benchmark import QUICK, reference_loads
    from wec_gym.envs import EnvConfig
    from wec_gym.evaluation import evaluate

    _, _, env_kwargs = shipped_sac()
    env_config = QUICK.env_config_for(SEA, base=EnvConfig(**env_kwargs))
    r = reference_loads(QUICK, QUICK.sea_state(SEA)).oracle_resistance
    power = evaluate(ConstantLoadAgent(r, env_config), env_config, seeds=EVAL_SEEDS)
    return env_config, r, np.asarray(power.mean_load_power)


def score(algos: list[str], budget: int, train_seeds: list[int]) -> None:
    from wec_gym.evaluation import evaluate

    t = time.perf_counter()
    env_config, r, oracle = oracle_reference()
    print(f"\noracle constant resistance {r:.4g} ohm ({time.perf_counter() - t:.0f} s): "
          f"{oracle.mean():.1f} W on seeds {EVAL_SEEDS} "
          f"({', '.join(f'{p:.1f}' for p in oracle)})", flush=True)  # fmt: skip
    print(f"\nscore: {budget} env steps from scratch per training seed, evaluated on {SEA}")
    print("algo          seed  train wall [s]  train CPU [s]  load power [W]  / oracle")
    summary = []
    for algo in algos:
        ratios, walls = [], []
        for seed in train_seeds:
            learner = make_learner(algo, seed)
            t, c = time.perf_counter(), time.process_time()
            learner.model.learn(budget)
            wall, cpu = time.perf_counter() - t, time.process_time() - c
            controller = NormalizedPolicy(learner.model, learner.venv)
            power = np.asarray(evaluate(controller, env_config, seeds=EVAL_SEEDS).mean_load_power)
            ratio = power.mean() / oracle.mean()
            ratios.append(ratio)
            walls.append(wall)
            print(f"{algo:<13} {seed:>4} {wall:>15.0f} {cpu:>14.0f} {power.mean():>15.1f} "
                  f"{ratio:>9.3f}", flush=True)  # fmt: skip
        summary.append((algo, statistics.mean(walls), ratios))
    print("\nalgo          mean train wall [s]  ratio to oracle per seed  mean")
    for algo, wall, ratios in summary:
        per_seed = " ".join(f"{x:.3f}" for x in ratios)
        print(f"{algo:<13} {wall:>19.0f}  {per_seed:<24}  {statistics.mean(ratios):.3f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--algos", nargs="+", choices=ALGOS, default=list(ALGOS))
    parser.add_argument("--warmup", type=int, default=2000, help="steps past learning_starts")
    parser.add_argument("--steps", type=int, default=6000, help="timed steps per repeat")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--budget", type=int, default=30_000, help="training env steps")
    parser.add_argument("--train-seeds", nargs="+", type=int, default=[0, 1])
    parser.add_argument("--no-score", action="store_true", help="throughput only")
    args = parser.parse_args()
    torch.set_num_threads(1)
    gym.logger.min_level = 40
    algos = list(args.algos)
    if not HAS_SBX:
        skipped = [a for a in algos if a.startswith("sbx-")]
        algos = [a for a in algos if not a.startswith("sbx-")]
        if skipped:
            print(f"sbx is not installed (pip install sbx-rl): skipping {', '.join(skipped)}")
    import stable_baselines3

    versions = f"stable-baselines3 {stable_baselines3.__version__}, torch {torch.__version__}"
    if HAS_SBX:
        import jax
        import sbx

        versions += f", sbx {sbx.__version__}, jax {jax.__version__}"
    print(
        f"{versions}; torch threads {torch.get_num_threads()}, XLA_FLAGS {os.environ['XLA_FLAGS']!r}"
    )
    if not algos:
        return
    print("throughput warm-up:")
    throughput(algos, args.warmup, args.steps, args.repeats)
    if not args.no_score:
        score(algos, args.budget, args.train_seeds)


if __name__ == "__main__":
    main()
