"""The aero monitor: force-coefficient histories, spanwise loads, convergence, plots, CSV.

What it watches is discovered from the bus's signal catalogue at setup, so it follows
whatever surfaces the vehicle has:

- every scalar signal under ``aero/`` (``aero/CL``, ``aero/CD``, ``aero/<surface>/CL``,
  ``aero/n_particles`` ...), and the components of the 3-vectors ``aero/force_B`` and
  ``aero/moment_B`` (CSV columns ``aero/force_B.x`` ...);
- the sectional arrays of each surface: every 1-D signal ``aero/<surface>/<name>``; the
  spanwise coordinate is the first of ``SPAN_COORDINATES`` present (or ``span_coordinate``
  from the config) and the others are plotted against it.

Figures (``summary()``, for ``summary.json``): ``CL``, ``CD`` and ``<surface>/CL``,
``<surface>/CD`` are means over the last 10 % of the observed steps (``last_fraction``; at
least one sample), and ``CL_std_last_10pct`` is the standard deviation of ``aero/CL`` over the
same window, the convergence measure. At finalize, with a run folder, it writes
``monitor_history.csv`` (one row per observed tick), ``spanwise.csv`` (the sectional arrays at
the last tick and averaged over the window) and PNG plots in ``plots/``:
``aero_coefficients.png`` (CL and CD histories) and ``spanwise_<surface>.png``.
"""

from __future__ import annotations

import csv
import math
import re
from collections import deque
from pathlib import Path

import numpy as np
from pydantic import Field

from vortexhub.core.bus import Observer, PluginSpec, Role, SetupContext, Signal, Snapshot
from vortexhub.core.bus.time import to_s
from vortexhub.core.config.base import StrictModel
from vortexhub.core.signals import shared
from vortexhub.plugins.monitors.plotting import new_figure
from vortexhub.plugins.monitors.reference import SpanwiseReference

SPAN_COORDINATES = ("eta_span", "y_span", "span_y", "eta", "y", "s_span", "r_span")
_VECTORS = ("aero/force_B", "aero/moment_B")
_SURFACE_ARRAY = re.compile(r"^aero/([^/]+)/([^/]+)$")
_ALPHA = "aero/alpha"


class Spectrum(StrictModel):
    """The dominant frequency of a recorded scalar (figure ``<signal>_dominant_hz``).

    Parameters
    ----------
    signal : str
        A scalar ``aero/`` signal the monitor records (``aero/wing/CL``).
    after : float
        Only samples at t >= ``after`` [s] are used (skip the start transient).
    """

    signal: str
    after: float = Field(0.0, ge=0.0)


class AeroMonitorConfig(StrictModel):
    """``config:`` block of the aero monitor.

    Parameters
    ----------
    last_fraction : float
        Fraction of the observed steps averaged for the figures, in (0, 1] [1].
    plots : bool
        Write PNG plots into ``<run>/plots/``.
    csv : bool
        Write ``monitor_history.csv`` and ``spanwise.csv`` into the run folder.
    span_coordinate : str or None
        Name (last path part) of the spanwise coordinate array; None picks the first of
        ``SPAN_COORDINATES`` (``eta_span`` = 2y/b first, then ``y_span`` [m] ...) that a
        surface publishes.
    reference : list of SpanwiseReference
        Measured sectional data: the RMS difference of the last step's distribution at the
        measured stations becomes the figure ``<surface>/<quantity>_rms`` (the computed values
        are interpolated on the positive-coordinate half), and the points are drawn on the
        spanwise plot.
    spectra : list of Spectrum
        Scalars whose dominant frequency (largest non-zero FFT bin of the mean-removed,
        Hann-windowed, zero-padded history) becomes a figure.
    """

    last_fraction: float = Field(0.1, gt=0.0, le=1.0)
    plots: bool = True
    csv: bool = True
    span_coordinate: str | None = None
    reference: list[SpanwiseReference] = Field(default_factory=list)
    spectra: list[Spectrum] = Field(default_factory=list)


