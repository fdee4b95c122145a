"""Mass properties of a vehicle: mass, CG and inertia tensor, given directly or from components.

In a vehicle YAML (``mass:`` block), either directly::

    mass:
      mass: 2.5                        # [kg]
      cg_B: [0.0, 0.0, 0.0]            # [m] CG relative to the body reference point, in B
      inertia_B: [[0.20, 0, -0.01], [0, 0.30, 0], [-0.01, 0, 0.45]]   # [kg m^2] about the CG

or with principal moments and products of inertia instead of ``inertia_B``::

      principal: [0.20, 0.30, 0.45]    # Ixx, Iyy, Izz [kg m^2]
      products: [0.0, 0.01, 0.0]       # Ixy, Ixz, Iyz = ∫xy dm, ∫xz dm, ∫yz dm [kg m^2]

or computed from components (point masses and solid boxes, positions in B)::

    mass:
      components:
        - {type: point, mass: 0.5, position_B: [0.3, 0, 0]}
        - {type: box, mass: 2.0, center_B: [0, 0, 0], size: [0.1, 1.5, 0.02]}

Convention: the tensor is ``J = ∫ (|r|^2 1 - r r^T) dm`` about the CG in body axes (x forward,
y right, z down), so its off-diagonal elements are minus the products of inertia:
``J = [[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]]`` (Etkin's convention).

After validation every model holds the resolved ``mass``, ``cg_B`` and ``inertia_B``, whichever
form was given.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field, ValidationError, model_validator

from vortexhub.core.config.base import StrictModel

__all__ = ["BoxMass", "MassComponent", "MassProperties", "PointMass", "inertia_tensor"]

Vec3 = tuple[float, float, float]
Mat3 = tuple[Vec3, Vec3, Vec3]


def inertia_tensor(principal, products=(0.0, 0.0, 0.0)) -> np.ndarray:
    """The tensor ``J`` [kg m^2] from ``(Ixx, Iyy, Izz)`` and ``(Ixy, Ixz, Iyz)`` (∫xy dm ...)."""
    ixx, iyy, izz = (float(v) for v in principal)
    ixy, ixz, iyz = (float(v) for v in products)
    return np.array([[ixx, -ixy, -ixz], [-ixy, iyy, -iyz], [-ixz, -iyz, izz]])


def _parallel_axis(mass: float, r: np.ndarray) -> np.ndarray:
    """Inertia of a point mass ``mass`` [kg] at ``r`` [m] about the origin [kg m^2]."""
    return mass * (float(r @ r) * np.eye(3) - np.outer(r, r))


class PointMass(StrictModel):
    """A point mass (optionally with its own inertia about its centre).

    Parameters
    ----------
    mass : float
        [kg], > 0.
    position_B : (3,) float
        Position relative to the body reference point, in B [m].
    inertia_B : (3, 3) float, optional
        Own inertia about its centre, body axes [kg m^2] (default 0).
    """

    type: Literal["point"] = "point"
    mass: float = Field(gt=0)
    position_B: Vec3
    inertia_B: Mat3 | None = None

    def centre(self) -> np.ndarray:
        """Centre of mass in B [m]."""
        return np.asarray(self.position_B, dtype=float)

    def own_inertia(self) -> np.ndarray:
        """Inertia about its own centre [kg m^2]."""
        return np.zeros((3, 3)) if self.inertia_B is None else np.asarray(self.inertia_B, float)


class BoxMass(StrictModel):
    """A solid homogeneous box aligned with the body axes.

    Parameters
    ----------
    mass : float
        [kg], > 0.
    center_B : (3,) float
        Centre in B [m].
    size : (3,) float
        Edge lengths along x, y, z [m], >= 0.
    """

    type: Literal["box"] = "box"
    mass: float = Field(gt=0)
    center_B: Vec3
    size: tuple[Annotated[float, Field(ge=0)], Annotated[float, Field(ge=0)],
                Annotated[float, Field(ge=0)]]

    def centre(self) -> np.ndarray:
        """Centre of mass in B [m]."""
        return np.asarray(self.center_B, dtype=float)

    def own_inertia(self) -> np.ndarray:
        """``m/12 (b^2 + c^2)`` etc. about its centre [kg m^2]."""
        a, b, c = self.size
        return self.mass / 12.0 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])


MassComponent = Annotated[PointMass | BoxMass, Field(discriminator="type")]


class MassProperties(StrictModel):
    """Mass, CG and inertia of a rigid vehicle (see the module docstring for the forms).

    Parameters
    ----------
    mass : float, optional
        Total mass [kg], > 0 (required unless ``components`` is given).
    cg_B : (3,) float
        CG relative to the body reference point, in B [m] (default: at the reference point).
    inertia_B : (3, 3) float, optional
        Inertia tensor about the CG in body axes [kg m^2], symmetric positive definite.
    principal : (3,) float, optional
        ``Ixx, Iyy, Izz`` [kg m^2] (instead of ``inertia_B``).
    products : (3,) float, optional
        ``Ixy, Ixz, Iyz`` = ``∫xy dm, ∫xz dm, ∫yz dm`` [kg m^2] (with ``principal``).
    components : list, optional
        Point masses and boxes; then ``mass``, ``cg_B`` and ``inertia_B`` are computed and must
        not be given.
    """

    mass: float | None = Field(None, gt=0)
    cg_B: Vec3 | None = None
    inertia_B: Mat3 | None = None
    principal: Vec3 | None = None
    products: Vec3 | None = None
    components: list[MassComponent] | None = None

    @model_validator(mode="wrap")
    @classmethod
    def _inertia_too(cls, data: Any, handler: Any) -> Any:
        """A field's problem (``mass: -1``) hides the inertia check that runs after the
        fields; run it on the raw values then, so that both are reported at once."""
        try:
            return handler(data)
        except ValidationError as exc:
            why = _raw_inertia_problem(data)
            if why is None:
                raise
            extra = {"type": "value_error", "loc": (), "input": data,
                     "ctx": {"error": ValueError(why)}}
            raise ValidationError.from_exception_data(exc.title, [*exc.errors(), extra]) \
                from None

    @model_validator(mode="after")
    def _resolve(self) -> MassProperties:
        if self.components is not None:
            given = [k for k in ("mass", "cg_B", "inertia_B", "principal", "products")
                     if getattr(self, k) is not None]
            if given:
                raise ValueError(f"give either 'components' or {', '.join(given)}, not both "
                                 "(the components define mass, CG and inertia)")
            if not self.components:
                raise ValueError("'components' is empty: give at least one point or box")
            m = sum(c.mass for c in self.components)
            cg = sum(c.mass * c.centre() for c in self.components) / m
            J = sum(c.own_inertia() + _parallel_axis(c.mass, c.centre() - cg)
                    for c in self.components)
            object.__setattr__(self, "mass", float(m))
            object.__setattr__(self, "cg_B", tuple(float(v) for v in cg))
            object.__setattr__(self, "inertia_B", _as_mat3(J))
            return self
        if self.mass is None:
            raise ValueError("'mass' [kg] is required (or give 'components')")
        if self.inertia_B is not None and (self.principal is not None
                                           or self.products is not None):
            raise ValueError("give either 'inertia_B' or 'principal' (+ 'products'), not both")
        if self.inertia_B is None:
            if self.principal is None:
                raise ValueError("give the inertia: 'inertia_B' (3x3) or 'principal' "
                                 "[Ixx, Iyy, Izz] (+ 'products' [Ixy, Ixz, Iyz]) [kg m^2]")
            J = inertia_tensor(self.principal, self.products or (0.0, 0.0, 0.0))
            object.__setattr__(self, "inertia_B", _as_mat3(J))
        elif self.products is not None:
            raise ValueError("'products' goes with 'principal', not with 'inertia_B'")
        if self.cg_B is None:
            object.__setattr__(self, "cg_B", (0.0, 0.0, 0.0))
        _check_tensor(np.asarray(self.inertia_B, dtype=float))
        return self

    def tensor(self) -> np.ndarray:
        """Inertia tensor about the CG in B [kg m^2], shape (3, 3)."""
        return np.asarray(self.inertia_B, dtype=float)

    def cg(self) -> np.ndarray:
        """CG relative to the reference point, in B [m], shape (3,)."""
        return np.asarray(self.cg_B, dtype=float)


def _raw_inertia_problem(data: Any) -> str | None:
    """What :func:`_check_tensor` says of the raw ``principal``/``products`` or ``inertia_B``
    (None if they are fine or not numbers at all: then their own field reports them)."""
    if not isinstance(data, dict):
        return None
    try:
        if data.get("inertia_B") is not None:
            J = np.asarray(data["inertia_B"], dtype=float).reshape(3, 3)
        elif data.get("principal") is not None:
            J = np.asarray(inertia_tensor(np.asarray(data["principal"], dtype=float),
                                          np.asarray(data.get("products") or (0.0, 0.0, 0.0),
                                                     dtype=float)), dtype=float)
        else:
            return None
    except (TypeError, ValueError, IndexError):
        return None
    if not np.all(np.isfinite(J)):
        return None  # the field itself says so
    try:
        _check_tensor(J)
    except ValueError as exc:
        return str(exc)
    return None


def _as_mat3(J: np.ndarray) -> Mat3:
    return tuple(tuple(float(v) for v in row) for row in J)  # type: ignore[return-value]


def _check_tensor(J: np.ndarray) -> None:
    if not np.all(np.isfinite(J)):
        raise ValueError("inertia_B: every element must be a finite number [kg m^2]")
    scale = float(np.abs(J).max()) or 1.0
    if np.abs(J - J.T).max() > 1e-12 * scale:
        raise ValueError(f"inertia_B must be symmetric (got {J.tolist()})")
    eig = np.linalg.eigvalsh(J)
    if eig.min() <= 0:
        raise ValueError(f"inertia_B must be positive definite (principal moments "
                         f"{eig.tolist()} [kg m^2])")
    a, b, c = sorted(eig)
    if a + b < c * (1.0 - 1e-9):
        raise ValueError(f"inertia_B breaks the triangle inequality of a rigid body: principal "
                         f"moments {eig.tolist()} [kg m^2] (the two smallest must sum to at "
                         "least the largest)")
