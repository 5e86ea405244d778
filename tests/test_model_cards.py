"""Model cards of shipped policies: written from the run's records, scores with intervals."""

import json
import shutil
from pathlib import Path

import pytest

from training.model_cards import model_card, ratio_interval, write_model_card

SHIPPED = Path(__file__).parents[1] / "wec_gym" / "data" / "policies"


def test_ratio_interval_is_students_t_over_the_seeds():
    # mean 1.1, sample std 0.1, n = 3: half-width t(0.975, 2) * 0.1 / sqrt(3) = 0.24841
    mean, low, high = ratio_interval([1.0, 1.1, 1.2])
    assert mean == pytest.approx(1.1)
    assert (high - mean) == pytest.approx(4.302653 * 0.1 / 3**0.5, rel=1e-6)
    assert mean - low == pytest.approx(high - mean)
    assert ratio_interval([1.05]) == (1.05, 1.05, 1.05)
    for bad in ([], [1.0, float("nan")], [[1.0, 2.0]]):
        with pytest.raises(ValueError, match="ratios must be"):
            ratio_interval(bad)
    with pytest.raises(ValueError, match="confidence"):
        ratio_interval([1.0, 1.1], confidence=1.0)


def test_a_card_states_the_task_the_training_and_the_scores(tmp_path):
    folder = shutil.copytree(SHIPPED / "ppo-specialist", tmp_path / "ppo-specialist")
    config = json.loads((folder / "config.json").read_text())
    benchmark = {
        "suite": {"name": "quick"},
        "rows": [
            {"controller": "ppo-specialist", "sea_state": "seed-irregular",
             "per_seed": {"seeds": [1000, 1001, 1002], "ratio_to_oracle": [1.0, 1.1, 1.2]}},
            {"controller": "other", "sea_state": "seed-irregular",
             "per_seed": {"seeds": [1000], "ratio_to_oracle": [9.0]}},
        ],
    }  # fmt: skip
    card = model_card(folder, benchmark)
    assert card.startswith("# ppo-specialist\n")
    assert f"`{config['env_id']}`" in card and config["command"] in card
    assert f"control interval: {config['env_config']['ctrl_dt']:g} s" in card
    assert f"budget: {config['total_timesteps']} env steps" in card
    assert "| seed-irregular | 1000, 1001, 1002 | 1.1000 | 0.8516 - 1.3484 |" in card
    assert "9.0" not in card  # another controller's row is not this policy's score
    assert write_model_card(folder, benchmark).read_text() == card
    with pytest.raises(ValueError, match=r"config\.json"):
        model_card(tmp_path)
