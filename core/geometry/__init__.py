"""Geometry of lifting surfaces: wing planforms, spanwise spacing, airfoil polars.

What lives here: the wing description turned into sections and panels (``wing``; planforms
by stations and the elliptic one in ``sections``), spacing
rules (``spacing``) and airfoil polars from a CSV table or from ``neuralfoil`` (``airfoil``).

May import: numpy, the standard library and ``neuralfoil`` (lazily, only when a polar asks for
it); never the bus, ``vortexhub.plugins``, ``vortexhub.adapters`` or the top-level ``vortexhub``
modules.
"""
