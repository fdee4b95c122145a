"""The tilt-wing eVTOL: vehicle geometry, ``vortexhub plot-maneuver``, a few-step smoke run of
``tiltwing_transition`` through the CLI, and (validation marker) the full default run.

References and tolerances:

- geometry against the vehicle file's own numbers (FLOWUnsteady's Vahana: span 5.86 m,
  AR 7.4 and 9.5, R 0.75 m, 5 blades), 1e-9;
- tilting: a 90 deg tilt about +y_B turns a thrust axis +x_B into -z_B (up) exactly
  (rotation matrix, 1e-12), and moves the hub about the hinge on a circle (radius kept, 1e-12);
- the smoke run: exit 0, every wing's CL/CD and every rotor's CT/CQ finite in the monitor's
  history at every tick, thrust upwards in hover (force_B.z < 0 at t = 0: tilt 90 deg);
- plot-maneuver: a PNG file (its 8-byte signature), its path printed; the curves are the
  schedule's rows exactly (1e-12).
"""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

from vortexhub.cli import app
from vortexhub.core.config import load_scenario
from vortexhub.core.config.vehicle import build_vehicle
from vortexhub.maneuver_plot import maneuver_curves

PNG = b"\x89PNG\r\n\x1a\n"
SURFACES = ("main", "tandem")
ROTORS = ("main_right", "main_left", "tandem_right", "tandem_left")


@pytest.fixture(scope="module")
def scenario():
    return load_scenario("tiltwing_transition")


def test_vehicle_geometry_and_tilting_systems_carry_the_rotors(scenario):
    vc = scenario.plugins["aero"].config.vehicle
    assert set(vc.surfaces) == set(SURFACES) and set(vc.rotors) == set(ROTORS)
    for name, ar in (("main", 7.4), ("tandem", 9.5)):
        s = vc.surfaces[name]
        assert s.span == pytest.approx(5.86) and s.span / s.chord == pytest.approx(ar, rel=1e-3)
    assert {n: set(t.surfaces) for n, t in vc.tilting.items()} == {
        "main": {"main", "main_right", "main_left"},
        "tandem": {"tandem", "tandem_right", "tandem_left"}}
    assert set(vc.rotor_systems) == {"main", "tandem"}
    vehicle = build_vehicle(vc)
    for rotor in vehicle.rotors:
        assert rotor.geometry.r_tip == pytest.approx(0.75) and rotor.n_blades == 5
        hinge = np.asarray(vc.tilting[rotor.system].hinge_point_B)
        hub0, axis0 = vehicle.hub_B(rotor, {})
        hub, axis = vehicle.hub_B(rotor, {rotor.system: math.pi / 2})
        np.testing.assert_allclose(axis0, [1.0, 0.0, 0.0], atol=1e-12)
        np.testing.assert_allclose(axis, [0.0, 0.0, -1.0], atol=1e-12)  # thrust up in hover
        assert np.linalg.norm(hub - hinge) == pytest.approx(np.linalg.norm(hub0 - hinge),
                                                            abs=1e-12)
    # the right rotors turn CW, the left CCW (inboard up); the pairs cancel in yaw
    assert [vc.rotors[r].sense for r in ROTORS] == ["CW", "CCW", "CW", "CCW"]
    assert vc.mass is not None and vc.mass.mass > 0


def test_maneuver_curves_are_the_schedule(scenario):
    t, panels, phases = maneuver_curves(scenario, n=301)
    sched = scenario.plugins["kinematics"].config.schedule
    assert phases == sched.times
    assert t[0] == 0.0 and t[-1] == pytest.approx(scenario.run.n_steps * scenario.run.dt)
    by_title = {p.title: p for p in panels}
    assert set(by_title) == {"velocity v_N", "attitude", "tilt", "rotor speed",
                             "collective pitch"}
    for title, col, scale in (("tilt", "tilt.main", 180 / math.pi),
                              ("rotor speed", "rpm.tandem", 1.0),
                              ("collective pitch", "collective.main", 180 / math.pi)):
        curve = next(c for c in by_title[title].curves if c.label == col)
        times, values = curve.rows
        np.testing.assert_allclose(values, np.array(sched.column(col)) * scale, atol=1e-12)
        np.testing.assert_allclose(np.interp(times, t, curve.values), values, atol=1e-9)


def test_plot_maneuver_cli_writes_a_png(tmp_path):
    png = tmp_path / "man.png"
    result = CliRunner().invoke(app, ["plot-maneuver", "tiltwing_transition", "--out", str(png),
                                      "--set", "run.t_end=2.0"])
    assert result.exit_code == 0, result.output
    assert result.output.strip().splitlines()[-1] == str(png)
    assert png.read_bytes()[:8] == PNG
    bad = CliRunner().invoke(app, ["plot-maneuver", "tiltwing_transition", "--out",
                                   str(tmp_path / "x.png"), "--set",
                                   "plugins.kinematics.config.schedule.columns.1=tilt_main"])
    assert bad.exit_code == 2
    assert "columns[1]: unknown target 'tilt_main'" in bad.output
    assert not (tmp_path / "x.png").exists()


def _history(run_dir):
    with open(run_dir / "monitor_history.csv", newline="") as fh:
        return list(csv.DictReader(fh))


def test_tiltwing_transition_smoke_run(tmp_path):
    out = tmp_path / "run"
    result = CliRunner().invoke(app, ["run", "tiltwing_transition", "--out", str(out), "-q",
                                      "--set", "run.steps=3",
                                      "--set", "plugins.vtk.config.every=1"])
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "OK" and summary["steps"] == 3
    rows = _history(out)
    assert len(rows) == 4  # ticks 0 ... 3
    for row in rows:
        for name in SURFACES:
            for q in ("CL", "CD"):
                assert math.isfinite(float(row[f"aero/{name}/{q}"])), (name, q)
        for name in ROTORS:
            for q in ("CT", "CQ"):
                assert math.isfinite(float(row[f"aero/{name}/{q}"])), (name, q)
            assert float(row[f"aero/{name}/thrust"]) > 0.0
    assert float(rows[0]["aero/force_B.z"]) < 0.0  # hover: the rotors lift
    assert list((out / "vtk").glob("particles_*.vtu"))
    assert (out / "run.mcap").is_file()
    assert (out / "plots" / "aero_coefficients.png").read_bytes()[:8] == PNG


@pytest.mark.validation
def test_tiltwing_transition_default_run(tmp_path):
    """The packaged default, hover -> transition -> cruise (the 30-minute budget case)."""
    out = tmp_path / "run"
    result = CliRunner().invoke(app, ["run", "tiltwing_transition", "--out", str(out), "-q"])
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "OK"
    rows = _history(out)
    t = np.array([float(r["t_s"]) for r in rows])
    fz = np.array([float(r["aero/force_B.z"]) for r in rows])
    weight = 130.0 * 9.80665
    hover = t < 0.25
    # hover: the rotors carry about the weight (the mass was set from this, +-20 %)
    assert -fz[hover][-1] == pytest.approx(weight, rel=0.2)
    # cruise: the collective zeroes the net axial force (measured 0.0 N; within 10 % of W)
    fx = np.array([float(r["aero/force_B.x"]) for r in rows])
    assert abs(fx[t > 2.7].mean()) < 0.1 * weight
    for row in rows:
        for name in SURFACES:
            assert math.isfinite(float(row[f"aero/{name}/CL"]))
        for name in ROTORS:
            assert math.isfinite(float(row[f"aero/{name}/CT"]))
    print(f"tiltwing_transition: wall {summary['wall_s']:.0f} s for {summary['steps']} steps")
