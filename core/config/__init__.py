"""Typed scenario configs: YAML loading, includes, overrides, validation with precise messages."""

from vortexhub.core.config.errors import ConfigError, ConfigProblem
from vortexhub.core.config.loader import find_scenario, load_scenario, packaged_scenarios
from vortexhub.core.config.model import PluginEntry, Scenario
from vortexhub.core.config.scenario import (
    ConnectionSettings,
    OutputSettings,
    PluginSettings,
    RunSettings,
    ScenarioSettings,
    StrictModel,
)

__all__ = ["ConfigError", "ConfigProblem", "ConnectionSettings", "OutputSettings", "PluginEntry",
           "PluginSettings", "RunSettings", "Scenario", "ScenarioSettings", "StrictModel",
           "find_scenario", "load_scenario", "packaged_scenarios"]
