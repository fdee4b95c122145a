"""The aero engine: the bus participant ``engine`` (plugin ``aero``) coupling surfaces and VPM.

What lives here: ``AeroEngine`` (``node``), the coupling of the lifting surfaces with the
particle wake (``surfaces``), the signals it declares (``signals``) and the figures it reports
(``outputs``).

May import: the bus (it implements the ``Plugin`` protocol), the config models and every other
``vortexhub.core`` room; numpy. Never ``vortexhub.plugins``, ``vortexhub.adapters`` or the
top-level ``vortexhub`` modules: what it needs from other participants comes through declared
signals.
"""
