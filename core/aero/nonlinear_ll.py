"""Nonlinear lifting line: strip circulations from the section polars at the effective angle.

Rotor blades (blade-element loads in the wake) and wing surfaces with ``solve: polar`` take
their circulation from their section polar instead of from the flat-plate condition of no flow
through the 3/4-chord point. For every such strip i, with one chordwise ring whose bound
vortex lies on the quarter-chord line (the lifting line):

    V_i     = V0_i + Σ_j W_ij Γ_j                      (velocity at the bound midpoint)
    V⊥_i    = V_i - (V_i·s_i) s_i                      (in the section plane, s: span)
    α_i     = atan2(V⊥_i·n_i, V⊥_i·t_i)                (t: chord LE→TE, n: suction side)
    Γ_i     = o_i ½ c_i |V⊥_i| cl_i(α_i) · k_i · F_i   (Kutta–Joukowski = section lift)

``V0`` is everything known before the solve (freestream, kinematic, particle-induced, the
known part of the vortex shed at the trailing edge); ``W`` the velocity that every ring of the
lattice (bound segments, the trailing legs to the trailing edge and the trailing-edge closure
that carries the shed circulation) induces at the bound midpoints per unit circulation. The
strip's own bound segment induces nothing on its midpoint (it is straight), so only the near
wake of trailing legs and the other strips and blades enter, as in Phillips & Snyder's (2000)
and FLOWUnsteady's lifting lines; the far wake is the particle field in ``V0``. ``k_i`` is the
Prandtl–Glauert factor of the local Mach number (where asked for) and ``F_i`` the hub/tip loss
factor (rotors, where asked for); ``o_i = ±1`` the strip's orientation (:func:`section_frames`:
whether its suction side is ``t × s``, along which a positive Γ lifts).

Strips solved the classic way (the other rows of the lattice system, ``A Γ = b``) are solved
exactly for the current polar-strip circulations at every iteration of Newton's method on
``Γ_P = G(Γ_P)`` (:func:`solve_polar_rows`), started from the previous step's circulation.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from vortexhub.core.aero.biot_savart import segments_normalwash_matrix
from vortexhub.core.aero.lattice import Lattice
from vortexhub.core.aero.polars import MACH_CLIP, prandtl_glauert_factor

__all__ = ["PolarRows", "PolarSolution", "section_frames", "solve_polar_rows",
           "velocity_influence"]

_AXES = np.eye(3)


@dataclass
class PolarRows:
    """The strips of a lattice that take their circulation from their polars.

    Parameters
    ----------
    rings : numpy.ndarray of int, shape (k,)
        Ring index of every polar strip (strips with one chordwise ring).
    coefficients : callable
        ``coefficients(alpha_rad) -> (cl, cd, cm)`` for the k strips, one angle each
        (``vortexhub.core.aero.polars.PolarTable.coefficients``).
    loss : callable, optional
        ``loss(v_perp) -> (F, dF/dv_perp)``: hub/tip loss factors (k,) from the strips'
        section velocities (k, 3) [m/s] and their derivative (k, 3) [s/m] (for the Newton
        Jacobian); None: no loss factor.
    speed_of_sound : float or numpy.ndarray, optional
        [m/s] for the Prandtl–Glauert factor (per strip; ``inf``: incompressible); None: none.
    orientation : numpy.ndarray, shape (k,), optional
        ±1 per strip (:func:`section_frames`); None: all +1.
    """

    rings: np.ndarray
    coefficients: Callable
    loss: Callable | None = None
    speed_of_sound: float | np.ndarray | None = None
    orientation: np.ndarray | None = None


@dataclass
class PolarSolution:
    """Circulation and section state of a polar solve.

    Attributes
    ----------
    gamma : numpy.ndarray, shape (n,)
        Circulation of every ring [m^2/s].
    alpha, cl, cd, cm : numpy.ndarray, shape (k,)
        Effective angle [rad] and the coefficients used at the polar strips (cl after the
        Mach and loss factors).
    v_bound : numpy.ndarray, shape (k, 3)
        Velocity at the polar strips' bound midpoints [m/s].
    iterations : int
    residual : float
        Last ``max |Γ_new - Γ| / max |Γ_new|`` [1].
    """

    gamma: np.ndarray
    alpha: np.ndarray
    cl: np.ndarray
    cd: np.ndarray
    cm: np.ndarray
    v_bound: np.ndarray
    iterations: int
    residual: float


def velocity_influence(lat: Lattice, targets: np.ndarray) -> np.ndarray:
    """Velocity at ``targets`` per unit circulation of every ring [1/m], shape (k, n, 3)."""
    t = np.ascontiguousarray(targets, dtype=float)
    cols = []
    for axis in _AXES:
        normals = np.ascontiguousarray(np.broadcast_to(axis, t.shape))
        cols.append(segments_normalwash_matrix(t, normals, lat.seg_p1, lat.seg_p2,
                                               lat.seg_owner, lat.seg_coef, lat.n_elem,
                                               lat.eps))
    return np.stack(cols, axis=-1)


def section_frames(lat: Lattice, rings: np.ndarray, orientation: np.ndarray | None = None):
    """Span, chord (LE→TE) and suction-side normal unit vectors of the strips of ``rings``.

    The span ``s`` runs along the bound segment (a→b) and the chord ``t`` is made orthogonal
    to it. By Kutta–Joukowski a positive Γ lifts along ``t × s`` (``ρ Γ V × s`` with
    ``V ≈ |V| t``); the section's suction side is ``n = o (t × s)`` with the strip's
    ``orientation`` o = ±1 (+1: a wing meshed tip to tip, a CW blade; -1: a CCW blade, whose
    hub-to-tip span makes the section left-handed). Returns (span, chord, normal), each (k, 3).
    """
    span = lat.bound_b[rings] - lat.bound_a[rings]
    span /= np.linalg.norm(span, axis=1, keepdims=True)
    strips = lat.ring_strip[rings]
    chord = lat.strip_te[strips] - lat.strip_le[strips]
    chord -= np.sum(chord * span, axis=1, keepdims=True) * span
    chord /= np.linalg.norm(chord, axis=1, keepdims=True)
    normal = np.cross(chord, span)
    if orientation is not None:
        normal *= np.asarray(orientation, dtype=float)[:, None]
    return span, chord, normal


def _relative(res: np.ndarray, g: np.ndarray) -> float:
    """``max |R| / max |Γ|`` [1]."""
    return float(np.max(np.abs(res))) / max(float(np.max(np.abs(g))), 1e-300)


def _section_state(rows: PolarRows, v, span, chord, normal, chord_len, sign):
    """G(Γ) and its derivative with respect to the bound-midpoint velocity, see the docstring."""
    v_perp = v - np.sum(v * span, axis=1, keepdims=True) * span
    speed = np.maximum(np.linalg.norm(v_perp, axis=1), 1e-300)
    x = np.sum(v_perp * chord, axis=1)
    y = np.sum(v_perp * normal, axis=1)
    alpha = np.arctan2(y, x)
    cl, cd, cm = (np.array(c, dtype=float) for c in rows.coefficients(alpha))
    h = 1e-4
    slope = (rows.coefficients(alpha + h)[0] - rows.coefficients(alpha - h)[0]) / (2.0 * h)
    factor = np.ones_like(cl)
    dfactor = np.zeros_like(v)  # d factor / dV (k, 3)
    if rows.speed_of_sound is not None:
        vabs = np.maximum(np.linalg.norm(v, axis=1), 1e-300)
        mach = vabs / rows.speed_of_sound
        k_pg = prandtl_glauert_factor(mach)
        factor *= k_pg
        # dk/dV = M (1 - M^2)^(-3/2) dM/dV with dM/dV = V/(|V| a); 0 where the factor is held
        dk = np.where(mach < MACH_CLIP, mach * k_pg ** 3 / rows.speed_of_sound, 0.0)
        dfactor += (dk / vabs)[:, None] * v
    if rows.loss is not None:
        F, dF = rows.loss(v_perp)
        dfactor = dfactor * F[:, None] + factor[:, None] * dF
        factor = factor * F
    cl_raw = cl
    cl = cl_raw * factor
    # the Jacobian takes the slope no lower than 0: past stall (cl falling with α) a strip
    # and its neighbours can otherwise make J singular (a saw-tooth of stalled and attached
    # strips); with the clipped slope Newton becomes a quasi-Newton there and still converges
    slope = np.maximum(slope, 0.0) * factor
    g = sign * 0.5 * chord_len * speed * cl
    # dG/dV (k, 3): d|V⊥|/dV = V⊥/|V⊥|, dα/dV = (x n - y t)/|V⊥|^2 (n, t orthogonal to s),
    # and the factors' own dependence on V (Mach, loss)
    # (a strip in still air, e.g. a stopped rotor in hover, carries nothing and moves nothing)
    speed_sq = np.where(speed > 1e-12, speed * speed, np.inf)
    dalpha = (x[:, None] * normal - y[:, None] * chord) / speed_sq[:, None]
    dg_dv = (sign * 0.5 * chord_len)[:, None] * (cl[:, None] * v_perp / speed[:, None]
                                               + speed[:, None] * slope[:, None] * dalpha
                                               + (speed * cl_raw)[:, None] * dfactor)
    return g, dg_dv, dalpha, alpha, cl, cd, cm


def solve_polar_rows(lat: Lattice, rows: PolarRows, v0_bound: np.ndarray,
                     A: np.ndarray | None, rhs: np.ndarray | None, gamma0: np.ndarray, *,
                     tol: float = 1e-6, max_iter: int = 50,
                     induced: bool = True) -> PolarSolution:
    """Solve the polar strips (and the classic rows with them), see the module docstring.

    Newton's method on ``R(Γ_P) = Γ_P - G(Γ_P)`` with the exact Jacobian of the lattice part
    and the polar's slope by central differences (clipped at 0, see ``_section_state``), the
    step halved (up to 4 times; then taken as it is) until ``|R|`` decreases.
    The discretised lifting line is stiff where the strips are narrow against the chord (the
    loop gain of a fixed-point iteration is about c/Δs), which Newton does not mind; the
    polar's kinks and stall are what the step control and the slope clip are for. Where
    ``max_iter`` is reached the last iterate is returned with its ``residual``.

    Parameters
    ----------
    lat : Lattice
        The lattice of the solve (with its trailing-edge closure, if any).
    rows : PolarRows
    v0_bound : numpy.ndarray, shape (k, 3)
        Known velocity at the polar strips' bound midpoints [m/s].
    A, rhs : numpy.ndarray or None
        Normalwash system (n, n) and right-hand side (n,) of the classic rows; only the rows
        not in ``rows.rings`` are used. None when every ring is a polar strip.
    gamma0 : numpy.ndarray, shape (n,)
        Start value [m^2/s] (the previous step's solution).
    tol : float
        Relative convergence tolerance on ``max |R| / max |Γ_P|`` [1].
    max_iter : int
    induced : bool
        False: the lattice induces nothing on the polar strips (``W = 0``; each strip solved
        on ``v0_bound`` alone, blade-element theory without induction).
    """
    n = lat.n_elem
    P = np.asarray(rows.rings, dtype=np.int64)
    L = np.setdiff1d(np.arange(n), P)
    chord_len = lat.strip_chord[lat.ring_strip[P]]
    sign = np.ones(P.size) if rows.orientation is None else \
        np.asarray(rows.orientation, dtype=float)
    span, chord, normal = section_frames(lat, P, sign)
    W = velocity_influence(lat, lat.bound_mid[P]) if induced else \
        np.zeros((P.size, n, 3))  # (k, n, 3)
    gamma = np.array(gamma0, dtype=float, copy=True)
    if L.size:
        if A is None or rhs is None:
            raise ValueError("classic rows need the system matrix and right-hand side")
        lu = scipy.linalg.lu_factor(A[np.ix_(L, L)], check_finite=False)
        # the classic rows follow the polar ones: Γ_L = A_LL^-1 (b_L - A_LP Γ_P)
        gL0 = scipy.linalg.lu_solve(lu, rhs[L], check_finite=False)
        dL = -scipy.linalg.lu_solve(lu, A[np.ix_(L, P)], check_finite=False)
        v0 = v0_bound + np.einsum("knc,n->kc", W[:, L], gL0)
        W_P = W[:, P] + np.einsum("knc,np->kpc", W[:, L], dL)
    else:
        v0, W_P = v0_bound, W[:, P]

    def state(g):
        return _section_state(rows, v0 + np.einsum("kpc,p->kc", W_P, g), span, chord, normal,
                              chord_len, sign)

    g = gamma[P]
    out = state(g)
    res = g - out[0]
    residual, it = _relative(res, out[0]), 0
    while it < max_iter and residual > tol:
        it += 1
        J = np.eye(P.size) - np.einsum("kc,kpc->kp", out[1], W_P)
        step = np.linalg.lstsq(J, res, rcond=None)[0] if not np.all(np.isfinite(J)) else \
            np.linalg.solve(J, res)
        lam = 1.0
        merit = float(res @ res)
        for _ in range(4):
            trial = g - lam * step
            out_t = state(trial)
            res_t = trial - out_t[0]
            if float(res_t @ res_t) < merit:
                break
            lam *= 0.5
        g, out, res = trial, out_t, res_t
        residual = _relative(res, out[0])
    gamma[P] = g
    if L.size:
        gamma[L] = gL0 + dL @ g
    _, _, _, alpha, cl, cd, cm = out
    v = v0_bound + np.einsum("knc,n->kc", W, gamma)
    return PolarSolution(gamma, alpha, cl, cd, cm, v, it, residual)
