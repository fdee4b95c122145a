"""Viscous vortex particle method: kernels, direct sum, particle field, equations, solver."""
