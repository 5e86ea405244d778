"""Per sea state: how far each learned configuration is above the law, with an interval.

Reads a benchmark JSON whose learned configurations were scored over several training
seeds (rows ``<configuration>/seed-<k>``) and a reference JSON of the same suite and
evaluation seeds holding the law's row (and the ceiling's); the two runs meet the same
waves (their oracle rows agree, which is checked). For each configuration and sea state
it prints the mean over training seeds and evaluation seeds of the paired difference of
ratios to the oracle, ``r_policy - r_law`` (paired on the evaluation seed), and a 95 %
percentile-bootstrap interval that resamples training seeds and evaluation seeds
independently (10,000 replicates, seeded).

Usage::

    python benchmarks/law_difference.py runs/students_full/benchmark.json \\
        docs/benchmark.json --law wave-by-wave --output docs/students_full/law_difference.md
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict
from pathlib import Path

import numpy as np


def _rows(result: dict) -> dict[tuple[str, str], dict]:
    return {(r["controller"], r["sea_state"]): r for r in result["rows"]}


def differences(
    learned: dict, reference: dict, law: str, reps: int = 10_000, seed: int = 0
) -> list[dict]:
    """One record per configuration and sea state: mean difference and interval."""
    rows, ref = _rows(learned), _rows(reference)
    rng = np.random.default_rng(seed)
    groups: dict[str, list[str]] = defaultdict(list)
    for controller, _ in rows:
        if "/seed-" in controller and controller not in groups[controller.split("/seed-")[0]]:
            groups[controller.split("/seed-")[0]].append(controller)
    out = []
    for sea in sorted({s for _, s in rows}):
        oracle_new = rows[("oracle", sea)]["summary"]["mean_load_power_kw"]
        oracle_ref = ref[("oracle", sea)]["summary"]["mean_load_power_kw"]
        if not np.isclose(oracle_new, oracle_ref, rtol=1e-9):
            raise ValueError(f"{sea}: the two runs' oracles differ ({oracle_new} vs {oracle_ref})")
        law_ratio = np.array(ref[(law, sea)]["per_seed"]["ratio_to_oracle"])
        ceiling = reference.get("ceiling")
        for name, members in sorted(groups.items()):
            ratios = np.array([rows[(m, sea)]["per_seed"]["ratio_to_oracle"] for m in members])
            diff = ratios - law_ratio[None, :]
            n_train, n_eval = diff.shape
            i = rng.integers(0, n_train, size=(reps, n_train))
            j = rng.integers(0, n_eval, size=(reps, n_eval))
            boot = np.array([diff[i[k]][:, j[k]].mean() for k in range(reps)])
            record = {
                "configuration": name, "sea_state": sea, "training_seeds": n_train,
                "evaluation_seeds": n_eval, "mean_ratio": float(ratios.mean()),
                "law_ratio": float(law_ratio.mean()), "difference": float(diff.mean()),
                "low": float(np.percentile(boot, 2.5)), "high": float(np.percentile(boot, 97.5)),
            }  # fmt: skip
            if ceiling is not None:
                c = ref[(ceiling, sea)]["summary"]["ratio_to_oracle"]
                record["gap_closed"] = float((ratios.mean() - 1.0) / (c - 1.0))
                record["law_gap_closed"] = float((law_ratio.mean() - 1.0) / (c - 1.0))
            out.append(record)
    return out


def markdown(records: list[dict], law: str) -> str:
    """The records as a Markdown table."""
    lines = [
        f"| configuration | sea state | seeds (training x evaluation) | ratio | {law} ratio | "
        "difference [95 % interval] | gap closed (law) |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in records:
        gap = f"{r['gap_closed']:.2f} ({r['law_gap_closed']:.2f})" if "gap_closed" in r else "-"
        lines.append(
            f"| {r['configuration']} | {r['sea_state']} | {r['training_seeds']} x "
            f"{r['evaluation_seeds']} | {r['mean_ratio']:.4f} | {r['law_ratio']:.4f} | "
            f"{r['difference']:+.4f} [{r['low']:+.4f}, {r['high']:+.4f}] | {gap} |"
        )
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("learned", type=Path, help="benchmark.json with seed configurations")
    parser.add_argument("reference", type=Path, help="benchmark.json with the law's row")
    parser.add_argument("--law", default="wave-by-wave", help="the law's row name")
    parser.add_argument("--output", type=Path, default=None, help="write the table here too")
    args = parser.parse_args()
    records = differences(
        json.loads(args.learned.read_text()), json.loads(args.reference.read_text()), args.law
    )
    text = markdown(records, args.law)
    print(text)
    if args.output is not None:
        args.output.write_text(text)


if __name__ == "__main__":
    main()
