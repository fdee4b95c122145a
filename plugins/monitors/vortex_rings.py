"""Vortex-ring monitor: ring centroids, translation speed against theory, invariants, leapfrog.

Reads ``aero/particles`` (rows x, y, z [m], Γx, Γy, Γz [m^3/s], σ [m]) each tick it changes.
The particles of ring k are the k-th of ``n_rings`` equal contiguous index blocks (the engine
adds the ``initial_field`` rings in order), or the explicit ``ranges``.

Figures (``summary()``):

- ``ring_speed`` [m/s]: slope of a least-squares line through the |Γ|-weighted centroid of
  all rings, projected on the travel axis, over the samples after ``skip_fraction`` of the run
  (the initial core adjustment is left out).
- ``ring_speed_theory`` [m/s], ``ring_speed_error`` [1] (one ring only): Saffman's thin-ring
  speed of the core that the first snapshot's particles make
  (``vortexhub.core.vpm.init_fields.saffman_constant``); R is the |Γ|-weighted radius, the
  circulation Σ|Γ_p|/(2π r_p), and the core the particles' offsets in the meridional plane
  with weights |Γ_p|/r_p, each a Gaussian of standard deviation σ.
- ``impulse_drift`` [1]: |I(t) - I(0)| / |I(0)| at the last sample, I = ½ Σ x × Γ.
- ``vorticity_drift`` [1]: |Σ Γ(t) - Σ Γ(0)| / Σ |Γ_p(0)|.
- ``pass_throughs`` (two or more rings): times the order of rings 0 and 1 along the axis swaps.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from vortexhub.core.bus import Observer, PluginSpec, Role, Snapshot
from vortexhub.core.config.base import StrictModel
from vortexhub.core.signals import shared
from vortexhub.core.vpm.init_fields import saffman_constant


class VortexRingMonitorConfig(StrictModel):
    """``config:`` block of the ring monitor.

    Parameters
    ----------
    n_rings : int
        Number of rings, each an equal contiguous block of particle indices.
    ranges : list of [start, stop], optional
        Explicit index ranges per ring (overrides ``n_rings``).
    skip_fraction : float
        Fraction of the samples left out at the start of the speed fit, in [0, 1).
    """

    n_rings: int = Field(1, ge=1)
    ranges: list[tuple[int, int]] | None = None
    skip_fraction: float = Field(0.25, ge=0.0, lt=1.0)


def ring_blocks(n: int, n_rings: int, ranges=None) -> list[slice]:
    """Index blocks of the rings in a field of ``n`` particles."""
    if ranges is not None:
        out = [slice(int(a), int(b)) for a, b in ranges]
        if any(s.start < 0 or s.stop > n or s.start >= s.stop for s in out):
            raise ValueError(f"ring ranges {ranges} do not fit a field of {n} particles")
        return out
    if n % n_rings:
        raise ValueError(f"{n} particles do not split into {n_rings} equal rings; give ranges")
    m = n // n_rings
    return [slice(k * m, (k + 1) * m) for k in range(n_rings)]


def centroid(rows: np.ndarray) -> np.ndarray:
    """|Γ|-weighted centroid (3,) [m] of particle rows."""
    w = np.linalg.norm(rows[:, 3:6], axis=1)
    return (rows[:, :3] * w[:, None]).sum(axis=0) / w.sum()


def impulse(rows: np.ndarray) -> np.ndarray:
    """Linear impulse ½ Σ x × Γ (3,) [m^4/s]."""
    return 0.5 * np.cross(rows[:, :3], rows[:, 3:6]).sum(axis=0)


def ring_theory(rows: np.ndarray, axis: np.ndarray) -> float:
    """Saffman thin-ring speed [m/s] of the core the particle rows make (module docstring)."""
    c = centroid(rows)
    d = rows[:, :3] - c
    z = d @ axis
    rperp = np.linalg.norm(d - np.outer(z, axis), axis=1)
    g = np.linalg.norm(rows[:, 3:6], axis=1)
    w = g / rperp
    radius = float((rperp * g).sum() / g.sum())
    circ = float((g / (2.0 * np.pi * rperp)).sum())
    dr = rperp - radius
    zc = z - (z * w).sum() / w.sum()
    off_r = np.hypot(dr, zc)
    off_t = np.arctan2(zc, dr)
    sigma = float(np.median(rows[:, 6]))
    cst = saffman_constant(off_r, off_t, w, sigma)
    return circ / (4.0 * np.pi * radius) * (np.log(8.0 * radius) + cst)


def count_swaps(order_signal) -> int:
    """Number of sign changes of a sequence (zeros are skipped)."""
    s = np.sign(np.asarray(order_signal, dtype=float))
    s = s[s != 0]
    return int(np.count_nonzero(s[1:] != s[:-1]))


class VortexRingMonitor(Observer):
    """Vortex rings: centroid speed vs Saffman's thin-ring formula, invariants, leapfrog."""

    Config = VortexRingMonitorConfig

    def spec(self) -> PluginSpec:
        return PluginSpec(inputs=[shared("aero/particles")], role=Role.OBSERVER,
                          doc=self.doc_line())

    def initialize(self, t_ns: int) -> None:
        self._t: list[float] = []
        self._centroids: list[np.ndarray] = []
        self._last: np.ndarray | None = None
        self._first: np.ndarray | None = None
        self._axis: np.ndarray | None = None
        self._theory = float("nan")

    def observe(self, snap: Snapshot) -> None:
        rows = snap.values.get("aero/particles")
        if rows is None or np.ndim(rows) != 2 or len(rows) == 0:
            return
        rows = np.asarray(rows, dtype=np.float64)
        if self._last is not None and rows.shape == self._last.shape \
                and np.array_equal(rows, self._last):
            return
        if self._first is None:
            self._first = rows.copy()
            imp = impulse(rows)
            self._axis = imp / np.linalg.norm(imp)
            self._blocks = ring_blocks(len(rows), self.config.n_rings, self.config.ranges)
            if len(self._blocks) == 1:
                self._theory = ring_theory(rows, self._axis)
        self._last = rows.copy()
        self._t.append(snap.t_s)
        self._centroids.append(np.array([centroid(rows[b]) for b in self._blocks]))

    def checkpoint(self) -> dict:
        """The recorded samples as plain data (copies): times, centroids, first and last
        particle rows, travel axis, ring blocks and the theoretical speed."""
        blocks = getattr(self, "_blocks", None)
        return {"t": list(self._t), "centroids": [c.copy() for c in self._centroids],
                "first": None if self._first is None else self._first.copy(),
                "last": None if self._last is None else self._last.copy(),
                "axis": None if self._axis is None else self._axis.copy(),
                "blocks": None if blocks is None else [(b.start, b.stop) for b in blocks],
                "theory": self._theory}

    def restore(self, state: dict) -> None:
        """Set an initialized monitor to a state of :meth:`checkpoint`."""
        self._t = list(state["t"])
        self._centroids = [np.array(c) for c in state["centroids"]]
        for key in ("first", "last", "axis"):
            v = state[key]
            setattr(self, f"_{key}", None if v is None else np.array(v))
        if state["blocks"] is not None:
            self._blocks = [slice(a, b) for a, b in state["blocks"]]
        self._theory = state["theory"]

    def summary(self) -> dict[str, float]:
        if self._first is None or len(self._t) < 2:
            return {}
        t = np.array(self._t)
        cen = np.array(self._centroids)  # (samples, rings, 3)
        pos = cen.mean(axis=1) @ self._axis
        k0 = min(int(self.config.skip_fraction * len(t)), len(t) - 2)
        speed = float(np.polyfit(t[k0:], pos[k0:], 1)[0])
        i0, i1 = impulse(self._first), impulse(self._last)
        g0 = self._first[:, 3:6]
        out = {
            "ring_speed": speed,
            "impulse_drift": float(np.linalg.norm(i1 - i0) / np.linalg.norm(i0)),
            "vorticity_drift": float(np.linalg.norm(self._last[:, 3:6].sum(0) - g0.sum(0))
                                     / np.linalg.norm(g0, axis=1).sum()),
            "ring_samples": float(len(t)),
        }
        if len(self._blocks) == 1:
            out["ring_speed_theory"] = self._theory
            out["ring_speed_error"] = abs(speed / self._theory - 1.0)
        else:
            out["pass_throughs"] = float(count_swaps((cen[:, 1] - cen[:, 0]) @ self._axis))
        return out
