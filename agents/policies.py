"""Trained reinforcement-learning policies, loaded from a run directory as Predictors.

A run directory, as ``wec-gym train`` writes it, holds:

- ``model.zip``: the stable-baselines3 model (``model.save``); ``best_model.zip``, the
  model that did best on held-out evaluation, is used instead when present;
- ``vecnormalize.pkl`` (optional): the ``VecNormalize`` statistics the model was trained
  with; only the observation normalisation matters for acting;
- ``config.json``: ``{"algo": "ppo" | "sac" | "recurrentppo", "env_id": ...,
  "env_config": EnvConfig.to_dict(), "hyperparams": {...}, "seed": int,
  "total_timesteps": int, "package_version": str, "git_commit": str}``.

:func:`load_policy` turns it into an :class:`RLPolicy`, a
:class:`~wec_gym.evaluation.Predictor` that normalises the observation as in training
and carries a recurrent policy's LSTM state in ``state``. stable-baselines3 (and torch)
are imported only when a policy is loaded, ``sb3_contrib`` only for a recurrent one.

Both files are Python pickles underneath: load run directories you trust only.
"""

from __future__ import annotations

import json
import math
import pickle
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from wec_gym.control import observation_rows
from wec_gym.envs import EnvConfig

from .residual import ResidualLaw

__all__ = [
    "ALGORITHMS",
    "CONFIG_FILE",
    "ObservationNormalization",
    "RLPolicy",
    "load_policy",
]

#: Algorithm names of ``config.json`` and where their classes live.
ALGORITHMS: dict[str, tuple[str, str]] = {
    "ppo": ("stable_baselines3", "PPO"),
    "sac": ("stable_baselines3", "SAC"),
    "td3": ("stable_baselines3", "TD3"),
    "a2c": ("stable_baselines3", "A2C"),
    "recurrentppo": ("sb3_contrib", "RecurrentPPO"),
}
#: Algorithms whose policy keeps a memory (an LSTM state) between steps.
RECURRENT = frozenset({"recurrentppo"})
#: Files of a run directory.
CONFIG_FILE = "config.json"
MODEL_FILE = "model.zip"
BEST_MODEL_FILE = "best_model.zip"
NORMALIZATION_FILE = "vecnormalize.pkl"
#: The observation normalisation saved with the best model, at the same moment.
BEST_NORMALIZATION_FILE = "best_vecnormalize.pkl"
#: Learning-curve figure of a run directory, linked from the benchmark report.
LEARNING_CURVE_FILE = "learning_curve.png"


@dataclass(frozen=True, eq=False)
class ObservationNormalization:
    """stable-baselines3's ``VecNormalize`` observation normalisation, without the env.

    .. math:: \\hat o = \\mathrm{clip}\\left(\\frac{o - \\mu}{\\sqrt{\\sigma^2 + \\epsilon}},
       -c, c\\right)

    Parameters
    ----------
    mean : ndarray
        Running mean of each observation entry, ``mu`` (scaled signals, as observed).
    var : ndarray
        Running variance of each entry, ``sigma^2``.
    epsilon : float
        Guard against a zero variance [-].
    clip_obs : float
        Bound ``c`` of the normalised observation [-].
    """

    mean: NDArray[np.float64]
    var: NDArray[np.float64]
    epsilon: float = 1e-8
    clip_obs: float = 10.0

    def __post_init__(self) -> None:
        mean = np.array(self.mean, dtype=np.float64).reshape(-1)
        var = np.array(self.var, dtype=np.float64).reshape(-1)
        if mean.shape != var.shape:
            raise ValueError(
                f"mean and var must have the same shape; got {mean.shape} and {var.shape}"
            )
        if not (np.all(np.isfinite(mean)) and np.all(np.isfinite(var)) and np.all(var >= 0)):
            raise ValueError("mean must be finite and var finite and >= 0")
        if not (math.isfinite(self.epsilon) and self.epsilon >= 0):
            raise ValueError(f"epsilon must be a finite value >= 0; got {self.epsilon!r}")
        if not (self.clip_obs > 0):
            raise ValueError(f"clip_obs must be > 0; got {self.clip_obs!r}")
        mean.setflags(write=False)
        var.setflags(write=False)
        object.__setattr__(self, "mean", mean)
        object.__setattr__(self, "var", var)
        object.__setattr__(self, "epsilon", float(self.epsilon))
        object.__setattr__(self, "clip_obs", float(self.clip_obs))

    @property
    def size(self) -> int:
        """Entries of the observation it normalises."""
        return int(self.mean.size)

    def __call__(self, observation: NDArray[Any]) -> NDArray[np.float32]:
        """The normalised observation (one, or a batch in rows), as float32."""
        obs = np.asarray(observation, dtype=np.float64)
        if obs.shape[-1] != self.size:
            raise ValueError(
                f"observation must have {self.size} entries (the trained layout); got "
                f"shape {obs.shape}"
            )
        scaled = (obs - self.mean) / np.sqrt(self.var + self.epsilon)
        return np.clip(scaled, -self.clip_obs, self.clip_obs).astype(np.float32)

    @classmethod
    def from_vec_normalize(cls, vec_normalize: Any) -> ObservationNormalization | None:
        """The observation statistics of a ``VecNormalize`` (``None`` if it does not
        normalise observations)."""
        if not getattr(vec_normalize, "norm_obs", False):
            return None
        rms = vec_normalize.obs_rms
        if isinstance(rms, dict):
            raise ValueError("vecnormalize must normalise a Box observation, not a Dict one")
        return cls(rms.mean, rms.var, vec_normalize.epsilon, vec_normalize.clip_obs)

    @classmethod
    def load(cls, path: str | Path) -> ObservationNormalization | None:
        """Read a file of ``VecNormalize.save`` (a pickle: trusted files only)."""
        import stable_baselines3  # noqa: F401  (the pickle refers to its classes)

        with open(path, "rb") as file:
            vec_normalize = pickle.load(file)
        return cls.from_vec_normalize(vec_normalize)


