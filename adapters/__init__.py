"""Adapters: thin wrappers of foreign SDKs and file formats, knowing nothing of the bus.

What lives here: one module per foreign API or format, speaking it in its own terms and handing
back plain values (numpy arrays in SI units and our frames, dataclasses, dicts): ``jsbsim``,
``jsbsim_aircraft`` and ``jsbsim_state`` (JSBSim's ``FGFDMExec`` and its aircraft XML), ``fmi``
(FMI 2/3 FMUs through ``fmpy``), ``mcap``, ``mcap_codec`` and ``mcap_recording`` (the run log:
file, message layouts, reading API), ``vtk`` (ParaView files through ``pyevtk``).

May import: its SDK, numpy, the standard library, other adapters, and ``vortexhub.core``
outside the bus (``core.kinematics.frames``). Never ``vortexhub.core.bus`` (no signals, plugins
or statuses: what a bus value means is passed in as plain values), never ``vortexhub.plugins``
and never the top-level modules (``vortexhub.cli``, ``runner``, ``replay``, ``simulation``).
The users are the plugins (and ``vortexhub.replay``); ``tests/contract/test_layering.py``
checks these rules.
"""
