"""Settings of the vortex particle method (the ``engine.vpm`` block of a scenario).

```yaml
vpm:
  kernel: gaussian_erf           # singular | gaussian | gaussian_erf | winckelmans
  formulation: reformulated      # classic | reformulated (Alvarez & Ning 2022, f = 0, g = 1/5)
  stretching: transposed         # transposed | classic | none
  viscous: core_spreading        # inviscid | core_spreading | pse
  nu: 1.5e-5                     # kinematic viscosity [m^2/s]
  relaxation: pedrizzetti        # pedrizzetti | pedrizzetti_corrected | none
  rlxf: 0.3                      # factor per application (per step), or instead:
  # relax_rate: 142.67           # [1/s]: factor 1 - exp(-rate·relax_every·dt), the same per s
  relax_gradient: fresh          # fresh (∇u again at the new positions) | last_stage (the step's)
  integrator: rk3                # rk3 (Williamson low-storage) | euler
  evaluator: {mode: auto, accuracy: 1.0e-4}
  sfs: {model: none}             # none | constant | dynamic (subfilter-scale stretching)
```

The equations and the meaning of each choice are in ``docs/theory_vpm.md``.
"""

from __future__ import annotations

import math
from typing import Any, Literal

from pydantic import Field, model_validator

from vortexhub.core.config.base import StrictModel


class EvaluatorSettings(StrictModel):
    """How the particle field's u and ∇u are evaluated (``vortexhub.core.vpm.evaluate``).

    Parameters
    ----------
    mode : {"auto", "direct", "fast"}
        ``direct``: O(N²) sum; ``fast``: the fast summation of ``core/vpm/fast``; ``auto``: fast
        above ``crossover_n`` particles (plus targets), direct below.
    accuracy : float
        Relative accuracy asked of the fast evaluator [1].
    crossover_n : int, optional
        Size above which ``auto`` uses the fast evaluator; None = the measured default.

    precision : {"auto", "float64", "float32"}
        Arithmetic of the pair loops and of the FMM's M2L (its multipoles, locals and L2P
        are always float64). ``auto``: the direct sum in float64 (it is the exact reference),
        the FMM's near field in float32 for the Gaussian-erf kernel when ``accuracy >= 1e-4``
        (it adds ~1e-7 relative error; ``vortexhub.core.vpm.fast.fmm.near_precision``), its
        M2L in float32 at the same accuracies for every kernel (terms scaled per target cell;
        ~1e-6 in the local coefficients, ``fmm.far_precision``), and so the direct sums of
        probes (the velocity at the lattice's and blades' points; ~1e-6, ``mode`` ``auto`` or
        ``fast``:
        ``vortexhub.core.vpm.evaluate.direct_precision``). ``float32`` (Gaussian-erf and singular
        kernels only): both in float32, about 2.7x the direct pair rate on AVX2, relative error
        ~1e-6 (erf; singular ~1e-5 from its close pairs). See docs/theory_fast.md.
    """

    mode: Literal["auto", "direct", "fast"] = "auto"
    accuracy: float = Field(default=1e-4, gt=0.0, lt=1.0)
    crossover_n: int | None = Field(default=None, ge=1)
    precision: Literal["auto", "float64", "float32"] = "auto"


class SFSSettings(StrictModel):
    """Subfilter-scale model of vortex stretching (``vortexhub.core.vpm.sfs``; Alvarez & Ning
    2024, FLOWVPM's ``Estr`` with its pseudo-three-level dynamic procedure).

    Parameters
    ----------
    model : {"none", "constant", "dynamic"}
        No SFS term; dΓ/dt -= C σ³/ζ(0) E with a constant C; or C from the dynamic procedure.
    C : float
        Coefficient of ``constant`` [1] (FLOWVPM's ``ConstantSFS`` default 1).
    alpha : float
        ``dynamic``: test-filter width ratio α in (2/3, 1) [1]; the procedure's scaling
        3α - 2 is 1 at α → 1 (FLOWUnsteady's rotor cases: 0.999).
    rlxf : float
        ``dynamic``: factor of the Lagrangian average per step (0, 1] [1] (Δt/T of the
        averaging time T; FLOWVPM's default 0.005).
    C_min, C_max : float
        ``dynamic``: bounds of |C| [1] (FLOWUnsteady's rotor cases: 0 and 1).
    clip_backscatter : bool
        Set C = 0 where the term would add enstrophy (C Γ·E < 0).
    """

    model: Literal["none", "constant", "dynamic"] = "none"
    C: float = Field(default=1.0, ge=0.0)
    alpha: float = Field(default=0.999, gt=2.0 / 3.0, lt=1.0)
    rlxf: float = Field(default=0.005, gt=0.0, le=1.0)
    C_min: float = Field(default=0.0, ge=0.0)
    C_max: float = Field(default=1.0, gt=0.0)
    clip_backscatter: bool = True

    @model_validator(mode="after")
    def _bounds(self) -> SFSSettings:
        if self.C_min > self.C_max:
            raise ValueError(f"sfs: C_min {self.C_min} > C_max {self.C_max}")
        return self