class AeroMonitor(Observer):
    """CL/CD histories, spanwise loads, convergence (std of CL over the last 10 %), plots."""

    Config = AeroMonitorConfig

    def spec(self) -> PluginSpec:
        inputs = [shared("aero/CL", optional=True), shared("aero/CD", optional=True)]
        if any(r.alpha_column for r in self.config.reference):
            inputs.append(shared(_ALPHA, optional=True))
        return PluginSpec(inputs=inputs, role=Role.OBSERVER, observe_all=True,
                          doc=self.doc_line())

    # --------------------------------------------------------------------------- discovery

    def setup(self, ctx: SetupContext) -> None:
        self.ctx = ctx
        cat = ctx.signals
        self.scalars = sorted(n for n, s in cat.items()
                              if n.startswith("aero/") and s.shape == () and _numeric(s))
        self.vectors = [n for n in _VECTORS if n in cat and cat[n].shape == (3,)]
        self.columns = list(self.scalars) + [f"{v}.{c}" for v in self.vectors for c in "xyz"]
        self.sections: dict[str, dict[str, str]] = {}  # surface -> quantity -> signal
        for n, s in cat.items():
            m = _SURFACE_ARRAY.match(n)
            if m and len(s.shape) == 1 and _numeric(s):
                self.sections.setdefault(m.group(1), {})[m.group(2)] = n
        self.span_coord: dict[str, str | None] = {
            surf: self._coordinate(q) for surf, q in self.sections.items()}
        window = max(1, math.ceil(self.config.last_fraction * (ctx.steps + 1)))
        self._t: list[float] = []
        self._ticks: list[int] = []
        self._rows: list[np.ndarray] = []
        self._latest: dict[str, np.ndarray] = {}
        self._section_hist: dict[str, deque] = {
            sig: deque(maxlen=window) for q in self.sections.values() for sig in q.values()}
        self._alpha: list[float] = []  # aero/alpha [rad], the angle the engine flew
        for ref in self.config.reference:
            if ref.alpha_column is None:
                continue
            if _ALPHA not in cat:
                raise ValueError(
                    f"reference {ref.file}: 'alpha_column' matches the case's angle of attack, "
                    f"but nothing publishes {_ALPHA} (no aero engine with a vehicle); give a "
                    f"fixed 'where: {{{ref.alpha_column}: ...}}'")
            ref.alphas()  # the file and its columns now; the angle is matched at the end

    def _coordinate(self, quantities: dict[str, str]) -> str | None:
        if self.config.span_coordinate is not None:
            return self.config.span_coordinate if self.config.span_coordinate in quantities \
                else None
        return next((c for c in SPAN_COORDINATES if c in quantities), None)

    # ------------------------------------------------------------------------------ record

    def observe(self, snap: Snapshot) -> None:
        vals = snap.values
        row = np.full(len(self.columns), np.nan)
        for i, n in enumerate(self.scalars):
            if n in vals:
                row[i] = float(vals[n])
        j = len(self.scalars)
        for v in self.vectors:
            if v in vals:
                row[j:j + 3] = np.asarray(vals[v], dtype=float)
            j += 3
        if _ALPHA in vals:
            self._alpha.append(float(vals[_ALPHA]))
        self._t.append(to_s(snap.t_ns))
        self._ticks.append(int(snap.tick))
        self._rows.append(row)
        for sig, hist in self._section_hist.items():
            if sig in vals:
                arr = np.array(vals[sig], dtype=float)
                self._latest[sig] = arr
                hist.append(arr)

    # ----------------------------------------------------------------------------- results

    def history(self, name: str) -> np.ndarray:
        """Recorded values of a column (``aero/CL``, ``aero/force_B.x`` ...) over the ticks."""
        i = self.columns.index(name)
        return np.array([r[i] for r in self._rows])

    @property
    def times_s(self) -> np.ndarray:
        """Observed times [s]."""
        return np.asarray(self._t)

    def _window(self, n: int) -> int:
        return max(1, math.ceil(self.config.last_fraction * n))

    def _window_stats(self, name: str) -> tuple[float, float]:
        h = self.history(name)
        h = h[-self._window(len(h)):]
        h = h[np.isfinite(h)]
        if h.size == 0:
            return math.nan, math.nan
        return float(np.mean(h)), float(np.std(h))

    def summary(self) -> dict[str, float]:
        """``CL``, ``CD`` (means over the last 10 % of the observed steps), ``CL_std_last_10pct``
        and ``<surface>/CL``, ``<surface>/CD`` (same window)."""
        if not getattr(self, "_rows", None):
            return {}
        out: dict[str, float] = {}
        for c in ("CL", "CD"):
            if f"aero/{c}" in self.columns:
                mean, std = self._window_stats(f"aero/{c}")
                out[c] = mean
                if c == "CL":
                    out["CL_std_last_10pct"] = std
        for surf in sorted({n.split("/")[1] for n in self.scalars if n.count("/") == 2}):
            for c in ("CL", "CD"):
                if f"aero/{surf}/{c}" in self.columns:
                    out[f"{surf}/{c}"] = self._window_stats(f"aero/{surf}/{c}")[0]
        for name in ("aero/CL", "aero/CD"):
            if name in self.columns:
                hist = self.history(name)
                out[f"{name[5:]}_min"] = float(np.nanmin(hist))
                out[f"{name[5:]}_max"] = float(np.nanmax(hist))
        for spec in self.config.spectra:
            if spec.signal in self.columns:
                out[f"{spec.signal[5:]}_dominant_hz"] = self.dominant_frequency(spec)
        for ref in self.config.reference:
            rms = self.reference_rms(ref)
            if rms is not None:
                out[f"{ref.surface}/{ref.quantity}_rms"] = rms
        return out

    def dominant_frequency(self, spec: Spectrum) -> float:
        """Frequency [Hz] of the largest non-zero FFT bin of ``spec.signal`` after
        ``spec.after`` (mean removed, Hann window, zero-padded 16x for a finer bin spacing)."""
        t = self.times_s
        keep = t >= spec.after - 1e-12
        y = self.history(spec.signal)[keep]
        if y.size < 4:
            return float("nan")
        y = (y - y.mean()) * np.hanning(y.size)
        n = 16 * y.size
        freq = np.fft.rfftfreq(n, float(t[1] - t[0]))
        power = np.abs(np.fft.rfft(y, n))
        return float(freq[1:][np.argmax(power[1:])])

    def case_alpha_deg(self) -> float | None:
        """The case's angle of attack [deg]: the mean of ``aero/alpha`` (the angle the engine
        flew, ``atan2(V_z, V_x)`` of the airspeed in B) over the figures' window; None before
        the first tick."""
        if not self._alpha:
            return None
        a = np.asarray(self._alpha)
        return float(np.degrees(np.mean(a[-self._window(a.size):])))

    def reference_points(self, ref: SpanwiseReference) -> tuple[np.ndarray, np.ndarray]:
        """The measured points of ``ref``, matched to :meth:`case_alpha_deg` where it has an
        ``alpha_column``."""
        return ref.points(self.case_alpha_deg() if ref.alpha_column else None)

    def reference_rms(self, ref: SpanwiseReference) -> float | None:
        """RMS of (computed - measured) at the measured stations, last step; None if the
        surface or its span coordinate is not on the bus, or (logged as an error) if the
        measured angle of attack matches no reference row."""
        last = self.spanwise(ref.surface)["last"]
        coord = self.span_coord.get(ref.surface)
        if coord is None or coord not in last or ref.quantity not in last:
            return None
        x, y = last[coord], last[ref.quantity]
        half = x > 0
        order = np.argsort(x[half])
        try:
            x_ref, y_ref = self.reference_points(ref)
        except ValueError as exc:  # only a measured angle can fail here (setup checked the rest)
            self.ctx.log.error(f"aero monitor: {exc}")
            return None
        calc = np.interp(x_ref, x[half][order], y[half][order])
        return float(np.sqrt(np.mean((calc - y_ref) ** 2)))

    def spanwise(self, surface: str) -> dict[str, dict[str, np.ndarray]]:
        """Sectional arrays of ``surface``: ``{"last": {...}, "mean": {...}}`` by quantity
        (``mean`` over the same final window as the figures; arrays of changing length are
        not averaged)."""
        last, mean = {}, {}
        for q, sig in self.sections.get(surface, {}).items():
            if sig not in self._latest:
                continue
            last[q] = self._latest[sig]
            hist = list(self._section_hist[sig])
            k = self._window(len(self._t))
            hist = hist[-k:]
            if all(h.shape == hist[-1].shape for h in hist):
                mean[q] = np.mean(np.stack(hist), axis=0)
        return {"last": last, "mean": mean}

    # ------------------------------------------------------------------------- checkpoints

    def checkpoint(self) -> dict:
        """The recorded histories as plain data (copies): observed times and ticks, the rows
        of scalars, the latest sectional arrays and their window."""
        return {"t": list(self._t), "ticks": list(self._ticks),
                "rows": [r.copy() for r in self._rows],
                "latest": {k: v.copy() for k, v in self._latest.items()},
                "section_hist": {k: [a.copy() for a in h] for k, h in self._section_hist.items()}}

    def restore(self, state: dict) -> None:
        """Set a set-up monitor's histories to a state of :meth:`checkpoint` (the window
        length is this run's)."""
        self._t = list(state["t"])
        self._ticks = list(state["ticks"])
        self._rows = [np.array(r) for r in state["rows"]]
        self._latest = {k: np.array(v) for k, v in state["latest"].items()}
        for sig, hist in self._section_hist.items():
            hist.clear()
            hist.extend(np.array(a) for a in state["section_hist"].get(sig, ()))

    # ----------------------------------------------------------------------------- outputs

    def finalize(self, reason: str) -> None:
        run_dir = getattr(getattr(self, "ctx", None), "run_dir", None)
        if run_dir is None or not getattr(self, "_rows", None):
            return
        if not self.columns and not self.sections:
            self.ctx.log.info("aero monitor: no aero/ signals on the bus, nothing written")
            return
        run_dir = Path(run_dir)
        if self.config.csv:
            self._write_history(run_dir / "monitor_history.csv")
            if self.sections:
                self._write_spanwise(run_dir / "spanwise.csv")
        if self.config.plots:
            plots = run_dir / "plots"
            if any(c.startswith("aero/") and c.rsplit("/", 1)[-1] in ("CL", "CD")
                   for c in self.columns):
                self._plot_histories(plots / "aero_coefficients.png")
            for surf in self.sections:
                if self.span_coord[surf] is not None and self.spanwise(surf)["last"]:
                    self._plot_spanwise(plots / f"spanwise_{surf}.png", surf)

    def _plot_histories(self, path: Path) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        fig = new_figure((7.0, 6.0))
        axes = fig.subplots(2, 1, sharex=True)
        t = self.times_s
        t0 = t[-self._window(len(t))]
        for ax, c in zip(axes, ("CL", "CD"), strict=True):
            for col in self.columns:
                if col == f"aero/{c}" or (col.endswith(f"/{c}") and col.count("/") == 2):
                    label = "total" if col == f"aero/{c}" else col.split("/")[1]
                    ax.plot(t, self.history(col), label=label, lw=1.8 if label == "total" else 1)
            ax.axvspan(t0, t[-1], color="0.9", zorder=0, label="averaged window")
            ax.set_ylabel(c)
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=8)
        axes[-1].set_xlabel("t [s]")
        fig.suptitle(f"{self.ctx.case or self.name}: force coefficients")
        fig.savefig(path, dpi=120)

    def _plot_spanwise(self, path: Path, surface: str) -> None:
        data = self.spanwise(surface)
        coord = self.span_coord[surface]
        x_last = data["last"][coord]
        names = [q for q in data["last"] if q != coord and q not in SPAN_COORDINATES
                 and data["last"][q].shape == x_last.shape]
        if not names:
            return
        path.parent.mkdir(parents=True, exist_ok=True)
        fig = new_figure((7.0, 2.4 * len(names) + 0.8))
        axes = np.atleast_1d(fig.subplots(len(names), 1, sharex=True))
        for ax, q in zip(axes, names, strict=True):
            ax.plot(x_last, data["last"][q], label="last step")
            if q in data["mean"] and coord in data["mean"]:
                ax.plot(data["mean"][coord], data["mean"][q], "--",
                        label=f"mean, last {100 * self.config.last_fraction:g} %")
            for ref in self.config.reference:
                if ref.surface == surface and ref.quantity == q:
                    try:
                        ax.plot(*self.reference_points(ref), "ko", ms=4, label=ref.label)
                    except ValueError:
                        pass  # logged by reference_rms
            ax.set_ylabel(q)
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=8)
        axes[-1].set_xlabel(coord)
        fig.suptitle(f"{surface}: spanwise distribution")
        fig.savefig(path, dpi=120)

    def _write_history(self, path: Path) -> None:
        with open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["tick", "t_s", *self.columns])
            for k, t, row in zip(self._ticks, self._t, self._rows, strict=True):
                w.writerow([k, repr(t), *(repr(float(x)) for x in row)])

    def _write_spanwise(self, path: Path) -> None:
        with open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["surface", "quantity", "which", "values..."])
            for surf in self.sections:
                data = self.spanwise(surf)
                for which in ("last", "mean"):
                    for q, arr in data[which].items():
                        w.writerow([surf, q, which, *(repr(float(x)) for x in arr)])


def _numeric(s: Signal) -> bool:
    return np.dtype(s.dtype).kind in "fiu"


__all__ = ["AeroMonitor", "AeroMonitorConfig", "SPAN_COORDINATES", "SpanwiseReference"]
