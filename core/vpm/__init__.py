"""Viscous vortex particle method: kernels, direct sum, particle field, equations, solver.

What lives here: the regularised kernels (``kernels``), the direct sum and its float32 rows
(``direct``, ``_single``), the one evaluator choice (``evaluate``) between it and the FMM
(``fast/``), the particle field (``field``), the VPM equations, viscous schemes and time
integration (``equations``, ``viscous``, ``solver``) and initial fields (``init_fields``).

May import: numpy, numba (and its llvmlite), scipy and the config models; never the bus,
``vortexhub.plugins``, ``vortexhub.adapters``, the top-level ``vortexhub`` modules or
``fmm3dpy`` (the FMM3D reference lives in ``benchmarks/``).
"""
