"""Wake-like vortex particle clouds for tests and benchmarks of the fast summation.

``wake_cloud`` imitates the far wake of a wing with a rotor: a shed vortex sheet with elliptic
spanwise loading (trailing vorticity concentrated towards the tips), two rolled-up tip-vortex
tubes and a stack of rotor-wake vortex rings. Core sizes are ~1.3 times the local particle
spacing, with +-20 % scatter per particle.
"""

import numpy as np


def wake_cloud(n, seed=0, span=1.0):
    """Positions x (n, 3) [m], strengths Gamma (n, 3) [m^3/s] and cores sigma (n,) [m].

    Parameters
    ----------
    n : int
        Number of particles.
    seed : int
        Random seed (deterministic cloud).
    span : float
        Wing span b [m]; the wake is 4 b long.
    """
    rng = np.random.default_rng(seed)
    b = float(span)
    n_sheet = n // 2
    n_tip = (3 * n) // 10
    n_ring = n - n_sheet - n_tip
    # sheet: x in [0, 4b], y in [-b/2, b/2], gently undulating and rolling up near the tips
    h_sheet = np.sqrt(4.0 * b * b / max(n_sheet, 1))
    xs = rng.uniform(0.0, 4.0 * b, n_sheet)
    eta = rng.uniform(-0.999, 0.999, n_sheet)
    ys = 0.5 * b * eta
    zs = 0.02 * b * np.sin(2.0 * np.pi * xs / b) - 0.05 * b * eta**8 * (xs / (4.0 * b))
    wx = eta / np.sqrt(1.0 - eta**2)  # trailing vorticity of the elliptic loading
    wy = 0.2 * np.cos(2.0 * np.pi * xs / b)  # shed (unsteady) vorticity
    g_sheet = np.stack([wx, wy, np.zeros(n_sheet)], axis=1) * h_sheet**3
    s_sheet = np.full(n_sheet, 1.3 * h_sheet)
    # tip vortex tubes: core radius 0.03 b, centred at y = +-0.42 b, axial vorticity
    half = n_tip // 2
    xt = rng.uniform(0.0, 4.0 * b, n_tip)
    rr = 0.03 * b * np.sqrt(rng.uniform(0.0, 1.0, n_tip))
    th = rng.uniform(0.0, 2.0 * np.pi, n_tip)
    side = np.where(np.arange(n_tip) < half, 1.0, -1.0)
    yt = side * 0.42 * b + rr * np.cos(th)
    zt = rr * np.sin(th)
    vol_t = np.pi * (0.03 * b) ** 2 * 4.0 * b / max(n_tip, 1)
    h_tip = vol_t ** (1.0 / 3.0)
    g_tip = np.stack([side * 30.0, -0.5 * np.sin(th), 0.5 * np.cos(th)], axis=1) * vol_t
    s_tip = np.full(n_tip, 1.3 * h_tip)
    # rotor-wake rings: 10 rings of radius 0.15 b below the wing at x = 0.5 b
    k = np.arange(n_ring)
    ring = k % 10
    phi = rng.uniform(0.0, 2.0 * np.pi, n_ring)
    a_r = 0.02 * b * np.sqrt(rng.uniform(0.0, 1.0, n_ring))
    psi = rng.uniform(0.0, 2.0 * np.pi, n_ring)
    rad = 0.15 * b + a_r * np.cos(psi)
    xr = 0.5 * b + rad * np.cos(phi)
    yr = 0.2 * b + rad * np.sin(phi)
    zr = -0.1 * b - 0.06 * b * ring + a_r * np.sin(psi)
    vol_r = 10 * 2.0 * np.pi * 0.15 * b * np.pi * (0.02 * b) ** 2 / max(n_ring, 1)
    h_ring = vol_r ** (1.0 / 3.0)
    g_ring = np.stack([-np.sin(phi), np.cos(phi), np.zeros(n_ring)], axis=1) * 20.0 * vol_r
    s_ring = np.full(n_ring, 1.3 * h_ring)
    x = np.concatenate([np.stack([xs, ys, zs], 1), np.stack([xt, yt, zt], 1),
                        np.stack([xr, yr, zr], 1)])
    gam = np.concatenate([g_sheet, g_tip, g_ring])
    sig = np.concatenate([s_sheet, s_tip, s_ring]) * rng.uniform(0.8, 1.2, n)
    perm = rng.permutation(n)
    return x[perm], gam[perm], sig[perm]
