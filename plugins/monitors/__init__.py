"""Observers that turn the bus into figures: aero coefficients and spanwise loads, wake rings."""
