"""``vortexhub run freefall``: the packaged scenario through the runner, checked in closed form.

References: free fall from rest, drop = g t^2 / 2 with g JSBSim's gravitational acceleration
at the start altitude (1000 m on the flat non-rotating Earth: 9.80659 m/s^2), and the pure
pitch moment, q_dot = M / Iyy = 0.02 / 0.08 = 0.25 rad/s^2.

Tolerance of the drop, 1e-6 relative over 2 s: the integrator's known start-up offset is
-(dt / T)^2 = -2.5e-7 (Adams-Bashforth 2 for the position, first step with the initial
velocity), and g varies by 2 h / R = 1.3e-7 over the 19.6 m on the 1e9 ft sphere.
"""

import json

import numpy as np
import pytest

from vortexhub.runner import run


@pytest.fixture(scope="module")
def freefall(tmp_path_factory):
    """The packaged scenario, as `vortexhub run freefall` runs it (logger included)."""
    out = tmp_path_factory.mktemp("freefall")
    return run("freefall", out=out)


def test_freefall_drop_follows_g_t2_over_2(freefall):
    fig = freefall.summary["figures"]
    assert freefall.summary["status"] == "OK"
    assert fig["fdm_t_end_s"] == pytest.approx(2.0, abs=1e-9)
    assert fig["fdm_g_start_mps2"] == pytest.approx(9.80665 * (1 - 2 * 1000 / 3.048e8), rel=1e-9)
    assert abs(fig["freefall_drop_rel_error"]) < 1e-6
    drop = 0.5 * fig["fdm_g_start_mps2"] * 2.0**2
    assert fig["fdm_drop_m"] == pytest.approx(drop, rel=1e-6)
    assert json.loads((freefall.run_dir / "summary.json").read_text())["figures"] == fig


def test_pure_pitch_moment_gives_qdot_M_over_Iyy(freefall):
    fig = freefall.summary["figures"]
    assert fig["fdm_qdot_expected_radps2"] == pytest.approx(0.02 / 0.08, rel=1e-15)
    assert fig["fdm_qdot_mean_radps2"] == pytest.approx(0.25, rel=1e-9)
    assert abs(fig["fdm_pdot_mean_radps2"]) < 1e-12 and abs(fig["fdm_rdot_mean_radps2"]) < 1e-12
    assert np.isclose(fig["fdm_distance_north_m"], 0.0, atol=1e-9)


def test_the_log_holds_the_trajectory(freefall):
    from mcap.reader import make_reader

    with open(freefall.run_dir / "run.mcap", "rb") as f:
        summary = make_reader(f).get_summary()
    counts = {c.topic.lstrip("/"): summary.statistics.channel_message_counts.get(i, 0)
              for i, c in summary.channels.items()}
    for topic in ("vehicle/position_N", "vehicle/q_NB", "fdm/alt"):
        assert counts.get(topic) == 2001, topic  # ticks 0 .. 2000
