"""Kinematics: frames and rotations, time functions, tilting systems, the vehicle's motion.

What lives here: DCMs, quaternions and Euler angles (``frames``), the time-function models of
maneuvers (``timefunc``), tilting surface systems (``systems``) and the vehicle state
(``vehicle``), with SI units and the frames of docs/design.md.

May import: numpy, pydantic (the time-function models) and the standard library; never the bus,
``vortexhub.plugins``, ``vortexhub.adapters`` or the top-level ``vortexhub`` modules.
"""
