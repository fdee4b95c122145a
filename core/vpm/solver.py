"""The VPM time step: evaluate, integrate, relax, reset cores, check for blow-up.

Step algorithm (``VPMSolver.step(dt, t)``), one call per engine step:

1. Integrate t -> t + dt with Williamson's low-storage RK3 (a = 0, -5/9, -153/128;
   b = 1/3, 15/16, 8/15; stage times t, t + dt/3, t + 3dt/4) or forward Euler. Each stage:
   evaluate u, ∇u of the whole field (free and static particles induce) at the particles
   (``vortexhub.core.vpm.evaluate``), add U∞(t_stage), form dx/dt, dΓ/dt, dσ/dt
   (``equations.rates``, plus PSE when chosen, plus the subfilter-scale stretching term of
   ``vpm.sfs``, ``vortexhub.core.vpm.sfs``, its coefficient set at the first stage) for the
   free particles, update the registers
   q ← a q + dt f, y ← y + b q. Static particles keep x, Γ, σ.
2. Relaxation every ``relax_every`` steps: relax Γ towards ω = ∇ × u, with ``rlxf`` or,
   given ``relax_rate``, the factor of that rate over the interval (``relax_factor(dt)``);
   particles held by the caller (a surface's near wake) are not relaxed. ω comes from the
   ∇u of the step's last evaluation (``relax_gradient: last_stage``: FLOWVPM's Euler step,
   MyVPM's RK3) or from one more evaluation at the new positions (``fresh``: FLOWVPM's RK3).
3. Core spreading: when max σ of the free particles exceeds β σ₀, reset every free core to
   σ₀ and re-fit Γ (RBF, ``viscous.rbf_refit``).
4. Blow-up check: any non-finite x, Γ, σ, or max|Γ| grown by more than ``blowup_growth`` in
   the step raises ``VPMBlowUp`` naming the step and the worst particle; so does (the second
   line of defence, when the growth check is off or too loose) an enstrophy per free particle
   Σ |Γ|²/σ³ / n above ``blowup_enstrophy`` times the geometric mean of its earlier values.

The solver keeps no state outside the particle field except the scalars in ``field.meta``
(step count, time, σ₀), so ``field.save`` / ``ParticleField.load`` restart bit-for-bit.
"""

from __future__ import annotations

import copy
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from vortexhub.core.config.vpm import VPMSettings
from vortexhub.core.vpm import equations, sfs, viscous
from vortexhub.core.vpm.evaluate import evaluate
from vortexhub.core.vpm.field import ParticleField
from vortexhub.core.vpm.kernels import KERNEL_IDS

_RK3_A = (0.0, -5.0 / 9.0, -153.0 / 128.0)
_RK3_B = (1.0 / 3.0, 15.0 / 16.0, 8.0 / 15.0)
_RK3_C = (0.0, 1.0 / 3.0, 3.0 / 4.0)
_STRETCH = {"none": equations.STRETCH_NONE, "transposed": equations.STRETCH_TRANSPOSED,
            "classic": equations.STRETCH_CLASSIC}


class VPMBlowUp(RuntimeError):
    """The particle field became non-finite or its strengths grew without bound."""


