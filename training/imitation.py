"""Teacher and student: a causal policy cloned from the clairvoyant preview, then trained on.

The teacher is :class:`agents.preview.PreviewObservation`: at every control interval it
plans the resistance over the coming seconds on copies of the plant, knowing the future
wave. The student is a residual policy (:mod:`agents.residual`): it sees only what the
env observes and the law's causal features (with an elevation forecast, the forecast of
the coming wave that a device could make), and outputs a correction of the law's
action. :func:`imitate` fits the student's policy network to the teacher's actions by
behaviour cloning, with DAgger rounds (the student drives, the teacher labels the states
the student visits), before :func:`training.train.train` goes on with reinforcement
learning on the env's reward.

The behaviour cloning is written here on the policy's own ``evaluate_actions`` (the
negative log-likelihood of the teacher's corrections), because the ``imitation`` library
pins older gymnasium and stable-baselines3 releases than this package runs on.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from agents.policies import ObservationNormalization, RLPolicy
from agents.preview import PreviewObservation
from agents.residual import ResidualLaw
from wec_gym.envs import EnvConfig, WaveToWireEnv
from wec_gym.physics.checks import require_integer, require_real

__all__ = ["Imitation", "TeacherDataset", "behaviour_clone", "imitate", "teacher_dataset"]

#: First wave seed of the teacher's episodes (training seeds ``TEACHER_SEED_BASE + 1000 *
#: seed + k``: far from the validation seeds 900-902 and the benchmark's 1000-1004).
TEACHER_SEED_BASE = 20_000


@dataclass(frozen=True)
class Imitation:
    """The settings of the teacher-student stage (a YAML's ``imitation`` entry).

    Parameters
    ----------
    teacher : mapping
        Settings of :class:`agents.preview.PreviewObservation` (``horizon`` [s],
        ``candidates``, ``sweeps``...); it plans on the training plant.
    episodes : int
        Teacher episodes per round [-].
    dagger_rounds : int
        Rounds after the first in which the student drives and the teacher labels [-].
    epochs : int
        Passes over the data at each round [-].
    batch_size : int
        Samples per gradient step [-].
    learning_rate : float
        Adam's step size [-].
    """

    teacher: Mapping[str, Any] = field(default_factory=lambda: {"horizon": 2.0, "candidates": 8})
    episodes: int = 20
    dagger_rounds: int = 1
    epochs: int = 20
    batch_size: int = 256
    learning_rate: float = 1e-3

    def __post_init__(self) -> None:
        if not isinstance(self.teacher, Mapping):
            raise TypeError(f"imitation teacher must be a mapping; got {self.teacher!r}")
        object.__setattr__(self, "teacher", dict(self.teacher))
        object.__setattr__(self, "episodes", require_integer("episodes", self.episodes, 1, 10**5))
        object.__setattr__(
            self, "dagger_rounds", require_integer("dagger_rounds", self.dagger_rounds, 0, 100)
        )
        object.__setattr__(self, "epochs", require_integer("epochs", self.epochs, 1, 10**4))
        object.__setattr__(
            self, "batch_size", require_integer("batch_size", self.batch_size, 1, 10**6)
        )
        object.__setattr__(
            self,
            "learning_rate",
            require_real("learning_rate", self.learning_rate, 1e-8, 1.0, "[-]"),
        )

    @classmethod
    def from_dict(cls, data: Any) -> Imitation:
        """From a YAML's ``imitation`` mapping (unknown keys are refused by name)."""
        if not isinstance(data, Mapping):
            raise ValueError(f"hyperparameter imitation must be a mapping; got {data!r}")
        known = {"teacher", "episodes", "dagger_rounds", "epochs", "batch_size", "learning_rate"}
        unknown = sorted(set(data) - known)
        if unknown:
            raise ValueError(f"imitation settings {unknown} are unknown; known: {sorted(known)}")
        return cls(**dict(data))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready."""
        return {
            "teacher": dict(self.teacher), "episodes": self.episodes,
            "dagger_rounds": self.dagger_rounds, "epochs": self.epochs,
            "batch_size": self.batch_size, "learning_rate": self.learning_rate,
        }  # fmt: skip


@dataclass
class TeacherDataset:
    """The student's observations and the teacher's corrections, row by row.

    Attributes
    ----------
    observations : ndarray, shape (n, n_obs + n_features)
        What the student sees (unnormalised).
    corrections : ndarray, shape (n, 1)
        ``clip((a_teacher - a_law) / scale, -1, 1)``: the teacher's action as the
        student's output [-].
    load_energy : float
        Load energy of the episodes as driven [J].
    duration : float
        Their simulated time [s].
    """

    observations: NDArray[np.float32]
    corrections: NDArray[np.float32]
    load_energy: float
    duration: float

    def __add__(self, other: TeacherDataset) -> TeacherDataset:
        return TeacherDataset(
            np.concatenate([self.observations, other.observations]),
            np.concatenate([self.corrections, other.corrections]),
            self.load_energy + other.load_energy,
            self.duration + other.duration,
        )


def teacher_dataset(
    env_config: EnvConfig,
    residual: ResidualLaw,
    teacher: Mapping[str, Any],
    seeds: list[int],
    student: RLPolicy | None = None,
    progress: bool = False,
) -> TeacherDataset:
    """Run episodes on ``seeds``; at each interval record what the student sees and the
    teacher's correction; the teacher acts, or ``student`` (DAgger) when given."""
    from tqdm.auto import tqdm

    env = PreviewObservation(WaveToWireEnv(env_config=env_config), **teacher)
    rows: list[NDArray[np.float32]] = []
    targets: list[float] = []
    energy = duration = 0.0
    for seed in tqdm(seeds, desc="teacher episodes", disable=not progress):
        obs, _ = env.reset(seed=int(seed))
        memory: Any = None
        start, student_state = True, None
        while True:
            seen, planned = obs[:-1], float(obs[-1])
            augmented, base, memory = residual.observe(seen[None], memory, np.array([start]))
            rows.append(augmented[0])
            targets.append(float(np.clip((planned - base[0]) / residual.scale, -1.0, 1.0)))
            if student is None:
                action = np.array([planned], dtype=np.float32)
            else:
                action, student_state = student.predict(
                    seen, student_state, np.array([start]), deterministic=True
                )
            obs, _, terminated, truncated, info = env.step(action)
            energy += float(info["mean_load_power"]) * env_config.ctrl_dt
            duration += env_config.ctrl_dt
            start = False
            if terminated or truncated:
                break
    return TeacherDataset(
        np.array(rows, dtype=np.float32), np.array(targets, dtype=np.float32)[:, None],
        energy, duration,
    )  # fmt: skip


def behaviour_clone(
    policy: Any,
    observations: NDArray[np.float32],
    corrections: NDArray[np.float32],
    epochs: int,
    batch_size: int,
    learning_rate: float,
    seed: int,
) -> list[float]:
    """Fit a stable-baselines3 actor-critic policy to the teacher's corrections.

    Minimises the negative log-likelihood of ``corrections`` under the policy's action
    distribution on ``observations`` (already normalised as the policy sees them) with
    Adam; returns the mean loss of each epoch.
    """
    import torch

    generator = torch.Generator().manual_seed(int(seed))
    obs = torch.as_tensor(observations, dtype=torch.float32)
    act = torch.as_tensor(corrections, dtype=torch.float32)
    optimiser = torch.optim.Adam(policy.parameters(), lr=learning_rate)
    losses = []
    policy.set_training_mode(True)
    for _ in range(epochs):
        order = torch.randperm(obs.shape[0], generator=generator)
        total, batches = 0.0, 0
        for i in range(0, obs.shape[0], batch_size):
            index = order[i : i + batch_size]
            _, log_prob, _ = policy.evaluate_actions(obs[index], act[index])
            loss = -log_prob.mean()
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            total, batches = total + loss.item(), batches + 1
        losses.append(total / batches)
    policy.set_training_mode(False)
    return losses


def imitate(
    model: Any,
    env_config: EnvConfig,
    residual: ResidualLaw,
    settings: Imitation,
    seed: int,
    progress: bool = False,
) -> list[dict[str, float]]:
    """Behaviour cloning and DAgger rounds into ``model``'s policy (in place).

    When the model's env is a ``VecNormalize``, its observation statistics are set from
    the teacher's data first, so that the cloned policy and the reinforcement learning
    that follows see the same normalisation.

    Returns
    -------
    list of dict
        Per round: ``samples``, ``teacher_power`` [W] (mean load power of the round's
        episodes as driven), ``loss`` (the last epoch's).
    """
    venv = model.get_env()
    data: TeacherDataset | None = None
    log: list[dict[str, float]] = []
    student: RLPolicy | None = None
    for round_ in range(settings.dagger_rounds + 1):
        first = TEACHER_SEED_BASE + 1000 * int(seed) + round_ * settings.episodes
        seeds = list(range(first, first + settings.episodes))
        new = teacher_dataset(env_config, residual, settings.teacher, seeds, student, progress)
        data = new if data is None else data + new
        normalization = None
        if hasattr(venv, "obs_rms"):
            venv.obs_rms.mean = data.observations.mean(axis=0).astype(np.float64)
            venv.obs_rms.var = data.observations.var(axis=0).astype(np.float64)
            venv.obs_rms.count = float(data.observations.shape[0])
            normalization = ObservationNormalization.from_vec_normalize(venv)
        observations = (
            data.observations if normalization is None else normalization(data.observations)
        )
        losses = behaviour_clone(
            model.policy, observations, data.corrections, settings.epochs,
            settings.batch_size, settings.learning_rate, seed + round_,
        )  # fmt: skip
        log.append({
            "round": float(round_), "samples": float(data.observations.shape[0]),
            "driven_power": new.load_energy / new.duration, "loss": losses[-1],
        })  # fmt: skip
        student = RLPolicy(
            model, env_config, algo="ppo", name="student", normalization=normalization,
            residual=residual,
        )  # fmt: skip
    return log
