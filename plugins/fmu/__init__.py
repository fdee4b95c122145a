"""The fmu plugin: FMI 2 and FMI 3 co-simulation FMUs on the bus.

SDK: ``fmpy``, through ``vortexhub.adapters.fmi`` (and lazily in ``config`` and ``build`` to read
model descriptions and build the shipped test FMUs). Rules of the room: ``vortexhub.plugins``.
"""
