"""The one figure helper: a headless matplotlib figure saved as a PNG when the block ends."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from pathlib import Path
from typing import Any

__all__ = ["grid_and_legend", "saved_figure"]


@contextlib.contextmanager
def saved_figure(path: str | Path, nrows: int = 1, ncols: int = 1,
                 figsize: tuple[float, float] = (6, 4)) -> Iterator[tuple[Any, Any]]:
    """``with saved_figure(path) as (fig, ax):`` draws, then lays out, saves (120 dpi) and closes.
    """
    import matplotlib

    matplotlib.use("Agg")  # no display needed
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(nrows, ncols, figsize=figsize)
    try:
        yield fig, axes
        fig.tight_layout()
        fig.savefig(path, dpi=120)
    finally:
        plt.close(fig)


def grid_and_legend(ax: Any, **labels: Any) -> None:
    """Axis labels and limits, a light grid and the legend: the curves' common finish."""
    ax.set(**labels)
    ax.grid(alpha=0.3)
    ax.legend()
