"""The ``jsbsim`` plugin: free-flight 6-DOF dynamics from the loads on the bus.

JSBSim (through :mod:`vortexhub.adapters.jsbsim`) integrates the rigid-body motion of the
vehicle under the aero engine's loads, gravity and optional ground contacts. It publishes the
same vehicle-state signals as the ``prescribed`` plugin, so either can drive the engine.

Per tick (non-feedthrough: no output at t_k depends on an input at t_k)::

    get_outputs()        -> the state at t_k (computed when the step to t_k ended)
    set_inputs(values)   -> loads at t_k: aero/force_B + extra forces + constant_force_B,
                            aero/moment_B + extra moments + constant_moment_B (about the
                            reference point, in B)
    do_step(t_k, dt)     -> JSBSim integrates [t_k, t_k + dt] with those loads held (lag-free,
                            see the adapter); before ``release_time`` the hold loads that
                            cancel gravity replace them; TERMINATE when the altitude reaches
                            ``ground.terminate_altitude``

The aero <-> dynamics loop therefore needs no delay: the engine reads the state at t_k, computes
the loads at t_k, and JSBSim applies them over the step that follows.
"""

from __future__ import annotations

import math

import numpy as np

from vortexhub.core.bus import Plugin, PluginSpec, SetupContext, Signal, Status
from vortexhub.core.bus.time import to_s
from vortexhub.core.config.mass import MassProperties
from vortexhub.core.signals import MASS, shared
from vortexhub.plugins.jsbsim.checkpoint import Journal, checkpoint, restore
from vortexhub.plugins.jsbsim.config import JSBSimConfig

__all__ = ["JSBSimPlugin"]

_NAN = float("nan")


