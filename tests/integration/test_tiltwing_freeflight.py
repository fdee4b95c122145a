"""``tiltwing_transition_freeflight``: the tilt-wing transition in JSBSim free flight under the
tiltwing_hold FMU, the schedule fed forward by a ``prescribed`` plugin with ``state: false``.

References and tolerances:

- the wiring (loader, a few steps through the CLI): the schedule publishes only the
  feed-forward signals (no vehicle state: JSBSim's), the FMU's commands reach the engine
  (``vehicle/rpm/*`` in the MCAP equal to the schedule at rest, where the errors are zero, to
  1e-9 relative), the transition figures are in ``summary.json``;
- plot-maneuver draws the schedule (its PNG signature) with the renamed signals;
- (validation marker) the full default run: status OK (no divergence) and the scenario's
  design goals, not a physical reference: altitude loss below 1 m, pitch within 5 deg of its
  set point, 12-18 m/s at the end (measured 0.60 m, 2.15 deg, 13.4 m/s; docs/maneuvers.md).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

from vortexhub.cli import app
from vortexhub.core.config import load_scenario

NAME = "tiltwing_transition_freeflight"
FIGURES = ("transition_altitude_loss_m", "transition_altitude_gain_m",
           "transition_peak_pitch_excursion_deg", "transition_pitch_min_deg",
           "transition_pitch_max_deg", "transition_end_speed_mps")


def test_the_schedule_publishes_the_feed_forward_only():
    scenario = load_scenario(NAME)
    spec = scenario.plugins["schedule"].cls("schedule", scenario.plugins["schedule"].config).spec()
    names = {s.name for s in spec.outputs}
    assert names == {"ctrl/tilt_ff/main", "ctrl/tilt_ff/tandem", "ctrl/rpm_ff/main",
                     "ctrl/rpm_ff/tandem", "ctrl/pitch_sp", "vehicle/collective/main",
                     "vehicle/collective/tandem"}


def test_freeflight_smoke_run(tmp_path):
    out = tmp_path / "run"
    result = CliRunner().invoke(app, ["run", NAME, "--out", str(out), "-q",
                                      "--set", "run.steps=4",
                                      "--set", "plugins.flight.config.transition.t0=0.0",
                                      "--set", "plugins.vtk.config.every=2"])
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "OK" and summary["steps"] == 4
    for name in FIGURES:
        assert math.isfinite(summary["figures"][name]), name
    from vortexhub.adapters.mcap_recording import open as open_recording

    rec = open_recording(out / "run.mcap")
    # held until release_time (0.15 s): no error, so the commands are the feed-forward
    np.testing.assert_allclose(rec["vehicle/rpm/main"].values, 1000.0, rtol=1e-9)
    np.testing.assert_allclose(rec["vehicle/rpm/tandem"].values, 750.0, rtol=1e-9)
    np.testing.assert_allclose(rec["vehicle/tilt/main"].values, math.pi / 2, rtol=1e-12)
    assert np.all(rec["aero/force_B"].values[:, 2] < 0.0)   # hover: the rotors lift
    assert list((out / "vtk").glob("particles_*.vtu"))
    assert (out / "plots" / "multirotor_transition.png").is_file()


def test_plot_maneuver_shows_the_schedule(tmp_path):
    png = tmp_path / "m.png"
    result = CliRunner().invoke(app, ["plot-maneuver", NAME, "--out", str(png)])
    assert result.exit_code == 0, result.output
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.validation
def test_freeflight_default_run(tmp_path):
    """The packaged default: hover -> transition in free flight (~12 min here)."""
    out = tmp_path / "run"
    result = CliRunner().invoke(app, ["run", NAME, "--out", str(out), "-q"])
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "OK"
    figures = summary["figures"]
    print({k: figures[k] for k in FIGURES}, f"wall {summary['wall_s']:.0f} s")
    assert figures["transition_altitude_loss_m"] < 1.0
    assert figures["transition_peak_pitch_excursion_deg"] < 5.0
    assert 12.0 < figures["transition_end_speed_mps"] < 18.0
