"""vortexhub: unsteady mixed-fidelity aerodynamics (VPM wake) as a co-simulation hub."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("vortexhub")
except PackageNotFoundError:  # pragma: no cover - running from a bare checkout
    __version__ = "0.0.0"
