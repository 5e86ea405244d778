"""The progress of a run over a grid of sea states: rows kept, journaled and counted.

A :class:`GridProgress` holds the rows finished so far (those resumed from the journal
first), appends every new row to the journal at once and advances the progress bar;
the sweep of the optimal load and the table generator of the wave-by-wave law run
their grids through one.
"""

from __future__ import annotations

from collections.abc import Sequence
from types import TracebackType
from typing import Any

from tqdm.auto import tqdm

from .journal import SeaStateJournal

__all__ = ["GridProgress"]


class GridProgress:
    """The finished rows of a grid of sea states, with their journal and progress bar.

    Use it as a context manager (the bar is closed on leaving); :attr:`todo` lists the
    sea states left, :meth:`record` takes each finished row.

    Parameters
    ----------
    grid : sequence of (float, float)
        Every sea state ``(Hs [m], Tp [s])`` of the grid, in order.
    rows : dict
        The rows finished already, by ``(Hs, Tp)`` (what :meth:`SeaStateJournal.resume`
        returned); rows of sea states outside the grid are kept and ignored.
    journal : SeaStateJournal, optional
        Where each new row is appended; None: rows are kept in memory only.
    progress : bool
        Show a progress bar of the sea states.
    """

    def __init__(
        self,
        grid: Sequence[tuple[float, float]],
        rows: dict[tuple[float, float], dict[str, Any]],
        journal: SeaStateJournal | None,
        progress: bool,
    ) -> None:
        self.grid = list(grid)
        self.rows = rows
        self.journal = journal
        self.todo = [point for point in self.grid if point not in rows]
        self._bar = tqdm(
            total=len(self.grid),
            initial=len(self.grid) - len(self.todo),
            disable=not progress,
            desc="sea states",
            unit="state",
        )

    def __enter__(self) -> GridProgress:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        self._bar.close()

    def record(self, row: dict[str, Any]) -> None:
        """Keep a finished row, append it to the journal and advance the bar.

        Parameters
        ----------
        row : dict
            The row, with its sea state's ``Hs`` [m] and ``Tp`` [s].
        """
        self.rows[(row["Hs"], row["Tp"])] = row
        if self.journal is not None:
            self.journal.append(row)
        self._bar.update()
