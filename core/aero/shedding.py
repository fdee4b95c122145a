"""Vorticity shed from trailing edges into the particle wake (after FLOWUnsteady's VLM2VPM).

Over a step the fluid that was at a trailing-edge node ``te_prev`` has moved with the
freestream to ``te_prev + u_inf dt`` while the node moved to ``te``; the wake created in the step
fills the gap ``d = te_prev + u_inf dt - te`` (pointing downstream). Two kinds of particles:

- trailing circulation, every step, one per trailing-edge node and sub-step:
  ``Γ_p = (Γ_strip[j-1] - Γ_strip[j]) d / p`` at ``te + (q + 1/2) d / p`` (q = 0..p-1);
- unsteady (spanwise) circulation from the change of the strip circulation over the step,
  one per strip: ``Γ_p = -(Γ_i - Γ_i^prev) (te[i+1] - te[i])`` at the strip's trailing-edge
  midpoint. With ``Γ^prev = 0`` on the first step this is the starting vortex.

Signs follow the lattice: a strip's bound vortex runs from its node ``i`` to ``i + 1`` with
circulation Γ_i; its trailing legs leave the trailing edge downstream at node ``i + 1`` and come
back upstream at node ``i``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from vortexhub.core.aero.lattice import Lattice

__all__ = ["ShedParticles", "near_field_per_step", "trailing_particles", "unsteady_particles",
           "wake_gap"]


class ShedParticles(NamedTuple):
    """Particles shed in one step, each standing for a straight vortex filament.

    Attributes
    ----------
    x : numpy.ndarray, shape (k, 3)
        Positions [m]: the filaments' midpoints.
    gamma : numpy.ndarray, shape (k, 3)
        Vector strengths Γ = circulation × filament vector [m^3/s].
    length : numpy.ndarray, shape (k,)
        Length of each filament [m].
    surface : numpy.ndarray, shape (k,), int
        Index in ``Lattice.surfaces`` of the surface that shed it.
    """

    x: np.ndarray
    gamma: np.ndarray
    length: np.ndarray
    surface: np.ndarray


def _empty() -> ShedParticles:
    z = np.zeros((0, 3))
    return ShedParticles(z, z.copy(), np.zeros(0), np.zeros(0, dtype=np.int64))


def wake_gap(te: np.ndarray, te_prev: np.ndarray, u_inf: np.ndarray, dt: float) -> np.ndarray:
    """Downstream gap ``te_prev + u_inf dt - te`` [m] of every trailing-edge node, (t, 3)."""
    return te_prev + np.asarray(u_inf) * dt - te


def near_field_per_step(lat: Lattice, gap: np.ndarray, overlap: float, p_min: int,
                        chord_fraction: float, spacing_fraction: float | None,
                        max_per_step: int) -> np.ndarray:
    """Trailing particles per step of every trailing-edge node, from its chord and spacing.

    The near-field rule (``engine.wake.near_field.mode: chord``, docs/theory_wing.md "Wake
    near field"): the core of a node's particles may not exceed
    ``σ_max = f_c c_i`` (and ``<= f_s Δs_i`` where ``f_s`` is given), with ``c_i`` and ``Δs_i``
    the smaller chord and the smaller width of the (one or two) strips the node bounds, so the
    node sheds

        p_i = clip(ceil(λ |d_i| / σ_max), p_min, p_max)

    particles over its gap ``d_i``, each of core ``σ_i = λ |d_i| / p_i`` (<= σ_max unless
    ``p_max`` binds): the particles still overlap along the wake by λ. Per node, with no
    assumption about the surface (a wing's tip and a rotor blade's tip alike).

    Parameters
    ----------
    lat : Lattice
    gap : numpy.ndarray, shape (t, 3)
        Downstream gap of every trailing-edge node [m] (:func:`wake_gap`).
    overlap : float
        λ = ``wake.overlap`` [1].
    p_min : int
        ``wake.p_per_step``: the fewest particles per node and step.
    chord_fraction : float
        f_c [1].
    spacing_fraction : float or None
        f_s [1]; None: no cap from the strip width.
    max_per_step : int
        p_max [1].

    Returns
    -------
    numpy.ndarray, shape (t,), int
    """
    c_node = np.empty(lat.te.shape[0])
    w_node = np.empty(lat.te.shape[0])
    for s in lat.surfaces:
        for src, out in ((lat.strip_chord[s.strips], c_node), (lat.strip_width[s.strips],
                                                               w_node)):
            v = np.empty(s.n_span + 1)
            v[0], v[-1] = src[0], src[-1]
            v[1:-1] = np.minimum(src[:-1], src[1:])
            out[s.te_nodes] = v
    sig_max = chord_fraction * c_node
    if spacing_fraction is not None:
        sig_max = np.minimum(sig_max, spacing_fraction * w_node)
    with np.errstate(divide="ignore", invalid="ignore"):
        p = np.ceil(overlap * np.linalg.norm(gap, axis=1) / sig_max)
    p = np.where(np.isfinite(p), p, max_per_step)
    return np.clip(p, p_min, max_per_step).astype(np.int64)


def trailing_particles(lat: Lattice, gamma_prev: np.ndarray, gap: np.ndarray,
                       p_per_step: int | np.ndarray = 1, min_gamma: float = 0.0,
                       offset: np.ndarray | None = None) -> ShedParticles:
    """Trailing-circulation particles of the shedding edges.

    Parameters
    ----------
    lat : Lattice
        Lattice at the current position.
    gamma_prev : numpy.ndarray, shape (n,)
        Ring circulations of the step that created the gap [m^2/s].
    gap : numpy.ndarray, shape (t, 3)
        Downstream gap of every trailing-edge node [m] (:func:`wake_gap`).
    p_per_step : int or numpy.ndarray of int, shape (t,)
        Particles per node and step: one number for every node, or one per trailing-edge
        node (:func:`near_field_per_step`).
    min_gamma : float
        Nodes whose |Γ| is at most this [m^2/s] shed nothing.
    offset : numpy.ndarray, shape (t, 3), optional
        Where the gap starts, from each trailing-edge node [m] (``wake.te_offset`` of the
        gap: the ring's legs reach that far in the solve); default at the node.

    Returns
    -------
    ShedParticles
        Positions, vector strengths, the segment length each particle stands for and the
        surface that shed it.
    """
    g_node = lat.te_trailing_gamma(gamma_prev)
    keep = lat.te_shed & (np.abs(g_node) > min_gamma)
    te0 = lat.te if offset is None else lat.te + offset
    te, d, g = te0[keep], gap[keep], g_node[keep]
    surf = lat.surface_index("te_nodes")[keep]
    p = np.broadcast_to(np.asarray(p_per_step, dtype=np.int64), (lat.te.shape[0],))[keep]
    if te.shape[0] == 0 or not np.any(p >= 1):
        return _empty()
    if np.isscalar(p_per_step):  # all nodes alike: sub-step major order
        p1 = int(p_per_step)
        frac = (np.arange(p1) + 0.5) / p1
        x = te[None, :, :] + frac[:, None, None] * d[None, :, :]
        gam = np.broadcast_to((g[:, None] * d / p1)[None], x.shape)
        length = np.broadcast_to(np.linalg.norm(d, axis=1)[None] / p1, x.shape[:2])
        return ShedParticles(x.reshape(-1, 3), np.ascontiguousarray(gam.reshape(-1, 3)),
                             length.reshape(-1).copy(), np.tile(surf, p1))
    return _per_node(te, d, g, p, surf)


def _per_node(te, d, g, p, surf):
    """:func:`trailing_particles` with ``p[i]`` particles at node i (node by node)."""
    p = np.maximum(p.astype(np.int64), 0)
    node = np.repeat(np.arange(te.shape[0]), p)
    q = np.arange(node.size) - np.repeat(np.cumsum(p) - p, p)
    pn = p[node].astype(float)
    x = te[node] + ((q + 0.5) / pn)[:, None] * d[node]
    gam = g[node, None] * d[node] / pn[:, None]
    return ShedParticles(x, gam, np.linalg.norm(d, axis=1)[node] / pn, surf[node])


def unsteady_particles(lat: Lattice, gamma: np.ndarray, gamma_prev: np.ndarray,
                       offset: np.ndarray | None = None,
                       min_dgamma: float = 0.0) -> ShedParticles:
    """Spanwise particles from the change of every shedding strip's circulation.

    Parameters
    ----------
    lat : Lattice
    gamma, gamma_prev : numpy.ndarray, shape (n,)
        Ring circulations now and one step earlier [m^2/s].
    offset : numpy.ndarray, shape (t, 3), optional
        Displacement of the trailing-edge nodes for the particle position [m] (default none:
        at the trailing edge).
    min_dgamma : float
        Strips whose |ΔΓ| is at most this [m^2/s] shed nothing.

    Returns
    -------
    ShedParticles
        Positions, vector strengths, segment lengths and the shedding surface.
    """
    dg = lat.strip_gamma(gamma) - lat.strip_gamma(gamma_prev)
    xs, gs, ls, ss = [], [], [], []
    for i, s in enumerate(lat.surfaces):
        if not lat.te_shed[s.te0]:
            continue
        te = lat.te[s.te_nodes]
        if offset is not None:
            te = te + offset[s.te_nodes]
        d = dg[s.strips]
        keep = np.abs(d) > min_dgamma
        seg = te[1:] - te[:-1]
        xs.append((0.5 * (te[1:] + te[:-1]))[keep])
        gs.append((-d[:, None] * seg)[keep])
        ls.append(np.linalg.norm(seg, axis=1)[keep])
        ss.append(np.full(int(np.count_nonzero(keep)), i, dtype=np.int64))
    if not xs:
        return _empty()
    return ShedParticles(np.concatenate(xs), np.concatenate(gs), np.concatenate(ls),
                         np.concatenate(ss))
