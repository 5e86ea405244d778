"""``WaveToWireEnv``: adaptive electric-load control of a point-absorber wave energy converter."""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numba as nb
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from ..physics.checks import require_time_step, steps_per_interval
from ..physics.circuit import ACResistiveLoad
from ..physics.config import GeneratorPTO, WECConfig
from ..physics.kernel import SERIES, WORK_TERMS, wave_to_wire_run
from ..physics.signals import hermite_read
from ..physics.simulator import Simulator
from ..physics.waves import IrregularWave, RealisedWave

__all__ = [
    "OBSERVABLES",
    "SeaState",
    "SeaStateDistribution",
    "WaveToWireEnv",
    "action_to_resistance",
    "resistance_to_action",
]


def action_to_resistance(action: float, r_min: float, r_max: float) -> float:
    """Resistance [ohm] of an action in [-1, 1] (clipped): ``R_min (R_max/R_min)^((a+1)/2)``."""
    a = min(max(float(action), -1.0), 1.0)
    r = math.exp(math.log(r_min) + 0.5 * (a + 1.0) * math.log(r_max / r_min))
    return min(max(r, r_min), r_max)  # no round-off outside the range


def resistance_to_action(resistance: float, r_min: float, r_max: float) -> float:
    """Action in [-1, 1] giving ``resistance`` [ohm]; the resistance must lie in the range."""
    if not (r_min * (1 - 1e-12) <= resistance <= r_max * (1 + 1e-12)):
        raise ValueError(f"resistance must be in [{r_min:g}, {r_max:g}] ohm; got {resistance!r}")
    a = 2.0 * math.log(resistance / r_min) / math.log(r_max / r_min) - 1.0
    return min(max(a, -1.0), 1.0)


#: Signals the observation can hold: scale bringing each to order one [unit], unit, and
#: the bounds of the scaled value in the observation space (values beyond are clipped).
OBSERVABLES = {
    "eta": (1.0, "m", -20.0, 20.0),
    "velocity": (1.0, "m/s", -20.0, 20.0),
    "dc_voltage": (100.0, "V", 0.0, 100.0),
    "position": (1.0, "m", -20.0, 20.0),
    "resistance": (1.0, "action units", -1.0, 1.0),
    "dc_current": (50.0, "A", 0.0, 100.0),
}
DEFAULT_OBSERVATIONS = ("eta", "velocity", "dc_voltage")
_SERIES_COLUMN = {name: SERIES.index(series) for name, series in [
    ("velocity", "velocity"), ("dc_voltage", "dc_voltage"), ("position", "position"),
    ("dc_current", "dc_current"),
]}  # fmt: skip


@dataclass(frozen=True)
class SeaState:
    """A sea state: significant wave height, peak period and spectrum.

    Parameters
    ----------
    Hs : float
        Significant wave height [m].
    Tp : float
        Peak period [s].
    spectrum : {"pierson-moskowitz", "jonswap", "bretschneider"}
        Spectrum shape.
    gamma : float
        JONSWAP peak enhancement [-].
    """

    Hs: float = 0.8
    Tp: float = 2 * np.pi / 0.8
    spectrum: str = "pierson-moskowitz"
    gamma: float = 3.3

    def __post_init__(self) -> None:
        # IrregularWave validates Hs, Tp, spectrum and gamma with clear messages
        IrregularWave(Hs=self.Hs, Tp=self.Tp, spectrum=self.spectrum, gamma=self.gamma)  # type: ignore[arg-type]

    def wave(self, n_components: int) -> IrregularWave:
        """The irregular wave of this sea state (phases drawn later from the env's RNG)."""
        return IrregularWave(
            Hs=self.Hs, Tp=self.Tp, spectrum=self.spectrum, gamma=self.gamma,  # type: ignore[arg-type]
            n_components=n_components,
        )  # fmt: skip


