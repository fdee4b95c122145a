"""Observers that turn the bus into figures: aero coefficients and spanwise loads, wake rings.

No SDK beyond numpy; ``matplotlib`` lazily for the plots. Rules of the room:
``vortexhub.plugins``.
"""
