"""Packaged scenario files (``vortexhub run NAME`` looks here): YAML and data, no code."""
