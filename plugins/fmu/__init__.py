"""The fmu plugin: FMI 2 and FMI 3 co-simulation FMUs on the bus."""
