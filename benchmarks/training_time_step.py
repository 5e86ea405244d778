"""Does a policy care about the plant's time step? PPO specialists trained at 1, 2.5, 4 ms.

Trains the seed study's irregular specialist (PM, Hs 0.8 m, Tp 7.85 s; the shipped
``ppo-specialist`` set-up: ``ctrl_dt`` 0.5 s, five observed signals, the shipped PPO
hyperparameters) with the plant's ``sim_dt`` of 1, 2.5 and 4 ms, the same budget and the
same training seeds, and scores every final policy on the validated 1 ms plant, on
held-out evaluation seeds, as a ratio to the golden-section oracle's constant resistance
on the same waves. Runs go to ``<runs>/sim_dt-<ms>ms-seed<k>``; a finished run is not
trained again and a stopped one resumes from its checkpoint, so the study resumes where it
stopped. Each run's wall time and score are journaled to ``<output>.jsonl`` as they
finish; the Markdown table is written at the end. Usage::

    python benchmarks/training_time_step.py [--seeds 0 1 2] [--timesteps 300000]
        [--runs runs/time_step] [--output docs/training_time_step.md] [--workers 2]
"""

from __future__ import annotations

import argparse
import json
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

SIM_DTS = (1e-3, 2.5e-3, 4e-3)
ENV_KWARGS: dict[str, Any] = {
    "ctrl_dt": 0.5,
    "observations": ("eta", "velocity", "dc_voltage", "position", "resistance"),
}
#: Held-out evaluation seeds: the benchmark's (1000 and up), never trained or selected on.
EVAL_SEEDS = tuple(range(1000, 1010))


def _train(sim_dt: float, seed: int, timesteps: int, runs: Path) -> dict[str, Any]:
    import torch

    from training.train import train

    torch.set_num_threads(1)
    run_dir = runs / f"sim_dt-{sim_dt * 1e3:g}ms-seed{seed}"
    if not (run_dir / "model.zip").is_file():
        resume = (run_dir / "checkpoints" / "state.json").is_file()
        t0 = time.perf_counter()
        train(
            "ppo", run_dir=run_dir, env_kwargs={**ENV_KWARGS, "sim_dt": sim_dt},
            total_timesteps=timesteps, seed=seed, progress=False, resume=resume,
        )  # fmt: skip
        wall = time.perf_counter() - t0
    else:
        wall = float("nan")
    return {"sim_dt": sim_dt, "seed": seed, "run_dir": str(run_dir), "train_wall_s": wall}


def _oracle_power(oracle_resistance: float) -> np.ndarray:
    """Mean load power [W] of the oracle's constant resistance on each evaluation seed,
    on the validated 1 ms plant: the same for every run, so computed once."""
    from agents.baselines import ConstantLoadAgent
    from wec_gym.envs import EnvConfig
    from wec_gym.evaluation import evaluate

    plant = EnvConfig(**ENV_KWARGS)
    return evaluate(ConstantLoadAgent(oracle_resistance, plant), plant, EVAL_SEEDS).mean_load_power


def _score(row: dict[str, Any], oracle_power: np.ndarray) -> dict[str, Any]:
    from agents.policies import load_policy
    from wec_gym.envs import EnvConfig
    from wec_gym.evaluation import evaluate

    plant = EnvConfig(**ENV_KWARGS)  # the validated 1 ms plant
    policy = load_policy(Path(row["run_dir"]) / "model.zip")
    ratio = evaluate(policy, plant, EVAL_SEEDS).mean_load_power / oracle_power
    return {**row, "ratio": ratio.tolist(), "mean_ratio": float(np.mean(ratio))}


def main() -> None:
    from wec_gym.benchmark import QUICK, reference_loads
    from wec_gym.sweeps import RecordJournal

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--timesteps", type=int, default=300_000)
    parser.add_argument("--runs", type=Path, default=Path("runs/time_step"))
    parser.add_argument("--output", type=Path, default=Path("docs/training_time_step.md"))
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    journal = RecordJournal(args.output.with_suffix(".jsonl"), "training time-step study")
    done = journal.resume()
    sea = QUICK.sea_state("seed-irregular")
    oracle_resistance = reference_loads(QUICK, sea).oracle_resistance
    todo = [
        (dt, s) for dt in SIM_DTS for s in args.seeds
        if json.dumps([dt, s, args.timesteps]) not in done
    ]  # fmt: skip
    oracle_power = _oracle_power(oracle_resistance) if todo else None
    with ProcessPoolExecutor(args.workers) as pool:
        futures = [pool.submit(_train, dt, s, args.timesteps, args.runs) for dt, s in todo]
        for (dt, s), future in zip(todo, futures, strict=True):
            assert oracle_power is not None
            row = _score(future.result(), oracle_power)
            row["key"] = json.dumps([dt, s, args.timesteps])
            done[row["key"]] = row
            journal.append(row)
            print(f"sim_dt {dt * 1e3:g} ms seed {s}: ratio {row['mean_ratio']:.4f}", flush=True)
    rows = [r for r in done.values() if json.loads(r["key"])[2] == args.timesteps]
    args.output.write_text(page(rows, args))
    print(f"written to {args.output}")


