"""Replay of recorded signals from an MCAP log onto the bus."""
