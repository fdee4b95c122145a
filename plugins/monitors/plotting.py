"""Figures for the monitors' plots: matplotlib on the Agg canvas, no pyplot state."""

from __future__ import annotations

__all__ = ["new_figure"]


def new_figure(size: tuple[float, float]):
    """A matplotlib figure of ``size`` [in] on the Agg canvas (no pyplot, no global backend
    change), with constrained layout."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, layout="constrained")
    FigureCanvasAgg(fig)
    return fig
