"""Convergence of the clairvoyant preview reference in its search settings.

Runs :class:`agents.preview.PreviewAgent` on full episodes (300 s after 60 s warm-up, the
quick suite's episodes) of two sea states, varying one setting at a time from a base
(horizon, candidates per interval, sweeps of coordinate descent per interval, look-ahead
step), and reports the load power against the golden-section oracle's constant on the
same waves. Each finished run is appended to the journal ``<output>.jsonl`` at once
(:class:`wec_gym.sweeps.RecordJournal`: one JSON record a line, keyed by its ``"key"``,
which holds the sea state, the settings, the seeds and the duration), and a run
already there is not repeated, so the study resumes where it stopped; the markdown
table is written at the end.

Run: ``python benchmarks/preview_convergence.py --output docs/preview_convergence.md
--sea-states seed-irregular hs1.5-tp9 long-swell-jonswap --vary horizon`` after the
default run (about 40 min on one core in all; ``--seeds``, ``--duration`` for less). The
journal ``docs/preview_convergence.jsonl`` holds every run, so a rerun only rewrites
the page.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

import numpy as np

from agents.baselines import ConstantLoadAgent
from agents.preview import PreviewAgent
from agents.suite import PREVIEW_SETTINGS, QUICK_PREVIEW_SETTINGS
from wec_gym.benchmark import FULL, QUICK, BenchmarkSeaState, BenchmarkSuite, reference_loads
from wec_gym.envs import SeaState
from wec_gym.evaluation import evaluate
from wec_gym.sweeps import RecordJournal

BASE = {"horizon": 4.0, "candidates": 8, "sweeps": 1, "lookahead_dt": 5e-3}
VARIATIONS: dict[str, tuple[Any, ...]] = {
    "horizon": (1.0, 2.0, 3.0, 5.0, 6.0),
    "candidates": (4, 6, 12, 16),
    "sweeps": (2,),
    "lookahead_dt": (2.5e-3, 1e-3),
}
#: What the journal ``<output>.jsonl`` records, for its messages.
JOURNAL_KIND = "preview convergence"
SEA_STATES = (
    QUICK.sea_state("seed-irregular"),
    BenchmarkSeaState(
        "hs1.5-tp9", SeaState(Hs=1.5, Tp=9.0), description="Pierson-Moskowitz, Hs 1.5 m, Tp 9 s"
    ),
    FULL.sea_state("long-swell-jonswap"),
)


def settings_list(vary: list[str]) -> list[dict[str, Any]]:
    """The base settings, each variation of one of the settings ``vary``, and the
    benchmark's own settings (full and quick suites)."""
    out = [dict(BASE)]
    for key in vary:
        out += [dict(BASE, **{key: v}) for v in VARIATIONS[key]]
    return [*out, dict(PREVIEW_SETTINGS), dict(QUICK_PREVIEW_SETTINGS)]


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output", type=Path, default=Path("docs/preview_convergence.md"))
    parser.add_argument("--seeds", type=int, nargs="+", default=[1000])
    parser.add_argument("--duration", type=float, default=300.0)
    names = [sea.name for sea in SEA_STATES]
    parser.add_argument("--sea-states", nargs="+", choices=names, default=names[:2])
    parser.add_argument("--vary", nargs="+", choices=list(VARIATIONS), default=list(VARIATIONS))
    args = parser.parse_args(argv)
    seas = [sea for sea in SEA_STATES if sea.name in args.sea_states]
    args.output.parent.mkdir(parents=True, exist_ok=True)
    journal = RecordJournal(args.output.with_suffix(".jsonl"), JOURNAL_KIND, item="run")
    done = journal.resume()
    suite = BenchmarkSuite(
        "preview-convergence", tuple(seas), seeds=tuple(args.seeds),
        episode_duration=args.duration, warmup=QUICK.warmup, trace_sea_state=seas[0].name,
    )  # fmt: skip
    for sea in seas:
        cfg = suite.env_config_for(sea)
        oracle_key = json.dumps([sea.name, "oracle", args.seeds, args.duration])
        if oracle_key not in done:
            ref = reference_loads(suite, sea)
            oracle = evaluate(ConstantLoadAgent(ref.oracle_resistance, cfg), cfg, args.seeds)
            row = {"key": oracle_key, "sea": sea.name, "power": oracle.mean_load_power.tolist()}
            done[oracle_key] = row
            journal.append(row)
        oracle_power = np.array(done[oracle_key]["power"])
        for settings in settings_list(args.vary):
            key = json.dumps([sea.name, settings, args.seeds, args.duration], sort_keys=True)
            if key in done:
                continue
            t0 = time.perf_counter()
            result = evaluate(PreviewAgent(cfg, **settings), cfg, args.seeds)
            wall = (time.perf_counter() - t0) / len(args.seeds)
            row = {
                "key": key, "sea": sea.name, "settings": settings,
                "power": result.mean_load_power.tolist(),
                "ratio": (result.mean_load_power / oracle_power).tolist(),
                "wall_per_episode": wall,
            }  # fmt: skip
            done[key] = row
            journal.append(row)
            print(f"{sea.name} {settings}: ratio {np.mean(row['ratio']):.4f}, {wall:.0f} s")
    rows = [row for row in done.values() if "settings" in row]
    lines = [
        "# Convergence of the clairvoyant preview reference",
        "",
        f"Written by `python benchmarks/preview_convergence.py` (seeds {args.seeds}, "
        f"{args.duration:g} s episodes after {QUICK.warmup:g} s warm-up, the suite env's "
        "0.25 s control interval and 1 ms plant step). Ratio: load power over the "
        "golden-section oracle's on the same waves. Wall: seconds per episode on one core "
        "(several studies shared the machine's two cores, so read them as rough). One "
        f"setting varies at a time from the base {BASE}.",
        "",
        "## How the ceiling rises with each setting",
        "",
        "Load power at each value of one setting, the others at the base; in brackets the "
        "rise over the previous value.",
        "",
    ]
    for sea in {row["sea"]: None for row in rows}:
        lines.append(f"- **{sea}**:")
        for key in BASE:
            points = sorted(
                (row["settings"][key], float(np.mean(row["ratio"])))
                for row in rows
                if row["sea"] == sea
                and all(row["settings"][k] == v for k, v in BASE.items() if k != key)
            )
            text = [
                f"{value:g}: {ratio:.4f}"
                + ("" if i == 0 else f" ({100 * (ratio / points[i - 1][1] - 1):+.2f} %)")
                for i, (value, ratio) in enumerate(points)
            ]
            lines.append(f"  - {key}: " + ", ".join(text))
    lines += [
        "",
        "## The benchmark's settings",
        "",
        "Against the best run of each sea state:",
        "",
    ]
    for sea in {row["sea"]: None for row in rows}:
        here = [row for row in rows if row["sea"] == sea]
        best = max(here, key=lambda row: float(np.mean(row["ratio"])))
        for name, settings in (("full", PREVIEW_SETTINGS), ("quick", QUICK_PREVIEW_SETTINGS)):
            match = [row for row in here if row["settings"] == settings]
            if match:
                ratio = float(np.mean(match[0]["ratio"]))
                top = float(np.mean(best["ratio"]))
                lines.append(
                    f"- {sea}, {name} suite {settings}: ratio {ratio:.4f}, "
                    f"{100 * (ratio / top - 1):+.2f} % against the best run "
                    f"({top:.4f}, {best['settings']}), {match[0]['wall_per_episode']:.0f} s"
                )
    lines += [
        "",
        "## All runs",
        "",
        "| sea state | horizon [s] | candidates | sweeps | look-ahead dt [ms] | P_load [W] "
        "| ratio to oracle | wall [s] |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        s = row["settings"]
        lines.append(
            f"| {row['sea']} | {s['horizon']:g} | {s['candidates']} | {s['sweeps']} | "
            f"{1e3 * s['lookahead_dt']:g} | {np.mean(row['power']):.1f} | "
            f"{np.mean(row['ratio']):.4f} | {row['wall_per_episode']:.0f} |"
        )
    args.output.write_text("\n".join(lines) + "\n")
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
