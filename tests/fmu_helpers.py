"""Helpers for the tests that drive shipped FMUs through ``adapters/fmi.py`` directly."""


def start(fmu, reals=None, ints=None):
    """Set up ``fmu`` at t = 0, set the given real and integer start values in initialization
    mode, and leave it (the model derives its initial state there)."""
    fmu.setup_experiment(0.0)
    fmu.enter_initialization_mode()
    if reals:
        fmu.set_real(list(reals), list(reals.values()))
    if ints:
        fmu.set_integer(list(ints), list(ints.values()))
    fmu.exit_initialization_mode()