class VPMSettings(StrictModel):
    """Numerical scheme of the viscous vortex particle method (after FLOWVPM).

    Parameters
    ----------
    kernel : str
        Regularising kernel (``vortexhub.core.vpm.kernels``).
    formulation : {"classic", "reformulated"}
        Classic VPM, or the reformulated VPM (rVPM, f = 0, g = 1/5) where the core size follows
        the stretching.
    stretching : {"transposed", "classic", "none"}
        dΓ/dt = (Γ·∇)ᵀu (transposed, conserves total vorticity), (Γ·∇)u (classic), or none.
    viscous : {"inviscid", "core_spreading", "pse"}
        Viscous scheme.
    nu : float
        Kinematic viscosity [m^2/s]; > 0 for a viscous scheme.
    beta : float
        Core spreading: reset the cores to ``sigma0`` once σ has grown by this factor [1].
    sigma0 : float, optional
        Core size after a core-spreading reset [m]; None = the smallest σ of the field when
        the solver starts.
    rbf_tol, rbf_max_iter : float, int
        Relative residual and iteration limit of the conjugate-gradient RBF re-fit of Γ.
    relaxation : {"pedrizzetti", "pedrizzetti_corrected", "none"}
        Relaxation of Γ towards the local vorticity (divergence cleaning).
    rlxf : float
        Relaxation factor per application (0, 1]: a rate per step, so halving the step doubles
        the relaxation per unit time.
    relax_every : int
        Relax every this many steps.
    relax_rate : float, optional
        Relaxation rate per unit time k [1/s], instead of ``rlxf``: each application (every
        ``relax_every`` steps of ``dt``) uses the factor ``1 - exp(-k · relax_every · dt)``,
        the exact step of dΓ/dt = -k (Γ - |Γ| ω̂), so the relaxation over a second is the same
        at any step. ``rlxf`` r at a step dt is ``k = -ln(1 - r)/dt`` (0.3 at 2.5 ms: 142.67).
        Giving both, or a rate with ``relaxation: none``, is an error.
    relax_gradient : {"last_stage", "fresh"}
        The ∇u the relaxation takes ω from. ``last_stage``: the one the step's last evaluation
        already gave (Euler: at the start of the step; RK3: its third stage, at t + 3dt/4), as
        FLOWVPM's Euler step and MyVPM's RK3 do: no extra evaluation. ``fresh``: one more
        evaluation at the particles' new positions (FLOWVPM's RK3 step), which costs one
        evaluation per relaxed step: a third of an RK3 step, all of an Euler one's again.
        Measured (docs/theory_fast.md "Scheme choices"): ``last_stage`` moves the swept wing's
        CL by -0.006 % and the rotor hover's CT by +0.05 %, and those scenarios ship it; the
        default stays ``fresh`` until the other scenarios' figures are measured with it.
    integrator : {"rk3", "euler"}
        Williamson's low-storage third-order Runge–Kutta, or forward Euler.
    max_particles : int
        Hard limit on the particle count (a clear error when exceeded).
    blowup_growth : float or None
        The run stops (``VPMBlowUp``) when max|Γ| grows by more than this factor in one step;
        null: no growth check (non-finite particles still stop it, and ``blowup_enstrophy``).
    blowup_enstrophy : float or None
        The second line of defence: the run stops (``VPMBlowUp``) when the free particles'
        enstrophy per particle Σ |Γ|²/σ³ / n exceeds this factor times the geometric mean of
        its values over the earlier steps (default 1e4; measured at most 1.21 on the packaged
        cases; null: off).
    evaluator : EvaluatorSettings
    sfs : SFSSettings
        Subfilter-scale stretching model (default none).

    The freestream is not a VPM setting: the engine's ``engine.freestream_N`` is passed to
    the solver (``VPMSolver(settings, field, freestream)``).
    """

    kernel: Literal["singular", "gaussian", "gaussian_erf", "winckelmans"] = "gaussian_erf"
    formulation: Literal["classic", "reformulated"] = "reformulated"
    stretching: Literal["transposed", "classic", "none"] = "transposed"
    viscous: Literal["inviscid", "core_spreading", "pse"] = "inviscid"
    nu: float = Field(default=0.0, ge=0.0)
    beta: float = Field(default=1.5, gt=1.0)
    sigma0: float | None = Field(default=None, gt=0.0)
    rbf_tol: float = Field(default=1e-3, gt=0.0, lt=1.0)
    rbf_max_iter: int = Field(default=50, ge=1)
    relaxation: Literal["pedrizzetti", "pedrizzetti_corrected", "none"] = "pedrizzetti"
    rlxf: float = Field(default=0.3, gt=0.0, le=1.0)
    relax_every: int = Field(default=1, ge=1)
    relax_rate: float | None = Field(default=None, gt=0.0)
    relax_gradient: Literal["last_stage", "fresh"] = "fresh"
    integrator: Literal["rk3", "euler"] = "rk3"
    max_particles: int = Field(default=2_000_000, ge=1)
    blowup_growth: float | None = Field(default=10.0, gt=1.0)
    blowup_enstrophy: float | None = Field(default=1e4, gt=1.0)
    evaluator: EvaluatorSettings = Field(default_factory=EvaluatorSettings)
    sfs: SFSSettings = Field(default_factory=SFSSettings)

    @model_validator(mode="before")
    @classmethod
    def _freestream_moved(cls, data: Any) -> Any:
        if isinstance(data, dict) and "freestream_N" in data:
            raise ValueError("freestream_N is not a VPM setting: give the freestream once, as "
                             "engine.freestream_N (the surfaces and the wake see the same)")
        return data

    @model_validator(mode="after")
    def _check(self) -> VPMSettings:
        if self.viscous != "inviscid" and self.nu <= 0.0:
            raise ValueError(f"viscous: {self.viscous!r} needs nu > 0 [m^2/s], got nu = {self.nu}")
        if self.kernel == "singular" and self.viscous != "inviscid":
            raise ValueError("kernel: 'singular' has no core to spread or exchange; "
                             "use viscous: 'inviscid' or a regularised kernel")
        if self.evaluator.precision == "float32" and self.kernel not in ("gaussian_erf",
                                                                          "singular"):
            raise ValueError(f"evaluator.precision: 'float32' exists for the kernels "
                             f"'gaussian_erf' and 'singular' only, not {self.kernel!r}; use "
                             "'auto' or 'float64'")
        if self.sfs.model != "none" and (self.kernel == "singular"
                                          or self.stretching == "none"):
            raise ValueError(f"sfs.model: {self.sfs.model!r} models the unresolved stretching "
                             "of regularised cores: it needs a regularised kernel (not "
                             "'singular') and stretching other than 'none'")
        if self.relax_rate is not None:
            if "rlxf" in self.model_fields_set:
                raise ValueError("rlxf (a factor per step) and relax_rate (a rate per second) "
                                 "both given: keep one (rlxf r at step dt is relax_rate = "
                                 "-ln(1 - r)/dt)")
            if self.relaxation == "none":
                raise ValueError("relax_rate given with relaxation: 'none': remove relax_rate, "
                                 "or choose a relaxation")
        return self

    def relax_factor(self, dt_s: float) -> float:
        """Relaxation factor of one application after steps of ``dt_s`` [s] [1].

        Parameters
        ----------
        dt_s : float
            The step [s].

        Returns
        -------
        float
            ``rlxf``, or given ``relax_rate`` k, ``1 - exp(-k · relax_every · dt_s)``.
        """
        if self.relax_rate is None:
            return self.rlxf
        return -math.expm1(-self.relax_rate * self.relax_every * dt_s)
