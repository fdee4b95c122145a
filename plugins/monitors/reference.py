"""Measured sectional data for the aero monitor's ``reference:`` list, and the case's angle
of attack the rows are matched to (``alpha_column``).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field, ValidationInfo, field_validator, model_validator

from vortexhub.core.config.base import StrictModel

__all__ = ["SpanwiseReference"]


class SpanwiseReference(StrictModel):
    """Measured sectional data to compare a surface's spanwise distribution with.

    Parameters
    ----------
    surface : str
        Surface name (``aero/<surface>/...``).
    quantity : str
        Sectional array compared (``cl_span``).
    file : str
        CSV file with a header row; relative to the scenario, the working directory or the
        packaged configs.
    x_column, y_column : str
        Columns of the spanwise coordinate (same meaning as the monitor's span coordinate,
        e.g. 2y/b) and of the measured quantity.
    where : dict
        Rows kept: column -> value (e.g. ``{alpha_deg: 4.2}``), a fixed choice.
    alpha_column : str, optional
        Column holding the angle of attack of each row [deg]: the rows are then chosen to
        match the case's angle of attack (see :meth:`AeroMonitor.case_alpha_deg`) instead of
        a fixed ``where`` value.
    alpha_match : {'exact', 'interpolate'}
        ``exact``: the rows whose angle is within ``alpha_tol_deg`` of the case's; ``interpolate``:
        those rows if there are any, else the quantity interpolated linearly in the angle
        between the two nearest tabulated angles, at the stations both have. A case angle
        that cannot be matched (``exact``: none within the tolerance; ``interpolate``: outside
        the tabulated range) is refused, naming the file and the available angles.
    alpha_tol_deg : float
        Matching tolerance [deg].
    label : str
        Legend label of the measured points.
    """

    surface: str
    quantity: str = "cl_span"
    file: str
    x_column: str
    y_column: str
    where: dict[str, float] = Field(default_factory=dict)
    alpha_column: str | None = None
    alpha_match: Literal["exact", "interpolate"] = "exact"
    alpha_tol_deg: float = Field(0.01, gt=0.0)
    label: str = "experiment"

    @model_validator(mode="after")
    def _alpha_not_fixed(self):
        if self.alpha_column is not None and self.alpha_column in self.where:
            raise ValueError(f"{self.alpha_column!r} is in both 'where' (a fixed value) and "
                             f"'alpha_column' (matched to the case): give one")
        return self

    @field_validator("file")
    @classmethod
    def _resolve(cls, v: str, info: ValidationInfo) -> str:
        from vortexhub.core.config.vehicle import resolve_data_path

        base = (info.context or {}).get("base_dir") if info.context else None
        return str(resolve_data_path(v, base))

    def _table(self):
        tab = np.genfromtxt(self.file, delimiter=",", names=True)
        names = tab.dtype.names or ()
        cols = (self.x_column, self.y_column, *self.where,
                *([self.alpha_column] if self.alpha_column else []))
        missing = [c for c in cols if c not in names]
        if missing:
            raise ValueError(f"{self.file}: no column {', '.join(missing)} "
                             f"(columns: {', '.join(names)})")
        keep = np.isfinite(tab[self.x_column]) & np.isfinite(tab[self.y_column])
        for col, val in self.where.items():
            keep &= np.abs(tab[col] - val) < 1e-9 * max(1.0, abs(val))
        if not keep.any():
            raise ValueError(f"{self.file}: no rows with {self.where}")
        return tab, keep

    def alphas(self) -> np.ndarray:
        """The distinct angles of attack [deg] of the rows ``where`` keeps (``alpha_column``)."""
        tab, keep = self._table()
        a = tab[self.alpha_column][keep]
        return np.unique(a[np.isfinite(a)])

    def points(self, alpha_deg: float | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The measured (x, y) rows selected by ``where`` (blank cells dropped), and, with an
        ``alpha_column``, matched to ``alpha_deg`` [deg] (required then).

        Raises
        ------
        ValueError
            Naming the file and what it offers, for a missing column, no row left, or an
            angle that cannot be matched.
        """
        tab, keep = self._table()
        x, y = tab[self.x_column], tab[self.y_column]
        if self.alpha_column is None:
            return x[keep], y[keep]
        if alpha_deg is None or not np.isfinite(alpha_deg):
            raise ValueError(f"{self.file}: 'alpha_column: {self.alpha_column}' needs the "
                             f"case's angle of attack, which is not known")
        a = tab[self.alpha_column]
        avail = self.alphas()
        listed = ", ".join(f"{v:g}" for v in avail)
        hit = keep & (np.abs(a - alpha_deg) <= self.alpha_tol_deg)
        if hit.any():
            near = avail[np.argmin(np.abs(avail - alpha_deg))]
            hit &= a == near
            return x[hit], y[hit]
        if self.alpha_match == "exact":
            raise ValueError(f"{self.file}: no rows with {self.alpha_column} = {alpha_deg:g} "
                             f"(within {self.alpha_tol_deg:g} deg); the file has {listed}; "
                             f"use alpha_match: interpolate or a fixed 'where'")
        if avail.size < 2 or not avail[0] < alpha_deg < avail[-1]:
            raise ValueError(f"{self.file}: {self.alpha_column} = {alpha_deg:g} is outside the "
                             f"tabulated angles ({listed}); interpolation only between them")
        hi = int(np.searchsorted(avail, alpha_deg))
        a0, a1 = avail[hi - 1], avail[hi]
        r0, r1 = keep & (a == a0), keep & (a == a1)
        x0, x1 = x[r0], x[r1]
        common = np.intersect1d(x0, x1)
        if common.size == 0:
            raise ValueError(f"{self.file}: the rows at {a0:g} and {a1:g} deg share no "
                             f"station, nothing to interpolate")
        y0 = np.array([y[r0][x0 == c][0] for c in common])
        y1 = np.array([y[r1][x1 == c][0] for c in common])
        w = (alpha_deg - a0) / (a1 - a0)
        return common, y0 + w * (y1 - y0)
