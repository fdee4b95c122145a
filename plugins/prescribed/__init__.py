"""The prescribed-maneuver plugin: vehicle state and tilt angles from functions of time.

No SDK: the time functions of ``vortexhub.core.kinematics.timefunc``. Rules of the room:
``vortexhub.plugins``.
"""
