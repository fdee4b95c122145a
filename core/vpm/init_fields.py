"""Initial particle fields: vortex rings (FLOWVPM's discretisation) and their thin-ring speed.

Ring discretisation (after FLOWVPM's ``addvortexring``): ``n_azimuth`` cross-sections around
the ring; each cross-section, a disc of radius a (``core_radius``), is split into
``n_layers`` + 1 layers of equal-area cells of width 2 r_l, r_l = a / (2 n_layers + 1): layer 0
is one particle at the centre (area π r_l²), layer k ≥ 1 has 8k particles at radius 2k r_l
(the annulus between (2k - 1) r_l and (2k + 1) r_l cut into 8k sectors, again π r_l² each). So
every particle carries the same share Γ/(2 n_layers + 1)² of the circulation: the intended core
is a *uniform* disc of radius a. Its vector strength is that share times its arc length
(R + r cos θ) 2π/n_azimuth along the azimuthal direction, right-handed about ``axis`` (the
ring moves along +axis for Γ > 0).

The vorticity actually produced is that uniform disc smoothed by the particles' Gaussian cores
(a 3-D Gaussian blob of scale σ seen in the cross-section is a 2-D Gaussian of standard
deviation σ). ``thin_ring_speed`` therefore does not assume a core shape: it evaluates
Saffman's thin-ring formula for the azimuthally averaged core that the particles make,

    U = Γ/(4πR) [ ln(8R) - 1/2 + lim_{ρ→∞} ( (4π²/Γ²) ∫_0^ρ r v(r)² dr - ln ρ ) ],

v(r) = Γ(r)/(2πr) the swirl of the core. It gives ln(8R/a) - 1/4 for a uniform core (Kelvin)
and ln(8R/δ) - 0.558 for a Gaussian core ω ∝ exp(-r²/δ²) (Saffman 1970), both checked in
tests/unit/test_vpm_ring.py.
"""

from __future__ import annotations

import numpy as np
from scipy.special import i0e


def _basis(axis):
    n = np.asarray(axis, dtype=np.float64)
    nn = np.linalg.norm(n)
    if not nn > 0.0:
        raise ValueError(f"ring axis must be a non-zero vector, got {axis}")
    n = n / nn
    trial = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = trial - n * (trial @ n)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)
    return n, e1, e2


def cross_section(core_radius, n_layers):
    """Offsets (r, θ) of the particles of one cross-section and the layer spacing r_l [m]."""
    rl = core_radius / (2 * n_layers + 1)
    r = [0.0]
    th = [0.0]
    for k in range(1, n_layers + 1):
        m = 8 * k
        r += [2.0 * k * rl] * m
        th += list(2.0 * np.pi * (np.arange(m) + 0.5) / m)
    return np.array(r), np.array(th), rl


def default_sigma(radius, core_radius, n_azimuth, n_layers, sigma_factor=1.0):
    """Particle core σ [m]: sigma_factor × the larger of the azimuthal spacing 2πR/n_azimuth
    and the layer spacing (2 r_l; the core radius a for a single-particle cross-section)."""
    h_layer = core_radius if n_layers == 0 else 2.0 * core_radius / (2 * n_layers + 1)
    return sigma_factor * max(2.0 * np.pi * radius / n_azimuth, h_layer)


