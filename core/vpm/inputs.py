"""Argument checks shared by the direct and the fast evaluators (one contract, one check)."""

from __future__ import annotations

import numpy as np

from vortexhub.core.vpm.kernels import KERNEL_IDS


def points(a, name: str, n: int | None = None) -> np.ndarray:
    """``a`` as a finite float64 (n, 3) array, or a ValueError naming ``name`` and the shape."""
    a = np.asarray(a, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != 3 or (n is not None and a.shape[0] != n):
        want = f"({n}, 3)" if n is not None else "(N, 3)"
        raise ValueError(f"{name} must have shape {want}, got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite")
    return a


def checked(targets_x, src_x, src_gamma, src_sigma, kernel_id, target_sigma, out_u, out_J,
            want_J: bool):
    """Check an evaluation's arguments; allocate missing outputs (zeros).

    Returns
    -------
    tx (M, 3), sx (N, 3), gamma (N, 3), sigma (N,), target_sigma (M,) or None, kernel id,
    out_u (M, 3), out_J (M, 3, 3) or None — all float64, contiguous.
    """
    tx = points(targets_x, "targets_x")
    sx = points(src_x, "src_x")
    m, n = tx.shape[0], sx.shape[0]
    gam = points(src_gamma, "src_gamma", n)
    sig = np.ascontiguousarray(np.asarray(src_sigma, dtype=np.float64).reshape(-1))
    if sig.shape[0] != n:
        raise ValueError(f"src_sigma must have shape ({n},), got {np.shape(src_sigma)}")
    if n and not np.all(sig > 0.0):
        raise ValueError("src_sigma must be > 0 everywhere")
    tsig = None
    if target_sigma is not None:
        tsig = np.ascontiguousarray(np.asarray(target_sigma, dtype=np.float64).reshape(-1))
        if tsig.shape[0] != m:
            raise ValueError(f"target_sigma must have shape ({m},), got {np.shape(target_sigma)}")
    kid = int(kernel_id)
    if kid not in KERNEL_IDS.values():
        raise ValueError(f"unknown kernel id {kid}: kernel_id must be one of "
                         f"{sorted(KERNEL_IDS.values())} (see kernels.KERNEL_IDS)")
    if out_u is None:
        out_u = np.zeros((m, 3))
    elif out_u.shape != (m, 3) or out_u.dtype != np.float64:
        raise ValueError(f"out_u must be a float64 array of shape ({m}, 3)")
    if want_J:
        if out_J is None:
            out_J = np.zeros((m, 3, 3))
        elif out_J.shape != (m, 3, 3) or out_J.dtype != np.float64:
            raise ValueError(f"out_J must be a float64 array of shape ({m}, 3, 3)")
    return tx, sx, gam, sig, tsig, kid, out_u, out_J
