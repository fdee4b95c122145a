"""The mcap observer: every bus signal, the particle field and the vehicle in ``run.mcap``.

SDK: ``mcap``, through ``vortexhub.adapters.mcap`` (file) and ``vortexhub.adapters.mcap_codec``
(message layouts, viewer frame); ``foxglove`` holds the Foxglove schemas. Rules of the room:
``vortexhub.plugins``.
"""
