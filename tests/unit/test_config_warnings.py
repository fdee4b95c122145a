"""Check-time warnings for output rates set for a writer that is not there, and the removed
homes of settings (``run.output``, ``vpm.freestream_N``, the logger's ``particles_every``)."""

import pytest

from vortexhub.core.config import ConfigError, load_scenario, packaged_scenarios
from vortexhub.core.config.warnings import scenario_warnings

RING = """
run: {dt: 0.01, steps: 2}
engine:
  particles_every: 5
  initial_field:
    - {type: ring, radius: 1.0, core_radius: 0.1, circulation: 1.0, n_azimuth: 16}
"""


def _load(tmp_path, text, overrides=()):
    path = tmp_path / "s.yaml"
    path.write_text(text)
    return load_scenario(path, overrides)


@pytest.mark.parametrize("name", list(packaged_scenarios()))
def test_packaged_scenarios_warn_of_nothing(name):
    assert scenario_warnings(load_scenario(name)) == []


def test_particle_rate_without_a_reader_is_named(tmp_path):
    assert scenario_warnings(_load(tmp_path, RING)) == []  # the default logger records them
    for override in ("plugins.log.enabled=false", "plugins.log.config.exclude=[aero/*]"):
        (warning,) = scenario_warnings(_load(tmp_path, RING, [override]))
        assert warning.startswith("s.yaml: engine.particles_every: no plugin records")
    text = RING + "plugins:\n  log: {enabled: false}\n  vtk: {use: vtk}\n"
    assert scenario_warnings(_load(tmp_path, text)) == []  # the vtk writer does
    # the default rate, not set: nothing to say
    no_rate = RING.replace("  particles_every: 5\n", "")
    assert scenario_warnings(_load(tmp_path, no_rate, ["plugins.log.enabled=false"])) == []


def test_vtk_writer_with_nothing_to_write_is_named(tmp_path):
    text = "run: {dt: 0.01, steps: 2}\nplugins:\n  vtk: {use: vtk, config: {every: 2}}\n"
    (warning,) = scenario_warnings(_load(tmp_path, text))
    assert warning.startswith("s.yaml: plugins.vtk: the vtk writer has nothing to write")


def test_removed_homes_say_where_the_setting_lives_now(tmp_path):
    with pytest.raises(ConfigError) as err:
        _load(tmp_path, "run: {dt: 0.01, steps: 2, output: {particles_every: 10}}\n")
    assert "s.yaml: run: run.output was removed: the particle field's rate is " \
           "engine.particles_every" in str(err.value)
    assert "vtk plugin's config.every" in str(err.value)
    with pytest.raises(ConfigError, match=r"engine.vpm: freestream_N is not a VPM setting: "
                                          r"give the freestream once, as engine.freestream_N"):
        _load(tmp_path, RING, ["engine.vpm.freestream_N=[1, 0, 0]"])
    with pytest.raises(ConfigError, match=r"plugins.log.config: particles_every is not a logger "
                                          r"setting: .*engine.particles_every"):
        _load(tmp_path, RING, ["plugins.log.config.particles_every=3"])


def test_a_rotor_turning_too_far_per_step_is_warned_about():
    """The DJI hover at 5400 rpm: 10 deg per step as packaged (no warning); dt = 2 ms turns
    it 64.8 deg per step (5400/60 rev/s * 360 deg * 0.002 s), which is warned about."""
    from vortexhub.core.config import load_scenario
    from vortexhub.core.config.warnings import scenario_warnings

    assert not [w for w in scenario_warnings(load_scenario("dji9443_hover")) if "rotor" in w]
    lines = scenario_warnings(load_scenario("dji9443_hover", ["run.dt=0.002"]))
    assert any("engine.vehicle.rotors.rotor" in w and "64.8 deg" in w for w in lines)


def test_the_rotor_step_warning_uses_the_engine_period_and_a_published_rpm():
    """The engine's own period multiplies its step (plugins.aero.period 2 on the DJI hover:
    20 deg, at the limit, then 21.6 deg with dt 1/(36 n) * 1.08); a prescribed plugin's rpm
    for the system wins over the vehicle file's (tiltwing: its schedule flies 1000 rpm, 18 deg
    per 3 ms step, while the vehicle file says 1400 rpm, which would be 25.2 deg)."""
    from vortexhub.core.config import load_scenario
    from vortexhub.core.config.warnings import scenario_warnings

    lines = scenario_warnings(load_scenario("dji9443_hover", [
        "plugins.aero.period=2", "run.dt=3.3333333333333335e-04"]))
    assert any("engine.vehicle.rotors.rotor" in w and "21.6 deg" in w for w in lines)
    assert not [w for w in scenario_warnings(load_scenario("tiltwing_transition"))
                if "deg per step" in w]