class RLPolicy:
    """A trained stable-baselines3 model as a :class:`~wec_gym.evaluation.Predictor`.

    ``predict`` normalises the observation with the training statistics (if any) and
    asks the model; a recurrent model (RecurrentPPO) gets the ``state`` and
    ``episode_start`` it needs to carry and reset its LSTM state, the others ignore
    them. The benchmark runs the policy on its own :attr:`env_config` (observations,
    history, ``ctrl_dt``), substituting only the sea state and episode settings.

    Parameters
    ----------
    model : stable_baselines3.common.base_class.BaseAlgorithm
        The trained model.
    env_config : EnvConfig
        The env the model was trained on.
    algo : str
        Key of :data:`ALGORITHMS`.
    name : str
        Name in tables and reports.
    normalization : ObservationNormalization, optional
        The training's observation normalisation; ``None`` for raw observations.
    run_dir : Path, optional
        The run directory it was loaded from.
    metadata : dict, optional
        The rest of ``config.json`` (hyperparameters, seed, timesteps, versions).
    residual : ResidualLaw, optional
        For a residual policy (:mod:`agents.residual`): the law whose action the model
        corrects; the model then sees the observation with the law's features appended,
        and ``state`` carries the law's memory with the model's.

    Attributes
    ----------
    observes_sea_state : bool
        True when the model's observation has two more entries than ``env_config``'s
        layout: it was trained with :class:`~wec_gym.envs.SeaStateObservation`.
    recurrent : bool
        Whether the policy carries an LSTM state.
    """

    def __init__(
        self,
        model: Any,
        env_config: EnvConfig,
        *,
        algo: str,
        name: str,
        normalization: ObservationNormalization | None = None,
        run_dir: Path | None = None,
        metadata: dict[str, Any] | None = None,
        residual: ResidualLaw | None = None,
    ) -> None:
        if not isinstance(env_config, EnvConfig):
            raise TypeError(f"env_config must be an EnvConfig; got {type(env_config).__name__}")
        if algo not in ALGORITHMS:
            raise ValueError(f"algo must be one of {sorted(ALGORITHMS)}; got {algo!r}")
        if not callable(getattr(model, "predict", None)):
            raise TypeError(f"model must be a stable-baselines3 model; got {type(model).__name__}")
        self.model = model
        self.env_config = env_config
        self.algo = algo
        self.name = str(name)
        self.normalization = normalization
        self.run_dir = run_dir
        self.metadata = dict(metadata or {})
        self.recurrent = algo in RECURRENT
        if residual is not None and not isinstance(residual, ResidualLaw):
            raise TypeError(f"residual must be a ResidualLaw or None; got {residual!r}")
        self.residual = residual
        extra = 0 if residual is None else residual.n_features
        layout_size = env_config.observation_layout.size
        shape = getattr(getattr(model, "observation_space", None), "shape", None)
        size = int(shape[0]) if shape else layout_size + extra
        if size - extra not in (layout_size, layout_size + 2):
            with_law = f", plus {extra} features of the residual law" if extra else ""
            raise ValueError(
                f"the model observes {size} entries, but env_config's observation layout has "
                f"{layout_size} ({layout_size + 2} with the sea state appended){with_law}"
            )
        if normalization is not None and normalization.size != size:
            raise ValueError(
                f"normalization has {normalization.size} entries, the model observes {size}"
            )
        self.observes_sea_state = size - extra == layout_size + 2
        if self.observes_sea_state and residual is not None:
            raise ValueError("a residual policy cannot also observe the true sea state")

    def __repr__(self) -> str:
        return f"RLPolicy(name={self.name!r}, algo={self.algo!r}, run_dir={self.run_dir!r})"

    @property
    def learning_curve(self) -> Path | None:
        """The run directory's ``learning_curve.png``, if there is one."""
        if self.run_dir is None:
            return None
        path = self.run_dir / LEARNING_CURVE_FILE
        return path if path.is_file() else None

    def normalize(self, observation: NDArray[Any]) -> NDArray[np.float32]:
        """The observation as the model saw it in training (float32)."""
        if self.normalization is None:
            return np.asarray(observation, dtype=np.float32)
        return self.normalization(observation)

    def predict(
        self,
        observation: NDArray[np.float32],
        state: Any = None,
        episode_start: NDArray[np.bool_] | None = None,
        deterministic: bool = True,
    ) -> tuple[NDArray[np.float32], Any]:
        """Actions for one observation or a batch (stable-baselines3's signature).

        Parameters
        ----------
        observation : ndarray
            One observation, shape ``(n_obs,)``, or a batch, shape ``(n_envs, n_obs)``,
            raw (as the env returns it).
        state : object, optional
            A recurrent policy's LSTM state from the previous call (``None`` at the
            first); passed back unchanged by the others.
        episode_start : ndarray of bool, optional
            Shape ``(n_envs,)``: where an episode starts (the LSTM state is reset there).
        deterministic : bool
            Whether to act on the policy's mode instead of a sample.

        Returns
        -------
        action : ndarray of float32
            Shape ``(1,)`` or ``(n_envs, 1)``, in [-1, 1] [-].
        state : object
            The LSTM state for the next call (recurrent), else ``state``.
        """
        if self.residual is not None:
            return self._predict_residual(observation, state, episode_start, deterministic)
        return self._predict_model(
            self.normalize(observation), state, episode_start, deterministic
        )

    def _predict_model(
        self,
        obs: NDArray[np.float32],
        state: Any,
        episode_start: NDArray[np.bool_] | None,
        deterministic: bool,
    ) -> tuple[NDArray[np.float32], Any]:
        if self.recurrent:
            if episode_start is None:
                n = 1 if obs.ndim == 1 else obs.shape[0]
                episode_start = np.full(n, state is None, dtype=bool)
            action, state = self.model.predict(
                obs, state=state, episode_start=episode_start, deterministic=deterministic
            )
        else:
            action, _ = self.model.predict(obs, deterministic=deterministic)
        return np.asarray(action, dtype=np.float32), state

    def _predict_residual(
        self,
        observation: NDArray[Any],
        state: Any,
        episode_start: NDArray[np.bool_] | None,
        deterministic: bool,
    ) -> tuple[NDArray[np.float32], Any]:
        """The law's action plus the model's correction; ``state`` is ``(law memories,
        model state)``."""
        assert self.residual is not None
        rows, single = observation_rows(observation)
        if state is None:
            memories, model_state = None, None
        elif isinstance(state, tuple) and len(state) == 2:
            memories, model_state = state
        else:
            raise ValueError(
                "state must be None or the state of the previous predict call, (law "
                f"memories, model state); got {type(state).__name__}"
            )
        augmented, base_action, memories = self.residual.observe(rows, memories, episode_start)
        correction, model_state = self._predict_model(
            self.normalize(augmented), model_state, episode_start, deterministic
        )
        action = self.residual.compose(base_action, correction)
        return (action[0] if single else action), (memories, model_state)


