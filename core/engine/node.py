"""The aero engine node on the bus: one FLOWUnsteady step per tick.

Step order (docs/design.md §5); the VPM-only mode (no vehicle) runs step 7 only:

1. move the geometry to the vehicle state; tilt the tilting systems; rotors at their azimuth
2. kinematic velocity of every control point from its displacement over the step
3. shed trailing-circulation particles from every wake-shedding edge
4. solve every lifting surface with freestream + VPM-induced + kinematic velocity (rotor
   blades and ``solve: polar`` surfaces from their section polars)
5. shed unsteady-loading particles from the change in circulation
6. loads: Kutta-Joukowski + unsteady term + parasitic drag from polars
7. advance the particle field (convection, stretching, diffusion, relaxation; RK3)

Timing on the bus: steps 1-6 run once per tick at t_k, on the first of ``get_outputs`` and
``do_step`` (with the vehicle inputs of t_k), so the loads published at t_k belong to the
state at t_k (feedthrough); step 7 runs in ``do_step`` and takes the wake to t_k+1. The vehicle
inputs are optional: where no plugin publishes them, the vehicle flies the ``engine.state`` of
the scenario at constant velocity and body rates (``position_N = p0 + v_N t``,
``q_NB = q0 ⊗ exp(omega_B t / 2)``). The air density is ``engine.rho``, else the optional input
``atmo/rho`` (an atmosphere model such as JSBSim's), else 1.225 kg/m^3.
The engine provides the setup-time resource ``vehicle/mass`` (its vehicle's ``mass:`` block)
to plugins that require it (free-flight dynamics).
The surface part lives in :mod:`vortexhub.core.engine.surfaces`.

Sanity (issue 18): at every solve the engine checks its own outputs, the loads and
coefficients (``aero/force_B``, ``aero/CL``, ... every figure it publishes) and the particle
strengths; a NaN or an infinity there raises :class:`EngineBlowUp`, which ends the run FAILED
at that tick (whatever ``on_error`` says) naming the tick, the time, the signals and any
non-finite input, instead of running on to null figures. The VPM's own guards (non-finite
particles, ``vpm.blowup_growth``, ``vpm.blowup_enstrophy``) run in every ``do_step``.
"""

from __future__ import annotations

import copy

import numpy as np

from vortexhub.core.aero.body_drag import body_drag_loads
from vortexhub.core.bus import Plugin, PluginSpec, SetupContext, Signal
from vortexhub.core.bus.deadline import FatalPluginError
from vortexhub.core.bus.time import to_s
from vortexhub.core.config.engine import EngineSettings
from vortexhub.core.config.vehicle import build_vehicle
from vortexhub.core.engine.outputs import vehicle_figures, wind_axes
from vortexhub.core.engine.rotor_outputs import rotor_figures, rotor_outputs
from vortexhub.core.engine.signals import STATE_INPUTS, surface_inputs, surface_outputs
from vortexhub.core.engine.surfaces import SurfaceCoupling
from vortexhub.core.kinematics.frames import (
    quat_from_euler,
    quat_integrate,
    rotate_B_to_N,
    rotate_N_to_B,
)
from vortexhub.core.kinematics.vehicle import VehicleState
from vortexhub.core.signals import MASS, collective_signal, rpm_signal, shared
from vortexhub.core.vpm.field import ParticleField
from vortexhub.core.vpm.solver import VPMSolver

PARTICLES = shared("aero/particles")
N_PARTICLES = shared("aero/n_particles")
RHO = "atmo/rho"
ISA_SEA_LEVEL_RHO = 1.225  # [kg/m^3] where neither the config nor a signal gives the density


class EngineBlowUp(FatalPluginError):
    """The engine's loads, coefficients or particle strengths became NaN or infinite."""


def default_state(cfg: EngineSettings) -> VehicleState:
    """The engine's vehicle state where no driver publishes one."""
    s = cfg.state
    return VehicleState(np.array(s.position_N), quat_from_euler(np.radians(s.euler_deg)),
                        cfg.flight_velocity_N(), np.array(s.omega_B))


