"""A scenario flies an existing JSBSim aircraft folder through the jsbsim plugin (issue 17).

Aircraft: the SGS 2-33 glider shipped with the ``jsbsim`` package. References: its mass from
its own file (970 lbf, JSBSim's weight -> mass constant: 439.985 kg, 1e-6); with its own
aerodynamics it glides (descends, airspeed stays within 20 % of the start over 1 s); the copy
JSBSim flew stays in the run folder; a ``mass:`` beside ``aircraft:`` and a missing folder are
config errors naming the key.
"""

from pathlib import Path

import pytest

import vortexhub
import vortexhub.replay
from vortexhub.core.config import ConfigError, load_scenario

jsbsim = pytest.importorskip("jsbsim")
SGS233 = Path(jsbsim.get_default_root_dir()) / "aircraft" / "sgs233"


def _scenario(tmp_path, aircraft: str, extra: str = "") -> Path:
    path = tmp_path / "glider.yaml"
    path.write_text(f"""
case: sgs233
run: {{name: sgs233, dt: 0.01, steps: 100}}
plugins:
  log: {{use: mcap}}
  fdm:
    use: jsbsim
    config:
      aircraft: {aircraft}
      initial: {{altitude: 1000.0, airspeed: 25.0, alpha: 0.05, gamma: -0.05}}
{extra}""")
    return path


def test_an_existing_aircraft_glides_with_its_own_aerodynamics(tmp_path):
    scenario = _scenario(tmp_path, f"{{folder: {SGS233}, aero: true}}")
    res = vortexhub.run(scenario, out=tmp_path / "run")
    assert res.exit_code == 0
    rec = vortexhub.replay.open(tmp_path / "run" / "run.mcap")
    assert rec.summary["figures"]["fdm_mass_kg"] == pytest.approx(439.98459, rel=1e-6)
    alt, vt = rec["fdm/alt"].values, rec["fdm/airspeed"].values
    assert alt[-1] < alt[0] and abs(vt[-1] / vt[0] - 1) < 0.2
    assert "/tf" in {c.topic for c in rec.channels}
    kept = tmp_path / "run" / "jsbsim" / "fdm" / "aircraft" / "sgs233" / "sgs233.xml"
    assert 'name="vh_force"' in kept.read_text()


def test_mass_beside_an_aircraft_and_a_missing_folder_are_config_errors(tmp_path):
    scenario = _scenario(tmp_path, f"{{folder: {SGS233}}}", "      mass: {mass: 1.0, "
                         "principal: [1, 1, 1]}")
    with pytest.raises(ConfigError, match="an existing aircraft has its own mass"):
        load_scenario(scenario)
    with pytest.raises(ConfigError, match="no such aircraft folder 'nowhere/x'"):
        load_scenario(_scenario(tmp_path, "{folder: nowhere/x}"))
