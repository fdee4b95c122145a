"""The ``prescribed`` plugin: vehicle state and control angles as functions of time.

This is FLOWUnsteady's ``KinematicManeuver``: nothing reacts to loads, the vehicle follows the
functions given in the scenario::

    plugins:
      kin:
        use: prescribed
        config:
          velocity_N: [49.7, 0.0, 0.0]          # [m/s] N, E, D; or position_N: [...] [m]
          position_N0: [0.0, 0.0, 0.0]          # [m] start point (velocity mode only)
          pitch: {type: sine, amplitude: 1.4deg, omega: 157, offset: 4.2deg}    # [rad]
          roll: 0.0                             # [rad]   (3-2-1 Euler angles)
          yaw: 0.0                              # [rad]
          pivot_B: [0.0, 0.0, 0.0]              # [m] point the attitude turns about
          tilt: {elevator: "2deg*sin(157*t)"}   # -> vehicle/tilt/elevator [rad]
          rpm: {front: {type: ramp, ...}}       # -> vehicle/rpm/front [rpm] (rev/min, >= 0)
          collective: {front: 2deg}             # -> vehicle/collective/front [rad]
          schedule: {columns: [t, ...], rows: [[...], ...], interpolation: smooth}
          signals:                              # any other prescribed scalar
            ctrl/rpm_front: {function: 5400, unit: 1/min}
          state: true                           # publish the vehicle state (false: an FDM does)
          publish_as: {rpm.front: ctrl/rpm_ff/front}   # a function under another signal name

Each entry is a time function of :mod:`vortexhub.core.kinematics.timefunc` (a number, an
expression string, or a ``{type: ...}`` block). ``schedule`` gives any of them as the columns of
one table of phases (:mod:`vortexhub.plugins.prescribed.schedule`; ``docs/maneuvers.md``); a
target is given by the table or by its own key, not both. :attr:`PrescribedConfig.functions`
holds the functions in use, the table's expanded into ``table`` functions.

Rotor speeds (``rpm:``) are magnitudes in rev/min: the rotation sense is the rotor's (its
``CW``/``CCW``), never a sign of the signal. A negative constant is refused with the config; a
function that goes negative on the run's time grid is reported at setup (key and first time),
and a negative value met later (a run continued past the grid) stops the run naming the key.
Nothing is clipped. Collective pitch (``collective:``) [rad] is added by the engine to the
twist of every blade of the rotor system (positive raises the leading edge), on top of each
rotor's static ``collective_deg``; any sign.

Position integration (velocity mode): ``position_N(t_k+1) = position_N(t_k) + ∫ v_N dt`` over
the step, with each function's analytic integral (exact for constant, linear, ramp, sine,
table and step; expressions use 5-point Gauss-Legendre per step, error O(dt^10)), so the
position is consistent with ``v_N`` to round-off whatever ``dt``. Position mode evaluates the
functions and takes ``v_N`` as their exact (forward-mode) derivative.

Attitude: ``euler = [roll, pitch, yaw](t)``, ``q_NB = quat_from_euler(euler)`` and
``omega_B = omega_B_from_euler_rates(euler, d euler/dt)`` with the exact rates, so
``q_dot = 1/2 q_NB ⊗ (0, omega_B)`` holds at every instant.

Pivot: the translation functions move the point ``pivot_B`` (body coordinates of the point the
vehicle turns about, e.g. the nose of a wing pitching about it; default the reference point,
the B origin). The published state is that of the reference point:
``position_N = pivot_N - C_NB @ pivot_B`` and ``v_N = v_pivot_N - C_NB @ (omega_B x pivot_B)``,
both exact.

Schedules for free flight (``state: false``): the plugin publishes no vehicle state (position,
attitude, velocity, rates: a flight dynamics model such as JSBSim owns them) and no translation
keys or columns are allowed; the attitude functions ``roll``/``pitch``/``yaw`` are published only
where ``publish_as`` names a signal for them (e.g. ``pitch: ctrl/pitch_sp``, a set point).
``publish_as`` maps a function key (``tilt.<system>``, ``rpm.<system>``,
``collective.<system>``, ``roll``, ``pitch``, ``yaw``; a schedule column name) to the scalar
signal that carries it instead of its own target, so that a controller can take a schedule as
its feed-forward and publish the command itself (``rpm.main: ctrl/rpm_ff/main``, the controller
then writes ``vehicle/rpm/main``). The unit is the target's.

No inputs, so no output is feedthrough; outputs at ``t_k`` are the functions at ``t_k``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np
from pydantic import Field, PrivateAttr, field_validator, model_validator

from vortexhub.core.bus import Plugin, PluginSpec, SetupContext, Signal
from vortexhub.core.bus.time import to_s
from vortexhub.core.config.base import StrictModel
from vortexhub.core.kinematics.frames import (
    omega_B_from_euler_rates,
    quat_from_euler,
    rotate_B_to_N,
)
from vortexhub.core.kinematics.timefunc import Constant, Quantity, TimeFunction, time_function
from vortexhub.core.signals import collective_signal, rpm_signal, shared, tilt_signal
from vortexhub.plugins.prescribed.schedule import VECTOR_TARGETS, ScheduleConfig, split_target

_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_\-]*$")
_SIGNAL = re.compile(r"^[A-Za-z_][\w\-]*(/[A-Za-z_][\w\-]*)+$")
_RESERVED = ("vehicle/position_N", "vehicle/q_NB", "vehicle/euler", "vehicle/v_N",
             "vehicle/omega_B")
_ANGLES = ("roll", "pitch", "yaw")
_GROUP_UNITS = {"tilt": "rad", "rpm": "rpm", "collective": "rad"}

Vector3 = tuple[TimeFunction, TimeFunction, TimeFunction]


def _zero():
    return time_function(0.0)


class PrescribedSignal(StrictModel):
    """An extra scalar signal published from a time function."""

    function: TimeFunction
    unit: str = "1"
    doc: str = ""


@dataclass
class ManeuverFunctions:
    """The time functions a prescribed maneuver flies: its own keys and its schedule's columns.

    Attributes
    ----------
    velocity_N, position_N : tuple of 3 TimeFunction or None
        [m/s] / [m], N frame; at most one of them.
    roll, pitch, yaw : TimeFunction
        [rad]
    tilt, rpm, collective : dict of str to TimeFunction
        By system: [rad], [rev/min], [rad].
    scheduled : set of str
        The keys that came from the schedule (``tilt.main``, ``velocity_N.0``, ``pitch``).
    """

    velocity_N: tuple | None
    position_N: tuple | None
    roll: object
    pitch: object
    yaw: object
    tilt: dict = field(default_factory=dict)
    rpm: dict = field(default_factory=dict)
    collective: dict = field(default_factory=dict)
    scheduled: set = field(default_factory=set)


class PrescribedConfig(StrictModel):
    """``config:`` block of the ``prescribed`` plugin (see the module docstring)."""

    velocity_N: Vector3 | None = None
    position_N: Vector3 | None = None
    position_N0: tuple[Quantity, Quantity, Quantity] | None = None
    pivot_B: tuple[Quantity, Quantity, Quantity] = (0.0, 0.0, 0.0)
    roll: TimeFunction = Field(default_factory=_zero)
    pitch: TimeFunction = Field(default_factory=_zero)
    yaw: TimeFunction = Field(default_factory=_zero)
    tilt: dict[str, TimeFunction] = Field(default_factory=dict)
    rpm: dict[str, TimeFunction] = Field(default_factory=dict)
    collective: dict[str, TimeFunction] = Field(default_factory=dict)
    schedule: ScheduleConfig | None = None
    signals: dict[str, PrescribedSignal] = Field(default_factory=dict)
    state: bool = Field(True, description="publish the vehicle state; false where a flight "
                        "dynamics model owns it (free flight: only the schedules)")
    publish_as: dict[str, str] = Field(default_factory=dict, description="function key "
                                       "(tilt.<system>, rpm.<system>, collective.<system>, "
                                       "roll, pitch, yaw) -> the signal that carries it instead")
    _functions: ManeuverFunctions | None = PrivateAttr(None)

    @model_validator(mode="after")
    def _one_translation(self):
        if self.velocity_N is not None and self.position_N is not None:
            raise ValueError("give either 'velocity_N' or 'position_N', not both")
        if self.position_N is not None and self.position_N0 is not None:
            raise ValueError("'position_N0' applies to 'velocity_N' only; "
                             "'position_N' functions already fix the position")
        return self

    @model_validator(mode="after")
    def _merge_schedule(self):
        """The functions in use: the keys, with the schedule's columns added (each target
        one way only)."""
        fn = ManeuverFunctions(velocity_N=self.velocity_N, position_N=self.position_N,
                               roll=self.roll, pitch=self.pitch, yaw=self.yaw,
                               tilt=dict(self.tilt), rpm=dict(self.rpm),
                               collective=dict(self.collective))
        if self.schedule is not None:
            given = self.model_fields_set
            vectors: dict[str, list] = {}
            for col, table in self.schedule.functions().items():
                key, member = split_target(col)
                if key in VECTOR_TARGETS:
                    if getattr(self, key) is not None:
                        raise ValueError(f"schedule column {col!r} and the key {key!r} both give "
                                         f"the {key} (give it one way)")
                    vectors.setdefault(key, [_zero(), _zero(), _zero()])[member] = table
                elif member is None:
                    if key in given:
                        raise ValueError(f"schedule column {col!r} and the key {key!r} both give "
                                         f"the {key} (give it one way)")
                    setattr(fn, key, table)
                else:
                    if member in getattr(self, key):
                        raise ValueError(f"schedule column {col!r} and the key "
                                         f"{key}.{member} both give it (give it one way)")
                    getattr(fn, key)[member] = table
                fn.scheduled.add(col)
            for key, vec in vectors.items():
                other = "position_N" if key == "velocity_N" else "velocity_N"
                if getattr(self, other) is not None:
                    raise ValueError(f"schedule columns {key}.* and the key {other!r} exclude "
                                     "each other (the vehicle follows a velocity or a position)")
                if key == "position_N" and self.position_N0 is not None:
                    raise ValueError("'position_N0' applies to a velocity only; the schedule's "
                                     "position_N.* columns already fix the position")
                setattr(fn, key, tuple(vec))
        self._functions = fn
        return self

    @model_validator(mode="after")
    def _published_names(self):
        """``publish_as`` names known functions under free signal names; ``state: false``
        has no translation and publishes an angle only under its ``publish_as`` name."""
        fn = self._functions
        keys = {f"{g}.{n}" for g in ("tilt", "rpm", "collective") for n in getattr(fn, g)}
        keys.update(_ANGLES)
        for key, name in self.publish_as.items():
            if key not in keys:
                raise ValueError(f"publish_as.{key}: not a function of this plugin (expected one "
                                 "of " + ", ".join(sorted(keys)) + ")")
            if not _SIGNAL.match(name):
                raise ValueError(f"publish_as.{key}: signal name {name!r}: expected "
                                 "'group/quantity'")
            if name in _RESERVED or name in self.signals:
                raise ValueError(f"publish_as.{key}: {name!r} is published otherwise")
        names = [self.signal_name(k) for k in sorted(keys) if "." in k or k in self.publish_as]
        if len(set(names)) != len(names):
            raise ValueError("publish_as: two functions under one signal name")
        if not self.state:
            if (fn.velocity_N is not None or fn.position_N is not None
                    or self.position_N0 is not None):
                raise ValueError("state: false publishes no vehicle state (a flight dynamics "
                                 "model owns it): velocity_N/position_N/position_N0 (keys or "
                                 "schedule columns) have no target")
            for angle in _ANGLES:
                given = angle in self.model_fields_set or angle in fn.scheduled
                if given and angle not in self.publish_as:
                    raise ValueError(f"state: false publishes no attitude: {angle!r} needs a "
                                     f"signal in publish_as (e.g. {angle}: ctrl/{angle}_sp)")
        else:
            for angle in _ANGLES:
                if angle in self.publish_as:
                    raise ValueError(f"publish_as.{angle}: the attitude is part of the vehicle "
                                     "state; only with state: false")
        return self

    def signal_name(self, key: str) -> str:
        """The signal that carries function ``key`` (``rpm.main`` -> ``vehicle/rpm/main``
        unless ``publish_as`` renames it)."""
        if key in self.publish_as:
            return self.publish_as[key]
        group, _, name = key.partition(".")
        return f"vehicle/{group}/{name}"

    @property
    def functions(self) -> ManeuverFunctions:
        """The functions in use (keys and schedule together)."""
        return self._functions

    @field_validator("tilt", "rpm", "collective")
    @classmethod
    def _system_names(cls, v, info):
        for name in v:
            if not _NAME.match(name):
                raise ValueError(f"{info.field_name} system name {name!r}: expected letters, "
                                 "digits, '_' or '-' (it becomes the signal "
                                 f"vehicle/{info.field_name}/<name>)")
        return v

    @field_validator("rpm")
    @classmethod
    def _rpm_not_negative(cls, v):
        for name, f in v.items():
            if isinstance(f, Constant) and f.value_ < 0.0:
                raise ValueError(f"rpm.{name}: {f.value_:g} rev/min is negative; a rotor speed "
                                 "is >= 0 and the rotation sense is the rotor's (CW/CCW)")
        return v

    @field_validator("signals")
    @classmethod
    def _signal_names(cls, v):
        for name in v:
            if not _SIGNAL.match(name):
                raise ValueError(f"signal name {name!r}: expected 'group/quantity'")
            if name in _RESERVED or name.startswith(("vehicle/tilt/", "vehicle/rpm/",
                                                     "vehicle/collective/")):
                raise ValueError(f"signal name {name!r} is published by the plugin itself; "
                                 "use the dedicated key")
        return v


class PrescribedManeuver(Plugin):
    """Vehicle state (position, attitude, velocity, body rates), tilt angles and rotor speeds
    from time functions (FLOWUnsteady's KinematicManeuver)."""

    Config = PrescribedConfig

    def spec(self) -> PluginSpec:
        """Outputs only; their start values are the state at t = 0 (what a delayed edge sees
        before the first output)."""
        c = self.config
        fn = c.functions
        with np.errstate(all="ignore"):
            s0 = self._state(0.0, np.array(self._position_start(), dtype=float))
        outs = []
        if c.state:
            outs += [shared(name, start=s0[name]) for name in _RESERVED]
        makers = {"tilt": (tilt_signal, "tilt angle of {}"),
                  "rpm": (rpm_signal, "rotational speed of {} [rev/min]"),
                  "collective": (collective_signal, "collective pitch of {}")}
        for group, (make, doc) in makers.items():
            for name in getattr(fn, group):
                key = f"{group}.{name}"
                start = s0[c.signal_name(key)]
                if key in c.publish_as:
                    outs.append(Signal(c.publish_as[key], _GROUP_UNITS[group], (), start=start,
                                       doc=f"schedule {key} ({doc.format(name)})"))
                else:
                    outs.append(make(name, start=start, doc=doc.format(name)))
        outs += [Signal(c.publish_as[a], "rad", (), start=s0[c.publish_as[a]],
                        doc=f"schedule {a} [rad]") for a in _ANGLES if a in c.publish_as]
        outs += [Signal(name, sig.unit, (), start=s0[name], doc=sig.doc)
                 for name, sig in c.signals.items()]
        return PluginSpec(outputs=outs, feedthrough=False, doc=self.doc_line())

    # ---------------------------------------------------------------------------- lifecycle

    def _position_start(self) -> list[float]:
        p0 = self.config.position_N0
        return [0.0, 0.0, 0.0] if p0 is None else [float(x) for x in p0]

    def named_functions(self) -> list[tuple[str, object]]:
        """Every function with the key it came from (``schedule.<column>`` for the table's),
        as ``(key, function)`` pairs, in output order."""
        c = self.config
        fn = c.functions

        def key(name: str, col: str) -> str:
            return f"schedule.{col}" if col in fn.scheduled else name

        named = []
        for vkey in ("velocity_N", "position_N"):
            vec = getattr(fn, vkey)
            if vec is not None:
                named += [(key(f"{vkey}[{i}]", f"{vkey}.{i}"), f) for i, f in enumerate(vec)]
        named += [(key(k, k), getattr(fn, k)) for k in ("roll", "pitch", "yaw")]
        for group in ("tilt", "rpm", "collective"):
            named += [(key(f"{group}.{k}", f"{group}.{k}"), f)
                      for k, f in getattr(fn, group).items()]
        named += [(f"signals.{k}.function", s.function) for k, s in c.signals.items()]
        return named

    def setup(self, ctx: SetupContext) -> None:
        """Evaluate every function (and its rate) on the run's time grid before the first
        step, so an expression that is undefined somewhere (``sqrt(1 - t)`` past t = 1) is
        reported now, naming its key and the first bad time; so is a rotor speed (``rpm.*``)
        that goes negative on the grid."""
        t = np.arange(ctx.steps + 1) * to_s(ctx.dt_ns)
        problems = []
        with np.errstate(all="ignore"):
            for key, f in self.named_functions():
                for what, vals in (("value", f.value(t)), ("rate", f.derivative(t))):
                    vals = np.broadcast_to(vals, t.shape)
                    bad = ~np.isfinite(vals)
                    if bad.any():
                        i = int(np.argmax(bad))
                        problems.append(f"{key}: {what} is {float(vals[i])} at t = {t[i]:.6g} s")
                        break
            for name, f in self.config.functions.rpm.items():
                vals = np.broadcast_to(f.value(t), t.shape)
                neg = vals < 0.0
                if neg.any():
                    i = int(np.argmax(neg))
                    problems.append(f"rpm.{name}: {float(vals[i]):g} rev/min < 0 at "
                                    f"t = {t[i]:.6g} s (a rotor speed is >= 0; the sense is "
                                    "the rotor's)")
        if problems:
            raise ValueError(f"plugin '{self.name}' config: " + "; ".join(problems))

    def initialize(self, t_ns: int) -> None:
        self._t_ns = int(t_ns)
        if self.config.functions.position_N is None:
            self._position_N = np.array(self._position_start(), dtype=float)

    def get_outputs(self):
        pos = None if self.config.functions.position_N is not None else self._position_N
        out = self._state(to_s(self._t_ns), pos)
        for name in self.config.functions.rpm:
            value = float(out[self.config.signal_name(f"rpm.{name}")])
            if value < 0.0:
                raise ValueError(f"plugin '{self.name}' config: rpm.{name}: {value:g} rev/min "
                                 f"< 0 at t = {to_s(self._t_ns):.6g} s (a rotor speed is >= 0; "
                                 "the sense is the rotor's)")
        return out

    def _state(self, t: float, pivot_N: np.ndarray | None) -> dict[str, np.ndarray]:
        """Every output at time ``t`` [s]; ``pivot_N`` is the integrated pivot position [m]
        (velocity mode) or None (position mode)."""
        c = self.config
        fn = c.functions
        if fn.position_N is not None:
            position = np.array([float(f.value(t)) for f in fn.position_N])
            v_N = np.array([float(f.derivative(t)) for f in fn.position_N])
        else:
            position = np.array(pivot_N, dtype=float)
            v_N = (np.zeros(3) if fn.velocity_N is None
                   else np.array([float(f.value(t)) for f in fn.velocity_N]))
        angles = (fn.roll, fn.pitch, fn.yaw)
        euler = np.array([float(f.value(t)) for f in angles])
        rates = np.array([float(f.derivative(t)) for f in angles])
        q_NB = quat_from_euler(euler)
        omega_B = omega_B_from_euler_rates(euler, rates)
        pivot_B = np.asarray(c.pivot_B, dtype=float)
        if np.any(pivot_B):
            position = position - rotate_B_to_N(q_NB, pivot_B)
            v_N = v_N - rotate_B_to_N(q_NB, np.cross(omega_B, pivot_B))
        out = {}
        if c.state:
            out.update({"vehicle/position_N": position, "vehicle/q_NB": q_NB,
                        "vehicle/euler": euler, "vehicle/v_N": v_N, "vehicle/omega_B": omega_B})
        for i, angle in enumerate(_ANGLES):
            if angle in c.publish_as:
                out[c.publish_as[angle]] = np.asarray(float(euler[i]))
        for group in ("tilt", "rpm", "collective"):
            for name, f in getattr(fn, group).items():
                out[c.signal_name(f"{group}.{name}")] = np.asarray(float(f.value(t)))
        for name, s in c.signals.items():
            out[name] = np.asarray(float(s.function.value(t)))
        return out

    def do_step(self, t_ns: int, dt_ns: int):
        t1_ns = int(t_ns) + int(dt_ns)
        fn = self.config.functions
        if fn.position_N is None and fn.velocity_N is not None:
            t0, t1 = to_s(self._t_ns), to_s(t1_ns)
            self._position_N = self._position_N + np.array(
                [float(f.integral(t0, t1)) for f in fn.velocity_N])
        self._t_ns = t1_ns
        return None

    def checkpoint(self):
        pos = None if self.config.functions.position_N is not None else self._position_N.copy()
        return {"t_ns": self._t_ns, "position_N": pos}

    def restore(self, state) -> None:
        self._t_ns = int(state["t_ns"])
        if state["position_N"] is not None:
            self._position_N = np.array(state["position_N"], dtype=float)


__all__ = ["ManeuverFunctions", "PrescribedConfig", "PrescribedManeuver", "PrescribedSignal",
           "ScheduleConfig"]