class VPMSolver:
    """Viscous vortex particle method on a ``ParticleField``.

    Parameters
    ----------
    settings : VPMSettings
    field : ParticleField, optional
        Particles to advance (a new empty field if None).
    freestream : (3,) array-like [m/s] or callable t [s] -> (3,) [m/s], optional
        Uniform freestream U∞ added to the induced velocity of the particles: a constant (the
        aero engine passes its ``engine.freestream_N``, the scenario's one freestream) or a
        function of time. None or zero: still air.
    """

    def __init__(self, settings: VPMSettings | None = None, field: ParticleField | None = None,
                 freestream: Callable[[float], np.ndarray] | ArrayLike | None = None):
        self.settings = settings or VPMSettings()
        s = self.settings
        self.kernel_id = KERNEL_IDS[s.kernel]
        self.field = field if field is not None else ParticleField(
            max_particles=s.max_particles)
        if self.field.max_particles is None:
            self.field.max_particles = s.max_particles
        self._uinf: Callable[[float], np.ndarray] | None = None
        if callable(freestream):
            self._uinf = freestream
        elif freestream is not None and np.any(np.asarray(freestream, dtype=np.float64)):
            u0 = np.asarray(freestream, dtype=np.float64).reshape(3)
            self._uinf = lambda t: u0
        meta = self.field.meta
        meta.setdefault("step", 0.0)
        meta.setdefault("t_s", 0.0)
        if s.sigma0 is not None:
            meta["sigma0"] = float(s.sigma0)
        self.last_reset_info: dict | None = None

    # ---------------------------------------------------------------- state
    @property
    def step_count(self) -> int:
        """Steps taken (restored from the field's meta on restart)."""
        return int(self.field.meta["step"])

    @property
    def t_s(self) -> float:
        """Time of the field [s]."""
        return float(self.field.meta["t_s"])

    def freestream(self, t_s: float) -> np.ndarray:
        """U∞(t) [m/s]."""
        return np.zeros(3) if self._uinf is None else np.asarray(self._uinf(t_s), dtype=float)

    @property
    def sigma0(self) -> float | None:
        """Core size after a core-spreading reset [m]."""
        f = self.field
        if "sigma0" not in f.meta:
            free = ~f.static
            if not np.any(free):
                return None
            f.meta["sigma0"] = float(np.min(f.sigma[free]))
        return f.meta["sigma0"]

    # ---------------------------------------------------------------- evaluation
    def induced_velocity(self, targets_x) -> np.ndarray:
        """Velocity induced by all particles (free and static) at points (M, 3) [m/s].

        The freestream is not included.
        """
        u, _ = evaluate(self.field, self.kernel_id, self.settings.evaluator,
                        targets_x=np.asarray(targets_x, dtype=np.float64).reshape(-1, 3),
                        gradient=False)
        return u

    def _evaluate_field(self, t_s: float) -> None:
        f = self.field
        evaluate(f, self.kernel_id, self.settings.evaluator, out_u=f.u, out_J=f.J)
        if self._uinf is not None:
            f.u[...] += self.freestream(t_s)

    def _rates(self, dgdt, dsdt, first_stage: bool = True) -> None:
        f = self.field
        s = self.settings
        nu_spread = s.nu if s.viscous == "core_spreading" else 0.0
        equations.rates(f.static, f.gamma, f.sigma, f.J, _STRETCH[s.stretching],
                        s.formulation == "reformulated", nu_spread, dgdt, dsdt)
        sfs.add_sfs(f, s.sfs, self.kernel_id, s.stretching == "transposed", first_stage, dgdt)
        if s.viscous == "pse":
            pse = np.empty_like(dgdt)
            viscous.pse_rate(f.x, f.gamma, f.sigma, f.vol, s.nu, pse)
            pse[f.static] = 0.0
            dgdt += pse

    # ---------------------------------------------------------------- stepping
    def step(self, dt_s: float, t_s: float | None = None, hold=None) -> None:
        """Advance the free particles from t to t + dt (see the module docstring).

        Parameters
        ----------
        dt_s : float
            Time step [s], > 0.
        t_s : float, optional
            Time at the start of the step [s] (default: the solver's clock).
        hold : numpy.ndarray of bool, shape (n,), optional
            Free particles left out of this step's relaxation (the surfaces' near wake,
            which stands for filaments: ``vortexhub.core.engine.near_wake``).
        """
        self._hold = hold
        if not dt_s > 0.0:
            raise ValueError(f"VPM time step must be > 0 s, got {dt_s}")
        f = self.field
        t0 = self.t_s if t_s is None else float(t_s)
        _ = self.sigma0
        gmax0 = float(np.max(np.linalg.norm(f.gamma, axis=1))) if f.n else 0.0
        if f.n:
            if self.settings.integrator == "euler":
                self._euler(dt_s, t0)
            else:
                self._rk3(dt_s, t0)
            self._after_step(t0 + dt_s, dt_s)
        f.meta["step"] = float(self.step_count + 1)
        f.meta["t_s"] = t0 + dt_s
        self._check(gmax0)

    def _euler(self, dt, t0):
        f = self.field
        free = ~f.static
        self._evaluate_field(t0)
        dg = f.view("dgdt_s")
        dsig = f.view("dsdt_s")
        self._rates(dg, dsig)
        f.x[free] += dt * f.u[free]
        f.gamma[free] += dt * dg[free]
        f.sigma[free] += dt * dsig[free]

    def _rk3(self, dt, t0):
        f = self.field
        free = ~f.static
        qx = f.view("dxdt_s")
        qg = f.view("dgdt_s")
        qs = f.view("dsdt_s")
        dg = np.empty((f.n, 3))
        dsig = np.empty(f.n)
        for a, b, c in zip(_RK3_A, _RK3_B, _RK3_C, strict=True):
            self._evaluate_field(t0 + c * dt)
            self._rates(dg, dsig, first_stage=a == 0.0)
            qx[...] = a * qx + dt * f.u
            qg[...] = a * qg + dt * dg
            qs[...] = a * qs + dt * dsig
            f.x[free] += b * qx[free]
            f.gamma[free] += b * qg[free]
            f.sigma[free] += b * qs[free]

    def _relax(self, t1, dt):
        """Relax the free particles' Γ towards ω = ∇ × u, except those held by :meth:`step`:
        ∇u at the new positions (``relax_gradient: fresh``) or the last stage's."""
        f = self.field
        s = self.settings
        if s.relax_gradient == "fresh":
            self._evaluate_field(t1)
        skip = f.static if self._hold is None else (f.static | self._hold)
        equations.relax(skip, f.gamma, f.J, s.relax_factor(dt),
                        s.relaxation == "pedrizzetti_corrected")

    def _after_step(self, t1, dt):
        f = self.field
        s = self.settings
        if s.relaxation != "none" and (self.step_count + 1) % s.relax_every == 0:
            self._relax(t1, dt)
        self.last_reset_info = None
        if s.viscous == "core_spreading":
            free = ~f.static
            sig0 = self.sigma0
            if np.any(free) and np.max(f.sigma[free]) >= s.beta * sig0:
                idx = np.flatnonzero(free)
                g_new, info = viscous.rbf_refit(f.x[idx], f.gamma[idx], f.sigma[idx], sig0,
                                                self.kernel_id, s.rbf_tol, s.rbf_max_iter)
                f.gamma[idx] = g_new
                f.sigma[idx] = sig0
                self.last_reset_info = info

    def _check(self, gmax0):
        f = self.field
        if f.n == 0:
            return
        bad = ~(np.all(np.isfinite(f.x), axis=1) & np.all(np.isfinite(f.gamma), axis=1)
                & np.isfinite(f.sigma) & (f.sigma > 0.0))
        gnorm = np.linalg.norm(f.gamma, axis=1)
        step = self.step_count
        if np.any(bad):
            i = int(np.flatnonzero(bad)[0])
            raise VPMBlowUp(
                f"VPM blew up at step {step} (t = {self.t_s:.6g} s): {int(bad.sum())} of {f.n} "
                f"particles non-finite; first is #{i} at x = {f.x[i].tolist()}, "
                f"Γ = {f.gamma[i].tolist()}, σ = {f.sigma[i]:.6g}")
        i = int(np.argmax(gnorm))
        growth = self.settings.blowup_growth
        if growth is not None and gmax0 > 0.0 and gnorm[i] > growth * gmax0:
            raise VPMBlowUp(
                f"VPM blew up at step {step} (t = {self.t_s:.6g} s): max|Γ| grew from "
                f"{gmax0:.6g} to {gnorm[i]:.6g} m^3/s in one step (limit x"
                f"{self.settings.blowup_growth:g}); worst particle #{i} at "
                f"x = {f.x[i].tolist()}, σ = {f.sigma[i]:.6g}")
        self._check_enstrophy()

    def _check_enstrophy(self) -> None:
        """``blowup_enstrophy``: the free particles' enstrophy per particle
        e = Σ |Γ_p|² / σ_p³ / n [m^3/s^2] (Σ |ω_p|² V_p with each particle's own vorticity
        Γ_p / V_p, V_p ~ σ_p³: no ∇u needed) against the geometric mean of its values over
        the earlier steps (``field.meta`` ``enstrophy_logsum`` / ``enstrophy_count``, so it
        restarts with the field). A developing wake keeps e within a few times that mean
        (measured <= 1.21 on the packaged wing, ring and rotor cases); strengths that diverge
        grow it geometrically, and a geometric mean lags such growth by half its exponent."""
        limit = self.settings.blowup_enstrophy
        f = self.field
        free = np.flatnonzero(~f.static)
        if limit is None or free.size == 0:
            return
        g = f.gamma[free]
        with np.errstate(over="ignore", invalid="ignore"):
            e = float(np.sum(np.einsum("ij,ij->i", g, g) / f.sigma[free] ** 3)) / free.size
        count = f.meta.get("enstrophy_count", 0.0)
        ref = np.exp(f.meta["enstrophy_logsum"] / count) if count else 0.0
        if not np.isfinite(e) or (ref > 0.0 and e > limit * ref):
            raise VPMBlowUp(
                f"VPM blew up at step {self.step_count} (t = {self.t_s:.6g} s): enstrophy per "
                f"particle {e:.6g} m^3/s^2, over {limit:g} x the geometric mean {ref:.6g} of "
                f"its earlier values (vpm.blowup_enstrophy; {free.size} free particles, "
                f"max|Γ| {float(np.max(np.linalg.norm(g, axis=1))):.6g} m^3/s)")
        if e > 0.0:
            f.meta["enstrophy_logsum"] = f.meta.get("enstrophy_logsum", 0.0) + float(np.log(e))
            f.meta["enstrophy_count"] = count + 1.0

    # ---------------------------------------------------------------- diagnostics
    def diagnostics(self) -> dict:
        """Figures of the field (all particles; ω from the last evaluated J).

        Returns
        -------
        dict
            ``total_vorticity`` Σ Γ (3,) [m^3/s], ``linear_impulse`` ½ Σ x × Γ (3,) [m^4/s],
            ``enstrophy`` Σ Γ·ω(x_p) ≈ ∫ ω·ω dV [m^3/s^2], ``max_gamma`` max|Γ| [m^3/s],
            ``n`` (particles), ``n_static``.
        """
        return field_diagnostics(self.field)

    # ---------------------------------------------------------------- checkpoints
    def checkpoint(self) -> dict:
        """The solver's state as plain data (a deep copy): the field (with its ``meta``: step
        count, time, σ₀) and the last core-reset report. The settings and the freestream come
        from the config, so they are not part of it."""
        info = self.last_reset_info
        return {"field": self.field.checkpoint(),
                "last_reset_info": None if info is None else copy.deepcopy(info)}

    def restore(self, state: dict) -> None:
        """Set the solver (and its field, in place) to a state of :meth:`checkpoint`."""
        self.field.restore(state["field"])
        info = state["last_reset_info"]
        self.last_reset_info = None if info is None else copy.deepcopy(info)


def field_diagnostics(field: ParticleField) -> dict:
    """Diagnostics of a particle field (see ``VPMSolver.diagnostics``)."""
    x, g, J = field.x, field.gamma, field.J
    w = np.stack([J[:, 2, 1] - J[:, 1, 2], J[:, 0, 2] - J[:, 2, 0], J[:, 1, 0] - J[:, 0, 1]],
                 axis=1)
    return {
        "total_vorticity": g.sum(axis=0),
        "linear_impulse": 0.5 * np.cross(x, g).sum(axis=0),
        "enstrophy": float(np.einsum("ij,ij->", g, w)),
        "max_gamma": float(np.max(np.linalg.norm(g, axis=1))) if field.n else 0.0,
        "n": field.n,
        "n_static": field.n_static,
    }
