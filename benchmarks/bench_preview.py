"""Wall time of the clairvoyant preview reference on one episode, beside a constant load.

One 300 s episode (after 60 s warm-up) of the seed study's irregular sea, seed 1000,
run by :func:`wec_gym.evaluation.evaluate` with :class:`agents.preview.PreviewAgent` at
the benchmark's settings (``agents.suite.PREVIEW_SETTINGS``), at the quick suite's, and
with the look-ahead on the plant's own 1 ms step; and the same episode with a constant
load (the reference: the plant alone). Pin it to one core:

    taskset -c 1 python benchmarks/bench_preview.py
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from agents.baselines import ConstantLoadAgent
from agents.preview import PreviewAgent
from agents.suite import PREVIEW_SETTINGS, QUICK_PREVIEW_SETTINGS
from wec_gym.envs import EnvConfig, SeaState
from wec_gym.evaluation import evaluate


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=300.0, help="episode [s]")
    parser.add_argument("--exact", action="store_true", help="also the 1 ms look-ahead (slow)")
    args = parser.parse_args(argv)
    cfg = EnvConfig(
        sea_state=SeaState(Hs=0.8, Tp=2 * np.pi / 0.8), warmup=60.0,
        episode_duration=args.duration,
    )  # fmt: skip
    runs = {
        "constant load (plant alone)": ConstantLoadAgent(2.84, cfg),
        f"preview, benchmark settings {PREVIEW_SETTINGS}": PreviewAgent(cfg, **PREVIEW_SETTINGS),
        f"preview, quick settings {QUICK_PREVIEW_SETTINGS}": PreviewAgent(
            cfg, **QUICK_PREVIEW_SETTINGS
        ),
    }
    if args.exact:
        exact = dict(PREVIEW_SETTINGS, lookahead_dt=None)
        runs[f"preview, look-ahead on the plant's step {exact}"] = PreviewAgent(cfg, **exact)
    evaluate(runs["constant load (plant alone)"], cfg.replace(episode_duration=1.0), [0])
    for name, agent in runs.items():
        evaluate(agent, cfg.replace(episode_duration=1.0, warmup=1.0), [0])  # compile, load
        t0 = time.perf_counter()
        result = evaluate(agent, cfg, [1000])
        wall = time.perf_counter() - t0
        print(
            f"{name}: {wall:.1f} s per {args.duration:g} s episode, "
            f"P_load {result.mean_load_power[0]:.1f} W"
        )


if __name__ == "__main__":
    main()
