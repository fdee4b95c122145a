"""Typed scenario configs: YAML loading, includes, overrides, validation with precise messages."""

from vortexhub.core.config.base import FrozenStrictModel, StrictModel
from vortexhub.core.config.errors import ConfigError, ConfigProblem
from vortexhub.core.config.loader import find_scenario, load_scenario, packaged_scenarios
from vortexhub.core.config.model import PluginEntry, Scenario
from vortexhub.core.config.scenario import (
    ConnectionSettings,
    PluginSettings,
    RunSettings,
    ScenarioSettings,
)

__all__ = ["ConfigError", "ConfigProblem", "ConnectionSettings", "FrozenStrictModel",
           "PluginEntry", "PluginSettings", "RunSettings", "Scenario", "ScenarioSettings",
           "StrictModel", "find_scenario", "load_scenario", "packaged_scenarios"]
