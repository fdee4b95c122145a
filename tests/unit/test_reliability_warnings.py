"""Absurd but valid settings are warned about at check (issue 18, item 1): time step against
chord travel, lattice size, particle budget against memory and against the wake shed.

References: the swept wing (49.7 m/s, chord 0.4978 m, 100 spanwise elements, p_per_step 1,
40 steps) and the arithmetic in each message; the packaged scenarios give no such warning.
"""

from __future__ import annotations

import pytest

from vortexhub.core.config import load_scenario
from vortexhub.core.config.loader import packaged_scenarios
from vortexhub.core.config.warnings import scenario_warnings


def warnings_of(*overrides: str) -> list[str]:
    return scenario_warnings(load_scenario("swept_wing", list(overrides)))


@pytest.mark.parametrize("dt, chords", [("10", "998"), ("0.02", "2")])
def test_time_step_against_chord_travel(dt, chords):
    (line,) = warnings_of(f"run.dt={dt}")
    assert line.startswith(f"swept_wing.yaml: engine.vehicle.surfaces.wing: travels {chords} "
                           f"mean chords per step (49.7 m/s x dt {dt} s, chord 0.4978 m)")
    assert warnings_of("run.dt=0.01") == []  # 0.998 chord: just under the limit


@pytest.mark.parametrize("n, gb", [(2_000_000, "3.2e+04"), (30_000, "7.2")])
def test_element_counts(n, gb):
    lines = warnings_of(f"engine.vehicle.surfaces.wing.n_span={n}")
    assert (f"swept_wing.yaml: engine.vehicle.surfaces.wing: {n:,} lattice elements (n_span x "
            f"n_chord); the dense solve holds {gb} GB") in lines[0]


def test_particle_budget_against_memory_and_against_the_wake():
    (line,) = warnings_of("engine.vpm.max_particles=1000000000")
    assert line.startswith("swept_wing.yaml: engine.vpm.max_particles: 1,000,000,000 particles "
                           "take about 600 GB at full size")
    (line,) = warnings_of("engine.vpm.max_particles=1000")
    assert line.startswith("swept_wing.yaml: engine.vpm.max_particles: the wings shed at least "
                           "101 particles per step, 4,040 over 40 steps")
    assert warnings_of("engine.vpm.max_particles=1000", "engine.wake.max_length=1.0") == []


def test_no_packaged_scenario_is_warned_about():
    for name in packaged_scenarios():
        assert scenario_warnings(load_scenario(name)) == [], name
