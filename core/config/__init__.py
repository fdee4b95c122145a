"""vortexhub."""
