"""The rotor monitor: thrust, torque, power and their coefficients per rotor, averaged over the
last revolutions, blade loading against reference data, plots.

It watches the signals the aero engine publishes for every rotor named in ``rotors:``
(``aero/<rotor>/<quantity>``, see :data:`QUANTITIES`): the scalars ``thrust`` [N], ``torque``
[N*m], ``power`` [W], ``CT``, ``CQ``, ``CP``, ``eta``, ``FM``, ``J`` [1], ``rpm`` [rpm] and
``azimuth`` [rad] (blade 0, unwrapped, growing with time whatever the rotation sense) are
required inputs, so a rotor the engine does not have is a build error (``vortexhub check``);
the blade-0 arrays ``r_span`` [m], ``np_span``, ``tp_span`` [N/m] and ``thrust_blades`` [N]
are optional (required when a loading reference is given).

Window: the figures are means (standard deviations, ``np.std``) over the samples whose
azimuth lies within the last ``average_revs`` revolutions, ``azimuth > azimuth_end - 2 pi N``
(the boundary sample excluded, so that a whole number of revolutions counts every phase once).
A run shorter than that averages over every sample and says so (a log warning; the figure
``<rotor>/window_revs`` is then below ``average_revs``). Non-finite samples (``eta``, ``FM`` of
a rotor at rest) are left out of a figure.

Figures (``summary()``, a flat dict like the aero monitor's, prefixed by the rotor name):

- ``<rotor>/<q>`` and ``<rotor>/<q>_std`` for q in ``CT``, ``CQ``, ``CP``, ``eta``, ``FM``,
  ``thrust`` [N], ``torque`` [N*m], ``power`` [W]; ``<rotor>/J`` and ``<rotor>/rpm`` (means);
  ``<rotor>/revs`` (revolutions flown) and ``<rotor>/window_revs`` (revolutions averaged);
- with exactly one rotor also unprefixed: ``CT``, ``CT_std``, ``CQ``, ``CP``, ``eta``, ``FM``,
  ``J``;
- with the span arrays and a known tip radius: ``<rotor>/np75`` [N/m], the blade-0 normal load
  at r = 0.75 R averaged over the window, and ``<rotor>/np75_amp_rel`` = (max - min) /
  (2 |mean|) of it over the window (the loading asymmetry over the revolution of a rotor in
  non-axial flow; ~0 in axial flow);
- with ``reference.CT``: ``<rotor>/CT_err`` = (CT - CT_ref) / CT_ref (signed);
- with ``reference.loading_csv``: ``<rotor>/np_rms_diff`` [N/m], the RMS over the reference
  stations of (window mean of the blade-0 ``np_span``, interpolated linearly in r/R) minus the
  reference Np (stations outside the computed r/R range are not extrapolated, they are left
  out), and ``<rotor>/np_rms_rel`` = that divided by the RMS of the reference Np at the same
  stations.

The tip radius R (for r/R) is ``tip_radius[<rotor>]`` from the config, or else the diameter
that the engine's own coefficients imply, D = Q CT / (T CQ) (exact for CT = T/(rho n^2 D^4),
CQ = Q/(rho n^2 D^5), whatever rho and n), the median over the window's ticks.

Files at finalize, with a run folder: ``rotor_history.csv`` (tick, t, and every rotor's
scalars plus its revolutions), ``rotor_loading.csv`` (window-mean blade-0 loading by r/R) and
PNG plots in ``plots/``: ``rotor_CT_<rotor>.png`` (CT and thrust vs revolution with the
reference band and the reference thrust history), ``rotor_coefficients_<rotor>.png`` (CT, CQ
and the rpm vs time, for maneuvers that change the rotor speed), ``rotor_loading_<rotor>.png``
(np and tp vs r/R with the reference loading) and, for a rotor whose loading varies over the
revolution (``np75_amp_rel`` > 1 %, or ``azimuth_plot: true``), ``rotor_azimuth_<rotor>.png``
(np at 0.75 R vs azimuth over the window).
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
from pydantic import Field, field_validator, model_validator

from vortexhub.core.bus import Observer, PluginSpec, Role, SetupContext, Signal, Snapshot
from vortexhub.core.bus.time import to_s
from vortexhub.core.config.base import StrictModel
from vortexhub.core.signals import PATTERNS
from vortexhub.plugins.monitors.plotting import new_figure
from vortexhub.plugins.monitors.rotor_reference import RotorReference

__all__ = ["QUANTITIES", "RotorMonitor", "RotorMonitorConfig", "RotorReference"]

#: Rotor signals ``aero/<rotor>/<quantity>``: quantity -> (unit, shape, doc); -1 = per element.
QUANTITIES: dict[str, tuple[str, tuple[int, ...], str]] = {
    "thrust": ("N", (), "thrust along the rotor axis x_H"),
    "torque": ("N*m", (), "aerodynamic torque opposing the rotation"),
    "power": ("W", (), "shaft power Q Omega"),
    "CT": ("1", (), "thrust coefficient T/(rho n^2 D^4)"),
    "CQ": ("1", (), "torque coefficient Q/(rho n^2 D^5)"),
    "CP": ("1", (), "power coefficient P/(rho n^3 D^5)"),
    "eta": ("1", (), "propulsive efficiency J CT/CP"),
    "FM": ("1", (), "figure of merit CT^1.5/(CP sqrt(pi/2))"),
    "J": ("1", (), "advance ratio V_axial/(n D)"),
    "rpm": ("rpm", (), "rotational speed [rev/min]"),
    "azimuth": ("rad", (), "azimuth of blade 0, unwrapped, growing with time"),
    "r_span": ("m", (-1,), "radius of the blade-0 elements"),
    "np_span": ("N/m", (-1,), "blade-0 load per unit length along x_H"),
    "tp_span": ("N/m", (-1,), "blade-0 in-plane load per unit length opposing the motion"),
    "thrust_blades": ("N", (-1,), "thrust of each blade"),
}
SCALARS = ("thrust", "torque", "power", "CT", "CQ", "CP", "eta", "FM", "J", "rpm", "azimuth")
ARRAYS = ("r_span", "np_span", "tp_span", "thrust_blades")
#: Figures given as window mean and standard deviation.
WITH_STD = ("CT", "CQ", "CP", "eta", "FM", "thrust", "torque", "power")
#: Figures also given without the rotor prefix when exactly one rotor is monitored.
UNPREFIXED = ("CT", "CT_std", "CQ", "CP", "eta", "FM", "J")
R_075 = 0.75  # r/R of the azimuth figures and plot
_ASYM_PLOT = 0.01  # np75_amp_rel above which the azimuth plot is written (auto)
_TWO_PI = 2.0 * math.pi


def rotor_signal(rotor: str, quantity: str, optional: bool = False) -> Signal:
    """``aero/<rotor>/<quantity>`` as the monitor declares it (unit and shape of
    :data:`QUANTITIES`, or of ``vortexhub.core.signals.PATTERNS`` when the catalogue has the
    pattern ``aero/<rotor>/<quantity>``)."""
    unit, shape, doc = QUANTITIES[quantity]
    found = PATTERNS.get(f"aero/<rotor>/{quantity}")
    if found is not None:
        unit = found[0]
        shape = tuple(-1 if d == "n" or isinstance(d, str) else int(d) for d in found[1])
    start = np.zeros(0) if shape else 0.0
    return Signal(f"aero/{rotor}/{quantity}", unit, shape, start=start, optional=optional,
                  doc=f"{doc} ({rotor})")


class RotorMonitorConfig(StrictModel):
    """``config:`` block of the rotor monitor.

    Parameters
    ----------
    rotors : list of str
        Rotors watched (names of the vehicle's rotors, ``aero/<rotor>/...``); at least one.
    average_revs : float
        Revolutions at the end of the run averaged for the figures [rev].
    tip_radius : dict of str to float
        Tip radius R per rotor [m], for r/R; a rotor not listed takes the radius its
        coefficients imply (D = Q CT / (T CQ)).
    reference : RotorReference, optional
        Reference CT, blade loading and thrust history.
    plots : bool
        Write PNG plots into ``<run>/plots/``.
    csv : bool
        Write ``rotor_history.csv`` and ``rotor_loading.csv`` into the run folder.
    azimuth_plot : bool, optional
        Write the loading-over-azimuth plot: True always, False never, None when the loading
        at 0.75 R varies over the window by more than 1 % (non-axial flow).
    """

    rotors: list[str] = Field(min_length=1)
    average_revs: float = Field(2.0, gt=0.0)
    tip_radius: dict[str, float] = Field(default_factory=dict)
    reference: RotorReference | None = None
    plots: bool = True
    csv: bool = True
    azimuth_plot: bool | None = None

    @field_validator("rotors")
    @classmethod
    def _names(cls, v: list[str]) -> list[str]:
        bad = [n for n in v if not n or "/" in n or n != n.strip()]
        if bad:
            raise ValueError(f"rotor names must be plain names without '/' (got {bad})")
        twice = sorted({n for n in v if v.count(n) > 1})
        if twice:
            raise ValueError(f"rotor listed twice: {', '.join(twice)}")
        return v

    @field_validator("tip_radius")
    @classmethod
    def _positive(cls, v: dict[str, float]) -> dict[str, float]:
        bad = {k: r for k, r in v.items() if not r > 0.0}
        if bad:
            raise ValueError(f"tip radii must be > 0 m (got {bad})")
        return v

    @model_validator(mode="after")
    def _radius_of_a_watched_rotor(self):
        extra = sorted(set(self.tip_radius) - set(self.rotors))
        if extra:
            raise ValueError(f"tip_radius: {', '.join(extra)} is not in rotors "
                             f"({', '.join(self.rotors)})")
        return self


class RotorMonitor(Observer):
    """Per rotor CT, CQ, CP, eta, FM, thrust over the last revolutions, blade loading, plots."""

    Config = RotorMonitorConfig

    def spec(self) -> PluginSpec:
        loading = self.config.reference is not None and self.config.reference.loading_csv
        inputs = []
        for rotor in self.config.rotors:
            inputs += [rotor_signal(rotor, q) for q in SCALARS]
            inputs += [rotor_signal(rotor, q, optional=not (loading and q in ("r_span",
                                                                              "np_span")))
                       for q in ARRAYS]
        return PluginSpec(inputs=inputs, role=Role.OBSERVER, doc=self.doc_line())

    # ------------------------------------------------------------------------------ record

    def setup(self, ctx: SetupContext) -> None:
        self.ctx = ctx
        self._t: list[float] = []
        self._ticks: list[int] = []
        self._warned: set[str] = set()  # rotors whose short window was logged
        # rotor -> scalar quantity -> samples; rotor -> array quantity -> samples
        self._scalars: dict[str, dict[str, list[float]]] = {
            r: {q: [] for q in SCALARS} for r in self.config.rotors}
        self._arrays: dict[str, dict[str, list[np.ndarray]]] = {
            r: {q: [] for q in ARRAYS if f"aero/{r}/{q}" in ctx.connected}
            for r in self.config.rotors}

    def observe(self, snap: Snapshot) -> None:
        vals = snap.values
        self._t.append(to_s(snap.t_ns))
        self._ticks.append(int(snap.tick))
        for rotor in self.config.rotors:
            rec = self._scalars[rotor]
            for q in SCALARS:
                v = vals.get(f"aero/{rotor}/{q}")
                rec[q].append(float(v) if v is not None else math.nan)
            for q, hist in self._arrays[rotor].items():
                v = vals.get(f"aero/{rotor}/{q}")
                hist.append(np.array(v, dtype=float) if v is not None else np.zeros(0))

    # ----------------------------------------------------------------------------- results

    @property
    def times_s(self) -> np.ndarray:
        """Observed times [s]."""
        return np.asarray(self._t)

    def history(self, rotor: str, quantity: str) -> np.ndarray:
        """Recorded samples of a scalar ``quantity`` of ``rotor`` over the observed ticks."""
        return np.asarray(self._scalars[rotor][quantity], dtype=float)

    def revolutions(self, rotor: str) -> np.ndarray:
        """Revolutions of blade 0 since the first observed tick, (azimuth - azimuth_0)/(2 pi)."""
        az = self.history(rotor, "azimuth")
        return (az - az[0]) / _TWO_PI if az.size else az

    def window(self, rotor: str) -> tuple[np.ndarray, float]:
        """The samples averaged for ``rotor`` (a boolean mask over the observed ticks) and the
        revolutions they span (``average_revs``, or fewer when the run is shorter)."""
        rev = self.revolutions(rotor)
        if rev.size == 0:
            return np.zeros(0, dtype=bool), 0.0
        flown = float(rev[-1])
        n_rev = self.config.average_revs
        if flown < n_rev * (1.0 - 1e-9):
            return np.ones(rev.size, dtype=bool), max(flown, 0.0)
        start = flown - n_rev
        return rev > start + 1e-9 * max(1.0, n_rev), n_rev

    def _stats(self, rotor: str, quantity: str, mask: np.ndarray) -> tuple[float, float]:
        h = self.history(rotor, quantity)[mask]
        h = h[np.isfinite(h)]
        if h.size == 0:
            return math.nan, math.nan
        return float(np.mean(h)), float(np.std(h))

    def tip_radius(self, rotor: str) -> float | None:
        """R [m]: the configured one, else D/2 with D = Q CT / (T CQ), the median over the
        window's ticks where T and CQ are non-zero; None when nothing gives it."""
        if rotor in self.config.tip_radius:
            return self.config.tip_radius[rotor]
        mask, _ = self.window(rotor)
        t, q = self.history(rotor, "thrust")[mask], self.history(rotor, "torque")[mask]
        ct, cq = self.history(rotor, "CT")[mask], self.history(rotor, "CQ")[mask]
        with np.errstate(divide="ignore", invalid="ignore"):
            d = q * ct / (t * cq)
        d = d[np.isfinite(d) & (d > 0)]
        return float(np.median(d)) / 2.0 if d.size else None

    def loading(self, rotor: str) -> dict[str, np.ndarray] | None:
        """Window means of the blade-0 span arrays of ``rotor``: ``r_span`` [m], ``np_span``,
        ``tp_span`` [N/m], and ``r_R`` [1] when the tip radius is known; None without
        ``r_span`` and ``np_span`` on the bus (or with arrays of changing length)."""
        arrays = self._arrays.get(rotor, {})
        if "r_span" not in arrays or "np_span" not in arrays:
            return None
        mask, _ = self.window(rotor)
        out = {}
        for q, hist in arrays.items():
            if q == "thrust_blades":
                continue
            picked = [h for h, keep in zip(hist, mask, strict=True) if keep]
            if not picked or any(h.shape != picked[0].shape or h.size == 0 for h in picked):
                continue
            out[q] = np.mean(np.stack(picked), axis=0)
        if "r_span" not in out or "np_span" not in out \
                or out["r_span"].shape != out["np_span"].shape:
            return None
        radius = self.tip_radius(rotor)
        if radius is not None:
            out["r_R"] = out["r_span"] / radius
        return out

    def np_at_075(self, rotor: str) -> tuple[np.ndarray, np.ndarray] | None:
        """Blade-0 normal load at r = 0.75 R [N/m] over the window, by sample, with the
        azimuth of blade 0 [rad] (mod 2 pi); None without the span arrays or R."""
        arrays = self._arrays.get(rotor, {})
        radius = self.tip_radius(rotor)
        if radius is None or "r_span" not in arrays or "np_span" not in arrays:
            return None
        mask, _ = self.window(rotor)
        az = self.history(rotor, "azimuth")[mask]
        vals = []
        for r, n, keep in zip(arrays["r_span"], arrays["np_span"], mask, strict=True):
            if not keep:
                continue
            if r.size < 2 or r.shape != n.shape:
                vals.append(math.nan)
                continue
            order = np.argsort(r)
            vals.append(float(np.interp(R_075 * radius, r[order], n[order])))
        vals = np.asarray(vals)
        keep = np.isfinite(vals)
        return np.mod(az[keep], _TWO_PI), vals[keep]

    def loading_rms(self, rotor: str) -> tuple[float, float, int] | None:
        """(RMS of computed - reference Np [N/m], that over the reference RMS [1], number of
        stations compared) for the reference loading; None without one, without the span
        arrays, or without a tip radius."""
        ref = self.config.reference
        if ref is None or ref.loading_csv is None:
            return None
        data = self.loading(rotor)
        if data is None or "r_R" not in data:
            return None
        x_ref, y_ref = ref.loading()
        order = np.argsort(data["r_R"])
        x, y = data["r_R"][order], data["np_span"][order]
        inside = (x_ref >= x[0] - 1e-12) & (x_ref <= x[-1] + 1e-12)
        if not inside.any():
            return None
        calc = np.interp(x_ref[inside], x, y)
        diff = float(np.sqrt(np.mean((calc - y_ref[inside]) ** 2)))
        scale = float(np.sqrt(np.mean(y_ref[inside] ** 2)))
        return diff, diff / scale if scale > 0 else math.nan, int(inside.sum())

    def summary(self) -> dict[str, float]:
        """The figures of the module docstring (empty before the first tick)."""
        if not getattr(self, "_t", None):
            return {}
        out: dict[str, float] = {}
        for rotor in self.config.rotors:
            out.update(self._rotor_summary(rotor))
        if len(self.config.rotors) == 1:
            rotor = self.config.rotors[0]
            for key in UNPREFIXED:
                if f"{rotor}/{key}" in out:
                    out[key] = out[f"{rotor}/{key}"]
        return out

    def _rotor_summary(self, rotor: str) -> dict[str, float]:
        out: dict[str, float] = {}
        mask, window_revs = self.window(rotor)
        p = f"{rotor}/"
        for q in WITH_STD:
            out[p + q], out[p + q + "_std"] = self._stats(rotor, q, mask)
        out[p + "J"] = self._stats(rotor, "J", mask)[0]
        out[p + "rpm"] = self._stats(rotor, "rpm", mask)[0]
        rev = self.revolutions(rotor)
        out[p + "revs"] = float(rev[-1]) if rev.size else 0.0
        out[p + "window_revs"] = window_revs
        if window_revs < self.config.average_revs * (1.0 - 1e-9) and rotor not in self._warned:
            self._warned.add(rotor)
            self.ctx.log.warning(
                f"rotor monitor: {rotor} flew {out[p + 'revs']:.3g} revolutions, fewer than "
                f"average_revs = {self.config.average_revs:g}; its figures average over "
                f"all of them ({rotor}/window_revs)")
        at = self.np_at_075(rotor)
        if at is not None and at[1].size:
            mean = float(np.mean(at[1]))
            out[p + "np75"] = mean
            out[p + "np75_amp_rel"] = (float(np.ptp(at[1])) / (2.0 * abs(mean))
                                       if mean != 0 else math.nan)
        ref = self.config.reference
        if ref is not None and ref.CT is not None:
            out[p + "CT_err"] = (out[p + "CT"] - ref.CT) / ref.CT
        rms = self.loading_rms(rotor)
        if rms is not None:
            out[p + "np_rms_diff"], out[p + "np_rms_rel"] = rms[0], rms[1]
        return out

    # ------------------------------------------------------------------------- checkpoints

    def checkpoint(self) -> dict:
        """The recorded histories as plain data (copies)."""
        return {"t": list(self._t), "ticks": list(self._ticks),
                "scalars": {r: {q: list(v) for q, v in d.items()}
                            for r, d in self._scalars.items()},
                "arrays": {r: {q: [a.copy() for a in v] for q, v in d.items()}
                           for r, d in self._arrays.items()}}

    def restore(self, state: dict) -> None:
        """Set a set-up monitor's histories to a state of :meth:`checkpoint`."""
        self._t = list(state["t"])
        self._ticks = list(state["ticks"])
        for r, d in self._scalars.items():
            for q in d:
                d[q] = list(state["scalars"][r][q])
        for r, d in self._arrays.items():
            for q in d:
                d[q] = [np.array(a) for a in state["arrays"].get(r, {}).get(q, ())]

    # ----------------------------------------------------------------------------- outputs

    def finalize(self, reason: str) -> None:
        run_dir = getattr(getattr(self, "ctx", None), "run_dir", None)
        if run_dir is None or not getattr(self, "_t", None):
            return
        run_dir = Path(run_dir)
        if self.config.csv:
            self._write_history(run_dir / "rotor_history.csv")
            self._write_loading(run_dir / "rotor_loading.csv")
        if self.config.plots:
            plots = run_dir / "plots"
            for rotor in self.config.rotors:
                self._plot_ct(plots / f"rotor_CT_{rotor}.png", rotor)
                self._plot_coefficients(plots / f"rotor_coefficients_{rotor}.png", rotor)
                if self.loading(rotor) is not None:
                    self._plot_loading(plots / f"rotor_loading_{rotor}.png", rotor)
                self._maybe_plot_azimuth(plots / f"rotor_azimuth_{rotor}.png", rotor)

    def _plot_coefficients(self, path: Path, rotor: str) -> None:
        """CT, CQ and the rotor speed against time (a maneuver that changes the rpm)."""
        path.parent.mkdir(parents=True, exist_ok=True)
        t = self.times_s
        fig = new_figure((7.0, 6.0))
        axes = fig.subplots(3, 1, sharex=True)
        for ax, (q, label) in zip(axes, (("CT", "CT"), ("CQ", "CQ"), ("rpm", "rpm [rev/min]")),
                                  strict=True):
            ax.plot(t, self.history(rotor, q), lw=1.1)
            ax.set_ylabel(label)
            ax.grid(True, alpha=0.3)
        axes[0].set_title(f"rotor {rotor}", fontsize=9)
        axes[-1].set_xlabel("t [s]")
        fig.savefig(path, dpi=110)

    def _plot_ct(self, path: Path, rotor: str) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        rev = self.revolutions(rotor)
        mask, _ = self.window(rotor)
        fig = new_figure((7.0, 6.0))
        ax_ct, ax_t = fig.subplots(2, 1, sharex=True)
        ref = self.config.reference
        ax_ct.plot(rev, self.history(rotor, "CT"), lw=1.2, label="CT")
        ct_mean = self._stats(rotor, "CT", mask)[0]
        if np.isfinite(ct_mean):
            ax_ct.axhline(ct_mean, color="C0", ls="--", lw=1,
                          label=f"mean, last {self.config.average_revs:g} rev: {ct_mean:.4g}")
        if ref is not None and ref.CT is not None:
            if ref.CT_std:
                ax_ct.axhspan(ref.CT - ref.CT_std, ref.CT + ref.CT_std, color="k", alpha=0.12,
                              label=f"{ref.source} ± std")
            ax_ct.axhline(ref.CT, color="k", lw=1, label=f"{ref.source}: {ref.CT:.4g}")
        ax_t.plot(rev, self.history(rotor, "thrust"), lw=1.2, label="thrust")
        blades = self._arrays[rotor].get("thrust_blades")
        if blades and len({b.shape for b in blades}) == 1 and blades[0].size > 1:
            per = np.stack(blades)
            for b in range(per.shape[1]):
                ax_t.plot(rev, per[:, b], lw=0.7, alpha=0.7, label=f"blade {b}")
        if ref is not None and ref.thrust_history_csv is not None:
            rpm = ref.thrust_history_rpm or self._stats(rotor, "rpm", mask)[0]
            if np.isfinite(rpm) and rpm > 0:
                t_ref, thrust_ref = ref.thrust_history()
                rev_ref = t_ref * rpm / 60.0
                last = rev_ref > rev_ref[-1] - 1.0
                ax_t.plot(rev_ref, thrust_ref, "k", lw=0.9, label=ref.thrust_history_source)
                ax_t.axhline(float(np.mean(thrust_ref[last])), color="k", ls=":", lw=1,
                             label=f"{ref.thrust_history_source}, its last revolution")
        for ax, label in ((ax_ct, "CT"), (ax_t, "thrust [N]")):
            if mask.any():
                ax.axvspan(rev[mask][0], rev[-1], color="0.9", zorder=0, label="averaged window")
            ax.set_ylabel(label)
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=8)
        if rev.size > 1 and rev[-1] > 0:
            ax_t.set_xlim(0.0, float(rev[-1]))  # a longer reference history is cut there
        ax_t.set_xlabel("revolutions")
        fig.suptitle(f"{self.ctx.case or self.name}: {rotor}")
        fig.savefig(path, dpi=120)

    def _plot_loading(self, path: Path, rotor: str) -> None:
        data = self.loading(rotor)
        x_key = "r_R" if "r_R" in data else "r_span"
        names = [q for q in ("np_span", "tp_span") if q in data]
        path.parent.mkdir(parents=True, exist_ok=True)
        fig = new_figure((7.0, 2.6 * len(names) + 0.8))
        axes = np.atleast_1d(fig.subplots(len(names), 1, sharex=True))
        ref = self.config.reference
        for ax, q in zip(axes, names, strict=True):
            ax.plot(data[x_key], data[q], "-", label=f"mean, last {self.config.average_revs:g}"
                    " rev")
            if q == "np_span" and ref is not None and ref.loading_csv and x_key == "r_R":
                ax.plot(*ref.loading(), "ko", ms=4, label=ref.loading_source)
            ax.set_ylabel({"np_span": "np [N/m]", "tp_span": "tp [N/m]"}[q])
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=8)
        axes[-1].set_xlabel("r/R" if x_key == "r_R" else "r [m]")
        fig.suptitle(f"{rotor}: blade-0 loading")
        fig.savefig(path, dpi=120)

    def _maybe_plot_azimuth(self, path: Path, rotor: str) -> None:
        if self.config.azimuth_plot is False:
            return
        at = self.np_at_075(rotor)
        if at is None or at[1].size < 2:
            return
        az, vals = at
        mean = float(np.mean(vals))
        amp = float(np.ptp(vals)) / (2.0 * abs(mean)) if mean != 0 else math.inf
        if self.config.azimuth_plot is None and not amp > _ASYM_PLOT:
            return
        path.parent.mkdir(parents=True, exist_ok=True)
        fig = new_figure((7.0, 3.6))
        ax = fig.subplots()
        order = np.argsort(az)
        ax.plot(np.degrees(az[order]), vals[order], ".-", ms=3, lw=0.8)
        ax.set_xlabel("azimuth of blade 0 [deg]")
        ax.set_ylabel("np at r = 0.75 R [N/m]")
        ax.set_xlim(0.0, 360.0)
        ax.grid(True, alpha=0.3)
        fig.suptitle(f"{rotor}: loading over the revolution (last "
                     f"{self.config.average_revs:g} rev)")
        fig.savefig(path, dpi=120)

    def _write_history(self, path: Path) -> None:
        cols = [(r, q) for r in self.config.rotors for q in SCALARS]
        revs = {r: self.revolutions(r) for r in self.config.rotors}
        with open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["tick", "t_s", *(f"{r}/{q}" for r, q in cols),
                        *(f"{r}/revs" for r in self.config.rotors)])
            for i, (k, t) in enumerate(zip(self._ticks, self._t, strict=True)):
                w.writerow([k, repr(t), *(repr(self._scalars[r][q][i]) for r, q in cols),
                            *(repr(float(revs[r][i])) for r in self.config.rotors)])

    def _write_loading(self, path: Path) -> None:
        rows = []
        for rotor in self.config.rotors:
            data = self.loading(rotor)
            if data is None:
                continue
            for q in ("r_R", "r_span", "np_span", "tp_span"):
                if q in data:
                    rows.append([rotor, q, *(repr(float(x)) for x in data[q])])
        if not rows:
            return
        with open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["rotor", "quantity", "values..."])
            w.writerows(rows)
