"""``remote``: an external solver over Zenoh, request/reply per tick with a deadline.

:mod:`.protocol` holds the wire protocol (shared with the peer SDK ``vortexhub.remote``),
:mod:`.plugin` the bus-side stand-in of a peer. Reference: ``docs/remote.md``.
"""