@dataclass(frozen=True)
class SeaStateDistribution:
    """A small scatter of sea states with weights; one is drawn at every reset.

    Parameters
    ----------
    sea_states : tuple of SeaState
        The sea states.
    weights : tuple of float, optional
        Relative occurrence of each [-]; default equal.
    """

    sea_states: tuple[SeaState, ...]
    weights: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        if len(self.sea_states) == 0:
            raise ValueError("sea_states must hold at least one SeaState")
        if self.weights is not None:
            w = np.asarray(self.weights, dtype=float)
            if (
                w.shape != (len(self.sea_states),)
                or np.any(~np.isfinite(w))
                or np.any(w < 0)
                or w.sum() <= 0
            ):
                raise ValueError(
                    f"weights must be {len(self.sea_states)} finite values >= 0 with a positive sum; "
                    f"got {self.weights!r}"
                )

    @classmethod
    def scatter(
        cls, Hs: tuple[float, ...], Tp: tuple[float, ...], spectrum: str = "pierson-moskowitz"
    ) -> SeaStateDistribution:
        """Every combination of the given heights [m] and periods [s], equally weighted."""
        return cls(tuple(SeaState(h, t, spectrum) for h in Hs for t in Tp))

    def draw(self, rng: np.random.Generator) -> SeaState:
        """One sea state, drawn with the weights."""
        p = None
        if self.weights is not None:
            w = np.asarray(self.weights, dtype=float)
            p = w / w.sum()
        return self.sea_states[int(rng.choice(len(self.sea_states), p=p))]


@nb.njit(cache=True)
def _push_sample(
    history, last, eta_t0, eta_h, eta_value, eta_slope, t, resistance, columns, scales, low, high
):  # pragma: no cover - jit
    """Shift ``history`` up one row, fill its last row with the scaled signals, and return
    the flat float32 observation clipped to ``[low, high]``.

    ``columns[k]`` indexes the kernel's SERIES, or is -1 for the elevation and -2 for the
    resistance in action units.
    """
    n_rows = history.shape[0]
    for i in range(n_rows - 1):
        for k in range(history.shape[1]):
            history[i, k] = history[i + 1, k]
    for k in range(columns.shape[0]):
        c = columns[k]
        if c == -1:
            value = hermite_read(eta_t0, eta_h, eta_value, eta_slope, t)
        elif c == -2:
            value = resistance
        else:
            value = last[c]
        history[n_rows - 1, k] = value / scales[k]
    flat = history.ravel()
    out = np.empty(flat.shape[0], dtype=np.float32)
    for i in range(flat.shape[0]):
        out[i] = min(max(flat[i], low[i]), high[i])
    return out


@nb.njit(cache=True)
def _control_interval(
    y, elec, work, step0, dt, n_steps, mech, ss_a, ss_b, ss_c, exc_t0, exc_h, exc_value,
    exc_slope, pto_kind, gen, circ, load_kind, load, resistance, last_state, last_work,
    history, eta_t0, eta_h, eta_value, eta_slope, resistance_action, columns, scales, low,
    high, work_delta,
):  # fmt: skip  # pragma: no cover - jit
    """One control interval in one compiled call: the kernel, the interval's work
    integrals into ``work_delta`` [J], and the new observation (as :func:`_push_sample`)."""
    for k in range(work.shape[0]):
        work_delta[k] = work[k]
    no_motion = np.zeros(0)
    wave_to_wire_run(
        y, elec, work, step0, dt, n_steps, n_steps, 0, mech, ss_a, ss_b, ss_c, exc_t0, exc_h,
        exc_value, exc_slope, no_motion, no_motion, pto_kind, gen, circ, load_kind, load,
        resistance, last_state, last_work,
    )  # fmt: skip
    for k in range(work.shape[0]):
        work_delta[k] = work[k] - work_delta[k]
    return _push_sample(
        history, last_state[0], eta_t0, eta_h, eta_value, eta_slope, (step0 + n_steps) * dt,
        resistance_action, columns, scales, low, high,
    )  # fmt: skip


