"""The multirotor monitor: hover trim, step responses of position and altitude, trim in forward
flight, rotor speeds and thrust fluctuation of a free-flying multirotor.

It watches the vehicle state (``vehicle/position_N`` [m] NED relative to the start point,
``vehicle/euler`` [rad], ``vehicle/v_N`` [m/s]), every rotor named in ``rotors:``
(``aero/<rotor>/thrust`` [N], ``rpm`` [rpm], ``power`` [W]) and, per step response, its set
point signal (a scalar [m], NED component ``axis`` of the position).

Figures (``summary()``):

- hover (``hover: {t0, t1}`` [s], a window with the vehicle at rest before the first step):
  ``hover_rpm`` the mean rotor speed over the window and rotors [rev/min];
  ``hover_rpm_isolated`` the speed at which ``n_rotors`` isolated rotors carry the weight,
  ``60 sqrt(m g / (n ρ CT D⁴))`` with the isolated-rotor ``isolated_CT`` (propeller convention),
  the vehicle mass m (the ``vehicle/mass`` resource, or ``mass``), ρ (``rho``) and D the rotor
  diameter implied by the engine's own coefficients (D = Q CT / (T CQ)); ``hover_rpm_ratio``
  the first over the second (> 1 where the rotors lose thrust to their mutual interaction);
  ``hover_thrust_N`` the mean total thrust over the window and ``hover_weight_N`` = m g;
  ``thrust_fluctuation_pct`` the standard deviation of each rotor's thrust over the window
  divided by its mean, averaged over the rotors [%] (the rotor–rotor wake interaction and the
  blade passage).
- every step response ``steps.<name>`` (set point signal, NED axis, sign, window
  ``[t_step, t_end]``): ``<name>_rise_time_s`` (10–90 %), ``<name>_overshoot_pct``,
  ``<name>_settling_time_s`` (2 %), ``<name>_steady_state_error_m`` = |set point − response| at
  the window's last sample (:func:`vortexhub.plugins.fmu.metrics.step_response`, on
  ``sign · position_N[axis]``: sign −1 turns the NED down axis into altitude);
- every trim window ``trim: [{t0, t1}, ...]`` (steady flight): ``trim<k>_speed_mps`` (ground
  speed, = airspeed in still air), ``trim<k>_pitch_deg``, ``trim<k>_power_W`` (sum over the
  rotors) and ``trim<k>_altitude_change_m`` (the altitude change over the window);
- a transition window ``transition: {t0, t1, pitch_setpoint}`` (a tilt-wing going from hover to
  cruise under an altitude and pitch hold): ``transition_altitude_loss_m`` the largest drop
  below the altitude at t0 (0 if it never sinks), ``transition_altitude_gain_m`` the largest
  rise above it, ``transition_pitch_min_deg`` / ``max_deg``,
  ``transition_peak_pitch_excursion_deg`` the largest |pitch − set point| (the scalar
  ``pitch_setpoint`` signal [rad]; without one, |pitch − pitch at t0|) and
  ``transition_end_speed_mps`` the speed at t1 (norm of ``vehicle/v_N``).

Files at finalize, with a run folder: ``multirotor_history.csv`` and PNG plots in ``plots/``
(``multirotor_position.png``: the watched axes with their set points; ``multirotor_rpm.png``:
every rotor's speed and thrust; ``multirotor_trim.png`` with trim windows: pitch and power vs
speed).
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
from vortexhub.core.signals import MASS, shared
from vortexhub.plugins.fmu.metrics import step_response
from vortexhub.plugins.monitors.plotting import new_figure

__all__ = ["MultirotorMonitor", "MultirotorMonitorConfig"]

G0 = 9.80665  # [m/s^2] standard gravity (JSBSim's flat Earth uses the same)
STATE = ("vehicle/position_N", "vehicle/euler", "vehicle/v_N")
ROTOR_QUANTITIES = {"thrust": "N", "rpm": "rpm", "power": "W", "CT": "1", "CQ": "1",
                    "torque": "N*m"}


class Window(StrictModel):
    """A time window ``[t0, t1]`` [s], ``t0 < t1``."""

    t0: float = Field(ge=0, allow_inf_nan=False)
    t1: float = Field(gt=0, allow_inf_nan=False)

    @model_validator(mode="after")
    def _ordered(self):
        if self.t1 <= self.t0:
            raise ValueError(f"t1 = {self.t1:g} s must be > t0 = {self.t0:g} s")
        return self


class StepWatch(StrictModel):
    """One step response: the set point signal, the NED axis it commands, its window.

    Parameters
    ----------
    setpoint : str
        Scalar set point signal [m] (e.g. the FMU plugin's ``ctrl/z_sp``), NED.
    axis : {0, 1, 2}
        Component of ``vehicle/position_N`` it commands (0 north, 1 east, 2 down).
    sign : {1, -1}
        Figures on ``sign · position`` (−1 on the down axis: altitude).
    t_step, t_end : float
        The step's time and the end of its window [s] (the next step, or the run's end).
    """

    setpoint: str = Field(min_length=1)
    axis: int = Field(ge=0, le=2)
    sign: int = 1
    t_step: float = Field(ge=0, allow_inf_nan=False)
    t_end: float = Field(gt=0, allow_inf_nan=False)

    @field_validator("sign")
    @classmethod
    def _unit(cls, v: int) -> int:
        if v not in (1, -1):
            raise ValueError(f"sign must be 1 or -1, got {v}")
        return v

    @model_validator(mode="after")
    def _ordered(self):
        if self.t_end <= self.t_step:
            raise ValueError(f"t_end = {self.t_end:g} s must be > t_step = {self.t_step:g} s")
        return self


class TransitionWatch(Window):
    """A transition window ``[t0, t1]`` [s] and the pitch set point it is held to."""

    pitch_setpoint: str | None = Field(None, min_length=1, description="scalar pitch set "
                                       "point signal [rad]")


class MultirotorMonitorConfig(StrictModel):
    """Settings of the multirotor monitor (module docstring).

    Parameters
    ----------
    rotors : list of str
        Rotors to watch (``aero/<rotor>/...``), at least one.
    isolated_CT : float
        Hover CT of one isolated rotor (propeller convention), for ``hover_rpm_isolated``.
    rho : float
        Air density [kg/m^3] of the isolated-rotor trim speed.
    mass : float, optional
        Vehicle mass [kg]; default the ``vehicle/mass`` resource.
    hover : Window, optional
    steps : dict of str to StepWatch
    trim : list of Window
    transition : TransitionWatch, optional
    plots, csv : bool
    """

    rotors: list[str] = Field(min_length=1)
    isolated_CT: float | None = Field(default=None, gt=0)
    rho: float = Field(default=1.225, gt=0)
    mass: float | None = Field(default=None, gt=0)
    hover: Window | None = None
    steps: dict[str, StepWatch] = Field(default_factory=dict)
    trim: list[Window] = Field(default_factory=list)
    transition: TransitionWatch | None = None
    plots: bool = True
    csv: bool = True


class MultirotorMonitor(Observer):
    """Hover trim, position/altitude step responses and forward-flight trim of a multirotor."""

    Config = MultirotorMonitorConfig

    def spec(self) -> PluginSpec:
        c = self.config
        inputs = [shared(name) for name in STATE]
        inputs += [Signal(f"aero/{r}/{q}", unit, (), start=0.0)
                   for r in c.rotors for q, unit in ROTOR_QUANTITIES.items()]
        inputs += [Signal(name, "m", (), start=0.0)
                   for name in dict.fromkeys(s.setpoint for s in c.steps.values())]
        if c.transition is not None and c.transition.pitch_setpoint is not None:
            inputs.append(Signal(c.transition.pitch_setpoint, "rad", (), start=0.0))
        requires = [] if c.mass is not None else [MASS]
        return PluginSpec(inputs=list({s.name: s for s in inputs}.values()), role=Role.OBSERVER,
                          requires=requires, doc=self.doc_line())

    def setup(self, ctx: SetupContext) -> None:
        self.ctx = ctx
        self._mass = (self.config.mass if self.config.mass is not None
                      else float(ctx.resources[MASS.name].mass))
        self._t: list[float] = []
        # watched signal -> samples; a missing sample is NaN of the signal's shape
        self._rows: dict[str, list] = {name: [] for name in self.spec_names()}
        self._missing = {name: np.full(3, math.nan) if name in STATE else math.nan
                         for name in self._rows}

    def observe(self, snap: Snapshot) -> None:
        vals = snap.values
        self._t.append(to_s(snap.t_ns))
        for name, rows in self._rows.items():
            v = vals.get(name)
            rows.append(np.array(v, dtype=float) if v is not None else self._missing[name])

    def spec_names(self) -> list[str]:
        """Every watched signal name."""
        c = self.config
        pitch_sp = ([c.transition.pitch_setpoint] if c.transition is not None
                    and c.transition.pitch_setpoint is not None else [])
        return list(dict.fromkeys(
            list(STATE) + [f"aero/{r}/{q}" for r in c.rotors for q in ROTOR_QUANTITIES]
            + [s.setpoint for s in c.steps.values()] + pitch_sp))

    # ----------------------------------------------------------------------------- results

    def series(self, name: str) -> np.ndarray:
        """Samples of one watched signal, (n,) or (n, 3)."""
        return np.asarray(self._rows.get(name, []), dtype=float)

    def _mask(self, t0: float, t1: float) -> np.ndarray:
        t = np.asarray(self._t)
        return (t >= t0 - 1e-12) & (t <= t1 + 1e-12)

    def _diameter(self, mask: np.ndarray) -> float:
        """Rotor diameter implied by the engine's coefficients, D = Q CT / (T CQ) [m]."""
        r = self.config.rotors[0]
        T, Q = self.series(f"aero/{r}/thrust")[mask], self.series(f"aero/{r}/torque")[mask]
        ct, cq = self.series(f"aero/{r}/CT")[mask], self.series(f"aero/{r}/CQ")[mask]
        ok = (T > 0) & (cq > 0)
        return float(np.median(Q[ok] * ct[ok] / (T[ok] * cq[ok]))) if ok.any() else math.nan

    def summary(self) -> dict[str, float]:
        c, out = self.config, {}
        if not self._t:
            return out
        if c.hover is not None:
            m = self._mask(c.hover.t0, c.hover.t1)
            rpm = np.array([self.series(f"aero/{r}/rpm")[m] for r in c.rotors])
            thrust = np.array([self.series(f"aero/{r}/thrust")[m] for r in c.rotors])
            out["hover_rpm"] = float(np.mean(rpm))
            out["hover_thrust_N"] = float(np.mean(thrust.sum(axis=0)))
            out["hover_weight_N"] = self._mass * G0
            means = thrust.mean(axis=1)
            out["thrust_fluctuation_pct"] = float(np.mean(thrust.std(axis=1)
                                                          / np.abs(means)) * 100.0)
            if c.isolated_CT is not None:
                D = self._diameter(m)
                n = math.sqrt(self._mass * G0 / (len(c.rotors) * c.rho * c.isolated_CT * D ** 4))
                out["hover_rpm_isolated"] = 60.0 * n
                out["hover_rpm_ratio"] = out["hover_rpm"] / out["hover_rpm_isolated"]
        pos = self.series("vehicle/position_N")
        t = np.asarray(self._t)
        for name, s in c.steps.items():
            m = self._mask(s.t_step - 1e-3, s.t_end)
            if np.count_nonzero(t[m] >= s.t_step) < 2:  # the run ended before the step
                continue
            y, r = s.sign * pos[m, s.axis], s.sign * self.series(s.setpoint)[m]
            try:
                fig = step_response(t[m], r, y, t_step=s.t_step)
            except ValueError as exc:
                self.ctx.log.warning("step %r: no step response (%s)", name, exc)
                continue
            out[f"{name}_rise_time_s"] = fig["rise_time_s"]
            out[f"{name}_overshoot_pct"] = fig["overshoot_pct"]
            out[f"{name}_settling_time_s"] = fig["settling_time_s"]
            out[f"{name}_steady_state_error_m"] = abs(fig["steady_state_error"])
        euler, vel = self.series("vehicle/euler"), self.series("vehicle/v_N")
        for k, w in enumerate(c.trim):
            m = self._mask(w.t0, w.t1)
            if not m.any():
                continue
            power = sum(self.series(f"aero/{r}/power")[m] for r in c.rotors)
            out[f"trim{k}_speed_mps"] = float(np.mean(np.linalg.norm(vel[m, :2], axis=1)))
            out[f"trim{k}_pitch_deg"] = float(np.degrees(np.mean(euler[m, 1])))
            out[f"trim{k}_power_W"] = float(np.mean(power))
            alt = -pos[m, 2]
            out[f"trim{k}_altitude_change_m"] = float(alt[-1] - alt[0])
        if c.transition is not None:
            out.update(self._transition(c.transition, pos, euler, vel))
        return out

    def _transition(self, w: TransitionWatch, pos, euler, vel) -> dict[str, float]:
        """Altitude loss/gain, pitch extremes and excursion, end speed over ``w``."""
        m = self._mask(w.t0, w.t1)
        if not m.any():
            return {}
        alt, pitch = -pos[m, 2], euler[m, 1]
        ref = (self.series(w.pitch_setpoint)[m] if w.pitch_setpoint is not None
               else np.full_like(pitch, pitch[0]))
        return {"transition_altitude_loss_m": float(max(alt[0] - alt.min(), 0.0)),
                "transition_altitude_gain_m": float(max(alt.max() - alt[0], 0.0)),
                "transition_pitch_min_deg": float(np.degrees(pitch.min())),
                "transition_pitch_max_deg": float(np.degrees(pitch.max())),
                "transition_peak_pitch_excursion_deg": float(np.degrees(
                    np.max(np.abs(pitch - ref)))),
                "transition_end_speed_mps": float(np.linalg.norm(vel[m][-1]))}

    # ------------------------------------------------------------------------------- files

    def finalize(self, reason: str) -> None:
        run_dir = getattr(getattr(self, "ctx", None), "run_dir", None)
        if run_dir is None or not getattr(self, "_t", None):
            return
        run_dir = Path(run_dir)
        if self.config.csv:
            self._write_history(run_dir / "multirotor_history.csv")
        if self.config.plots:
            self._plot(run_dir / "plots")

    def _columns(self) -> dict[str, np.ndarray]:
        cols = {"t": np.asarray(self._t)}
        for name in self.spec_names():
            v = self.series(name)
            if v.ndim == 2:
                cols.update({f"{name}[{i}]": v[:, i] for i in range(v.shape[1])})
            else:
                cols[name] = v
        return cols

    def _write_history(self, path: Path) -> None:
        cols = self._columns()
        with path.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(list(cols))
            for row in zip(*cols.values(), strict=True):
                w.writerow([f"{x:.9g}" for x in row])

    def _plot(self, folder: Path) -> None:
        folder.mkdir(parents=True, exist_ok=True)
        c, t = self.config, np.asarray(self._t)
        pos = self.series("vehicle/position_N")
        if c.steps:
            fig = new_figure((7.0, 2.6 * len(c.steps) + 0.8))
            axes = np.atleast_1d(fig.subplots(len(c.steps), 1, sharex=True))
            for ax, (name, s) in zip(axes, c.steps.items(), strict=True):
                ax.plot(t, s.sign * pos[:, s.axis], label=f"{name} (sign {s.sign:+d} "
                        f"position_N[{s.axis}])")
                ax.plot(t, s.sign * self.series(s.setpoint), "--", label="set point")
                ax.set_ylabel("[m]")
                ax.legend(loc="best", fontsize=8)
            axes[-1].set_xlabel("t [s]")
            fig.savefig(folder / "multirotor_position.png", dpi=110)
        if c.transition is not None:
            self._plot_transition(folder / "multirotor_transition.png", t, pos)
        fig = new_figure((7.0, 6.0))
        ax_rpm, ax_t = fig.subplots(2, 1, sharex=True)
        for r in c.rotors:
            ax_rpm.plot(t, self.series(f"aero/{r}/rpm"), lw=1.0, label=r)
            ax_t.plot(t, self.series(f"aero/{r}/thrust"), lw=1.0, label=r)
        ax_rpm.set_ylabel("rotor speed [rev/min]")
        ax_t.set_ylabel("thrust [N]")
        ax_t.set_xlabel("t [s]")
        ax_rpm.legend(loc="best", fontsize=8)
        fig.savefig(folder / "multirotor_rpm.png", dpi=110)
        figs = self.summary()
        speeds = [figs.get(f"trim{k}_speed_mps") for k in range(len(c.trim))]
        if any(v is not None for v in speeds):
            ks = [k for k, v in enumerate(speeds) if v is not None]
            fig = new_figure((7.0, 5.0))
            ax_p, ax_w = fig.subplots(2, 1, sharex=True)
            v = [figs[f"trim{k}_speed_mps"] for k in ks]
            ax_p.plot(v, [figs[f"trim{k}_pitch_deg"] for k in ks], "o-")
            ax_p.set_ylabel("trim pitch [deg]")
            ax_w.plot(v, [figs[f"trim{k}_power_W"] for k in ks], "o-")
            ax_w.set_ylabel("rotor power [W]")
            ax_w.set_xlabel("forward speed [m/s]")
            fig.savefig(folder / "multirotor_trim.png", dpi=110)

    def _plot_transition(self, path: Path, t: np.ndarray, pos: np.ndarray) -> None:
        """Altitude, pitch (with its set point) and speed over the run, the window shaded."""
        w = self.config.transition
        fig = new_figure((7.0, 7.0))
        ax_h, ax_p, ax_v = fig.subplots(3, 1, sharex=True)
        ax_h.plot(t, -pos[:, 2])
        ax_h.set_ylabel("altitude change [m]")
        ax_p.plot(t, np.degrees(self.series("vehicle/euler")[:, 1]), label="pitch")
        if w.pitch_setpoint is not None:
            ax_p.plot(t, np.degrees(self.series(w.pitch_setpoint)), "--", label="set point")
        ax_p.set_ylabel("pitch [deg]")
        ax_p.legend(loc="best", fontsize=8)
        ax_v.plot(t, np.linalg.norm(self.series("vehicle/v_N"), axis=1))
        ax_v.set_ylabel("speed [m/s]")
        ax_v.set_xlabel("t [s]")
        for ax in (ax_h, ax_p, ax_v):
            ax.axvspan(w.t0, w.t1, color="0.9", zorder=0)
        fig.savefig(path, dpi=110)
