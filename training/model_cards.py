"""Model cards: the ``README.md`` of a shipped policy, written from what its run recorded.

A card says what the policy was trained for and how (env id and version, sea state,
observations, control interval, training and evaluation plants, algorithm, budget,
seed, hyperparameters, the command that reproduces it, its training wall time), how its
checkpoint was chosen, and how it scores on the benchmark's held-out waves: per sea
state the ratio of load power to the golden-section oracle, with a 95 % interval over
the evaluation seeds (Student's t). Everything comes from the policy folder's
``config.json`` and ``learning_curve.csv`` and from a benchmark results file; nothing is
typed by hand, so a card is rewritten whenever the policy or the benchmark changes.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats

__all__ = ["MODEL_CARD", "model_card", "ratio_interval", "write_model_card"]

#: File name of a policy folder's card.
MODEL_CARD = "README.md"


def ratio_interval(ratios: Any, confidence: float = 0.95) -> tuple[float, float, float]:
    """Mean of per-seed ratios and its Student-t interval over the seeds.

    Parameters
    ----------
    ratios : sequence of float
        One ratio to the oracle per evaluation seed [-].
    confidence : float
        Coverage of the interval, in (0, 1).

    Returns
    -------
    (mean, low, high) : tuple of float
        ``low == high == mean`` for a single seed (no interval can be given).
    """
    values = np.asarray(ratios, dtype=float)
    if values.ndim != 1 or values.size == 0 or not np.all(np.isfinite(values)):
        raise ValueError(f"ratios must be a non-empty sequence of finite numbers; got {ratios!r}")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must lie in (0, 1); got {confidence!r}")
    mean = float(values.mean())
    if values.size == 1:
        return mean, mean, mean
    half = float(stats.t.ppf(0.5 + confidence / 2, values.size - 1)) * float(
        values.std(ddof=1) / math.sqrt(values.size)
    )
    return mean, mean - half, mean + half


def _sea_state_text(sea: Mapping[str, Any]) -> str:
    kind = sea.get("type")
    if kind == "RegularSea":
        return f"regular wave, amplitude {sea['amplitude']:g} m, omega {sea['omega']:g} rad/s"
    if kind == "SeaStateDistribution":
        states = sea.get("sea_states", [])
        hs = sorted({s["Hs"] for s in states})
        tp = sorted({s["Tp"] for s in states})
        return (
            f"a scatter of {len(states)} sea states drawn per episode, Hs "
            f"{', '.join(f'{h:g}' for h in hs)} m, Tp {', '.join(f'{t:g}' for t in tp)} s"
        )
    return f"{sea.get('spectrum', 'pierson-moskowitz')}, Hs {sea['Hs']:g} m, Tp {sea['Tp']:.3g} s"


def _curve(folder: Path) -> list[dict[str, float]]:
    path = folder / "learning_curve.csv"
    if not path.is_file():
        return []
    with path.open() as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def model_card(
    policy_dir: str | Path, benchmark: Mapping[str, Any] | None = None, name: str | None = None
) -> str:
    """The Markdown card of a policy folder.

    Parameters
    ----------
    policy_dir : str or Path
        A policy folder (``config.json``, ``learning_curve.csv``, the model), as
        :func:`training.train.export_policy` writes it.
    benchmark : mapping, optional
        A benchmark results file's content (``wec-gym benchmark --output``'s JSON); its
        rows for the controller ``name`` give the scores.
    name : str, optional
        The policy's name in the benchmark; default the folder's name.

    Returns
    -------
    str
    """
    folder = Path(policy_dir)
    config_path = folder / "config.json"
    if not config_path.is_file():
        raise ValueError(f"policy_dir must hold a config.json; {str(folder)!r} does not")
    config = json.loads(config_path.read_text())
    name = folder.name if name is None else name
    env = config["env_config"]
    hp = config.get("hyperparams", {})
    sim_dt = float(env.get("sim_dt", 1e-3))
    eval_sim_dt = float(config.get("eval_sim_dt", sim_dt))
    curve = _curve(folder)
    lines = [
        f"# {name}",
        "",
        f"A {config['algo'].upper()} load controller for `{config['env_id']}`, trained by "
        "wec-gym. This card is written from the run's `config.json`, its learning curve "
        "and the benchmark results by `training.model_cards`.",
        "",
        "## Task",
        "",
        f"- env: `{config['env_id']}`",
        f"- sea state: {_sea_state_text(env['sea_state'])}",
        f"- observations: {', '.join(env['observations'])} (history {env.get('history', 1)})",
        f"- control interval: {env['ctrl_dt']:g} s; episodes of {env['episode_duration']:g} s "
        f"after a {env['warmup']:g} s warm-up",
        f"- training plant: sim_dt {sim_dt * 1e3:g} ms; held-out evaluations on sim_dt "
        f"{eval_sim_dt * 1e3:g} ms",
        *_residual_lines(config.get("residual")),
        *_imitation_lines(config.get("imitation")),
        "",
        "## Training",
        "",
        f"- algorithm: {config['algo']}, policy {hp.get('policy', 'MlpPolicy')}, "
        f"{hp.get('n_envs', 1)} envs ({config.get('vec_env', 'dummy')} vector env)",
        f"- budget: {config['total_timesteps']} env steps; seed {config['seed']}",
        f"- command: `{config.get('command') or 'not recorded'}`",
        f"- package version {config.get('package_version', '?')}, git commit "
        f"{config.get('git_commit', '?')}",
    ]
    if curve:
        best = max(curve, key=lambda row: row.get("validation_ratio", row["mean_load_power"]))
        lines += [
            f"- training wall time: {curve[-1]['wall_time']:.0f} s",
            f"- checkpoint: the best of {len(curve)} held-out evaluations on wave seeds "
            f"{', '.join(str(s) for s in config.get('eval_seeds', []))} (mean load power "
            f"{best['mean_load_power']:.1f} W"
            + (
                f", {best['validation_ratio']:.4f} times the optimal-load table's constant"
                if "validation_ratio" in best
                else ""
            )
            + f" at {best['timesteps']:.0f} env steps)",
        ]
    settings = {k: v for k, v in hp.items() if k not in ("policy", "n_envs")}
    lines += [
        "",
        "Hyperparameters: " + ", ".join(f"`{k}={v}`" for k, v in sorted(settings.items())),
    ]
    rows = [r for r in (benchmark or {}).get("rows", []) if r.get("controller") == name]
    if rows:
        suite = benchmark.get("suite", {}) if benchmark else {}
        lines += [
            "",
            f"## Scores (benchmark suite `{suite.get('name', '?')}`)",
            "",
            "Ratio of load power to the golden-section oracle's constant resistance on the "
            "same held-out waves; mean over the evaluation seeds with its 95 % interval "
            "(Student's t over those seeds: wave-to-wave spread, one training seed).",
            "",
            "| sea state | evaluation seeds | ratio to oracle [-] | 95 % interval [-] |",
            "| --- | --- | --- | --- |",
        ]
        for row in rows:
            per_seed = row["per_seed"]
            mean, low, high = ratio_interval(per_seed["ratio_to_oracle"])
            lines.append(
                f"| {row['sea_state']} | {', '.join(str(s) for s in per_seed['seeds'])} "
                f"| {mean:.4f} | {low:.4f} - {high:.4f} |"
            )
    return "\n".join(lines) + "\n"


def write_model_card(
    policy_dir: str | Path, benchmark: Mapping[str, Any] | None = None, name: str | None = None
) -> Path:
    """Write :func:`model_card` to ``policy_dir/README.md``; returns the path."""
    path = Path(policy_dir) / MODEL_CARD
    path.write_text(model_card(policy_dir, benchmark, name))
    return path


def _residual_lines(residual: Any) -> list[str]:
    """The card's line on the law a residual policy corrects (none for the others)."""
    if not isinstance(residual, dict):
        return []
    settings = ", ".join(
        f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}"
        for k, v in residual.items()
        if k not in ("base", "scale", "forecast")
    )
    forecast = residual.get("forecast")
    seen = (
        ""
        if not isinstance(forecast, dict)
        else f"; it also sees an AR({forecast.get('order')}) forecast of the elevation "
        f"{forecast.get('steps')} control intervals ahead"
    )
    return [
        f"- residual: corrects the `{residual.get('base')}` law ({settings}) by at most "
        f"{residual.get('scale')} action units (`agents.residual`){seen}"
    ]


def _imitation_lines(imitation: Any) -> list[str]:
    """The card's line on a student's teacher (none for policies trained on reward only)."""
    if not isinstance(imitation, dict):
        return []
    teacher = ", ".join(f"{k} {v}" for k, v in imitation.get("teacher", {}).items())
    return [
        f"- teacher: cloned from the clairvoyant preview ({teacher}) by behaviour cloning "
        f"on {imitation.get('episodes')} episodes and {imitation.get('dagger_rounds')} "
        "DAgger rounds of as many, then PPO on the reward (`training.imitation`)"
    ]
