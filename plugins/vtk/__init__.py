"""The vtk observer: particle field and lifting surfaces as ParaView (.vtu/.pvd) files.

SDK: ``pyevtk``, through ``vortexhub.adapters.vtk``. Rules of the room: ``vortexhub.plugins``.
"""
