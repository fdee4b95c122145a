"""The lattice's linear system: LU factorised on one BLAS thread, reused while it holds.

Two things make the small dense solve (~100 to ~1000 unknowns) cheap in the engine step:

- **One BLAS thread.** numpy's and scipy's OpenBLAS run ``getrf`` on every core by default. In
  the engine that call falls between numba ``prange`` kernels (OpenMP threads, one per core),
  and OpenBLAS's threads synchronise by spinning: on the 2-core machine of issue 20 the
  100×100 ``numpy.linalg.solve`` of the swept wing took 40-90 ms inside the run (as much CPU
  as wall time) against 0.25 ms on one thread. :func:`blas_single_thread` limits every loaded
  BLAS to one thread (``threadpoolctl``) around the factorisation and the substitution only;
  the rest of the process keeps its settings. The factors come from scipy's LAPACK
  (``getrf``/``getrs``), whose OpenBLAS build is not numpy's: against ``numpy.linalg.solve``
  the swept wing's figures move in the last bits (at most 4e-15 relative, the noise-level
  ``final_CY`` 3e-9 relative; measured by swapping the solve back), heaving_wing and
  tandem_canard not at all.
- **Reuse.** :class:`LatticeSystem` keeps the LU factors while the matrix's inputs are the
  same, bit for bit (:func:`lattice_key`): the matrix would then be the same, so reusing its
  factors changes nothing, not even the last bit. The caller chooses the frame the matrix is
  assembled in (``engine.lattice.matrix_frame``): in ``N`` (default) the inputs hold
  for a vehicle at rest in a wind; in body axes ``B`` (the influence matrix is invariant under
  the rigid motion of the lattice) they hold for every rigid vehicle whose tilting systems do
  not move, but Γ then differs from the ``N`` assembly in the last bits (measured on
  the swept wing, 40 steps: figures move by ~1e-8 relative, visible at 6 digits only in
  noise-level figures such as final_CY; so ``N`` is the default).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from contextlib import contextmanager

import numpy as np
import scipy.linalg

__all__ = ["LatticeSystem", "blas_single_thread", "lattice_key"]

_CONTROLLER = None


def _controller():
    """The process's ``threadpoolctl`` controller (created on first use, after scipy.linalg
    has loaded its OpenBLAS, so that both numpy's and scipy's are seen)."""
    global _CONTROLLER
    if _CONTROLLER is None:
        from threadpoolctl import ThreadpoolController

        _CONTROLLER = ThreadpoolController()
    return _CONTROLLER


@contextmanager
def blas_single_thread():
    """Run the enclosed BLAS/LAPACK calls on one thread; restore the previous limits after."""
    with _controller().limit(limits=1, user_api="blas"):
        yield


def lattice_key(lat) -> bytes:
    """Exact fingerprint of the inputs of ``lat.normalwash_matrix()`` (points, normals,
    segments, owners, coefficients, core size)."""
    parts = [np.float64(lat.eps).tobytes(), np.int64(lat.n_elem).tobytes()]
    for a in (lat.cp, lat.normal, lat.seg_p1, lat.seg_p2, lat.seg_owner, lat.seg_coef):
        a = np.ascontiguousarray(a)
        parts += [str(a.dtype).encode(), np.asarray(a.shape, dtype=np.int64).tobytes(),
                  a.tobytes()]
    return b"".join(parts)


class LatticeSystem:
    """LU factors of a lattice's influence matrix, kept while the matrix's inputs hold.

    Attributes
    ----------
    factorisations : int
        How many times the matrix was assembled and factorised.
    solves : int
        How many right-hand sides were solved.
    """

    def __init__(self) -> None:
        self._key: bytes | None = None
        self._lu = None
        self.factorisations = 0
        self.solves = 0

    def solve(self, key: bytes, assemble: Callable[[], np.ndarray], rhs: np.ndarray) -> np.ndarray:
        """Solve ``A Γ = rhs``; ``assemble()`` (the matrix) is called only when ``key`` changed.

        Parameters
        ----------
        key : bytes
            Fingerprint of everything ``assemble`` builds the matrix from (:func:`lattice_key`).
        assemble : callable
            Returns the (n, n) matrix; a function of ``key`` only.
        rhs : numpy.ndarray, shape (n,)
        """
        with blas_single_thread():
            if key != self._key or self._lu is None:
                A = assemble()
                with warnings.catch_warnings():  # singular: raised below, as numpy does
                    warnings.simplefilter("ignore", scipy.linalg.LinAlgWarning)
                    lu = scipy.linalg.lu_factor(A, overwrite_a=True, check_finite=False)
                if not np.all(np.diagonal(lu[0])):  # what numpy.linalg.solve raises
                    raise np.linalg.LinAlgError("Singular matrix")
                self._lu = lu
                self._key = key
                self.factorisations += 1
            gamma = scipy.linalg.lu_solve(self._lu, rhs, check_finite=False)
        self.solves += 1
        return gamma

    def clear(self) -> None:
        """Forget the factors (the next solve assembles and factorises)."""
        self._key = None
        self._lu = None
