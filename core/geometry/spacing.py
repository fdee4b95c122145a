"""Spanwise node distributions on [0, 1]: uniform, cosine and geometric expansion.

Every function returns ``n + 1`` increasing node positions ``s`` with ``s[0] = 0`` and
``s[-1] = 1`` for ``n`` elements. For a wing half, ``s = 0`` is the root and ``s = 1`` the tip.
"""

from __future__ import annotations

import numpy as np

__all__ = ["SPACINGS", "spacing_nodes"]

SPACINGS = ("uniform", "cosine", "geometric")


def uniform_nodes(n: int) -> np.ndarray:
    """``n`` equal elements."""
    return np.linspace(0.0, 1.0, n + 1)


def cosine_nodes(n: int) -> np.ndarray:
    """Half-cosine nodes ``s = sin(pi/2 * i/n)``: fine at ``s = 1`` (the tip), coarse at the root.

    On a full symmetric wing this is the classic full-cosine distribution
    ``y = b/2 * cos(theta)`` with equal ``theta`` steps.
    """
    return np.sin(0.5 * np.pi * np.linspace(0.0, 1.0, n + 1))


def geometric_nodes(n: int, ratio: float) -> np.ndarray:
    """Elements whose lengths change geometrically from the first to the last.

    Parameters
    ----------
    n : int
        Number of elements.
    ratio : float
        Length of the first element over the last (``s = 0`` end over ``s = 1`` end) [1].
        ``ratio > 1`` refines towards ``s = 1`` (the tip), as FLOWVLM's expansion ``r`` does.
    """
    if n == 1 or abs(ratio - 1.0) < 1e-12:
        return uniform_nodes(n)
    q = (1.0 / ratio) ** (1.0 / (n - 1))  # successive length ratio
    lengths = q ** np.arange(n)
    s = np.concatenate([[0.0], np.cumsum(lengths)])
    return s / s[-1]


def spacing_nodes(kind: str, n: int, ratio: float = 1.0) -> np.ndarray:
    """Nodes of ``n`` elements on [0, 1] for a spacing ``kind`` (see :data:`SPACINGS`).

    Raises
    ------
    ValueError
        For an unknown kind, ``n < 1`` or a non-positive ratio.
    """
    if n < 1:
        raise ValueError(f"need at least one element, got n={n}")
    if kind == "uniform":
        return uniform_nodes(n)
    if kind == "cosine":
        return cosine_nodes(n)
    if kind == "geometric":
        if ratio <= 0.0:
            raise ValueError(f"geometric spacing needs a positive expansion ratio, got {ratio}")
        return geometric_nodes(n, ratio)
    raise ValueError(f"unknown spacing {kind!r}; expected one of {', '.join(SPACINGS)}")
