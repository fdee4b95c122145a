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

import numpy as np

from vortexhub.core.aero.lattice import Lattice

__all__ = ["near_field_per_step", "trailing_particles", "unsteady_particles", "wake_gap"]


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
                       p_per_step: int | np.ndarray = 1, min_gamma: float = 0.0):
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

    Returns
    -------
    x, gamma, length : numpy.ndarray
        Positions (k, 3) [m], vector strengths (k, 3) [m^3/s] and the segment length each
        particle stands for (k,) [m].
    """
    g_node = lat.te_trailing_gamma(gamma_prev)
    keep = lat.te_shed & (np.abs(g_node) > min_gamma)
    te, d, g = lat.te[keep], gap[keep], g_node[keep]
    if not np.isscalar(p_per_step):
        return _per_node(te, d, g, np.asarray(p_per_step)[keep])
    if te.shape[0] == 0 or p_per_step < 1:
        z = np.zeros((0, 3))
        return z, z.copy(), np.zeros(0)
    frac = (np.arange(p_per_step) + 0.5) / p_per_step
    x = te[None, :, :] + frac[:, None, None] * d[None, :, :]
    gam = np.broadcast_to((g[:, None] * d / p_per_step)[None], x.shape)
    length = np.broadcast_to(np.linalg.norm(d, axis=1)[None] / p_per_step, x.shape[:2])
    return x.reshape(-1, 3), np.ascontiguousarray(gam.reshape(-1, 3)), length.reshape(-1).copy()


def _per_node(te, d, g, p):
    """:func:`trailing_particles` with ``p[i]`` particles at node i (node by node)."""
    p = np.maximum(p.astype(np.int64), 0)
    node = np.repeat(np.arange(te.shape[0]), p)
    q = np.arange(node.size) - np.repeat(np.cumsum(p) - p, p)
    pn = p[node].astype(float)
    x = te[node] + ((q + 0.5) / pn)[:, None] * d[node]
    gam = g[node, None] * d[node] / pn[:, None]
    return x, gam, np.linalg.norm(d, axis=1)[node] / pn


def unsteady_particles(lat: Lattice, gamma: np.ndarray, gamma_prev: np.ndarray,
                       offset: np.ndarray | None = None, min_dgamma: float = 0.0):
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
    x, gamma, length : numpy.ndarray
        Positions (k, 3) [m], vector strengths (k, 3) [m^3/s], segment lengths (k,) [m].
    """
    dg = lat.strip_gamma(gamma) - lat.strip_gamma(gamma_prev)
    xs, gs, ls = [], [], []
    for s in lat.surfaces:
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
    if not xs:
        z = np.zeros((0, 3))
        return z, z.copy(), np.zeros(0)
    return np.concatenate(xs), np.concatenate(gs), np.concatenate(ls)
