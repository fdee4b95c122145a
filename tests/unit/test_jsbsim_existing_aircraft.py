"""An existing JSBSim aircraft flown under the bus loads (issue 17 item 5, adapter level).

Aircraft: the SGS 2-33 glider shipped with the ``jsbsim`` package (``aircraft/sgs233``: empty
weight 610 lbf at x = 103.2 in plus two 180 lbf point masses at x = 43 and 85 in).

References:
- mass 970 lbf and CG x = (610 * 103.2 + 180 * 43 + 180 * 85) / 970 = 88.6515 in, by hand;
- with its aerodynamics switched off and the loads the bus sets = its weight upward at the CG,
  it holds its velocity (1e-6 m/s over 1 s; g of the flat Earth at 1000 m); with zero loads
  it falls as g t^2 / 2 (JSBSim's integrators: 1e-3 relative);
- with its aerodynamics kept, the same hover force gives a different motion (its own lift and
  drag act as well).
"""

from pathlib import Path

import numpy as np
import pytest

jsbsim = pytest.importorskip("jsbsim")

from vortexhub.adapters.jsbsim import JSBSimBody  # noqa: E402
from vortexhub.adapters.jsbsim_aircraft import (  # noqa: E402
    FLAT_RADIUS_FT,
    ExistingAircraft,
    Units,
    prepare_aircraft,
)
from vortexhub.adapters.jsbsim_state import InitialState  # noqa: E402

SGS233 = Path(jsbsim.get_default_root_dir()) / "aircraft" / "sgs233"
IC = InitialState(altitude=1000.0, euler=(0.0, 0.0, 0.0), v_B=(30.0, 0.0, 0.0))
M_KG = 970 / Units.JSBSIM_SLUG_TO_LB * Units.KG_PER_SLUG
R_M = FLAT_RADIUS_FT * Units.M_PER_FT
G_1000 = Units.G0 * (R_M / (R_M + 1000.0)) ** 2  # the flat Earth's gravity at 1000 m


def _fly(aircraft, force_B, tmp_path, seconds=1.0):
    body = JSBSimBody(aircraft, dt=0.01, workdir=tmp_path)
    try:
        s = body.initialize(IC)
        for _ in range(round(seconds / 0.01)):
            body.set_loads(force_B, np.zeros(3))
            s = body.step()
        return body.cg_B, body.mass_properties()[0], s
    finally:
        body.close()


def test_mass_and_cg_of_the_aircraft_itself(tmp_path):
    cg_B, m, _ = _fly(ExistingAircraft(SGS233, aero=False, reference="AERORP"), np.zeros(3),
                      tmp_path, seconds=0.01)
    assert m == pytest.approx(M_KG, rel=1e-9)
    cg_x_in = (610 * 103.2 + 180 * 43 + 180 * 85) / 970
    assert cg_B[0] == pytest.approx((103.2 - cg_x_in) * Units.M_PER_IN, rel=1e-9)  # ahead


def test_aero_off_the_bus_loads_alone_move_it(tmp_path):
    hover = np.array([0.0, 0.0, -M_KG * G_1000])
    cg_B, _, s = _fly(ExistingAircraft(SGS233, aero=False), hover, tmp_path / "a")
    assert np.abs(cg_B).max() < 1e-12  # reference: CG, the CG with the point masses
    np.testing.assert_allclose(s.v_N, [30.0, 0.0, 0.0], atol=1e-6)
    _, _, s = _fly(ExistingAircraft(SGS233, aero=False), np.zeros(3), tmp_path / "b")
    assert s.position_N[2] == pytest.approx(0.5 * G_1000 * 1.0**2, rel=1e-3)


def test_aero_kept_adds_its_own_loads(tmp_path):
    hover = np.array([0.0, 0.0, -M_KG * G_1000])
    _, _, s = _fly(ExistingAircraft(SGS233, aero=True), hover, tmp_path)
    assert np.abs(s.v_N - [30.0, 0.0, 0.0]).max() > 0.1


def test_the_prepared_copy_is_what_plain_jsbsim_flies(tmp_path):
    ref = prepare_aircraft(ExistingAircraft(SGS233, aero=False, reference="AERORP"), tmp_path,
                           "flat")
    assert ref == pytest.approx((103.2, 0.0, 0.0))
    text = (tmp_path / "aircraft" / "sgs233" / "sgs233.xml").read_text()
    assert 'name="vh_force"' in text and "flat-nonrotating" in text
    assert "<function" not in text.split("<aerodynamics>")[1]  # aerodynamics emptied
    fdm = jsbsim.FGFDMExec(str(tmp_path))
    fdm.set_debug_level(0)
    assert fdm.load_model("sgs233")


def test_bad_folders_and_references_are_named(tmp_path):
    with pytest.raises(ValueError, match=r"no nothere\.xml"):
        prepare_aircraft(ExistingAircraft(tmp_path / "nothere"), tmp_path, "flat")
    with pytest.raises(ValueError, match="reference 'NOSE': expected one of CG, AERORP"):
        prepare_aircraft(ExistingAircraft(SGS233, reference="NOSE"), tmp_path, "flat")
