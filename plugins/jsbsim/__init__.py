"""The jsbsim plugin: free-flight 6-DOF dynamics (JSBSim) driven by the loads on the bus.

SDK: ``jsbsim``, only through ``vortexhub.adapters.jsbsim`` (imported in ``setup``). Rules of the
room: ``vortexhub.plugins``.
"""
