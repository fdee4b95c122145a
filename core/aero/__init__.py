"""Lifting-surface aerodynamics: vortex lattice, Biot-Savart of segments, shedding, forces.

What lives here: the lattice of bound rings on a surface (``lattice``), its linear system
(``lattice_solve``: LU on one BLAS thread, factors reused), induced velocities of vortex
segments (``biot_savart``), wake shedding at trailing edges (``shedding``) and the loads on the
panels (``forces``), as numpy/numba/scipy functions of arrays in SI units.

May import: numpy, numba, scipy, threadpoolctl (``lattice_solve``) and other ``vortexhub.core``
rooms (geometry, kinematics); never the bus, ``vortexhub.plugins``, ``vortexhub.adapters`` or
the top-level ``vortexhub`` modules.
"""
