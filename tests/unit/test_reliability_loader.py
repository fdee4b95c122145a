"""Every problem of a plugin's config at once, each at its own key (issue 18, item 1).

A config check that lists several problems (the FMU plugin's, one ``key.path: message`` per
line) becomes one problem per key; a field error no longer hides the model's checks (the
loader validates again without the failing entries and keeps the new problems that cannot
follow from the pruning). References: the packaged ``glider_pitch_hold`` (the shipped PID
FMU, parameters kp, ki, kd, u_min, u_max, ...; inputs setpoint, measurement, enable).
"""

from __future__ import annotations

import pytest

from vortexhub.core.config import ConfigError, load_scenario

CTRL = "plugins.ctrl.config"


def problems(*overrides: str) -> list[tuple[str, str]]:
    with pytest.raises(ConfigError) as info:
        load_scenario("glider_pitch_hold", list(overrides))
    return [(p.path, p.message) for p in info.value.problems]


def test_a_field_error_and_the_fmu_checks_all_at_once():
    found = problems(f"{CTRL}.parameters.kp=.nan", f"{CTRL}.parameters.kq=1",
                     f"{CTRL}.inputs.bogus=x")
    assert [p for p, _ in found] == [f"{CTRL}.parameters.kp", f"{CTRL}.inputs.bogus",
                                     f"{CTRL}.parameters.kq"]
    assert found[0][1] == "expected true or false or a finite number or a list (got nan)"
    assert found[1][1].startswith("the FMU has no input 'bogus'; its inputs: setpoint, ")
    assert found[2][1].startswith("the FMU has no parameter 'kq' (did you mean 'kp'?)")


def test_several_fmu_problems_each_at_its_key():
    found = problems(f"{CTRL}.outputs.uu=x/y", f"{CTRL}.start_values.nope=1")
    assert sorted(p for p, _ in found) == [f"{CTRL}.outputs.uu", f"{CTRL}.start_values.nope"]


def test_pruning_adds_nothing_that_only_follows_from_it():
    """chord: .inf is pruned; the surface's 'missing chord' check that then fails is not
    reported (it is the same problem)."""
    with pytest.raises(ConfigError) as info:
        load_scenario("swept_wing", ["engine.vehicle.surfaces.wing.chord=.inf"])
    assert [str(p) for p in info.value.problems] == [
        "--set engine.vehicle.surfaces.wing.chord=.inf: engine.vehicle.surfaces.wing.chord: "
        "expected a finite number (got inf)"]
