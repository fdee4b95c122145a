"""The replay plugin: recorded signals from an MCAP log put back on the bus.

SDK: ``mcap``, through ``vortexhub.adapters.mcap_recording`` (imported when the config is
validated). Rules of the room: ``vortexhub.plugins``.
"""
