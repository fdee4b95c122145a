"""The newest wake as vortex filaments at the surfaces' own points (``near_field.mode: filaments``).

A particle shed from a trailing edge stands for a straight vortex filament: a trailing particle
for the piece ``d / p`` of a trailing leg continued over the step's gap, an unsteady particle
for the piece of the trailing edge over which the strip's circulation changed. Its smoothed
core (``σ = λ |d| / p``) is as large as the gap, so where a strip's chord or width is small
against the gap (a tapered or elliptic tip, a rotor blade's tip) the newest particles' cut
downwash at the control point is a large error, and it is an error of the evaluation only: the
vorticity is where it should be.

For the control points and bound-vortex midpoints of the surface that shed them, the particles
of the last ``rows`` engine steps are therefore evaluated as the filaments they stand for
(Biot–Savart segments with the lattice's own cut-off, as the rigid lattice's legs), instead of
as blobs::

    u(x) = u_field(x) + Σ_recent own [ u_segment(x; x_p ∓ Γ_p / (2 c_p), c_p) - u_blob(x; x_p) ]

with ``c_p`` the filament's circulation (``ParticleField.circulation`` of a shed particle,
``|Γ_p| / length``) and ``Γ_p / c_p`` its vector, which the particle's stretching keeps
following the filament as it moves and turns. The particle field itself (the VPM step, the
other surfaces' points, every later evaluation) keeps the blobs, so the wake's dynamics are
unchanged; older particles, further than ``rows`` steps of travel from the trailing edge, have
cores small against their distance to the surface's points and need no correction. This is
DUST's near wake of vortex panels converted to particles downstream, for the points where it
matters, without a second wake representation to convect. docs/theory_wing.md ("Wake near
field") states the rule and what it measured.
"""

from __future__ import annotations

import numpy as np

from vortexhub.core.aero.biot_savart import segments_velocity
from vortexhub.core.vpm import direct

__all__ = ["near_wake", "near_wake_correction"]


def near_wake(field, step: int, rows: int) -> np.ndarray:
    """Mask (n,) of the particles a surface shed in the last ``rows`` engine steps up to
    ``step``: the near wake, evaluated as filaments and held from the relaxation."""
    return (field.born > step - rows) & (field.origin >= 0)


def near_wake_correction(field, kernel_id: int, targets: np.ndarray,
                         target_surface: np.ndarray, step: int, rows: int,
                         eps: float) -> np.ndarray:
    """Filament-minus-blob velocity of every surface's newest own wake at its points [m/s].

    Parameters
    ----------
    field : vortexhub.core.vpm.field.ParticleField
        The particle field (its ``origin``, ``born`` and ``circulation`` columns).
    kernel_id : int
        The VPM's kernel (``vortexhub.core.vpm.kernels``), the blobs' smoothing.
    targets : numpy.ndarray, shape (m, 3)
        Evaluation points [m] (control points, bound-vortex midpoints).
    target_surface : numpy.ndarray, shape (m,), int
        Lattice surface of every target.
    step : int
        The engine step of this solve (particles shed now carry ``born == step``).
    rows : int
        Steps of the wake evaluated as filaments (``near_field.rows``).
    eps : float
        Cut-off of the segments relative to their length (the lattice's ``core``).

    Returns
    -------
    numpy.ndarray, shape (m, 3)
        To be added to the field's velocity at the targets.
    """
    out = np.zeros((targets.shape[0], 3))
    if field.n == 0 or rows < 1:
        return out
    recent = np.flatnonzero(near_wake(field, step, rows) & ~field.static
                            & (field.circulation > 0.0))
    if recent.size == 0:
        return out
    origin = field.origin[recent]
    for s in np.unique(origin):
        src = recent[origin == s]
        tsel = np.flatnonzero(target_surface == s)
        if tsel.size == 0:
            continue
        x = np.ascontiguousarray(field.x[src])
        g = np.ascontiguousarray(field.gamma[src])
        half = 0.5 * g / field.circulation[src][:, None]
        t = np.ascontiguousarray(targets[tsel])
        u_fil = segments_velocity(t, x - half, x + half, field.circulation[src].copy(), eps)
        u_blob = direct.induced_velocity(t, x, g, np.ascontiguousarray(field.sigma[src]),
                                         kernel_id)
        out[tsel] = u_fil - u_blob
    return out