class WaveToWireEnv(gym.Env[NDArray[np.float32], NDArray[np.float32]]):
    """Adaptive load control of a point-absorber wave energy converter.

    ## Description

    A floating cylinder buoy (diameter 4 m, draft 0.5 m, 20 m of water) drives a
    three-phase linear permanent-magnet generator through rigid coupling in heave; a sea
    cable and a passive six-diode rectifier feed a DC load whose resistance is the only
    control (Wang et al., "Improving electric power generation of a standalone wave
    energy converter via optimal electric load control", Energy). The agent changes the
    resistance once per control interval to maximise the energy delivered to the load.
    The plant is the validated time-domain model of :mod:`wec_gym.physics` (Cummins
    equation with state-space radiation memory from Capytaine, generator, cable, diodes
    and load), advanced ``ctrl_dt / sim_dt`` steps per action. Heave ``z`` is positive
    upwards; the wave elevation is measured at the buoy axis.

    ## Action space

    ``Box(-1, 1, (1,), float32)``: the load resistance on a log scale,
    ``R = R_min (R_max / R_min)^((a + 1) / 2)``. Actions outside [-1, 1] are clipped; NaN
    or infinite actions raise ``ValueError``.

    | Num | Action | Min | Max | Unit |
    |-----|--------|-----|-----|------|
    | 0 | load resistance (log-mapped) | -1 (R_min) | 1 (R_max) | - |

    ## Observation space

    ``Box(low, high, (k * n,), float32)``: the last ``history`` = k samples (one per
    control interval, oldest first) of the n ``observations``, each divided by its scale
    and clipped to the bounds (which lie far outside normal operation):

    | Signal | Scale | Unit | Bounds (scaled) | Default |
    |--------|-------|------|-----------------|---------|
    | ``eta``: wave elevation at the buoy | 1 | m | [-20, 20] | yes |
    | ``velocity``: buoy heave velocity | 1 | m/s | [-20, 20] | yes |
    | ``dc_voltage``: DC-side voltage | 100 | V | [0, 100] | yes |
    | ``position``: buoy heave position | 1 | m | [-20, 20] | no |
    | ``resistance``: load resistance in action units | 1 | - | [-1, 1] | no |
    | ``dc_current``: rectifier output current | 50 | A | [0, 100] | no |

    ## Rewards

    The energy delivered to the load during the interval, times ``reward_scale``
    (default 1e-3: kJ). ``info`` carries, under stable keys, the interval's energies in J
    (``"load_energy"``, ``"pto_work"``, ``"excitation_work"``, ``"radiated_energy"``,
    ``"stator_copper_loss"``, ``"cable_copper_loss"``, ``"diode_loss"``, ``"emf_work"``,
    ``"extra_work"``), ``"mean_load_power"`` and ``"mean_mechanical_power"`` in W,
    ``"resistance"`` in ohm, ``"time"`` in s and ``"sea_state"`` (Hs [m], Tp [s], spectrum).

    ## Starting state

    Each reset draws a sea state (fixed, or from a :class:`SeaStateDistribution`) and a
    wave realisation from the env's RNG, starts the buoy at rest and runs ``warmup``
    seconds (default 60 s, the first two peak periods ramped in) at the geometric mean
    of ``R_min`` and ``R_max``, so that the first observation is not a start-up
    transient.

    ## Episode end

    No termination in normal operation. Truncation by the time limit set at
    registration: 1200 steps (300 s at the default ``ctrl_dt``); pass
    ``max_episode_steps`` to ``gymnasium.make`` for another length. A numerical failure
    raises ``FloatingPointError`` rather than returning NaN.

    ## Arguments

    | Argument | Default | Meaning |
    |----------|---------|---------|
    | ``config`` | ``WECConfig.paper()`` | the converter; its PTO must be a ``GeneratorPTO`` |
    | ``sea_state`` | ``SeaState(0.8, 2 pi / 0.8)`` | a ``SeaState`` or ``SeaStateDistribution`` |
    | ``ctrl_dt`` | 0.25 s | control interval, a whole multiple of ``sim_dt`` |
    | ``sim_dt`` | 1e-3 s | integration step |
    | ``resistance_range`` | (0.5, 50) ohm | ``(R_min, R_max)`` |
    | ``reward_scale`` | 1e-3 | reward per J of load energy |
    | ``observations`` | eta, velocity, dc_voltage | observed signals (table above) |
    | ``history`` | 1 | samples of each signal in the observation |
    | ``warmup`` | 60 s | simulated time before the first observation |
    | ``episode_duration`` | 300 s | time the wave is tabulated for (it extends itself) |
    | ``sea_state_drift`` | 0 | relative change of the wave amplitude per hour |
    | ``n_components`` | 200 | harmonic components of the irregular wave |
    | ``render_mode`` | None | ``"rgb_array"`` for plotted frames |

    ## Version history

    - v0: initial release.

    ## Example

    >>> import gymnasium as gym
    >>> import wec_gym  # registers the environment
    >>> env = gym.make("wec_gym/WaveToWire-v0")
    >>> obs, info = env.reset(seed=0)
    >>> obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}  # noqa: RUF012  (gymnasium.Env field)

    def __init__(
        self,
        config: WECConfig | None = None,
        sea_state: SeaState | SeaStateDistribution | None = None,
        ctrl_dt: float = 0.25,
        sim_dt: float = 1e-3,
        resistance_range: tuple[float, float] = (0.5, 50.0),
        reward_scale: float = 1e-3,
        observations: tuple[str, ...] = DEFAULT_OBSERVATIONS,
        history: int = 1,
        warmup: float = 60.0,
        episode_duration: float = 300.0,
        sea_state_drift: float = 0.0,
        n_components: int = 200,
        render_mode: str | None = None,
    ) -> None:
        self.config = WECConfig.paper() if config is None else config
        if not isinstance(self.config.pto, GeneratorPTO) or isinstance(
            self.config.pto.load, ACResistiveLoad
        ):
            raise ValueError(
                "config.pto must be a GeneratorPTO with a DC load (ResistiveLoad, RCLoad or BatteryLoad)"
            )
        self.sea_state = SeaState() if sea_state is None else sea_state
        if not isinstance(self.sea_state, (SeaState, SeaStateDistribution)):
            raise TypeError(
                f"sea_state must be a SeaState or SeaStateDistribution; got {type(sea_state).__name__}"
            )
        require_time_step("sim_dt", sim_dt)
        n_substeps = steps_per_interval("ctrl_dt", ctrl_dt, "sim_dt", sim_dt)
        r_min, r_max = (float(r) for r in resistance_range)
        if not (np.isfinite(r_min) and np.isfinite(r_max) and 0 < r_min < r_max <= 1e6):
            raise ValueError(
                f"resistance_range must be (R_min, R_max) with 0 < R_min < R_max <= 1e6 ohm; got {resistance_range!r}"
            )
        if not (np.isfinite(reward_scale) and reward_scale > 0):
            raise ValueError(f"reward_scale must be finite and > 0; got {reward_scale!r}")
        unknown = [name for name in observations if name not in OBSERVABLES]
        if unknown or len(observations) == 0:
            raise ValueError(
                f"observations must be a non-empty subset of {sorted(OBSERVABLES)}; got {observations!r}"
            )
        if int(history) != history or not (1 <= history <= 1000):
            raise ValueError(f"history must be an integer in [1, 1000]; got {history!r}")
        if not (np.isfinite(warmup) and 0 <= warmup <= 3600):
            raise ValueError(f"warmup must be in [0, 3600] s; got {warmup!r}")
        if not (np.isfinite(episode_duration) and ctrl_dt <= episode_duration <= 1e5):
            raise ValueError(
                f"episode_duration must be in [ctrl_dt, 1e5] s; got {episode_duration!r}"
            )
        if not (np.isfinite(sea_state_drift) and -1 < sea_state_drift <= 10):
            raise ValueError(
                f"sea_state_drift must be in (-1, 10] per hour; got {sea_state_drift!r}"
            )
        if int(n_components) != n_components or not (10 <= n_components <= 5000):
            raise ValueError(
                f"n_components must be an integer in [10, 5000]; got {n_components!r}"
            )
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be None or one of {self.metadata['render_modes']}; got {render_mode!r}"
            )
        self.ctrl_dt, self.sim_dt = float(ctrl_dt), float(sim_dt)
        self.n_substeps = n_substeps
        self.r_min, self.r_max = r_min, r_max
        self.reward_scale = float(reward_scale)
        self.observations = tuple(observations)
        self.history = int(history)
        self.warmup = float(warmup)
        self.episode_duration = float(episode_duration)
        self.sea_state_drift = float(sea_state_drift)
        self.n_components = int(n_components)
        self.render_mode = render_mode
        self.action_space = spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
        n_obs = len(self.observations) * self.history
        low = np.tile([OBSERVABLES[name][2] for name in self.observations], self.history)
        high = np.tile([OBSERVABLES[name][3] for name in self.observations], self.history)
        self.observation_space = spaces.Box(
            low.astype(np.float32), high.astype(np.float32), shape=(n_obs,), dtype=np.float32
        )
        self._scales = np.array([OBSERVABLES[name][0] for name in self.observations])
        self._low, self._high = low.astype(np.float32), high.astype(np.float32)
        # the sampled signals: the kernel's SERIES, then elevation and resistance
        column = {"eta": -1, "resistance": -2, **_SERIES_COLUMN}
        self._columns = np.array([column[name] for name in self.observations], dtype=np.int64)
        self._history = np.zeros((self.history, len(self.observations)))
        self._obs = np.zeros(n_obs, dtype=np.float32)
        self._work_delta = np.zeros(len(WORK_TERMS))
        self._resistance = np.ones(1)
        self._load_column = WORK_TERMS.index("load_energy")
        self._pto_column = WORK_TERMS.index("pto_work")
        self.simulator: Simulator | None = None
        self.current_sea_state: SeaState | None = None
        self._frames: deque[tuple[float, ...]] = deque(maxlen=max(1, round(60.0 / ctrl_dt)))

    # ------------------------------------------------------------------ helpers
    def resistance_of(self, action: float) -> float:
        """Load resistance [ohm] for an action in [-1, 1] (clipped)."""
        return action_to_resistance(action, self.r_min, self.r_max)

    def action_of(self, resistance: float) -> float:
        """Action in [-1, 1] that gives ``resistance`` [ohm] (inside the range)."""
        return resistance_to_action(resistance, self.r_min, self.r_max)

    def _sample(self) -> None:
        """Shift the history by one sample, write the newest values, keep the observation."""
        sim = self.simulator
        assert sim is not None
        eta = sim.elevation
        resistance_action = resistance_to_action(self._resistance[0], self.r_min, self.r_max)
        self._obs = _push_sample(
            self._history, sim._last_state[0], eta.t0, eta.h, eta.value, eta.slope, sim.time,
            resistance_action, self._columns, self._scales, self._low, self._high,
        )  # fmt: skip

    def _observation(self) -> NDArray[np.float32]:
        return self._obs.copy()

    def _advance(self, resistance: float) -> NDArray[np.float64]:
        """One control interval; returns the interval's work integrals [J]."""
        sim = self.simulator
        assert sim is not None
        self._resistance[0] = resistance
        n = self.n_substeps
        sim.prepare(n)
        eta = sim.elevation
        self._obs = _control_interval(
            sim.y, sim.elec, sim.work, sim.step_index, sim.dt, n, *sim.model_arguments,
            *sim.pto_arguments, self._resistance, sim._last_state, sim._last_work,
            self._history, eta.t0, eta.h, eta.value, eta.slope,
            resistance_to_action(resistance, self.r_min, self.r_max), self._columns,
            self._scales, self._low, self._high, self._work_delta,
        )  # fmt: skip
        sim.commit(n)
        return self._work_delta

    # ------------------------------------------------------------------ Env API
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[NDArray[np.float32], dict[str, Any]]:
        """Draw a sea state and a wave, warm up, and return the first observation."""
        super().reset(seed=seed)
        rng = self.np_random
        sea = (
            self.sea_state.draw(rng)
            if isinstance(self.sea_state, SeaStateDistribution)
            else self.sea_state
        )
        self.current_sea_state = sea
        components = sea.wave(self.n_components).components(rng)
        self.simulator = Simulator(
            self.config,
            RealisedWave(components, sea.Tp),
            self.sim_dt,
            horizon=self.warmup + self.episode_duration + 10 * self.ctrl_dt,
            amplitude_rate=self.sea_state_drift / 3600.0,
        )
        self._history[:] = 0.0
        self._obs = self._history.reshape(-1).astype(np.float32)
        self._frames.clear()
        r_warm = float(np.sqrt(self.r_min * self.r_max))
        n_warm = math.floor(self.warmup / self.ctrl_dt + 1e-9)
        for _ in range(n_warm):
            self._advance(r_warm)
        remainder = round(self.warmup / self.sim_dt) - n_warm * self.n_substeps
        if remainder > 0:
            self._resistance[0] = r_warm
            self.simulator.advance(remainder, self._resistance)
        if n_warm == 0 or remainder > 0:
            self._sample()
        return self._observation(), {
            "sea_state": (sea.Hs, sea.Tp, sea.spectrum),
            "time": self.simulator.time,
        }

    def step(
        self, action: NDArray[np.float32]
    ) -> tuple[NDArray[np.float32], float, bool, bool, dict[str, Any]]:
        """Hold the resistance of ``action`` for ``ctrl_dt`` and return the load energy."""
        if self.simulator is None:
            raise RuntimeError("call reset() before step()")
        try:
            (element,) = np.ravel(action)
            value = float(element)
        except (TypeError, ValueError):
            raise ValueError(
                f"action must be one finite value in [-1, 1]; got {action!r}"
            ) from None
        if not math.isfinite(value):
            raise ValueError(f"action must be one finite value in [-1, 1]; got {action!r}")
        resistance = self.resistance_of(value)
        work = self._advance(resistance)
        load_energy = float(work[self._load_column])
        info: dict[str, Any] = dict(zip(WORK_TERMS, work.tolist(), strict=True))
        info["mean_load_power"] = load_energy / self.ctrl_dt
        info["mean_mechanical_power"] = float(work[self._pto_column]) / self.ctrl_dt
        info["resistance"] = resistance
        info["time"] = self.simulator.time
        sea = self.current_sea_state
        assert sea is not None
        info["sea_state"] = (sea.Hs, sea.Tp, sea.spectrum)
        if self.render_mode is not None:
            sim = self.simulator
            last = sim._last_state[0]
            eta = float(sim.elevation(sim.time))
            self._frames.append(
                (sim.time, eta, last[0], last[9], resistance, info["mean_load_power"])
            )
        return self._observation(), load_energy * self.reward_scale, False, False, info

    def render(self) -> NDArray[np.uint8] | None:
        """An RGB frame of the last minute: elevation, heave, DC voltage, resistance, power."""
        if self.render_mode != "rgb_array":
            return None
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        frames = np.array(self._frames) if self._frames else np.zeros((1, 6))
        fig, axes = plt.subplots(
            4, 1, figsize=(6, 6), sharex=True, dpi=80, constrained_layout=True
        )
        t = frames[:, 0]
        axes[0].plot(t, frames[:, 1], label="η [m]")
        axes[0].plot(t, frames[:, 2], label="z [m]")
        axes[0].legend(loc="upper left", fontsize=7)
        axes[1].plot(t, frames[:, 3], color="tab:purple")
        axes[1].set_ylabel("V_dc [V]")
        axes[2].step(t, frames[:, 4], where="post", color="tab:green")
        axes[2].set_ylabel("R [Ω]")
        axes[3].plot(t, frames[:, 5] / 1e3, color="tab:red")
        axes[3].set_ylabel("P_load [kW]")
        axes[3].set_xlabel("time [s]")
        fig.canvas.draw()
        image = np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()  # type: ignore[attr-defined]
        plt.close(fig)
        return image