class AeroEngine(Plugin):
    """Aero engine: VPM wake and lifting surfaces, one FLOWUnsteady step per tick."""

    Config = EngineSettings

    def __init__(self, name: str, config=None):
        super().__init__(name, config)
        self.vehicle = build_vehicle(self.config.vehicle) if self.config.vehicle else None
        self._state0 = default_state(self.config)

    def spec(self) -> PluginSpec:
        outputs = [PARTICLES, N_PARTICLES]
        inputs: list[Signal] = []
        feed = {s.name: False for s in outputs}
        provides = []
        if self.vehicle is not None:
            inputs = surface_inputs(self.vehicle, self._state0)
            if self.config.rho is None:  # the density of an atmosphere model, else ISA SL
                inputs.append(shared(RHO, start=ISA_SEA_LEVEL_RHO, optional=True,
                                     doc="air density at the vehicle (else 1.225 kg/m^3)"))
            systems = self.config.vehicle.rotor_systems
            # a system without an rpm of its own needs a plugin that publishes it: a required
            # input, so the wiring check (vortexhub check) reports it before the run
            inputs += [rpm_signal(sys, optional=systems[sys].rpm is not None,
                                  start=0.0 if systems[sys].rpm is None
                                  else self._rpm_default(sys, 0.0),
                                  doc=f"speed of rotor system {sys}")
                       for sys in self._rotor_systems()]
            inputs += [collective_signal(sys, optional=True,
                                         start=self._collective_default(sys, 0.0),
                                         doc=f"collective pitch of rotor system {sys}")
                       for sys in self._rotor_systems()]
            extra = surface_outputs(self.vehicle) + rotor_outputs(self.vehicle)
            outputs += extra
            feed.update({s.name: True for s in extra})
            if self.config.vehicle.mass is not None:
                provides.append(MASS)
        return PluginSpec(inputs=inputs, outputs=outputs, feedthrough=feed, provides=provides,
                          doc=self.doc_line())

    def _rotor_systems(self) -> list[str]:
        """Rotor systems of the vehicle, in rotor order."""
        return list(dict.fromkeys(r.system for r in self.vehicle.rotors))

    def _rpm_default(self, system: str, t: float) -> float:
        """Speed of a rotor system [rev/min] where no plugin publishes it: its ``rpm``."""
        fn = self.config.vehicle.rotor_systems[system].rpm
        if fn is None:
            raise ValueError(f"rotor system {system!r}: no plugin publishes vehicle/rpm/"
                             f"{system} and engine.vehicle.rotor_systems.{system} has no rpm")
        return float(fn.value(t))

    def _collective_default(self, system: str, t: float) -> float:
        """Collective pitch of a rotor system [rad] where no plugin publishes it: its
        ``collective`` (0 without one)."""
        fn = self.config.vehicle.rotor_systems[system].collective
        return 0.0 if fn is None else float(fn.value(t))

    def _collective(self) -> dict[str, float]:
        """Collective pitch of every rotor system at t_k [rad]: the input, else the config's."""
        return self._per_system("collective", self._collective_default,
                                lambda v: abs(v) < 0.5 * np.pi, "collective pitch", "rad",
                                "a finite value within +-90 deg")

    def _rpm(self) -> dict[str, float]:
        """Speed of every rotor system at t_k [rev/min]: the input, else the config's."""
        return self._per_system("rpm", self._rpm_default, lambda v: v >= 0.0, "speed",
                                "rev/min", "a finite value >= 0")

    def _per_system(self, quantity: str, default, valid, what: str, unit: str,
                    expected: str) -> dict[str, float]:
        """``vehicle/<quantity>/<system>`` of every rotor system at t_k: the input where a
        plugin publishes it, else ``default(system, t)``; a non-finite or invalid value is an
        error naming the system and the time."""
        t = to_s(self._t_ns)
        out = {}
        for sys in self._rotor_systems():
            name = f"vehicle/{quantity}/{sys}"
            value = (float(self._inputs.get(name, 0.0)) if name in self.ctx.connected
                     else default(sys, t))
            if not (np.isfinite(value) and valid(value)):
                raise ValueError(f"rotor system {sys!r}: {what} {value} {unit} at t = {t:g} s "
                                 f"(expected {expected})")
            out[sys] = value
        return out

    def resources(self):
        """``vehicle/mass``: the mass block of the engine's vehicle, where it has one."""
        vehicle = self.config.vehicle
        return {MASS.name: vehicle.mass} if vehicle is not None and vehicle.mass else {}

    def setup(self, ctx: SetupContext) -> None:
        self.ctx = ctx
        self.field = ParticleField()
        if self.config.initial_field:
            from vortexhub.core.vpm.init_fields import vortex_ring
        for ring in self.config.initial_field:
            x, gamma, sigma, vol = vortex_ring(
                radius=ring.radius, core_radius=ring.core_radius, circulation=ring.circulation,
                center=ring.center, axis=ring.axis, n_azimuth=ring.n_azimuth,
                n_layers=ring.n_layers)
            self.field.add(x, gamma, sigma, vol)
        self.solver = VPMSolver(self.config.vpm, self.field, freestream=self.config.freestream_N)
        self._published: np.ndarray | None = None
        self._inputs: dict[str, np.ndarray] = {}
        self.coupling = None
        if self.vehicle is not None:
            c = self.config
            self.coupling = SurfaceCoupling(self.vehicle, c.wake, c.lattice, c.freestream_N,
                                            self.solver, speed_of_sound=c.speed_of_sound,
                                            log=ctx.log)
        self._figures: dict = {}
        self._axes = self._state_k = None  # wind axes and state of the last solve
        self._solved_tick = -1
        self._driven = {name: name in ctx.connected for name in STATE_INPUTS}

    def initialize(self, t_ns: int) -> None:
        self._tick = 0
        self._t_ns = t_ns

    def set_inputs(self, inputs) -> None:
        self._inputs = dict(inputs)

    def _state(self) -> VehicleState:
        """Vehicle state at t_k: the inputs, or the default state flown at constant rates."""
        s0, t = self._state0, to_s(self._t_ns)
        vals = {}
        for name, default in zip(STATE_INPUTS, (s0.position_N, s0.q_NB, s0.v_N, s0.omega_B),
                                 strict=True):
            vals[name] = self._inputs.get(name, default) if self._driven[name] else default
        if not self._driven["vehicle/position_N"]:
            vals["vehicle/position_N"] = s0.position_N + vals["vehicle/v_N"] * t
        if not self._driven["vehicle/q_NB"]:
            vals["vehicle/q_NB"] = quat_integrate(s0.q_NB, vals["vehicle/omega_B"], t)
        return VehicleState(*(vals[n] for n in STATE_INPUTS))

    def _rho(self) -> float:
        """Air density at t_k [kg/m^3]: the config's, else the ``atmo/rho`` input."""
        if self.config.rho is not None:
            return float(self.config.rho)
        return float(self._inputs.get(RHO, ISA_SEA_LEVEL_RHO))

    def _solve(self) -> None:
        """Steps 1-6 at the current tick (once)."""
        if self.coupling is None or self._solved_tick == self._tick:
            return
        state = self._state()
        tilts = {s.name: float(self._inputs.get(f"vehicle/tilt/{s.name}", 0.0))
                 for s in self.vehicle.tilting}
        dt = to_s(self.ctx.dt_ns * self.ctx.period)
        rho, u_inf_N = self._rho(), np.asarray(self.config.freestream_N)
        res = self.coupling.solve(to_s(self._t_ns), dt, state, tilts, rho=rho,
                                  rpm=self._rpm(), collective=self._collective())
        axes = wind_axes(state, u_inf_N, rho, self.config.reference_speed)
        body = None
        if self.vehicle.body_drag is not None:  # the unmeshed body's parasite drag
            body = body_drag_loads(self.vehicle.body_drag,
                                   rotate_N_to_B(state.q_NB, state.v_N - u_inf_N), rho,
                                   np.asarray(self.vehicle.reference.point_B, dtype=float))
        self._figures = vehicle_figures(self.vehicle, state, res.lattice, res.gamma, res.loads,
                                        axes, extra_B=body)
        self._figures.update(rotor_figures(self.vehicle, state, res.lattice, res.loads,
                                           self.coupling.blades, res.rotors,
                                           rho, u_inf_N))
        airspeed = float(np.linalg.norm(state.v_N - u_inf_N))
        self._figures.update({"aero/position_N": state.position_N, "aero/q_NB": state.q_NB,
                              "aero/airspeed": airspeed, "aero/alpha": axes.alpha,
                              "aero/beta": axes.beta})
        self._axes, self._state_k = axes, state
        self._solved_tick = self._tick
        self._check_outputs()

    def _check_outputs(self) -> None:
        """Raise :class:`EngineBlowUp` if a published figure or a particle strength is not
        finite (one ``isfinite`` pass over the figures and Γ per solve)."""
        bad = [k for k, v in self._figures.items() if not np.all(np.isfinite(v))]
        if self.field.n and not np.isfinite(self.field.gamma).all():
            bad.append("aero/particles (strengths)")
        if not bad:
            return
        inputs = [k for k, v in self._inputs.items()
                  if np.asarray(v).dtype.kind in "fc" and not np.all(np.isfinite(v))]
        more = f" and {len(bad) - 4} more" if len(bad) > 4 else ""
        raise EngineBlowUp(
            f"non-finite {', '.join(bad[:4])}{more} at tick {self._tick} (t = "
            f"{to_s(self._t_ns):.6g} s): the solution diverged"
            + (f"; non-finite inputs: {', '.join(inputs)}" if inputs else
               " (its inputs are finite: see the time step, cores and wake settings)"))

    def get_outputs(self):
        self._solve()
        n = self.field.n
        if self._published is None or self._tick % self.config.particles_every == 0:
            self._published = np.hstack([self.field.x, self.field.gamma,
                                         self.field.sigma[:, None]])
        out = {"aero/particles": self._published, "aero/n_particles": float(n)}
        out.update(self._figures)
        return out

    def do_step(self, t_ns: int, dt_ns: int):
        self._t_ns = t_ns
        if self.coupling is None:
            self.solver.step(to_s(dt_ns), to_s(t_ns))
        else:
            self._solve()
            st = self._state_k
            flight = rotate_B_to_N(st.q_NB, -self._axes.drag_B)
            self.coupling.advance(to_s(t_ns), to_s(dt_ns), self.vehicle.reference_point_N(st),
                                  flight, q_NB=st.q_NB)
        self._tick += 1
        self._t_ns = t_ns + dt_ns

    def summary(self) -> dict[str, float]:
        diag = self.solver.diagnostics()
        out = {"n_particles": float(self.field.n),
               "enstrophy": float(diag.get("enstrophy", np.nan))}
        if self._figures:
            for k in ("CL", "CD", "CY", "Cm"):
                out[f"final_{k}"] = float(self._figures[f"aero/{k}"])
            for r in self.vehicle.rotors:
                for k in ("CT", "CQ", "thrust"):
                    out[f"final_{r.name}/{k}"] = float(self._figures[f"aero/{r.name}/{k}"])
            if self.coupling.removed_capped:
                out["wake_capped_particles"] = float(self.coupling.removed_capped)
        return out

    def checkpoint(self) -> dict:
        """The engine's state between ticks as plain data (deep copies, picklable).

        Tick and time, the solver with its particle field, the surface coupling's memory
        (previous circulation and nodes, last solve), the published particle array (held
        between ``particles_every`` ticks), the last inputs and figures, the solved tick and
        the state and wind axes of that solve. The vehicle, the settings and the freestream
        come from the config; a restored engine must have been ``setup()`` with the same one.
        """
        return {
            "tick": self._tick, "t_ns": self._t_ns, "solved_tick": self._solved_tick,
            "solver": self.solver.checkpoint(),
            "coupling": None if self.coupling is None else self.coupling.checkpoint(),
            "published": None if self._published is None else self._published.copy(),
            "inputs": {k: np.array(v) for k, v in self._inputs.items()},
            "figures": copy.deepcopy(self._figures),
            "solve": copy.deepcopy((self._axes, self._state_k)),
        }

    def restore(self, state: dict) -> None:
        """Set a set-up engine to a state of :meth:`checkpoint` (the field in place)."""
        self._tick, self._t_ns = int(state["tick"]), int(state["t_ns"])
        self._solved_tick = int(state["solved_tick"])
        self.solver.restore(state["solver"])
        if self.coupling is not None:
            self.coupling.restore(state["coupling"])
        pub = state["published"]
        self._published = None if pub is None else np.array(pub)
        self._inputs = {k: np.array(v) for k, v in state["inputs"].items()}
        self._figures = copy.deepcopy(state["figures"])
        self._axes, self._state_k = copy.deepcopy(state["solve"])
