"""Plugins: bus participants and observers, each bringing one foreign SDK onto the bus.

What lives here: one package per plugin ``use:`` name (``jsbsim``, ``fmu``, ``mcap``,
``replay``, ``vtk``, ``prescribed``, ``monitors``): its pydantic ``Config``, its declared
signals and its lifecycle. The plugins are the only place where the bus (``vortexhub.core.bus``)
and the adapters (``vortexhub.adapters``) meet.

May import: ``vortexhub.core`` (the bus, config models, kinematics ...), at most one SDK per
plugin, imported lazily (in ``setup`` or the first call, so that ``vortexhub plugins`` and
``check`` do not load it) and preferably through its adapter; other plugins' modules only within
the same plugin package. Never the top-level modules (``vortexhub.cli``, ``runner``, ``replay``,
``simulation``, ``from vortexhub import ...``): a plugin gets what it needs through the
``Plugin`` protocol. Checked by ``tests/contract/test_layering.py``.
"""
