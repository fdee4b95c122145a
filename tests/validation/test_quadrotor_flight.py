"""The packaged quadrotor scenarios run in full (configs/quadrotor_hover_step.yaml,
configs/quadrotor_forward.yaml): the loop closes around the VPM rotor wakes.

References and tolerances:
- issue 16's acceptance: no divergence over the run and ``alt_steady_state_error_m`` <= 0.02
  (the altitude 1.5 s after the 1 m climb step);
- hover trim against thrust = weight at the isolated-rotor CT (Zawodny & Boyd 2016, 0.072):
  the trim speed within 10 % of the isolated-rotor speed; the margin is the rotor–rotor
  interaction (the side-by-side pair at s/D = 0.1 loses 14.6 % of its CT at these numerics,
  configs/rotor_rotor.yaml, i.e. +7.6 % of speed; the quadrotor's tip gap is s/D = 0.33) plus
  the reduced-fidelity wake's own CT error (+8 % for one rotor at the scenario's numerics,
  docs/multirotor.md "Numerics", i.e. -4 % of speed);
- forward flight: steady trims at 2.5 and 5 m/s, nose down (a multirotor tilts its thrust
  forward against the drag) and more so at the higher speed.
Runs through the front door (tens of minutes on 2 cores).
"""

from __future__ import annotations

import pytest

import vortexhub as vh


@pytest.mark.validation
def test_quadrotor_hover_step(tmp_path):
    result = vh.run("quadrotor_hover_step", ["plugins.vtk.enabled=false"], out=tmp_path / "run")
    fig = result.summary["figures"]
    print("\nquadrotor_hover_step:", {k: round(v, 4) for k, v in fig.items()
                                      if not k.startswith("final_")})
    assert result.status == "OK"
    assert fig["alt_steady_state_error_m"] <= 0.02
    assert fig["hover_rpm_ratio"] == pytest.approx(1.0, abs=0.10)
    assert fig["lateral_steady_state_error_m"] <= 0.1
    assert fig["alt_overshoot_pct"] < 30.0 and fig["lateral_overshoot_pct"] < 30.0


@pytest.mark.validation
def test_quadrotor_forward(tmp_path):
    result = vh.run("quadrotor_forward", ["plugins.vtk.enabled=false"], out=tmp_path / "run")
    fig = result.summary["figures"]
    print("\nquadrotor_forward:", {k: round(v, 4) for k, v in fig.items()
                                   if k.startswith(("trim", "hover"))})
    assert result.status == "OK"
    assert fig["trim1_speed_mps"] == pytest.approx(2.5, rel=0.05)
    assert fig["trim2_speed_mps"] == pytest.approx(5.0, rel=0.05)
    assert fig["trim2_pitch_deg"] < fig["trim1_pitch_deg"] < 0.0
    for k in (1, 2):
        assert abs(fig[f"trim{k}_altitude_change_m"]) < 0.05
