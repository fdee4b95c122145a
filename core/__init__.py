"""The numerical core: bus, config models, kinematics, geometry, aerodynamics, VPM, engine.

What lives here: algorithms on arrays with units, the plugin bus and its protocol, the typed
config models, and the aero engine (the one bus participant that lives in core).

May import: numpy, numba (and its llvmlite), scipy and pydantic; the standard library; PyYAML in
``core.config`` (scenario files), ``neuralfoil`` lazily in ``core.geometry.airfoil`` (a polar
source) and ``threadpoolctl`` lazily in ``core.aero.lattice_solve`` (BLAS threads of the small
lattice solve). Never ``vortexhub.plugins``, ``vortexhub.adapters`` or the top-level modules
(``vortexhub.cli``, ``runner``, ``replay``, ``simulation``, ``from vortexhub import ...``), and
never ``fmm3dpy`` (a test/benchmark reference, ``benchmarks/fmm3d_reference.py``). Checked by
``tests/contract/test_layering.py``.
"""
