"""Sea states of the environment: one fixed sea state, or a weighted scatter of them."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..physics.waves import IrregularWave

__all__ = ["SeaState", "SeaStateDistribution"]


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
        bad = [s for s in self.sea_states if not isinstance(s, SeaState)]
        if bad:
            raise TypeError(f"sea_states must all be SeaState; got {bad[0]!r}")
        object.__setattr__(self, "sea_states", tuple(self.sea_states))
        if self.weights is not None:
            object.__setattr__(self, "weights", tuple(float(w) for w in self.weights))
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
