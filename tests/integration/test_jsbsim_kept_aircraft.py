"""The aircraft XML the jsbsim plugin generates stays in the run folder (issue 17 item 5).

Reference: plain JSBSim (``jsbsim.FGFDMExec`` on the kept folder, no vortexhub code) loads it
and holds the run's mass [kg] (1 kg in configs/freefall.yaml; JSBSim's own weight -> mass
constant, 1e-6 relative).
"""

import pytest

import vortexhub

jsbsim = pytest.importorskip("jsbsim")


def test_the_generated_aircraft_is_kept_and_plain_jsbsim_loads_it(tmp_path):
    run = tmp_path / "run"
    assert vortexhub.run("freefall", ["run.steps=10"], out=run).exit_code == 0
    root = run / "jsbsim" / "fdm"  # jsbsim/<plugin name>: a JSBSim root folder
    xml = root / "aircraft" / "vortexhub_body" / "vortexhub_body.xml"
    assert xml.is_file() and "<mass_balance>" in xml.read_text()
    fdm = jsbsim.FGFDMExec(str(root))
    fdm.set_debug_level(0)
    assert fdm.load_model("vortexhub_body")
    assert fdm["inertia/mass-slugs"] * 14.593902937206364 == pytest.approx(1.0, rel=1e-6)