def _read_config(run_dir: Path) -> dict[str, Any]:
    path = run_dir / CONFIG_FILE
    if not path.is_file():
        raise ValueError(f"path must be a run directory with {CONFIG_FILE}; none in {run_dir}")
    try:
        config = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as error:
        raise ValueError(f"{path} is not valid JSON: {error}") from None
    if not isinstance(config, dict):
        raise ValueError(f"{path} must hold a JSON object; got {type(config).__name__}")
    for key in ("algo", "env_config"):
        if key not in config:
            raise ValueError(f"{path} must have the key {key!r}; it has {sorted(config)}")
    return config


def load_policy(path: str | Path, *, name: str | None = None, device: str = "cpu") -> RLPolicy:
    """Load a trained policy from its run directory.

    Parameters
    ----------
    path : str or Path
        The run directory, or a model ``.zip`` inside one (the directory's
        ``config.json`` and ``vecnormalize.pkl`` are used with it). For a directory,
        ``best_model.zip`` is taken if present, else ``model.zip``. ``best_model.zip``
        is paired with ``best_vecnormalize.pkl``, the normalisation saved with it, where
        that file exists; the final ``vecnormalize.pkl`` has moved on since.
    name : str, optional
        Name in tables and reports; default the run directory's name.
    device : str
        torch device of the model (``"cpu"``, ``"cuda"``, ``"auto"``).

    Returns
    -------
    RLPolicy

    Raises
    ------
    ValueError
        If ``path`` is not a run directory (no ``config.json`` or no model), the
        ``algo`` is unknown, or the model does not fit the env config's observations.
    ImportError
        If the algorithm's package (stable-baselines3, or sb3_contrib for
        RecurrentPPO) is not installed.
    """
    if not isinstance(path, (str, Path)):
        raise TypeError(f"path must be a run directory (str or Path); got {type(path).__name__}")
    given = Path(path)
    if given.is_file() and given.suffix == ".zip":
        run_dir, model_path = given.parent, given
    elif given.is_dir():
        run_dir = given
        model_path = given / BEST_MODEL_FILE
        if not model_path.is_file():
            model_path = given / MODEL_FILE
        if not model_path.is_file():
            raise ValueError(
                f"path must be a run directory with {MODEL_FILE} or {BEST_MODEL_FILE}; "
                f"neither is in {given}"
            )
    else:
        raise ValueError(f"path must be a run directory or a model .zip; got {str(given)!r}")
    config = _read_config(run_dir)
    algo = str(config["algo"]).lower().replace("-", "").replace("_", "")
    if algo not in ALGORITHMS:
        raise ValueError(
            f"algo in {run_dir / CONFIG_FILE} must be one of {sorted(ALGORITHMS)}; "
            f"got {config['algo']!r}"
        )
    env_config = EnvConfig.from_dict(config["env_config"])
    module_name, class_name = ALGORITHMS[algo]
    try:
        module = __import__(module_name, fromlist=[class_name])
    except ImportError as error:
        raise ImportError(
            f"loading a {config['algo']!r} policy needs the package {module_name!r}: {error}"
        ) from error
    algorithm = getattr(module, class_name)
    # schedules are only needed to continue training; constants avoid unpickling them
    custom_objects = {
        "learning_rate": 0.0,
        "lr_schedule": lambda _: 0.0,
        "clip_range": lambda _: 0.0,
    }
    model = algorithm.load(str(model_path), device=device, custom_objects=custom_objects)
    normalization_path = run_dir / NORMALIZATION_FILE
    if model_path.name == BEST_MODEL_FILE and (run_dir / BEST_NORMALIZATION_FILE).is_file():
        normalization_path = run_dir / BEST_NORMALIZATION_FILE  # the best model's own
    normalization = (
        ObservationNormalization.load(normalization_path) if normalization_path.is_file() else None
    )
    metadata = {k: v for k, v in config.items() if k != "env_config"}
    metadata["model_file"] = model_path.name
    residual = config.get("residual")
    return RLPolicy(
        model,
        env_config,
        algo=algo,
        name=run_dir.name if name is None else name,
        normalization=normalization,
        run_dir=run_dir,
        metadata=metadata,
        residual=None if residual is None else ResidualLaw.from_dict(residual, env_config),
    )
