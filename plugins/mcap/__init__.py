"""MCAP logger of every bus signal, the particle field and the vehicle (Foxglove-readable)."""
