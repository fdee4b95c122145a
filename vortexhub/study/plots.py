"""Plots of a study: every numeric figure against every numeric parameter, reference overlaid.

``plots/<figure>_vs_<parameter>.png`` in the study folder. With one parameter the cases are
joined by a line in the parameter's order; with more, the cases that share the other
parameters' values are joined (one line each, up to :data:`MAX_LINES`, else points only; a
Latin hypercube's points are never joined). Where
the study names reference data for that parameter and figure, the reference is drawn as black
squares with its label. Only the cases with status ``ok`` are drawn.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from vortexhub.study.schema import Study

__all__ = ["MAX_LINES", "plot_study", "read_reference", "reference_points"]

MAX_LINES = 8


def read_reference(path: Path) -> dict[str, list[float | None]]:
    """The columns of a CSV file with a header (``#`` lines skipped; blank cells are None).

    Raises
    ------
    ValueError
        If the file has no header or a cell is not a number.
    """
    with open(path, newline="", encoding="utf-8") as fh:
        reader = csv.reader(ln for ln in fh if ln.strip() and not ln.lstrip().startswith("#"))
        header = next(reader, None)
        if not header:
            raise ValueError(f"{path.name}: no header line")
        header = [h.strip() for h in header]
        cols: dict[str, list[float | None]] = {h: [] for h in header}
        for n, row in enumerate(reader, start=2):
            for h, cell in zip(header, row + [""] * (len(header) - len(row)), strict=False):
                cell = cell.strip()
                try:
                    cols[h].append(float(cell) if cell else None)
                except ValueError:
                    raise ValueError(f"{path.name}: data line {n}, column {h}: not a number "
                                     f"({cell[:40]!r})") from None
    return cols


def reference_points(study: Study) -> dict[float, dict[str, float]]:
    """``{x: {figure: value}}`` of the study's reference data ({} if it names none)."""
    ref = study.reference
    if ref is None:
        return {}
    cols = read_reference(study.base_dir / ref.file)
    xs = cols[ref.x or ref.parameter]
    out: dict[float, dict[str, float]] = {}
    for i, x in enumerate(xs):
        if x is None:
            continue
        out[x] = {fig: cols[col][i] for fig, col in ref.figures.items()
                  if cols[col][i] is not None}
    return out


def _number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)


def plot_study(folder: Path, study: Study, rows: Sequence[dict[str, Any]],
               figures: Sequence[str]) -> list[Path]:
    """Write the plots of the module doc; return their paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    done = [r for r in rows if r.get("status") == "ok"]
    params = [p for p in study.parameters if any(_number(r.get(p)) for r in done)]
    ref = reference_points(study) if study.reference is not None else {}
    out_dir = folder / "plots"
    written = []
    for fig_name in figures:
        if not any(_number(r.get(fig_name)) for r in done):
            continue
        for p in params:
            others = [q for q in study.parameters if q != p]
            groups: dict[tuple, list[tuple[float, float]]] = {}
            for r in done:
                if _number(r.get(p)) and _number(r.get(fig_name)):
                    label = tuple((q, r.get(q)) for q in others)
                    groups.setdefault(label, []).append((float(r[p]), float(r[fig_name])))
            fig, ax = plt.subplots(figsize=(6.0, 4.2), dpi=110)
            lines = len(groups) <= MAX_LINES and study.design != "lhs"
            for label, pts in groups.items():
                pts.sort()
                text = ", ".join(f"{q} = {v}" for q, v in label) or "vortexhub"
                ax.plot([x for x, _ in pts], [y for _, y in pts], "o-" if lines else "o",
                        ms=4, label=text if lines else None, color=None if lines else "C0")
            if study.reference is not None and study.reference.parameter == p and \
                    fig_name in study.reference.figures:
                pts = sorted((x, v[fig_name]) for x, v in ref.items() if fig_name in v)
                if pts:
                    ax.plot([x for x, _ in pts], [y for _, y in pts], "ks", mfc="none", ms=7,
                            label=study.reference.label)
            ax.set_xlabel(p)
            ax.set_ylabel(fig_name)
            ax.set_title(f"{study.folder_name}: {fig_name} vs {p}")
            ax.grid(True, alpha=0.3)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=8)
            out_dir.mkdir(exist_ok=True)
            path = out_dir / f"{_safe(fig_name)}_vs_{_safe(p)}.png"
            fig.tight_layout()
            fig.savefig(path)
            plt.close(fig)
            written.append(path)
    return written


def _safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "._-" else "_" for c in name)