def page(rows: list[dict[str, Any]], args: argparse.Namespace) -> str:
    """The Markdown page of the study: method, scores per plant, paired differences."""
    mean = {(r["sim_dt"], r["seed"]): float(np.mean(r["ratio"])) for r in rows}
    seeds = sorted({seed for _, seed in mean})
    lines = [
        "# Training on a coarser plant: does the policy care about the time step?",
        "",
        f"Written by `python benchmarks/training_time_step.py --seeds {' '.join(map(str, seeds))} "
        f"--timesteps {args.timesteps}`. PPO specialists of the seed study's irregular sea "
        "(Pierson-Moskowitz, Hs 0.8 m, Tp 7.85 s; the shipped PPO hyperparameters, "
        f"`ctrl_dt` 0.5 s, five observed signals, {args.timesteps} env steps) are trained "
        "with the plant integrated at `sim_dt` 1, 2.5 and 4 ms, with the same training "
        "seeds, and every final policy (`model.zip`, no checkpoint selection) is scored "
        f"on the validated 1 ms plant on the held-out wave seeds {EVAL_SEEDS[0]}-"
        f"{EVAL_SEEDS[-1]}, as its ratio of load power to the golden-section oracle's "
        "constant resistance on the same waves. The plant's load power is within 0.03 % of "
        "its converged value at 1 ms and within 0.48 % at 4 ms, worst case over regular "
        "and irregular waves and constant and jumping loads ([time_step.md](time_step.md)).",
        "",
        "| sim_dt [ms] | substeps per action | mean ratio to oracle [-] | std over training "
        "seeds [-] | per training seed [-] | training wall time per run [s] |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for dt in SIM_DTS:
        chosen = sorted((r for r in rows if r["sim_dt"] == dt), key=lambda r: r["seed"])
        if not chosen:
            continue
        means = np.array([mean[dt, r["seed"]] for r in chosen])
        spread = means.std(ddof=1) if means.size > 1 else float("nan")
        wall = np.nanmean([r["train_wall_s"] for r in chosen])
        lines.append(
            f"| {dt * 1e3:g} | {round(ENV_KWARGS['ctrl_dt'] / dt)} | {means.mean():.4f} "
            f"| {spread:.4f} | {', '.join(f'{m:.4f}' for m in means)} | {wall:.0f} |"
        )
    lines += [
        "",
        "Paired by training seed (the same seed trains on both plants), against 1 ms:",
        "",
        "| sim_dt [ms] | ratio difference per training seed [-] | mean difference [-] |",
        "| --- | --- | --- |",
    ]
    for dt in SIM_DTS[1:]:
        diffs = [mean[dt, s] - mean[SIM_DTS[0], s] for s in seeds if (dt, s) in mean]
        if diffs:
            lines.append(
                f"| {dt * 1e3:g} | {', '.join(f'{d:+.4f}' for d in diffs)} "
                f"| {np.mean(diffs):+.4f} |"
            )
    reference = np.array([mean[SIM_DTS[0], s] for s in seeds if (SIM_DTS[0], s) in mean])
    if reference.size > 1:
        spread = reference.std(ddof=1)
        inside = [
            f"{dt * 1e3:g} ms"
            for dt in SIM_DTS[1:]
            if any(k[0] == dt for k in mean)
            and abs(np.mean([mean[dt, s] - mean[SIM_DTS[0], s] for s in seeds])) <= spread
        ]
        lines += [
            "",
            f"Rule: a coarser plant is as good for training where its mean paired difference "
            f"lies within the 1 ms policies' standard deviation over training seeds "
            f"({spread:.4f}). Within it: {', '.join(inside) if inside else 'none'}.",
        ]
    lines += [
        "",
        "Wall times are of runs two at a time on a two-core machine that was doing other "
        "work; `benchmarks/bench_training.py` measures the speed of each plant alone.",
        "",
    ]
    return "\n".join(lines)


if __name__ == "__main__":
    main()
