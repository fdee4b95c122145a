"""``vortexhub run glider_freeflight``: the aero engine and JSBSim in a closed loop.

The glider of ``configs/vehicles/glider.yaml`` (wing + horizontal tail, statically stable) is
released at the trim found with the engine in a prescribed steady state (see the scenario's
comments) and flown by JSBSim under the engine's loads. Reference: in a steady glide without
thrust the forces balance along and across the path, so the glide angle is exactly
atan(D / L) = atan(CD / CL) of the loads; the issue asks for agreement within 5 %. The glide
must also be steady (small spread of gamma over the averaging window) and near the release.
"""

import pytest

from vortexhub.runner import run

pytestmark = pytest.mark.validation


@pytest.fixture(scope="module")
def glide(tmp_path_factory):
    return run("glider_freeflight", overrides=["plugins.log.enabled=false"],
               out=tmp_path_factory.mktemp("glider"))


def test_glide_angle_matches_atan_CD_over_CL(glide):
    fig = glide.summary["figures"]
    assert glide.summary["status"] == "OK", glide.summary["reason"]
    assert abs(fig["glide_angle_rel_diff"]) < 0.05
    assert 0.0 < fig["glide_angle_deg"] < 10.0  # a glider descends, gently
    assert fig["glide_angle_std_rad"] < 0.01  # steady over the window


def test_glide_figures_are_reported(glide):
    fig = glide.summary["figures"]
    for key in ("glide_airspeed_mps", "glide_CL", "glide_CD", "glide_alpha_deg",
                "glide_angle_from_CD_CL_deg"):
        assert key in fig
    assert 0.1 < fig["glide_CL"] < 1.2
    assert 5.0 < fig["glide_airspeed_mps"] < 30.0