def vortex_ring(radius, core_radius, circulation, center=(0.0, 0.0, 0.0),
                axis=(1.0, 0.0, 0.0), n_azimuth=100, n_layers=1, sigma=None, sigma_factor=1.0):
    """Particles of a thin vortex ring (see the module docstring).

    Parameters
    ----------
    radius : float
        Ring radius R [m].
    core_radius : float
        Radius a of the (uniform) core disc being discretised [m], < R.
    circulation : float
        Γ [m^2/s].
    center, axis : (3,) array
        Ring centre [m] and direction of travel (normal of the ring plane).
    n_azimuth : int
        Number of cross-sections.
    n_layers : int
        Layers per cross-section (1 + 4 n (n + 1) particles each).
    sigma : float, optional
        Particle core size [m]; default ``default_sigma(...)``.
    sigma_factor : float
        Overlap factor used when ``sigma`` is None.

    Returns
    -------
    x (k, 3) [m], gamma (k, 3) [m^3/s], sigma (k,) [m], vol (k,) [m^3]
    """
    if not 0.0 < core_radius < radius:
        raise ValueError(f"need 0 < core_radius < radius, got a = {core_radius}, R = {radius}")
    if n_azimuth < 3 or n_layers < 0:
        raise ValueError(f"need n_azimuth >= 3 and n_layers >= 0, got {n_azimuth}, {n_layers}")
    n, e1, e2 = _basis(axis)
    c = np.asarray(center, dtype=np.float64)
    r, th, rl = cross_section(core_radius, n_layers)
    share = circulation / (2 * n_layers + 1) ** 2
    phi = 2.0 * np.pi * np.arange(n_azimuth) / n_azimuth
    P, T = np.meshgrid(phi, np.arange(r.size), indexing="ij")
    rr = r[T]
    tt = th[T]
    er = np.cos(P)[..., None] * e1 + np.sin(P)[..., None] * e2
    ephi = -np.sin(P)[..., None] * e1 + np.cos(P)[..., None] * e2
    rad = radius + rr * np.cos(tt)
    x = c + rad[..., None] * er + (rr * np.sin(tt))[..., None] * n
    dl = rad * 2.0 * np.pi / n_azimuth
    gamma = (share * dl)[..., None] * ephi
    vol = np.pi * rl ** 2 * dl
    s = default_sigma(radius, core_radius, n_azimuth, n_layers, sigma_factor) \
        if sigma is None else float(sigma)
    k = x.shape[0] * x.shape[1]
    return x.reshape(k, 3), gamma.reshape(k, 3), np.full(k, s), vol.reshape(k)


def saffman_constant(offsets_r, offsets_theta, weights, sigma, n_r=20000):
    """C such that U = Γ/(4πR)(ln(8R) + C) for the core made of 2-D Gaussians.

    Parameters
    ----------
    offsets_r, offsets_theta : (k,) array
        Polar positions of the blobs in the cross-section [m], [rad].
    weights : (k,) array
        Circulation fractions (summing to 1).
    sigma : float
        Standard deviation of each 2-D Gaussian [m] (0: point vortices -> use a uniform disc).
    """
    w = np.asarray(weights, dtype=np.float64) / np.sum(weights)
    rp = np.asarray(offsets_r, dtype=np.float64)
    rmax = 12.0 * sigma + 2.0 * np.max(rp)
    r = np.linspace(0.0, rmax, n_r)
    # azimuthal average of a 2-D Gaussian centred at distance rp: exp(-(r²+rp²)/2σ²) I0(r rp/σ²)
    arg = r[:, None] * rp[None, :] / sigma ** 2
    prof = np.exp(-(r[:, None] - rp[None, :]) ** 2 / (2 * sigma ** 2)) * i0e(arg)
    omega = (prof * w).sum(axis=1) / (2.0 * np.pi * sigma ** 2)  # per unit Γ
    circ = np.concatenate([[0.0], np.cumsum(0.5 * (omega[1:] * r[1:] + omega[:-1] * r[:-1])
                                            * np.diff(r))]) * 2.0 * np.pi
    with np.errstate(divide="ignore", invalid="ignore"):
        v = np.where(r > 0.0, circ / (2.0 * np.pi * r), 0.0)
    f = r * v ** 2 * 4.0 * np.pi ** 2
    integral = np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(r))
    # beyond rmax the core is a point vortex to ~exp(-72): ∫ 1/r dr adds ln(ρ/rmax) exactly
    return -0.5 + integral * (1.0 / circ[-1] ** 2) - np.log(rmax)


def thin_ring_speed(radius, core_radius, circulation, n_layers, sigma):
    """Saffman thin-ring speed [m/s] of the ring ``vortex_ring`` makes (module docstring)."""
    r, th, _ = cross_section(core_radius, n_layers)
    cst = saffman_constant(r, th, np.ones_like(r), sigma)
    return circulation / (4.0 * np.pi * radius) * (np.log(8.0 * radius) + cst)
