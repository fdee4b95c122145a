"""The particle field: one preallocated structure-of-arrays buffer that grows by doubling.

Columns (each a numpy array of ``capacity`` rows; ``field.<name>`` is the live ``[:n]`` view):

=============  =========  ==========  ===============================================
name           shape      unit        meaning
=============  =========  ==========  ===============================================
x              (n, 3)     m           position
gamma          (n, 3)     m^3/s       vector strength Γ = ∫ ω dV
sigma          (n,)       m           core size σ
vol            (n,)       m^3         volume the particle stands for
circulation    (n,)       m^2/s       scalar circulation (bookkeeping; for shed particles the
                                      circulation of the filament they stand for, |Γ| / length)
origin         (n,)       int         lattice surface that shed the particle (-1: none)
born           (n,)       int         engine step that shed it (-1: not shed by a surface)
static         (n,)       bool        embedded (surface) particle: induces, never moves
u              (n, 3)     m/s         velocity (last evaluation, freestream included)
J              (n, 3, 3)  1/s         velocity gradient, J[i, a, b] = ∂u_a/∂x_b
dxdt_s         (n, 3)     m           integrator scratch (low-storage RK register of x)
dgdt_s         (n, 3)     m^3/s       integrator scratch (register of Γ)
dsdt_s         (n,)       m           integrator scratch (register of σ)
sfs_E          (n, 3)     1/s²        SFS stretching sum E (``vortexhub.core.vpm.sfs``)
sfs_C          (n,)       1           SFS model coefficient of the current step
sfs_num        (n,)       m^6/s^3     dynamic SFS: Lagrangian average of the numerator
sfs_den        (n,)       m^6/s^3     dynamic SFS: Lagrangian average of the denominator
=============  =========  ==========  ===============================================

Views are invalidated by growth (``add`` may reallocate): take them after adding. ``remove``
swap-removes (the last rows move into the holes), so indices are not stable across removals.
``save``/``load`` write and read every column plus ``meta`` (scalars of the solver) in an
``.npz`` file; a loaded field continues bit-for-bit. ``checkpoint``/``restore`` do the same in
memory (plain picklable data) for a whole-run checkpoint of the bus.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

_COLUMNS = {
    "x": ((3,), np.float64),
    "gamma": ((3,), np.float64),
    "sigma": ((), np.float64),
    "vol": ((), np.float64),
    "circulation": ((), np.float64),
    "origin": ((), np.int32),
    "born": ((), np.int64),
    "static": ((), np.bool_),
    "u": ((3,), np.float64),
    "J": ((3, 3), np.float64),
    "dxdt_s": ((3,), np.float64),
    "dgdt_s": ((3,), np.float64),
    "dsdt_s": ((), np.float64),
    "sfs_E": ((3,), np.float64),
    "sfs_C": ((), np.float64),
    "sfs_num": ((), np.float64),
    "sfs_den": ((), np.float64),
}
_DEFAULTS = {"origin": -1, "born": -1}
_FORMAT = 1


class ParticleFieldFull(RuntimeError):
    """Adding particles would exceed ``max_particles``."""


class ParticleField:
    """Preallocated particle buffer (structure of arrays) with add, swap-remove and restart.

    Parameters
    ----------
    capacity : int
        Initial number of rows allocated.
    max_particles : int, optional
        Hard limit; ``add`` raises ``ParticleFieldFull`` beyond it.
    """

    def __init__(self, capacity: int = 1024, max_particles: int | None = None):
        self._cap = max(int(capacity), 1)
        self.max_particles = max_particles
        self._n = 0
        self._buf = {k: np.zeros((self._cap, *shape), dtype=dt)
                     for k, (shape, dt) in _COLUMNS.items()}
        self.meta: dict[str, float] = {}

    # ------------------------------------------------------------------ size and views
    @property
    def n(self) -> int:
        """Number of particles (free and static)."""
        return self._n

    @property
    def capacity(self) -> int:
        """Rows allocated."""
        return self._cap

    def __len__(self) -> int:
        return self._n

    def view(self, name: str) -> np.ndarray:
        """Live ``[:n]`` view of a column (see the module docstring for the names)."""
        try:
            return self._buf[name][: self._n]
        except KeyError:
            raise KeyError(f"no particle column {name!r}; columns: {sorted(_COLUMNS)}") from None

    x = property(lambda self: self.view("x"), doc="positions (n, 3) [m]")
    gamma = property(lambda self: self.view("gamma"), doc="vector strengths (n, 3) [m^3/s]")
    sigma = property(lambda self: self.view("sigma"), doc="core sizes (n,) [m]")
    origin = property(lambda self: self.view("origin"), doc="shedding surface (n,), -1: none")
    born = property(lambda self: self.view("born"), doc="shedding step (n,), -1: none")
    vol = property(lambda self: self.view("vol"), doc="volumes (n,) [m^3]")
    circulation = property(lambda self: self.view("circulation"), doc="circulation [m^2/s]")
    static = property(lambda self: self.view("static"), doc="embedded-particle flags (n,)")
    u = property(lambda self: self.view("u"), doc="velocities (n, 3) [m/s]")
    J = property(lambda self: self.view("J"), doc="velocity gradients (n, 3, 3) [1/s]")

    @property
    def n_static(self) -> int:
        """Number of static (embedded) particles."""
        return int(np.count_nonzero(self.static))

    # ------------------------------------------------------------------ add / remove
    def _grow(self, need: int) -> None:
        cap = self._cap
        while cap < need:
            cap *= 2
        if cap == self._cap:
            return
        for k, a in self._buf.items():
            b = np.zeros((cap, *a.shape[1:]), dtype=a.dtype)
            b[: self._n] = a[: self._n]
            self._buf[k] = b
        self._cap = cap

    def add(self, x, gamma, sigma, vol=None, static=False, circulation=None, origin=-1,
            born=-1) -> slice:
        """Append particles; returns the slice of their rows.

        Parameters
        ----------
        x, gamma : (k, 3) array
            Positions [m] and vector strengths [m^3/s].
        sigma : float or (k,) array
            Core sizes [m], > 0.
        vol : float or (k,) array, optional
            Volumes [m^3]; default (4/3) π σ³.
        static : bool or (k,) array
            Embedded particles (induce velocity; not moved, stretched or diffused).
        circulation : float or (k,) array, optional
            Scalar circulation [m^2/s]; default |Γ| / σ.
        origin : int or (k,) array of int
            Lattice surface that shed them (-1: none; the wake near field uses it).
        born : int
            Engine step that shed them (-1: not shed by a surface).
        """
        x = np.asarray(x, dtype=np.float64).reshape(-1, 3)
        k = x.shape[0]
        gamma = np.asarray(gamma, dtype=np.float64).reshape(-1, 3)
        if gamma.shape[0] != k:
            raise ValueError(f"gamma has {gamma.shape[0]} rows, x has {k}")
        sigma = np.broadcast_to(np.asarray(sigma, dtype=np.float64), (k,))
        if k and not np.all(sigma > 0.0):
            raise ValueError("particle core sizes sigma must be > 0")
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(gamma))):
            raise ValueError("particle positions and strengths must be finite")
        if self.max_particles is not None and self._n + k > self.max_particles:
            raise ParticleFieldFull(
                f"adding {k} particles to {self._n} exceeds max_particles = {self.max_particles}")
        self._grow(self._n + k)
        s = slice(self._n, self._n + k)
        b = self._buf
        b["x"][s] = x
        b["gamma"][s] = gamma
        b["sigma"][s] = sigma
        b["vol"][s] = 4.0 / 3.0 * np.pi * sigma ** 3 if vol is None else vol
        if circulation is None:
            b["circulation"][s] = np.linalg.norm(gamma, axis=1) / sigma
        else:
            b["circulation"][s] = circulation
        b["static"][s] = static
        b["origin"][s] = origin
        b["born"][s] = born
        for name in ("u", "J", "dxdt_s", "dgdt_s", "dsdt_s", "sfs_E", "sfs_C", "sfs_num",
                     "sfs_den"):
            b[name][s] = 0.0
        self._n += k
        return s

    def remove(self, indices) -> None:
        """Remove particles by index (swap-remove: the last rows fill the holes)."""
        idx = np.unique(np.asarray(indices, dtype=np.int64).reshape(-1))
        if idx.size == 0:
            return
        if idx[0] < 0 or idx[-1] >= self._n:
            raise IndexError(f"particle index out of range [0, {self._n})")
        n_new = self._n - idx.size
        holes = idx[idx < n_new]
        tail = np.ones(self._n - n_new, dtype=bool)
        tail[idx[idx >= n_new] - n_new] = False
        fillers = np.arange(n_new, self._n)[tail]
        for a in self._buf.values():
            a[holes] = a[fillers]
        self._n = n_new

    def clear_static(self) -> None:
        """Remove every static (embedded) particle."""
        self.remove(np.flatnonzero(self.static))

    def clear(self) -> None:
        """Remove every particle (keeps the allocation)."""
        self._n = 0

    # ------------------------------------------------------------------ restart files
    def save(self, path) -> Path:
        """Write every column ``[:n]`` and ``meta`` to an ``.npz`` restart file."""
        path = Path(path)
        arrays = {f"col_{k}": a[: self._n] for k, a in self._buf.items()}
        meta_keys = np.array(sorted(self.meta), dtype=str)
        meta_vals = np.array([self.meta[k] for k in sorted(self.meta)], dtype=np.float64)
        np.savez(path, format=_FORMAT, n=self._n, max_particles=self.max_particles or -1,
                 meta_keys=meta_keys, meta_vals=meta_vals, **arrays)
        return path if path.suffix == ".npz" else path.with_name(path.name + ".npz")

    @classmethod
    def load(cls, path) -> ParticleField:
        """Read a restart file written by ``save``."""
        with np.load(Path(path), allow_pickle=False) as z:
            if int(z["format"]) != _FORMAT:
                raise ValueError(f"{path}: particle file format {int(z['format'])}, "
                                 f"expected {_FORMAT}")
            n = int(z["n"])
            mp = int(z["max_particles"])
            f = cls(capacity=max(n, 1), max_particles=None if mp < 0 else mp)
            for k in _COLUMNS:
                if f"col_{k}" in z:  # files written before a column existed keep its default
                    f._buf[k][:n] = z[f"col_{k}"]
                elif k in _DEFAULTS:
                    f._buf[k][:n] = _DEFAULTS[k]
            f._n = n
            f.meta = {str(k): float(v) for k, v in zip(z["meta_keys"], z["meta_vals"], strict=True)}
        return f

    def copy(self) -> ParticleField:
        """Deep copy (same capacity)."""
        f = ParticleField(self._cap, self.max_particles)
        for k, a in self._buf.items():
            f._buf[k][:] = a
        f._n = self._n
        f.meta = dict(self.meta)
        return f

    def checkpoint(self) -> dict:
        """A deep copy of the field as plain data (picklable): ``{"n", "capacity",
        "max_particles", "meta", "columns": {name: rows [:n]}}``; :meth:`restore` continues
        bit-for-bit (rows beyond ``n`` are never read, so they are not kept)."""
        return {"n": self._n, "capacity": self._cap, "max_particles": self.max_particles,
                "meta": dict(self.meta),
                "columns": {k: a[: self._n].copy() for k, a in self._buf.items()}}

    def restore(self, state: dict) -> None:
        """Set this field (in place: views and references to the object stay valid, views of
        columns must be taken again) to a state of :meth:`checkpoint`."""
        n = int(state["n"])
        cap = max(int(state["capacity"]), n, 1)
        self._buf = {k: np.zeros((cap, *shape), dtype=dt) for k, (shape, dt) in _COLUMNS.items()}
        for k, a in state["columns"].items():
            self._buf[k][:n] = a
        for k, v in _DEFAULTS.items():
            if k not in state["columns"]:
                self._buf[k][:n] = v
        self._cap, self._n = cap, n
        self.max_particles = state["max_particles"]
        self.meta = dict(state["meta"])

    def as_rows(self) -> np.ndarray:
        """(n, 7) array x, y, z, Γx, Γy, Γz, σ (the ``aero/particles`` signal layout)."""
        return np.concatenate([self.x, self.gamma, self.sigma[:, None]], axis=1)
