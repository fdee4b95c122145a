"""The prescribed-maneuver plugin: vehicle state and tilt angles from functions of time."""