class JSBSimPlugin(Plugin):
    """Free-flight 6-DOF dynamics by JSBSim, driven by the aero loads on the bus."""

    Config = JSBSimConfig

    def spec(self) -> PluginSpec:
        c = self.config
        ins = [
            shared("aero/force_B", optional=True,
                   doc="aerodynamic force on the vehicle, body axes"),
            shared("aero/moment_B", optional=True,
                   doc="aerodynamic moment about the reference point, body axes"),
            shared("aero/CL", start=_NAN, optional=True, doc="vehicle lift coefficient"),
            shared("aero/CD", start=_NAN, optional=True, doc="vehicle drag coefficient"),
        ]
        ins += [Signal(n, "N", (3,), frame="B", doc="extra force at the reference point")
                for n in c.extra_forces]
        ins += [Signal(n, "N*m", (3,), frame="B", doc="extra moment") for n in c.extra_moments]
        euler0, _, _ = c.initial.resolved()
        outs = [shared("vehicle/position_N"), shared("vehicle/q_NB"),
                shared("vehicle/euler", start=list(euler0)), shared("vehicle/v_N"),
                shared("vehicle/omega_B"), shared("fdm/alt"), shared("fdm/v_B"),
                shared("fdm/airspeed"), shared("fdm/alpha"), shared("fdm/beta"),
                shared("fdm/gamma"),
                shared("atmo/rho", doc="standard-atmosphere density at the vehicle")]
        # mass properties: config.mass (or config.vehicle's mass block), else the engine's
        requires = [] if c.mass is not None or c.aircraft is not None else [MASS]
        return PluginSpec(inputs=ins, outputs=outs, feedthrough=False, requires=requires,
                          doc=self.doc_line())

    # ----------------------------------------------------------------------------- lifecycle
    def setup(self, ctx: SetupContext) -> None:
        from vortexhub.adapters.jsbsim_aircraft import GroundContact, RigidBody

        c = self.config
        dt = ctx.dt_ns * ctx.period / 1e9 / c.substeps
        if c.aircraft is not None:  # an existing aircraft: its own mass (aircraft.py)
            return self._setup_fdm(ctx, c.aircraft.source(), dt)
        mass = self._mass(ctx)
        body = RigidBody(
            mass=float(mass.mass), inertia_B=mass.tensor(), cg_B=tuple(mass.cg()),
            ground_contacts=tuple(GroundContact(tuple(k.position_B), k.spring, k.damping,
                                                k.static_friction, k.dynamic_friction)
                                  for k in c.ground.contacts))
        self.mass_props = mass
        self._setup_fdm(ctx, body, dt)

    def _setup_fdm(self, ctx: SetupContext, body, dt: float) -> None:
        from vortexhub.adapters.jsbsim import Integrators, JSBSimBody

        c = self.config
        # the aircraft XML JSBSim flies stays in the run folder: <run>/jsbsim/<plugin>/aircraft/
        keep = None if ctx.run_dir is None else ctx.run_dir / "jsbsim" / self.name
        self.fdm = Journal(JSBSimBody(body, dt=dt, earth=c.earth, workdir=keep,
                                      integrators=Integrators(**c.integrators.model_dump())))
        if c.aircraft is not None:
            m, J = self.fdm.mass_properties()
            self.mass_props = MassProperties(mass=m, cg_B=tuple(self.fdm.cg_B),
                                             inertia_B=J.tolist())
        self._log = ctx.log
        self._dt_ns = ctx.dt_ns * ctx.period
        self._const = np.array([*c.constant_force_B, *c.constant_moment_B], dtype=float)

    def _mass(self, ctx: SetupContext) -> MassProperties:
        """Mass properties: the config's (``mass``, or ``vehicle``'s mass block), else the
        ``vehicle/mass`` resource (the engine's vehicle file), required in ``spec()``."""
        if self.config.mass is not None:
            return self.config.mass
        return ctx.resources[MASS.name]

    def initialize(self, t_ns: int) -> None:
        from vortexhub.adapters.jsbsim_state import InitialState

        ic = self.config.initial
        euler, v_B, v_N = ic.resolved()
        self._state = self.fdm.initialize(InitialState(
            altitude=float(ic.altitude), latitude=float(ic.latitude),
            longitude=float(ic.longitude), euler=tuple(float(v) for v in euler),
            v_B=None if v_B is None else tuple(float(v) for v in v_B),
            v_N=None if v_N is None else tuple(float(v) for v in v_N),
            omega_B=tuple(float(v) for v in ic.omega_B)))
        self._t0_ns = int(t_ns)
        self._start = self._state
        self._loads = self._const.copy()
        self._any_input_load = False
        self._history: list[tuple[float, float, float, float, float, float]] = []
        self._record(self._state, _NAN, _NAN)

    def set_inputs(self, inputs) -> None:
        c = self.config
        loads = self._const.copy()
        for name in ("aero/force_B", *c.extra_forces):
            if name in inputs:
                loads[:3] += np.asarray(inputs[name], dtype=float)
        for name in ("aero/moment_B", *c.extra_moments):
            if name in inputs:
                loads[3:] += np.asarray(inputs[name], dtype=float)
        self._loads = loads
        self._any_input_load = self._any_input_load or bool(np.any(loads != self._const))
        self._CL = float(inputs["aero/CL"]) if "aero/CL" in inputs else _NAN
        self._CD = float(inputs["aero/CD"]) if "aero/CD" in inputs else _NAN

    def get_outputs(self):
        s = self._state
        return {
            "vehicle/position_N": s.position_N, "vehicle/q_NB": s.q_NB,
            "vehicle/euler": s.euler, "vehicle/v_N": s.v_N, "vehicle/omega_B": s.omega_B,
            "fdm/alt": np.asarray(s.altitude), "fdm/v_B": s.v_B,
            "fdm/airspeed": np.asarray(s.airspeed), "fdm/alpha": np.asarray(s.alpha),
            "fdm/beta": np.asarray(s.beta), "fdm/gamma": np.asarray(s.gamma),
            "atmo/rho": np.asarray(s.rho),
        }

    def do_step(self, t_ns: int, dt_ns: int):
        if int(dt_ns) != self._dt_ns:
            self._dt_ns = int(dt_ns)
            self.fdm.set_dt(dt_ns / 1e9 / self.config.substeps)
        loads = self._loads
        if to_s(int(t_ns) - self._t0_ns) < self.config.release_time - 1e-12:
            loads = self._hold_loads()
        self.fdm.set_loads(loads[:3], loads[3:])
        # the coefficients belong to the loads of t_k, i.e. to the state before the step
        CL, CD = getattr(self, "_CL", _NAN), getattr(self, "_CD", _NAN)
        if self._history:
            h = self._history[-1]
            self._history[-1] = (h[0], h[1], h[2], h[3], CL, CD)
        self._state = self.fdm.step(self.config.substeps)
        self._record(self._state, _NAN, _NAN)
        stop = self.config.ground.terminate_altitude
        if stop is not None and self._state.altitude <= stop:
            t = to_s(int(t_ns) + int(dt_ns))
            self.message = (f"ground reached at t = {t:.6g} s: altitude "
                            f"{self._state.altitude:.6g} m <= {stop:g} m")
            return Status.TERMINATE
        return Status.OK

    def _hold_loads(self) -> np.ndarray:
        """Loads that cancel gravity: unaccelerated flight before the release."""
        from vortexhub.core.kinematics.frames import dcm_from_quat

        s = self._state
        C_NB = dcm_from_quat(s.q_NB)
        force_B = -float(self.mass_props.mass) * s.g * C_NB[2]  # C_BN @ (0, 0, 1) = C_NB[2]
        return np.concatenate([force_B, np.cross(self.mass_props.cg(), force_B)])

    def _record(self, s, CL: float, CD: float) -> None:
        self._history.append((s.t, s.gamma, s.airspeed, s.alpha, CL, CD))

    def checkpoint(self) -> dict:
        """The FDM's input journal and the plugin's state (restored by deterministic replay,
        :mod:`vortexhub.plugins.jsbsim.checkpoint`)."""
        return checkpoint(self)

    def restore(self, state: dict) -> None:
        """Replay a :meth:`checkpoint` on the freshly initialised FDM of a new run."""
        restore(self, state)

    def finalize(self, reason: str) -> None:
        fdm = getattr(self, "fdm", None)
        if fdm is not None:
            fdm.close()

    # ----------------------------------------------------------------------------- figures
    def summary(self) -> dict[str, float]:
        """Trajectory figures; the free-fall check; the glide figures over ``summary_window``.

        ``freefall_drop_rel_error`` (only when no load ever came from the bus and the body
        started at rest) is ``drop / (g t^2 / 2) - 1`` with ``g`` JSBSim's gravity at the start
        altitude. ``glide_*`` average the last ``summary_window`` seconds: the glide angle is
        ``-gamma``; ``glide_angle_from_CD_CL`` is ``atan(CD / CL)`` of the same loads.
        """
        if not getattr(self, "_history", None):
            return {}
        s0, s = self._start, self._state
        T = s.t - s0.t
        out = {
            "fdm_t_end_s": s.t, "fdm_altitude_start_m": s0.altitude,
            "fdm_altitude_end_m": s.altitude, "fdm_drop_m": s0.altitude - s.altitude,
            "fdm_distance_north_m": float(s.position_N[0]),
            "fdm_distance_east_m": float(s.position_N[1]),
            "fdm_airspeed_end_mps": s.airspeed, "fdm_g_start_mps2": s0.g,
            "fdm_mass_kg": float(self.mass_props.mass),
        }
        if T > 0:
            rate = (s.omega_B - s0.omega_B) / T
            out.update({"fdm_pdot_mean_radps2": float(rate[0]),
                        "fdm_qdot_mean_radps2": float(rate[1]),
                        "fdm_rdot_mean_radps2": float(rate[2])})
            J = self.mass_props.tensor()
            expected = np.linalg.solve(J, self._const[3:])
            if not self._any_input_load and not np.any(self._const[:3]):
                out["fdm_qdot_expected_radps2"] = float(expected[1])
        at_rest = np.all(s0.v_B == 0) and not self._any_input_load and \
            not np.any(self._const[:3])
        if T > 0 and at_rest:
            exact = 0.5 * s0.g * T * T
            out["freefall_drop_rel_error"] = (s0.altitude - s.altitude) / exact - 1.0
        w = self.config.summary_window
        if w > 0 and T > 0:
            out.update(self._glide(w))
        return out

    def _glide(self, window: float) -> dict[str, float]:
        h = np.array(self._history, dtype=float)
        t_end = h[-1, 0]
        sel = h[:, 0] >= t_end - window - 1e-12
        gamma, V, alpha = h[sel, 1], h[sel, 2], h[sel, 3]
        out = {"glide_window_s": window,
               "glide_angle_rad": float(-gamma.mean()),
               "glide_angle_deg": math.degrees(float(-gamma.mean())),
               "glide_angle_std_rad": float(gamma.std()),
               "glide_airspeed_mps": float(V.mean()),
               "glide_alpha_deg": math.degrees(float(alpha.mean()))}
        CL, CD = h[sel, 4], h[sel, 5]
        ok = np.isfinite(CL) & np.isfinite(CD)
        if ok.any():
            cl, cd = float(CL[ok].mean()), float(CD[ok].mean())
            ref = math.atan2(cd, cl)
            out.update({"glide_CL": cl, "glide_CD": cd, "glide_angle_from_CD_CL_rad": ref,
                        "glide_angle_from_CD_CL_deg": math.degrees(ref),
                        "glide_angle_rel_diff": float(-gamma.mean()) / ref - 1.0})
        return out
